#pragma once

#include <array>
#include <vector>

#include "cmg/spacecraft.h"
#include "optimal/nlp.h"

namespace cmgatlas {

enum class FinalGimbals { kFree, kInitial };
enum class PathConstraint { kFree, kEigenaxis };

/// What the transcription needs to know.
struct TranscriptionSetup {
  Spacecraft spacecraft;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit rotation axis
  double angle_rad = 0.0;
  FinalGimbals final_gimbals = FinalGimbals::kFree;
  PathConstraint path = PathConstraint::kFree;
  int segments = 32;
  double T_min_s = 1e-3, T_max_s = 1e3;  ///< bounds of T (equal: T fixed)
  /// The eigen-axis path rows hold within ±path_tolerance [-] (h_cmg / hw off the axis); 0: exactly. The
  /// continuation from the free path to the eigen-axis path tightens it step by step.
  double path_tolerance = 0.0;
  /// With the eigen-axis path, the final attitude rows are taken about the axis (= 0) and off it (within ± this
  /// band, in vec(q_f† ⊗ q(T))). On the path, ω ∥ α̂ makes the two off-axis rows redundant with the path rows
  /// but for the discretisation error between the nodes, so as equalities they leave the multipliers unbounded
  /// (measured: 5° maneuvers failed in 400 iterations with the dual infeasibility at 1e11). The verification checks
  /// the whole attitude error against its tolerance.
  double attitude_off_axis_band = 0.0;
  /// Free final gimbals ending on the pair family θ3 = -θ1, θ4 = -θ2 (mod 2π). There h_cmg = 0 holds identically,
  /// but its Jacobian (Eq. 9) has rank 2 everywhere (columns 1 and 3, and 2 and 4, coincide), so the three momentum
  /// rows are dependent and the NLP loses its constraint qualification. On that family the end rows are instead
  /// θ1 + θ3 = 2π pair_turns[0] and θ2 + θ4 = 2π pair_turns[1]: linear, independent, and the same set locally.
  bool final_on_pair_family = false;
  std::array<int, 2> pair_turns{0, 0};
  /// Empty: minimise T. Otherwise (one per node): minimise Σ w_k ‖θ̇_k - rate_reference_k‖², the trajectory
  /// modification of Section 5.1 (with T fixed through T_min_s = T_max_s).
  std::vector<Vector4d> rate_reference;
};

/// Direct transcription of the rest-to-rest minimum-time problem (SPEC "The optimal solution").
///
/// Variables: per node k = 0..N the state (θ, θ̇, q); per segment the control u = θ̈ (constant on the segment) and
/// the Hermite–Simpson midpoint q_m; and T. The gimbal states are integrated exactly (θ̇ linear, θ quadratic in
/// each segment), so the bounds at the nodes hold along the whole trajectory. The attitude follows q̇ = ½ Ω(ω(θ))
/// q with ω = -J⁻¹ h_cmg(θ) (Eqs. 5, 52), collocated by Hermite–Simpson with θ(t) evaluated exactly inside the
/// segment. End conditions: θ̇(T) = 0, vec(q_f† ⊗ q(T)) = 0, and h_cmg(θ(T)) = 0 (free) or θ(T) = θ0
/// (initial). The eigen-axis path adds e_j · h_cmg(θ_k) = 0 (j = 1, 2, e_j ⊥ Jα̂) at every interior node. Exact
/// first and second derivatives.
class TimeOptimalProblem : public NlpProblem {
 public:
  TimeOptimalProblem(const TranscriptionSetup& setup, std::vector<double> x0);

  int num_variables() const override { return 20 * n_ + 13; }
  int num_constraints() const override;
  void bounds(std::vector<double>& x_l, std::vector<double>& x_u, std::vector<double>& g_l,
              std::vector<double>& g_u) const override;
  std::vector<double> starting_point() const override { return x0_; }
  double objective(const double* x) const override;
  void objective_gradient(const double* x, double* grad) const override;
  void constraints(const double* x, double* g) const override;
  void jacobian(const double* x, SparseAccumulator& acc) const override;
  void hessian(const double* x, double sigma, const double* lambda, SparseAccumulator& acc) const override;
  /// Nondimensional scaling: time in units of τ = √(T_min T_max),
  /// gimbal rates in θ̇max, accelerations in θ̈max (and
  /// the rate defects with them). None (false) while every factor is within kUnscaledDecade of 1, as for the paper's
  /// spacecraft: their solves are the unscaled ones they were.
  bool scaling(double& objective_scale, std::vector<double>& x_scale, std::vector<double>& g_scale) const override;

  // Variable layout.
  int theta(int k) const { return 12 * k; }
  int rate(int k) const { return 12 * k + 4; }
  int quat(int k) const { return 12 * k + 8; }
  int ctl(int k) const { return 12 * (n_ + 1) + 8 * k; }
  int mid(int k) const { return 12 * (n_ + 1) + 8 * k + 4; }
  int T_index() const { return 20 * n_ + 12; }
  int segments() const { return n_; }
  /// Rows 16k..16k+15 are segment k's defects (θ, θ̇, q_m, q); the end and path rows follow.
  int num_defect_rows() const { return 16 * n_; }

 private:
  void weights(double T, std::vector<double>& w) const;
  // The steps of jacobian() and hessian(), which call them in this order (the accumulators rely on a fixed order).
  void add_linear_defect_jacobian(const double* x, int k, double h, SparseAccumulator& acc) const;
  void add_collocation_jacobian(const double* x, int k, int p, double h, SparseAccumulator& acc) const;
  void add_end_and_path_jacobian(const double* x, SparseAccumulator& acc) const;
  void add_objective_hessian(const double* x, double sigma, SparseAccumulator& acc) const;
  void add_gimbal_defect_hessian(const double* x, const double* lambda, int k, double h, double inv_n,
                                 SparseAccumulator& acc) const;
  void add_collocation_hessian(const double* x, const double* lambda, int k, int p, double h, double inv_n,
                               SparseAccumulator& acc) const;
  void add_end_and_path_hessian(const double* x, const double* lambda, SparseAccumulator& acc) const;
  TranscriptionSetup s_;
  int n_;
  std::vector<double> x0_;
  Eigen::Matrix3d W_;  // ω = W h0(θ), W = -hw J⁻¹
  Eigen::Vector4d q_f_;
  Eigen::Matrix<double, 3, 4> L_final_;  // vec(q_f† ⊗ q) = L q
  Eigen::Vector3d e1_, e2_;              // ⊥ Jα̂
};

}  // namespace cmgatlas
