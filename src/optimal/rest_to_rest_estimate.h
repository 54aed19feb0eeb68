#pragma once

#include "cmg/spacecraft.h"
#include "maneuver/approximate.h"

namespace cmgatlas {

/// An approximate rest-to-rest maneuver for any array, the time-optimal solver's first guess where the planner
/// (approximate_minimum_time) gives none: the eigen-axis coast at ω_c = h_mag / ‖Jα̂‖ (Eq. 32) with the CMG momentum
/// h_mag ê, ê = -Jα̂ / ‖Jα̂‖; its gimbal angles θc by damped Newton steps from θ0 along the line s h_mag ê,
/// s = 0 → 1 (so that θc is the state the array reaches from θ0 without a jump); the drive of Eq. 35 for the largest
/// travel; T = T_gimbal + φf/ω_c (Eq. 33). h_mag is the fraction of the envelope h_env (along ê) of least T among
/// kRestToRestFractions with T_c ≥ 0 (Eq. 31). Infeasible when none gives angles (or angle_rad is 0).
ManeuverEstimate rest_to_rest_estimate(const Spacecraft& spacecraft, const Eigen::Vector3d& axis, double angle_rad);

/// The approximate maneuver the time-optimal solve and the modification start from: the planner's
/// (approximate_minimum_time); for an array of other than 4 CMGs where it has none, rest_to_rest_estimate()'s (for 4
/// CMGs, the roof's and the pyramids', a maneuver without an approximate one stays without a guess, as before).
ManeuverEstimate solver_estimate(const Spacecraft& spacecraft, const Eigen::Vector3d& axis, double angle_rad);

/// [-] The fractions of h_env tried: well inside the envelope first, where the momentum line meets fewer internal
/// singular states, then ever smaller for short maneuvers (whose T_c would be negative).
inline constexpr double kRestToRestFractions[] = {0.85, 0.7, 0.55, 0.4, 0.25, 0.15, 0.08, 0.04, 0.02, 0.01};

}  // namespace cmgatlas
