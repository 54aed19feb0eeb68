#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "cmg/envelope.h"

namespace cmgatlas {

/// Gimbal angles, rates or accelerations of an array [rad, rad/s, rad/s^2]: one per CMG, 3 to 8, never on the heap.
using GimbalVector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 8, 1>;
/// A(θ) [-] of an array: 3×n, never on the heap.
using GimbalJacobian = Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 8>;
/// Any contiguous vector of gimbal angles (GimbalVector, Eigen::VectorXd, a fixed-size vector), read without a copy.
using GimbalAngles = Eigen::Ref<const Eigen::VectorXd>;

/// A single-gimbal CMG array: n CMGs, each with a unit gimbal axis g_i and a unit reference direction a_i ⊥ g_i.
/// CMG i's momentum is h_i(θ_i) = hw (cos θ_i a_i + sin θ_i (g_i × a_i)); its column of A is ∂h_i/∂θ_i / hw =
/// g_i × h_i / hw.
class CmgArray {
 public:
  /// The paper's roof array: g = (x, y, -x, -y) and a = (y, -x, -y, x) exactly (the pyramid at β = 90°), whose
  /// momentum, Jacobian and envelope are the closed forms of Eqs. 7 and 9 and Table 1, and whose inverse kinematics
  /// and exact mode are Section 4.3's (src/maneuver chooses them by analytic_roof()).
  static CmgArray roof();
  /// The pyramid family, skew angle β [rad] from the pyramid's axis z: a = (y, -x, -y, x) and
  /// g_i = sin β (x, y, -x, -y)_i + cos β z. At β = 90° it is the roof, with the same θ and signs.
  static CmgArray pyramid(double skew_rad);
  /// An n-CMG pyramid (3 ≤ n ≤ 8): CMG i (from 1) at azimuth ψ_i = 2π (i - 1) / n from +x, counter-clockwise about
  /// z, g_i = sin β_i (cos ψ_i, sin ψ_i, 0) + cos β_i z and a_i = z × (cos ψ_i, sin ψ_i, 0). `skews_rad` holds one
  /// β for every CMG or one per CMG. For n = 4 and one β it is pyramid(β), bit for bit (ψ_i at exact quadrants).
  static CmgArray pyramid(int count, const std::vector<double>& skews_rad);
  /// This array with the CMGs numbered in `failed` (1-based, as number() gives them) spun down: they contribute no
  /// momentum and no column of A. The result is a general array (never the analytic roof) that keeps the others'
  /// numbers. Throws InputError naming `field` for a number not in the array, one given twice, fewer than 3 CMGs
  /// left, or CMGs left whose gimbal axes are all parallel.
  CmgArray without(const std::vector<int>& failed, const std::string& field) const;
  /// An array given by its axes (normalised here). Throws InputError naming `field` unless 3 ≤ n ≤ 8, the rows have
  /// length 3 and are non-zero, a_i ⊥ g_i within 1e-9 after normalising, and the array has full rank.
  static CmgArray custom(const std::vector<Eigen::Vector3d>& gimbal_axes,
                         const std::vector<Eigen::Vector3d>& reference_dirs, const std::string& field);

  int size() const { return static_cast<int>(g_.size()); }
  /// Whether the closed forms of the paper's roof apply (CmgArray::roof()). Only src/cmg and src/maneuver ask: every
  /// other layer calls the array's functions, which choose.
  bool analytic_roof() const { return analytic_roof_; }
  /// Whether the paper's tables and figures (Tables 1, 3 and 4, Fig. 2) describe this array: the roof's.
  bool has_paper_values() const { return analytic_roof_; }
  /// CMG i's number [1-based] in the array as built: i + 1 unless a CMG before it has failed (it is then skipped).
  int number(int i) const { return numbers_[static_cast<size_t>(i)]; }
  /// Pairs (i, j) of CMGs [0-based] whose momenta cancel on a one-parameter family that the time-optimal problem's
  /// end rows describe: the roof's (1, 3) and (2, 4), θ3 = -θ1 and θ4 = -θ2 (their gimbal axes are opposite); none
  /// for another array.
  std::vector<std::pair<int, int>> cancelling_pairs() const;
  const Eigen::Vector3d& gimbal_axis(int i) const { return g_[i]; }
  const Eigen::Vector3d& reference_dir(int i) const { return a_[i]; }
  /// CMG i's unit momentum at θ_i [-]: cos θ_i a_i + sin θ_i (g_i × a_i).
  Eigen::Vector3d cmg_direction(int i, double theta_rad) const { return disk_direction(i, theta_rad); }

  /// h_cmg(θ) [N*m*s] = Σ h_i(θ_i) (Eq. 7 for the roof).
  Eigen::Vector3d momentum(GimbalAngles theta_rad, double hw_Nms) const;
  /// A(θ) [-], 3×n: column i = g_i × (cos θ_i a_i + sin θ_i (g_i × a_i)) (Eq. 9 for the roof).
  GimbalJacobian jacobian(GimbalAngles theta_rad) const;
  /// ∂²h0/∂θ_i² [-] (h0 = h_cmg / hw): minus CMG i's unit momentum.
  Eigen::Vector3d second_derivative(GimbalAngles theta_rad, int i) const;
  /// A rest state near `start` [rad]: gimbal angles with h_cmg(θ) = 0 (within 1e-13 hw), by Gauss–Newton steps of
  /// least norm (Δθ = -Aᵀ (A Aᵀ)⁻¹ h / hw, damped until |h| decreases) from `start`, and then from 64 starts spread
  /// over the torus (a fixed sequence), keeping the one of least ‖wrap(θ - start)‖∞. None when no start converges.
  std::optional<Eigen::VectorXd> rest_state_near(GimbalAngles start) const;
  /// The envelope along `direction` (non-zero): for the roof Table 1 with its region; for another array
  /// envelope_radius() with EnvelopeType::kNotRoof.
  EnvelopeRadius envelope(const Eigen::Vector3d& direction, double hw_Nms) const;

  /// The support function s(u) = hw Σ |P_i u| (P_i = I - g_i g_iᵀ) of the momentum set [N*m*s per unit u].
  double support(const Eigen::Vector3d& u, double hw_Nms) const;

  /// The envelope radius [N*m*s] along `direction` (non-zero): r(d) = min over u with u·d = 1 of s(u), a convex
  /// problem in the plane u·d = 1, solved by damped Newton steps on a smoothing of s whose width goes to 1e-12.
  /// `u_out`, when given, receives the minimiser: the envelope point is then Σ hw P_i u / |P_i u| (the
  /// singular momentum S_ε(u) = hw Σ ε_i P_i u / |P_i u| with every sign ε_i = +1: the envelope).
  double envelope_radius(const Eigen::Vector3d& direction, double hw_Nms, Eigen::Vector3d* u_out = nullptr) const;

  /// The gimbal angles [rad] of the singular state with singular direction u (non-zero) and signs ε_i = ±1: CMG i
  /// along ε_i P_i u / |P_i u|, so that every column of A is ⊥ u. On a seam (u along g_i, |P_i u| ≤ 1e-12 |u|)
  /// CMG i takes the limit from the side of `seam_tangent` t (⊥ u): ε_i P_i t / |P_i t|, the state that u + s t
  /// reaches as s → 0+.
  Eigen::VectorXd singular_angles(const Eigen::Vector3d& u, const std::vector<int>& signs,
                                  const Eigen::Vector3d& seam_tangent = Eigen::Vector3d::Zero()) const;
  /// S_ε(u) = hw Σ ε_i P_i u / |P_i u| [N*m*s]: the singular momentum of that state (all ε_i = +1: the envelope).
  Eigen::Vector3d singular_momentum(const Eigen::Vector3d& u, const std::vector<int>& signs, double hw_Nms) const;

  enum class SingularClass { kElliptic, kHyperbolic, kDegenerate };
  /// The class of a singular state θ with singular direction u (A(θ)ᵀ u = 0): the quadratic form diag(h_i·u) on
  /// the null space of A(θ), definite (elliptic: no null motion leaves the state), indefinite (hyperbolic), or
  /// singular within 1e-12 (degenerate), the test of Bedrossian et al. and of Kurokawa. For n - rank A = 1 the form is
  /// one number: definite unless it is zero.
  SingularClass singular_class(const Eigen::VectorXd& theta_rad, const Eigen::Vector3d& u) const;

 private:
  CmgArray(std::vector<Eigen::Vector3d> g, std::vector<Eigen::Vector3d> a);
  // CMG i's momentum direction at θ_i: cos θ_i a_i + sin θ_i (g_i × a_i) [-].
  Eigen::Vector3d disk_direction(int i, double theta_rad) const;
  // P_i u = u - g_i (g_i·u): u projected on CMG i's gimbal plane.
  Eigen::Vector3d project(int i, const Eigen::Vector3d& u) const;
  std::vector<Eigen::Vector3d> g_, a_;
  std::vector<int> numbers_;  // 1-based numbers of the CMGs as built
  bool analytic_roof_ = false;
};

}  // namespace cmgatlas
