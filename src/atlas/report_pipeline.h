#pragma once

#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "atlas/figures.h"
#include "atlas/report_metrics.h"
#include "config/scenario.h"

namespace cmgatlas::atlas {

/// How large a report is: the grids, the optimal solves, the meshes and the figures.
struct ReportPreset {
  std::string name;
  std::string approx_grid, optimal_grid;
  int starts = 3, nodes = 32, mesh_level = 5;
  int figure_width_px = 1600, figure_height_px = 1200;
  double figure_dpi = 200.0;
};

/// "paper", "quick" or "full"; throws InputError naming "preset" for another.
ReportPreset report_preset(const std::string& name);

/// What a report runs.
struct ReportRequest {
  ReportPreset preset;
  /// The maps' scenario and the modification's and simulation's: with a config both are that config; without, the
  /// paper's Table 2 and Table 5.
  Scenario maps_scenario, control_scenario;
  int jobs = 2;  ///< optimal worker processes
  bool quiet = false;
  std::optional<std::map<std::string, Metric>> baseline;
  std::string baseline_name;  ///< how the report names the baseline (the folder the user gave)
  std::time_t date = 0;       ///< the report's date (SOURCE_DATE_EPOCH when set)
  ProgressFn progress;        ///< the long stages' progress
};

/// How a report went.
struct ReportOutcome {
  std::vector<std::string> failures;     ///< failed or skipped stages, failed solves, a missing script
  std::vector<std::string> regressions;  ///< numbers beyond their tolerance against the baseline
  int failed_stages = 0;
  double total_wall_time_s = 0.0;
};

/// Runs every stage into `dir` (the report folder being built): the maps, the meshes, the modification, the
/// simulation, the figures, then index.html, the tables, report.json and timings.js. Every output but timings.js is
/// the same bytes for the same request and date; paths in them are relative to `dir`.
ReportOutcome build_report(const ReportRequest& request, const std::filesystem::path& dir);

}  // namespace cmgatlas::atlas
