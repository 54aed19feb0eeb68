#pragma once

#include <string>

#include "optimal/time_optimal.h"

namespace cmgatlas {

struct ModifiedTrajectory {
  OptimalStatus status = OptimalStatus::kFailed;
  /// "kept_T": the approximate T was feasible; "raised_T": the smallest feasible T above it was used.
  std::string T_case;
  double T_approx_s = 0.0, T_s = 0.0;
  double rate_distance = 0.0;  ///< [rad²/s] Σ w_k ‖θ̇_k - θ̇_approx(t_k)‖² at the solution
  int iterations = 0;
  double wall_time_s = 0.0;
  Verification verification;
  OptimalTrajectory trajectory;
  ManeuverEstimate estimate;  ///< the approximate maneuver it modifies
  /// Why there is no verified trajectory when it is not the verification's own failure: "the time budget of 45 s
  /// is spent" (kModificationBudget_s), a solve that did not converge; "" otherwise.
  std::string message;
};

/// [s] The whole modification's budget over its solves (each IPOPT solve gets what is left, at most 60 s): typical
/// modifications take well under a second; poorly resolved ones at the edges of the ranges took minutes without it.
inline constexpr double kModificationBudget_s = 45.0;

/// Trajectory modification (Section 5.1, Fig. 9): the gimbal-rate profile nearest the approximate one (least squares
/// at the nodes) that reaches q_f exactly, returns the gimbals to θ0 and respects the bounds. T stays at the
/// approximate value when that is feasible; otherwise the smallest feasible T above it (a minimum-time solve with
/// T ≥ T_approx) is used, with the reference profile stretched to it. The reference for the control simulation.
/// A result that misses only the attitude tolerance is solved again on 2, 4 and 8 times `segments` (long maneuvers);
/// the trajectory's size is the resolution used.
ModifiedTrajectory modify_trajectory(const Spacecraft& spacecraft, const Eigen::Vector3d& axis, double angle_rad,
                                     int segments = 48);

}  // namespace cmgatlas
