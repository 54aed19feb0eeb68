#pragma once

#include <ctime>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "atlas/history/run_history.h"
#include "atlas/maps/map_compute.h"
#include "atlas/maps/map_import.h"
#include "atlas/report/report_metrics.h"
#include "atlas/runner/stage_cache.h"
#include "atlas/runner/stage_runner.h"
#include "atlas/stages/figures.h"
#include "config/scenario.h"
#include "render/print_size.h"

namespace cmgatlas::atlas {

/// How large a report is: the grids, the optimal solves, the meshes and the figures.
struct ReportPreset {
  std::string name;
  std::string approx_grid, optimal_grid;
  /// The eigen-axis maps' grid: each of their solves is several solves (the free path, its continuation to the
  /// path, and the other starts), so a coarser grid than the free path's. Empty: no eigen-axis maps.
  std::string eigen_grid;
  int starts = 3;
  int nodes = 0;  ///< N of the first optimal solves; 0: from each maneuver (initial_segments())
  int mesh_level = 5;
  render::PrintSize print;  ///< every figure's printed size and text
};

/// "paper", "quick" or "full"; throws InputError naming "preset" for another.
ReportPreset report_preset(const std::string& name);
/// The preset's eigen-axis maps on `spec` ("none": none). Throws InputError naming `field` for a grid that is not
/// a direction set, or one with a direction that the optimal maps' grid does not have.
void set_eigen_grid(ReportPreset& preset, const std::string& spec, const std::string& field);

/// A report's test hooks (tests/app): faults and regressions injected into a run. The CLI fills them from the
/// environment (io::Environment); a library caller sets them or leaves them empty.
struct ReportHooks {
  std::string fault_stage;     ///< the stage that crashes (in its child) or fails, as a fault would; empty: none
  std::string perturb_metric;  ///< NAME*FACTOR: this run's metric NAME multiplied by FACTOR; empty: none
  /// The model-viewer script to bundle (absent: the one scripts/setup.sh installs; a path that does not exist: none,
  /// as on a machine without it).
  std::optional<std::string> model_viewer_js;
};

/// One array of report --arrays and the θ0 [deg] its maps start from: spacecraft.theta0_deg of its scenario, one
/// angle per CMG as built.
struct ArrayChoice {
  ArrayConfig array;
  std::vector<double> theta0_deg;
};

/// What a report runs.
struct ReportRequest {
  ReportPreset preset;
  /// The maps' scenario and the modification's and simulation's: with a config both are that config; without, the
  /// paper's Table 2 and Table 5.
  Scenario maps_scenario, control_scenario;
  int jobs = 2;  ///< optimal worker processes
  std::optional<std::map<std::string, Metric>> baseline;
  std::string baseline_name;    ///< how the report names the baseline (the folder, or the run of the history)
  std::time_t date = 0;         ///< the report's date (SOURCE_DATE_EPOCH when set)
  StageCache* cache = nullptr;  ///< the stage cache, or none
  History* history = nullptr;   ///< where the run is recorded and the trends come from, or none
  std::string commit;           ///< the commit the history records (the build's unless CMGATLAS_COMMIT is set)
  StageEventFn events;          ///< progress of the whole run
  /// Maps computed beforehand (report --maps), by stage name: these stages take them instead of computing.
  std::map<std::string, ImportedMap> imported_maps;
  /// report --arrays: the CMG arrays set side by side under the maps' spacecraft (the maps' own array among them or
  /// not); empty: no comparison.
  std::vector<ArrayChoice> arrays;
  /// report --laws: the steering laws flown over the optimal map in closed loop; empty: no such section.
  std::vector<SteeringLaw> laws;
  /// report --agility: the scenario's approximate agility model, its envelope and the section "Agility envelope".
  bool agility = false;
  ReportHooks hooks;
};

/// One array of the comparison and the stages of its maps: the report's own approximate and free-path maps when it
/// is the maps' array, else maps of its own with the same options.
struct ComparedArray {
  ArrayConfig array;
  std::vector<double> theta0_deg;  ///< [deg] its maps' spacecraft.theta0_deg (ArrayChoice)
  std::string label;               ///< array_label
  std::string key;                 ///< its name in folders and metrics: "roof", "pyramid_54.74", "custom"
  bool is_main = false;
  std::string approx_stage, free_stage;
};

/// request.arrays with their stages, in the order given.
std::vector<ComparedArray> compared_arrays(const ReportRequest& request);

/// Sets request.arrays from names roof, pyramid, pyramid:SKEW_DEG with options :count=N and :failed=K[+K] (see
/// parse_array_spec) and config (the config's own array): two to four distinct arrays, each with the maps' θ0 when it
/// is a rest state of the array, else the rest state nearest it (rest_theta0_deg). Throws InputError naming `field`.
void set_arrays(ReportRequest& request, const std::vector<std::string>& names, const std::string& field);

/// One map of the report: its stage, its folder in the report (data/NAME) and what it computes.
struct ReportMap {
  std::string stage, name;
  MapRequest request;
  bool other_array = false;  ///< a map of another array than the scenario's (report --arrays)
};

/// The report's maps, in order: the approximate map, then the optimal maps with the final gimbals free and at θ0,
/// then per compared array that is not the maps' own its approximate and free-path maps.
std::vector<ReportMap> report_maps(const ReportRequest& request);

/// Takes the maps in `dir` that the report needs (report --maps): DIR/NAME for each of report_maps(), a `cmgatlas
/// map --out` or `merge --out` folder, each checked to be computed for this report's scenario and options; the maps
/// not there are computed as usual. Throws InputError naming `field` when a folder belongs to another scenario or
/// options (with the values that differ), when DIR holds a map folder the report has no use for, or when it holds none
/// of them.
void import_maps(ReportRequest& request, const std::filesystem::path& dir, const std::string& field);

/// How a report went.
struct ReportOutcome {
  std::vector<std::string> failures;     ///< failed or skipped stages, failed solves, a missing script
  std::vector<std::string> regressions;  ///< numbers beyond their tolerance against the baseline
  std::vector<std::string> cache_notes;  ///< corrupt cache entries found (and recomputed)
  std::vector<std::string> store_notes;  ///< results that could not be stored in the cache (full, read-only)
  int failed_stages = 0, stages = 0, cache_hits = 0;
  double total_wall_time_s = 0.0;
  std::int64_t history_run = 0;  ///< the run's id in the history (0: none)
  std::filesystem::path index;   ///< run_report: the report's index.html, now in place
};

/// The baseline `which` of request.history: "last" (the newest run of the same preset and scenario; on the first run
/// there is none, which baseline_name says and which is not an error) or a commit. Throws InputError naming `field`
/// when there is no such run.
void set_history_baseline(ReportRequest& request, const std::string& which, const std::string& field);

/// The hash of what a report ran: the preset and both scenarios (the history keeps trends per preset and scenario).
std::string report_scenario_hash(const ReportRequest& request);

/// Runs every stage into `dir` (the report folder being built): the maps, the meshes, the modification, the
/// simulation, the figures, then index.html, the tables, report.json and timings.js. Every output but timings.js is
/// the same bytes for the same request and date, whether its stages came from the cache or not (timings.js, history.js
/// and history/ are a record of the run); paths in them are relative to `dir`. With a history, the run is recorded
/// there and the History section shows the last runs of the same preset and scenario.
ReportOutcome build_report(const ReportRequest& request, const std::filesystem::path& dir);

}  // namespace cmgatlas::atlas
