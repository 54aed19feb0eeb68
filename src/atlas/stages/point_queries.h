#pragma once

#include <optional>
#include <string>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "cmg/envelope.h"
#include "config/scenario.h"
#include "maneuver/approximate.h"

namespace cmgatlas::atlas {

/// The momentum envelope of the scenario's array in one direction.
struct EnvelopeRequest {
  Scenario scenario;                              ///< spacecraft.hw_Nms and the array
  Eigen::Vector3d dir = Eigen::Vector3d::Zero();  ///< [-] any non-zero length
};

/// Throws InputError unless envelope.dir is finite and non-zero (validate_axis()).
void validate(const EnvelopeRequest& request);

/// The envelope radius in the request's direction.
struct EnvelopePoint {
  double h_env_Nms = 0.0;  ///< [N*m*s]
  /// The roof's region of Table 1 (2H-x, 2H-y, 4H); none for another array, whose radius is its support function.
  std::optional<EnvelopeType> type;
  std::string array_kind;  ///< array.kind
  nlohmann::json json;     ///< dir (unit), h_env_Nms, h_env_over_hw, type (or null), array, hw_Nms, skew_deg (pyramid)
};

/// The roof's radius by Table 1 (the fast path, with its region); any other array's by its support function. Throws
/// InputError as validate() does.
EnvelopePoint envelope_point(const EnvelopeRequest& request);

/// The approximate minimum-time rest-to-rest maneuver (Section 4) of the scenario.
struct ManeuverRequest {
  Scenario scenario;  ///< maneuver.axis, maneuver.angle_deg, maneuver.mode, the spacecraft and its array
};

/// Throws InputError unless maneuver.axis is finite and non-zero and maneuver.angle_deg in [0, 180].
void validate(const ManeuverRequest& request);

/// The estimate of the request's maneuver.
struct ManeuverPoint {
  ManeuverEstimate estimate;
  /// [deg] The approximate trajectory's final attitude error, integrated (when the estimate is kOk).
  std::optional<double> final_attitude_error_deg;
  double wall_time_s = 0.0;  ///< of the estimate
  nlohmann::json json;       ///< the estimate's fields (Eqs. 30, 31, 35), the error and the wall time
  /// Why there is no maneuver ("infeasible: ..."; "" when the estimate is kOk).
  std::string failure;
};

/// Estimates the maneuver (ApproximateOptions with maneuver.mode). Throws InputError as validate() does, and
/// std::runtime_error when a value of a feasible estimate is not finite.
ManeuverPoint maneuver_point(const ManeuverRequest& request);

}  // namespace cmgatlas::atlas
