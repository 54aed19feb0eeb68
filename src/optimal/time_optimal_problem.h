#pragma once

#include <utility>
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
  /// Free final gimbals ending on the family of the array's cancelling pairs (CmgArray::cancelling_pairs(), which
  /// cover every CMG: the roof's θ3 = -θ1, θ4 = -θ2, mod 2π). There h_cmg = 0 holds identically, but its Jacobian
  /// (Eq. 9) has rank 2 everywhere (the columns of a pair coincide), so the three momentum rows are dependent and the
  /// NLP loses its constraint qualification. On that family the end rows are instead θi + θj = 2π pair_turns[p], one
  /// per pair p = (i, j): linear, independent, and the same set locally.
  bool final_on_pair_family = false;
  std::vector<int> pair_turns;  ///< one per cancelling pair; a missing one is 0
  /// Empty: minimise T. Otherwise (one per node): minimise Σ w_k ‖θ̇_k - rate_reference_k‖², the trajectory
  /// modification of Section 5.1 (with T fixed through T_min_s = T_max_s).
  std::vector<GimbalVector> rate_reference;
};

/// Direct transcription of the rest-to-rest minimum-time problem (SPEC "The optimal solution").
///
/// Variables, for an array of m CMGs (3 to 8): per node k = 0..N the state (θ, θ̇, q); per segment the control u = θ̈
/// (constant on the segment) and the Hermite–Simpson midpoint q_m; and T. The gimbal states are integrated exactly (θ̇
/// linear, θ quadratic in each segment), so the bounds at the nodes hold along the whole trajectory. The attitude
/// follows q̇ = ½ Ω(ω(θ)) q with ω = -J⁻¹ h_cmg(θ) (Eqs. 5, 52), collocated by Hermite–Simpson with θ(t) evaluated
/// exactly inside the segment. End conditions: θ̇(T) = 0, vec(q_f† ⊗ q(T)) = 0, and h_cmg(θ(T)) = 0 (free) or θ(T) = θ0
/// (initial). The eigen-axis path adds e_j · h_cmg(θ_k) = 0 (j = 1, 2, e_j ⊥ Jα̂) at every interior node. Exact
/// first and second derivatives.
class TimeOptimalProblem : public NlpProblem {
 public:
  TimeOptimalProblem(const TranscriptionSetup& setup, std::vector<double> x0);

  /// (3m + 8) N + 2m + 5 for m CMGs on N segments (20 N + 13 for 4).
  static int variable_count(int gimbals, int segments) { return (3 * gimbals + 8) * segments + 2 * gimbals + 5; }
  int num_variables() const override { return variable_count(m_, n_); }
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

  // Variable layout: node k's θ, θ̇ (m each) and q (4); then segment k's u (m) and q_m (4); then T.
  int theta(int k) const { return (2 * m_ + 4) * k; }
  int rate(int k) const { return (2 * m_ + 4) * k + m_; }
  int quat(int k) const { return (2 * m_ + 4) * k + 2 * m_; }
  int ctl(int k) const { return (2 * m_ + 4) * (n_ + 1) + (m_ + 4) * k; }
  int mid(int k) const { return ctl(k) + m_; }
  int T_index() const { return num_variables() - 1; }
  int segments() const { return n_; }
  int gimbals() const { return m_; }
  /// Rows (2m + 8) k .. (2m + 8) k + 2m + 7 are segment k's defects (θ, θ̇: m each; q_m, q: 4 each); the end and
  /// path rows follow.
  int num_defect_rows() const { return (2 * m_ + 8) * n_; }

 private:
  // The derivatives' kernels, fixed-size in the number of CMGs (instantiated for 3 to 8).
  template <int NG>
  friend class TranscriptionKernel;
  void weights(double T, std::vector<double>& w) const;
  void add_objective_hessian(const double* x, double sigma, SparseAccumulator& acc) const;
  int end_gimbal_rows() const;  // the momentum rows (3) or the pair rows (one per pair), free final gimbals only
  TranscriptionSetup s_;
  int n_, m_;
  std::vector<std::pair<int, int>> pairs_;  // the array's cancelling pairs
  std::vector<double> x0_;
  Eigen::Matrix3d W_;  // ω = W h0(θ), W = -hw J⁻¹
  Eigen::Vector4d q_f_;
  Eigen::Matrix<double, 3, 4> L_final_;  // vec(q_f† ⊗ q) = L q
  Eigen::Vector3d e1_, e2_;              // ⊥ Jα̂
};

}  // namespace cmgatlas
