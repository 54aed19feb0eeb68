#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cmg/spacecraft.h"
#include "maneuver/approximate.h"
#include "optimal/time_optimal_problem.h"

namespace cmgatlas {

std::string_view to_string(FinalGimbals f);
std::string_view to_string(PathConstraint p);
/// "free" | "initial"; "free" | "eigenaxis". Throw InputError naming `field` otherwise.
FinalGimbals parse_final_gimbals(std::string_view text, std::string_view field);
PathConstraint parse_path(std::string_view text, std::string_view field);

struct OptimalOptions {
  FinalGimbals final_gimbals = FinalGimbals::kFree;
  PathConstraint path = PathConstraint::kFree;
  /// N of the first solves: piecewise-constant θ̈ segments; 0 chooses it from the maneuver (initial_segments()).
  int segments = 0;
  /// The resolution follows the maneuver: a solution that misses the attitude tolerance is solved again on a finer
  /// grid (N times an integer, warm-started from it) until it verifies or N would pass this cap.
  int max_segments = 256;
  int starts = 3;  ///< multi-start: approximate guess, the seeds, then time-scaled and perturbed guesses
  /// Stop the starts once two of them have verified the same T (within 1e-6 relative): a further start lands on it
  /// too nearly always (measured: 1 in 24 improved, by 0.02%), and the map runs a third faster.
  bool stop_when_two_agree = true;
  double attitude_tolerance_rad = 0.01 * 3.141592653589793 / 180.0;  ///< verified final error to accept (0.01°)
  /// Verified bound violation to accept (Verification::max_bound_violation) [rad/s, rad/s^2 for bounds up to 1;
  /// relative to the bound above]: IPOPT relaxes a bound b by 1e-8 max(1, |b|), which at θ̈max = 1e4 rad/s^2 is 1e-4.
  double bound_tolerance = 1e-6;
  /// End conditions to accept, checked on the integrated trajectory. The NLP meets them to its constraint tolerance
  /// (about 1e-8); these leave two orders of magnitude for the integration.
  double final_rate_tolerance_rad_s = 1e-6;  ///< ‖θ̇(T)‖∞ [rad/s]
  double final_momentum_tolerance = 1e-6;    ///< |h_cmg(θ(T))| / (4 hw) [-]
  double final_gimbal_tolerance_rad = 1e-6;  ///< ‖wrap(θ(T) − θ0)‖∞ [rad], when the gimbals must return
  int max_iterations = 400;
  bool limited_memory_hessian = false;  ///< benchmark baseline only
  /// [s] The whole solve's budget (every start, refinement and continuation step; each IPOPT solve gets what is left
  /// of it, at most 60 s): starts that would begin after it are skipped, and a solve without a converged start says
  /// so. A typical solve takes well under a second; badly resolved maneuvers at the edges of the ranges
  /// (docs/ranges.md) took minutes without it.
  double max_wall_time_s = 45.0;
  /// [s] Each IPOPT solve's own limit within that budget, so that one start that wanders (measured: 0.3 s per
  /// iteration under heavy regularisation) leaves time for the refinement of another.
  double max_solve_wall_time_s = 15.0;
  /// When the optimal T lands on an end of its search interval [0.2, 4] T_approx, that end is moved by this factor
  /// and the solve continued from the solution, up to max_T_widenings times; a T still on it is reported unverified.
  double T_widening = 5.0;
  int max_T_widenings = 4;
};

/// A range of whole numbers, both ends included, and its text in validate()'s messages.
struct CountRange {
  int lo, hi;
  const char* text;
  bool contains(int n) const { return n >= lo && n <= hi; }
};
/// The counts validate() accepts: OptimalOptions::starts; segments (or 0, chosen from the maneuver); max_segments.
inline constexpr CountRange kOptimalStarts{1, 50, "[1, 50]"};
inline constexpr CountRange kOptimalSegments{4, 400, "[4, 400]"};
inline constexpr CountRange kOptimalMaxSegments{4, 1024, "[4, 1024]"};

/// Throws InputError for the first option that breaks its rule, naming it "optimal.<member>" with its value and the
/// rule ("optimal.starts = 0: must be a whole number in [1, 50]"): the counts within kOptimalStarts,
/// kOptimalSegments (or 0) and kOptimalMaxSegments, segments at most max_segments, every tolerance finite and > 0,
/// max_iterations >= 1, both wall-time budgets finite and >= 0, T_widening finite and > 1, max_T_widenings >= 0.
/// solve_time_optimal() checks its options with it.
void validate(const OptimalOptions& options);

/// A solved trajectory: node states and the piecewise-constant control.
struct OptimalTrajectory {
  double T_s = 0.0;
  std::vector<GimbalVector> theta_rad, rate_rad_s;  ///< N + 1 nodes, at t_k = k T/N, one angle per CMG
  std::vector<Eigen::Vector4d> q;                   ///< N + 1 nodes (scalar last)
  std::vector<GimbalVector> accel_rad_s2;           ///< N segments
};

/// A solved neighbour (a nearby direction or angle of a map) to start from: its control, stretched in time by
/// T_approx / T_approx_s of the two maneuvers, is integrated from θ0 into a first guess.
struct OptimalSeed {
  OptimalTrajectory trajectory;
  double T_approx_s = 0.0;  ///< [s] the approximate time of the seed's own maneuver
  std::string label;        ///< where it comes from, for the start's outcome
};

/// How one start (or one refinement) of a solve ended. Code branches on it; StartOutcome::outcome says it in words.
enum class StartStatus {
  kVerified,       ///< converged, and the solution passed the verification
  kUnverified,     ///< converged, and the verification failed
  kNotConverged,   ///< IPOPT did not converge, or was not reached (a starting point that is not finite)
  kSkippedBudget,  ///< not run: the solve's time budget (OptimalOptions::max_wall_time_s) was spent
  kSkippedAgreed,  ///< not run: two earlier starts had verified the same T (OptimalOptions::stop_when_two_agree)
};
/// True for the two statuses of a start that was not run.
bool is_skipped(StartStatus status);

/// What one start (or one refinement) of a solve gave.
struct StartOutcome {
  std::string start;          ///< "approximate x1", "seed <label>", "refined from N", "eigenaxis continuation"...
  int segments = 0;           ///< N of this solve
  std::string solver_status;  ///< IPOPT's outcome
  int iterations = 0;
  double T_s = 0.0;  ///< [s] when the NLP converged, else 0
  StartStatus status = StartStatus::kNotConverged;
  /// `status` in words: "verified", "not converged" (with the reason when IPOPT was not reached), why the
  /// verification failed, or why the start was skipped.
  std::string outcome;
  double wall_time_s = 0.0;
};

/// Independent check of a trajectory: the solved control integrated with an adaptive Runge–Kutta (Dormand–Prince
/// 5(4), tolerance 1e-12) from the initial state.
struct Verification {
  double final_attitude_error_rad = 0.0;  ///< against q_f
  /// max over t of (|θ̇| - θ̇max)+ / max(1, θ̇max) and (|θ̈| -
  /// θ̈max)+ / max(1, θ̈max): absolute for bounds up to 1
  /// [rad/s, rad/s^2], relative above (as IPOPT relaxes its bounds)
  double max_bound_violation = 0.0;
  double final_momentum_Nms = 0.0;      ///< |h_cmg(θ(T))| (zero momentum at rest)
  double final_rate_rad_s = 0.0;        ///< ‖θ̇(T)‖∞
  double final_gimbal_error_rad = 0.0;  ///< ‖wrap(θ(T) − θ0)‖∞ (checked when the gimbals must return)
  double max_defect = 0.0;              ///< largest collocation defect of the NLP solution
  /// max over t of |h_cmg − (h_cmg · ê) ê| / hw, ê = Jα̂/|Jα̂| (8 points per segment): how far the momentum
  /// leaves the eigen-axis line, which the eigen-axis path holds at the nodes. Reported, not a pass/fail criterion.
  double max_off_axis_momentum = 0.0;
};

/// [-] Two verified T within this relative difference are the same solution (the NLP's own tolerance is far below).
inline constexpr double kSameTRelative = 1e-6;

/// Why a solution is unverified: the first end condition or bound its verification fails, in the order
/// check_verification() tests them, or (kTOnBound) a T on an end of its search interval that the widening of that
/// interval did not move (OptimalOptions::T_widening).
enum class VerificationFailure { kNone, kAttitude, kBounds, kFinalRate, kFinalMomentum, kFinalGimbals, kTOnBound };

/// A verification judged against the tolerances: the failure, and its message naming the quantity, the value and
/// the tolerance ("final attitude error 0.97 deg > 0.01"; "" when it passes).
struct VerificationCheck {
  VerificationFailure failure = VerificationFailure::kNone;
  std::string message;
  bool passed() const { return failure == VerificationFailure::kNone; }
};

enum class OptimalStatus { kOk, kUnverified, kFailed };
std::string_view to_string(OptimalStatus status);

struct OptimalResult {
  OptimalStatus status = OptimalStatus::kFailed;
  std::string solver_status;  ///< IPOPT's outcome for the kept start
  /// Why the kept start is unverified (kNone when verified), and that in words ("" when verified), with what the
  /// refinement found appended ("... at the cap of 256 segments (128 used)").
  VerificationFailure verification_failure = VerificationFailure::kNone;
  std::string verification_message;
  FinalGimbals final_gimbals = FinalGimbals::kFree;
  PathConstraint path = PathConstraint::kFree;
  double T_s = 0.0;          ///< [s] optimal time
  double T_approx_s = 0.0;   ///< [s] approximate method (paper mode)
  double ratio = 0.0;        ///< T / T_approx
  int iterations = 0;        ///< IPOPT iterations of the kept start
  int total_iterations = 0;  ///< over all starts
  int starts = 0;            ///< starts tried
  int best_start = -1;       ///< index of the kept start (or refinement) in `outcomes`
  int segments = 0;          ///< N of the kept solution: the resolution the maneuver needed
  int refinements = 0;       ///< solves on a finer grid after the starts
  double wall_time_s = 0.0;
  std::vector<StartOutcome> outcomes;  ///< every start and refinement, in order
  Verification verification;
  OptimalTrajectory trajectory;
  /// The eigen-axis path only: the best free-path solution its solve found (the free path it continues from, and the
  /// free path solved again from the eigen-axis solution when that one is shorter). None for the free path.
  std::shared_ptr<const OptimalResult> free_path;
};

/// The time-optimal maneuver about `axis` by angle_rad, from the approximate trajectory as the first guess.
/// Keeps the shortest verified solution over the starts.
/// `seeds` are extra starts from solved neighbours (tried right after the approximate guess). A solution that misses
/// only the attitude tolerance is refined (OptimalOptions::max_segments). The eigen-axis path also starts from the
/// free-path solution, with the path constraint tightened by continuation. Throws InputError for options that
/// validate() refuses.
OptimalResult solve_time_optimal(const Spacecraft& spacecraft, const Eigen::Vector3d& axis, double angle_rad,
                                 const OptimalOptions& options, const std::vector<OptimalSeed>& seeds = {});

/// N of the first solves for a maneuver, from its approximate profile: enough segments that each gimbal phase
/// (T_gimbal of Eq. 35, at each end) spans at least 6, at least 28 and at most 64 in all, a multiple of 4.
int initial_segments(const ManeuverEstimate& estimate);

/// A consistent guess from a control: θ and θ̇ integrated exactly from θ0 at rest, q by RK4 (8 steps per half
/// segment), with the Hermite–Simpson midpoints in q_mid.
OptimalTrajectory trajectory_from_control(const Spacecraft& spacecraft, const std::vector<GimbalVector>& accel_rad_s2,
                                          double T_s, std::vector<Eigen::Vector4d>* q_mid);

/// Integrates a trajectory's control and checks it (see Verification). `max_defect` is left 0.
Verification verify_trajectory(const Spacecraft& spacecraft, const Eigen::Vector3d& axis, double angle_rad,
                               const OptimalTrajectory& trajectory, FinalGimbals final_gimbals);

/// ê = Jα̂ / |Jα̂|: the line the eigen-axis path keeps the momentum on (−h_cmg = Jω ∥ Jα̂).
Eigen::Vector3d eigen_axis_momentum_direction(const Spacecraft& spacecraft, const Eigen::Vector3d& axis);
/// |h0 − (h0 · ê) ê| with h0 = h_cmg(θ) / hw: how far the momentum is off that line, over hw.
double off_axis_momentum(const Spacecraft& spacecraft, GimbalAngles theta_rad, const Eigen::Vector3d& e);

/// Whether a verification passes the options' tolerances for the formulation (every end condition: attitude, zero
/// final rate, zero momentum, θ(T) = θ0 when `final_gimbals` is kInitial, and the bounds), and if not, the first it
/// fails. The final rate's tolerance is relative for θ̇max above 1 rad/s, as the bounds'
/// (OptimalOptions::bound_tolerance).
VerificationCheck check_verification(const Verification& verification, const OptimalOptions& options, double hw_Nms,
                                     FinalGimbals final_gimbals, double gimbal_rate_max_rad_s = 1.0);

/// NLP variables from a trajectory, and back.
std::vector<double> pack_trajectory(const TimeOptimalProblem& problem, const OptimalTrajectory& trajectory,
                                    const std::vector<Eigen::Vector4d>& q_mid);
OptimalTrajectory unpack_trajectory(const TimeOptimalProblem& problem, const std::vector<double>& x);

/// The Section 4.4 trajectory sampled on N segments (θ, θ̇ from the profile, θ̈ as segment averages, q
/// integrated), with its time stretched by time_scale. The first guess of the solver. For an array whose
/// approximate maneuver the planner does not give, `estimate` is rest_to_rest_estimate()'s and the profile its
/// drive (rest_to_rest_theta).
OptimalTrajectory approximate_guess(const Spacecraft& spacecraft, const ManeuverEstimate& estimate, int segments,
                                    double time_scale, std::vector<Eigen::Vector4d>* q_mid);

}  // namespace cmgatlas

#include "maneuver/reference_samples.h"

namespace cmgatlas {

/// A solved trajectory sampled every dt_s for tracking: θ from its exact piecewise-quadratic form, ω = -J⁻¹
/// h_cmg(θ) with the nominal J, and q integrated from Eq. 5 (RK4).
ReferenceSamples sample_reference(const Spacecraft& spacecraft, const OptimalTrajectory& trajectory, double dt_s);

}  // namespace cmgatlas
