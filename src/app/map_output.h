#pragma once

#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "maneuver/maneuver_map.h"

namespace cmgatlas::app {

/// Per-direction CSV: one row per (angle, direction) with the estimate's fields, status and wall time.
/// Fields that a failed row lacks are empty, never NaN.
std::string map_csv(const ManeuverMap& map);

/// The summary: {"angles": [{"angle_deg", "directions", "cells", "failed", "mean_T_s", "area_weighted_mean_T_s",
/// "min_T_s", "max_T_s", "wall_time_s", "paper_mean_T_s", ...}], "grid", "mode", "threads", ...}.
nlohmann::json map_summary_json(const ManeuverMap& map);

/// The Table 3-style text summary, with the paper's published mean beside ours.
void print_map_table(const ManeuverMap& map, std::ostream& out);

}  // namespace cmgatlas::app
