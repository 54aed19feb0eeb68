#pragma once

#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "app/optimal_map.h"
#include "maneuver/maneuver_map.h"

namespace cmgatlas::app {

/// The optimal part of a map run.
struct OptimalRun {
  OptimalOptions options;
  int jobs = 1;
  std::vector<std::optional<OptimalCell>> cells;  ///< the map's entry indexing
};

/// Per-direction CSV: one row per (angle, direction) of the map's shard with the estimate's fields, status and wall
/// time, and the optimal columns when `optimal` is given. Fields that a failed row lacks are empty, never NaN.
std::string map_csv(const ManeuverMap& map, const OptimalRun* optimal = nullptr);

/// The summary: {"angles": [{"angle_deg", "directions", "cells", "failed", "mean_T_s", "area_weighted_mean_T_s",
/// "min_T_s", "max_T_s", "wall_time_s", "paper_mean_T_s", ..., "optimal": {...}}], "grid", "mode", "threads", ...}.
nlohmann::json map_summary_json(const ManeuverMap& map, const OptimalRun* optimal = nullptr);

/// The Table 3-style text summary with the paper's values beside ours; with `optimal`, Table 3's optimal columns and
/// Table 4 too.
void print_map_table(const ManeuverMap& map, const OptimalRun* optimal, std::ostream& out);

}  // namespace cmgatlas::app
