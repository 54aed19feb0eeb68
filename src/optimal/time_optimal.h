#pragma once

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
  int segments = 32;  ///< N: piecewise-constant θ̈ segments
  int starts = 3;     ///< multi-start: approximate guess, then time-scaled and perturbed guesses
  double attitude_tolerance_rad = 0.01 * 3.141592653589793 / 180.0;  ///< verified final error to accept (0.01°)
  double bound_tolerance = 1e-6;  ///< verified bound violation to accept [rad/s, rad/s^2]
  /// End conditions to accept, checked on the integrated trajectory. The NLP meets them to its constraint tolerance
  /// (about 1e-8); these leave two orders of magnitude for the integration.
  double final_rate_tolerance_rad_s = 1e-6;  ///< ‖θ̇(T)‖∞ [rad/s]
  double final_momentum_tolerance = 1e-6;    ///< |h_cmg(θ(T))| / (4 hw) [-]
  double final_gimbal_tolerance_rad = 1e-6;  ///< ‖wrap(θ(T) − θ0)‖∞ [rad], when the gimbals must return
  int max_iterations = 400;
  bool limited_memory_hessian = false;  ///< benchmark baseline only
};

/// A solved trajectory: node states and the piecewise-constant control.
struct OptimalTrajectory {
  double T_s = 0.0;
  std::vector<Vector4d> theta_rad, rate_rad_s;  ///< N + 1 nodes, at t_k = k T/N
  std::vector<Eigen::Vector4d> q;               ///< N + 1 nodes (scalar last)
  std::vector<Vector4d> accel_rad_s2;           ///< N segments
};

/// Independent check of a trajectory: the solved control integrated with an adaptive Runge–Kutta (Dormand–Prince
/// 5(4), tolerance 1e-12) from the initial state.
struct Verification {
  double final_attitude_error_rad = 0.0;  ///< against q_f
  double max_bound_violation = 0.0;       ///< max over t of (|θ̇| - θ̇max)+ and (|θ̈| - θ̈max)+
  double final_momentum_Nms = 0.0;        ///< |h_cmg(θ(T))| (zero momentum at rest)
  double final_rate_rad_s = 0.0;          ///< ‖θ̇(T)‖∞
  double final_gimbal_error_rad = 0.0;    ///< ‖wrap(θ(T) − θ0)‖∞ (checked when the gimbals must return)
  double max_defect = 0.0;                ///< largest collocation defect of the NLP solution
};

enum class OptimalStatus { kOk, kUnverified, kFailed };
std::string_view to_string(OptimalStatus status);

struct OptimalResult {
  OptimalStatus status = OptimalStatus::kFailed;
  std::string solver_status;         ///< IPOPT's outcome for the kept start
  std::string verification_message;  ///< why the kept start is unverified ("" when verified)
  FinalGimbals final_gimbals = FinalGimbals::kFree;
  PathConstraint path = PathConstraint::kFree;
  double T_s = 0.0;          ///< [s] optimal time
  double T_approx_s = 0.0;   ///< [s] approximate method (paper mode)
  double ratio = 0.0;        ///< T / T_approx
  int iterations = 0;        ///< IPOPT iterations of the kept start
  int total_iterations = 0;  ///< over all starts
  int starts = 0;            ///< starts tried
  int best_start = -1;       ///< index of the kept start
  double wall_time_s = 0.0;
  Verification verification;
  OptimalTrajectory trajectory;
};

/// The time-optimal maneuver about `axis` by angle_rad, from the approximate trajectory as the first guess.
/// Keeps the shortest verified solution over the starts.
OptimalResult solve_time_optimal(const Spacecraft& spacecraft, const Eigen::Vector3d& axis, double angle_rad,
                                 const OptimalOptions& options);

/// Integrates a trajectory's control and checks it (see Verification). `max_defect` is left 0.
Verification verify_trajectory(const Spacecraft& spacecraft, const Eigen::Vector3d& axis, double angle_rad,
                               const OptimalTrajectory& trajectory, FinalGimbals final_gimbals);

/// Why a verification fails the options' tolerances for the formulation (every end condition: attitude, zero final
/// rate, zero momentum, θ(T) = θ0 when `final_gimbals` is kInitial, and the bounds), or "" when it passes.
std::string verification_failure(const Verification& verification, const OptimalOptions& options, double hw_Nms,
                                 FinalGimbals final_gimbals);

/// NLP variables from a trajectory, and back.
std::vector<double> pack_trajectory(const TimeOptimalProblem& problem, const OptimalTrajectory& trajectory,
                                    const std::vector<Eigen::Vector4d>& q_mid);
OptimalTrajectory unpack_trajectory(const TimeOptimalProblem& problem, const std::vector<double>& x);

/// The Section 4.4 trajectory sampled on N segments (θ, θ̇ from the profile, θ̈ as segment averages, q
/// integrated), with its time stretched by time_scale. The first guess of the solver.
OptimalTrajectory approximate_guess(const Spacecraft& spacecraft, const ManeuverEstimate& estimate, int segments,
                                    double time_scale, std::vector<Eigen::Vector4d>* q_mid);

}  // namespace cmgatlas

#include "maneuver/reference_samples.h"

namespace cmgatlas {

/// A solved trajectory sampled every dt_s for tracking: θ from its exact piecewise-quadratic form, ω = -J⁻¹
/// h_cmg(θ) with the nominal J, and q integrated from Eq. 5 (RK4).
ReferenceSamples sample_reference(const Spacecraft& spacecraft, const OptimalTrajectory& trajectory, double dt_s);

}  // namespace cmgatlas
