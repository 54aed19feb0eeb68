#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "cmg/cmg_array.h"

namespace cmgatlas {

/// Every gimbal solution of three CMGs of an array, h_a(θ_a) + h_b(θ_b) + h_c(θ_c) = r [-] (unit momenta, as
/// array_inverse_kinematics solves them with the other CMGs held), within a travel bound of θ0: found exactly, as the
/// real roots of one polynomial, rather than by sampling θ_a.
///
/// With θ_a = γ + φ and t = tan(φ/2), CMG b's (cos θ_b, sin θ_b) solves two linear equations whose coefficients
/// are linear in (cos φ, sin φ): g_c·h_b = g_c·(r − h_a) (CMG c makes nothing along its gimbal axis) and
/// (r − h_a)·h_b = |r − h_a|²/2 (so that |r − h_a − h_b| = 1, CMG c's momentum). By Cramer's rule
/// cos θ_b = X/(D(1+t²)) and sin θ_b = Y/(D(1+t²)), a unit vector exactly where P(t) = X² + Y² − D²(1+t²)²
/// vanishes, a polynomial of degree 8: at most 8 solutions on a stretch of θ_a. A momentum out of the three arcs'
/// reach (their support function along ±g_k, where two arcs must make g_k·r, and along the direction from their
/// momentum at θ0) has none. Otherwise the real roots of P on the stretches within the bound τ (|φ| ≤ min(τ, π/2)
/// about θ0_a, |φ'| ≥ π − τ about θ0_a + π; so |t| ≤ 1), narrowed to where g_c·h_a leaves what CMG b's arc can make
/// along g_c (and g_b·h_a what CMG c's can make along g_b), are isolated by subdividing P's Bernstein form
/// (Descartes' rule of signs:
/// coefficients of one sign, no root; one sign change, one root), refined by Newton's method inside their
/// brackets, and polished by Newton's method on the three momentum equations as array_inverse_kinematics polishes
/// its roots. Two roots closer than 1e-13 in t are one candidate, which the polish keeps when it makes the
/// momentum to 1e-9 (a fold).
class ThreeCmgInverse {
 public:
  /// `cmgs` = (a, b, c), three distinct CMGs of `array`, and `theta0_rad` their angles [rad] from which the travel
  /// is measured. Nothing of `array` is kept by reference.
  ThreeCmgInverse(const CmgArray& array, const std::array<int, 3>& cmgs, const Eigen::Vector3d& theta0_rad);

  /// The order array_inverse_kinematics solves three CMGs in: (a, b, c) with b's gimbal axis least parallel to c's.
  static std::array<int, 3> conditioned_order(const CmgArray& array, const std::array<int, 3>& cmgs);

  enum class Outcome { kSolved, kDegenerate };
  /// Appends to `out` every solution (θ_a, θ_b, θ_c) [rad, each in [-π, π]] of the momentum r [-] with
  /// max_i |wrap(θ_i − θ0_i)| ≤ max_travel_rad (and perhaps some up to kTravelSlackRad beyond it), distinct to
  /// 1e-9 rad. kDegenerate, with nothing appended, where the closed form does not hold: P vanishes for every θ_a (a
  /// continuum, as where two CMGs' momenta cancel), the two equations are dependent for every θ_a, or b's gimbal axis
  /// is parallel to c's. array_inverse_kinematics solves those.
  Outcome solve(const Eigen::Vector3d& r, double max_travel_rad, std::vector<Eigen::Vector3d>& out) const;

  static constexpr double kTravelSlackRad = 1e-9;  ///< [rad] far above the polished angles' rounding

 private:
  // A stretch of θ_a = γ + φ, |φ| ≤ π/2: CMG a's unit momentum there is cos φ A + sin φ E, and the products of
  // A and E that the two equations need [-].
  struct Stretch {
    double gamma = 0.0;  // [rad]
    Eigen::Vector3d A = Eigen::Vector3d::Zero(), E = Eigen::Vector3d::Zero();
    double gc_A = 0, gc_E = 0, A_ab = 0, E_ab = 0, A_eb = 0, E_eb = 0;
    // g_k·h_a(γ + φ) = P_k cos φ + Q_k sin φ [-] for k = c (index 0) and b (index 1): CMG a along their axes
    std::array<double, 2> P{}, Q{};
  };
  static constexpr int kMaxRanges = 32;  // t ranges of a stretch at most (16 a base range, two base ranges)
  // The terms of a travel bound τ [rad] that solve() needs: cos τ, sin τ, the chord 2 sin(τ/2), what CMG i's arc
  // can make along ±g_k (arc_reach[k][i][0] along +g_k, [1] along -g_k) and the two other arcs together
  // (axis_reach[k]) [-].
  struct TauTerms {
    std::uint64_t owner = 0;  // the id_ of the instance they are of
    double tau = -1.0, cos_tau = 1.0, sin_tau = 0.0, chord = 0.0;
    double t_near = 0.0, t_far = 1.0;  // [-] tan(min(τ, π/2)/2) and tan((π - τ)/2) (1 for τ ≤ π/2)
    double arc_reach[3][3][2] = {}, axis_reach[3][2] = {};
  };
  // τ's terms, kept per thread (the searches call solve() with one bound many times in a row).
  const TauTerms& tau_terms(double tau) const;
  // The t ranges of stretch `s` (t = tan(φ/2), θ_a = γ + φ) within the `count` ranges `base` where CMGs b and c
  // can make the rest within τ: where g_c·h_a leaves what CMG b's arc can make along g_c, and g_b·h_a what CMG c's
  // can make along g_b. At most kMaxRanges, written to `out`; their count.
  int admissible_ranges(const Stretch& s, const std::array<double, 2>* base, int count, const Eigen::Vector3d& r,
                        const TauTerms& terms, std::array<double, 2>* out) const;
  // The candidate at root t of stretch `s`: the three angles [rad], before the polish; false when it has none.
  bool candidate(const Stretch& s, double t, const Eigen::Vector3d& r, const double* X, const double* Y,
                 const double* D, double D_scale, Eigen::Vector3d& theta) const;
  // Appends the solutions on `count` ranges of t of stretch `s` within τ [rad]; false when the closed form
  // degenerates.
  bool add_solutions(const Stretch& s, const std::array<double, 2>* ranges, int count, const Eigen::Vector3d& r,
                     double tau, size_t first, std::vector<Eigen::Vector3d>& out) const;
  // True when no solution within τ can make r [-]: r beyond three unit momenta, or beyond the reach of the three
  // arcs of travel τ (their support function) along ±g_k or along the direction from their momentum at θ0 to r.
  bool out_of_reach(const Eigen::Vector3d& r, const TauTerms& terms) const;
  // Polishes a candidate and appends it when its travel is within τ and it is not among out[first..] already.
  void keep(Eigen::Vector3d theta, const Eigen::Vector3d& r, double tau, size_t first,
            std::vector<Eigen::Vector3d>& out) const;
  // Newton's method on h_a + h_b + h_c = r from `theta` while it reduces the error; true when it ends below 1e-9.
  bool polish(const Eigen::Vector3d& r, Eigen::Vector3d& theta) const;
  Eigen::Vector3d unit_momentum(int k, double theta) const { return std::cos(theta) * a_[k] + std::sin(theta) * e_[k]; }

  std::array<Eigen::Vector3d, 3> g_, a_, e_;  // gimbal axes, reference directions and g × a of (a, b, c)
  std::array<Eigen::Vector3d, 3> c0_, s0_;    // [-] each unit momentum at θ0, and g × it
  double g_c0_[3][3] = {}, g_s0_[3][3] = {};  // [-] g_k·c0_i and g_k·s0_i
  Eigen::Vector3d theta0_, momentum0_;        // [rad] θ0, and [-] the momentum the three make there
  double alpha_ = 0, beta_ = 0;               // [-] g_c·a_b, g_c·e_b
  std::array<Stretch, 2> stretches_;          // centred on θ0_a and on θ0_a + π
  bool degenerate_ = false;                   // b's gimbal axis parallel to c's
  std::uint64_t id_ = 0;                      // unique to each construction (copies share it, and their data)
};

}  // namespace cmgatlas
