#pragma once

#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "atlas/maps/optimal_map.h"
#include "config/scenario.h"
#include "maneuver/maneuver_map.h"

namespace cmgatlas::atlas {

/// The optimal part of a map run.
struct OptimalRun {
  OptimalOptions options;
  int jobs = 1;
  std::vector<std::optional<OptimalCell>> cells;  ///< the map's entry indexing
};

/// The summary: {"angles": [{"angle_deg", "directions", "cells", "failed", "mean_T_s", "area_weighted_mean_T_s",
/// "min_T_s", "max_T_s", "wall_time_s", "paper_mean_T_s", ..., "optimal": {...}}], "grid", "mode", "threads", ...}.
nlohmann::json map_summary_json(const ManeuverMap& map, const OptimalRun* optimal = nullptr);

/// A non-default array's provenance entry: its [array] keys of its kind (scenario_fields.h), each as the file gives
/// it, count and failed only when they are not the defaults.
nlohmann::json array_provenance(const ArrayConfig& array);

/// What a map's numbers depend on, for shards to be merged only with their own kind and for maps computed elsewhere
/// to be used only in their own report: {"spacecraft": {J_kgm2, hw_Nms, gimbal_rate_max_rad_s,
/// gimbal_accel_max_rad_s2, theta0_deg}, "grid", "mode", "angles_deg", "attitude", "optimal": {final_gimbals, path,
/// starts, nodes, max_nodes} or null}, and for an array other than the default "array": array_provenance() (a roof map
/// has no "array", so its provenance is as before). Thread and job counts are not part of it.
nlohmann::json map_provenance(const SpacecraftConfig& spacecraft, const std::string& grid_spec, Mode mode,
                              const std::vector<double>& angles_deg, bool with_attitude, const OptimalOptions* optimal,
                              const ArrayConfig* array = nullptr);

/// The provenance entries that differ, flattened to their paths: "spacecraft.hw_Nms = 0.1 in A, 0.05 in B; ...", with
/// `a_name` and `b_name` for A and B ("" when they are the same).
std::string provenance_differences(const nlohmann::json& a, const nlohmann::json& b, const std::string& a_name,
                                   const std::string& b_name);

/// A 16-hex-digit hash of the provenance's canonical JSON text: FNV-1a's steps (xor, times the 64-bit prime) from the
/// offset 1469598103934665603, which is not FNV's standard basis (14695981039346656037, one digit longer). Kept as it
/// is: every map folder written so far carries this hash, and `report --maps` compares it.
std::string provenance_hash(const nlohmann::json& provenance);

/// The Table 3-style text summary with the paper's values beside ours; with `optimal`, Table 3's optimal columns and
/// Table 4 too.
void print_map_table(const ManeuverMap& map, const OptimalRun* optimal, std::ostream& out);

}  // namespace cmgatlas::atlas
