#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config/scenario.h"
#include "optimal/time_optimal.h"

namespace cmgatlas::atlas {

/// A time-optimal solve (Section 4.6) of the scenario's maneuver, verified independently.
struct OptimalRequest {
  Scenario scenario;  ///< maneuver.axis, maneuver.angle_deg, the spacecraft and its array
  OptimalOptions options;
  /// When given: the folder (an OutputFolder of kind "optimal", replaced whole) that receives optimal.json and, when
  /// solved, trajectory.csv.
  std::optional<std::filesystem::path> out;
};

/// A solve, what it wrote and whether it is the verified solution asked for.
struct OptimalSolve {
  double angle_deg = 0.0;  ///< [deg] the maneuver's angle
  OptimalOptions options;
  OptimalResult result;
  nlohmann::json json;                           ///< optimal.json (optimal_json())
  std::optional<std::filesystem::path> written;  ///< the folder written, when `out` was given
  /// Why there is no verified solution ("no solution: ..." or "the best solution is not verified: ..."; "" when
  /// there is one).
  std::string failure;
};

/// Checks the request (InputError naming maneuver.axis, maneuver.angle_deg in [0, 180], the optimal.* of
/// validate(OptimalOptions), or out for the folder), claims `out` before the solve so that a bad folder fails at once,
/// solves and writes the folder whole. Throws std::runtime_error, writing nothing, when a value of the result is not
/// finite (a failed solve's missing values are nulls by design, never a NaN written as one).
OptimalSolve run_optimal_solve(const OptimalRequest& request);

/// optimal.json: status, T, the approximate T and the ratio (null without a solution), iterations, starts, the
/// verification (null without a solution) and every start's outcome.
nlohmann::json optimal_json(const OptimalResult& result, double angle_deg);
/// Every start's outcome of a solve, as optimal.json's starts_tried.
nlohmann::json starts_json(const std::vector<StartOutcome>& outcomes);

}  // namespace cmgatlas::atlas
