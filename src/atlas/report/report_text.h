#pragma once

// Internal to atlas/report/ (with report_internal.h). Outside the part, include "atlas/report.h".

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "atlas/report/report_internal.h"
#include "atlas/report/report_metrics.h"
#include "reports/report_model.h"

namespace cmgatlas::atlas {

/// The report's numbers and the sentences about them, each computed from the runs it describes.

/// The numbers a report compares and shows, from the typed runs.
struct ReportNumbers {
  std::map<std::string, Metric> metrics;  ///< report.json: reproducible numbers (report.failures set with the model)
  nlohmann::json timings;                 ///< timings.js: Table 4, the stages' and the total wall time, and metrics
  std::vector<std::string> failures;      ///< optimal solves that failed verification, per map and angle
  /// The maps' summaries (null where a map failed).
  nlohmann::json approx, free, initial, eigen_free, eigen_initial;
  /// What holding the eigen axis costs over the free path, on the directions both maps solved (eigen_path_costs).
  nlohmann::json eigen_costs;
  /// report --arrays, per compared array: {"label", "key" (its metrics' name), "radii_over_hw" (per direction of
  /// kRadiusDirections), "approx", "free" (the maps' summaries, null where a map failed)}.
  nlohmann::json compared = nlohmann::json::array();
};

/// The directions of the compared envelope radii: the axes and the diagonals, by name.
struct NamedDirection {
  const char* name;
  Eigen::Vector3d direction;  ///< not normalised
};
const std::vector<NamedDirection>& radius_directions();

/// Per final-gimbal condition ("free", "initial") and angle: {"angle_deg", "directions" (solved in both maps),
/// "mean_pct", "min_pct", "max_pct" (of T_eigen / T_free − 1), "shorter" (cells with T_eigen below T_free by more
/// than 1e-6 relative, which a time-optimal free path cannot allow), "adopted" (free-path cells taken from the
/// eigen-axis map's solves, adopt_free_paths)}; null where a map is missing.
nlohmann::json eigen_path_costs(const std::optional<MapRun>& free_path, const std::optional<MapRun>& eigen_path);

ReportNumbers report_numbers(const ReportRequest& request, const ReportRuns& runs, const StageRunner& runner,
                             double total_wall_time_s);

/// Table 3 beside the paper's values (when the maps ran the paper's Table 2 spacecraft) and what the ratios say.
reports::ReportSection table3_section(const ReportRequest& request, const ReportNumbers& numbers);

/// report --arrays: the arrays' envelopes, singular surfaces and time maps side by side, their envelope radii and
/// Table 3 for each under the same spacecraft, and what they say.
/// report --laws: "Steering laws against the optimum": per law a table over the angles, sentences from the data
/// (which law comes closest, where each is trapped and which singular surface its worst cell met), the heat maps per
/// angle and each law's worst path (run_laws' results).
reports::ReportSection laws_section(const ReportRequest& request, const ReportRuns& runs);
/// report --agility: "Agility envelope": the model's grid and file, the worst, mean and best reach per T as a table,
/// sentences from the data (the worst and best axes, the time every axis needs for the largest angle), the envelope's
/// heat maps and its surface (run_agility's model).
reports::ReportSection agility_section(const ReportRequest& request, const ReportRuns& runs);
reports::ReportSection comparison_section(const ReportRequest& request, const ReportRuns& runs,
                                          const ReportNumbers& numbers);

/// The numbers beyond their tolerance against the baseline (appended to `regressions`, one line each).
reports::ReportSection baseline_section(const ReportRequest& request, const ReportNumbers& numbers,
                                        std::vector<std::string>& regressions);

/// Where the scenario came from and whether the paper's values apply to it.
std::string scenario_sentence(const ReportRequest& request);
std::string modification_sentence(const ModificationRun& run);
std::string simulation_sentence(const SimulationRun& run);

/// What the free/free ratio means say against the approximate estimate, and which formulation the paper's ratio
/// means are closest to; "" when there is nothing to compare. Each argument: one value per angle, NaN where absent.
std::string ratio_sentence(const std::vector<double>& angles_deg, const std::vector<double>& free_means,
                           const std::vector<double>& initial_means, const std::vector<double>& paper_means);

/// Whether the maps' scenario is the paper's Table 2 spacecraft in paper mode (the paper's values apply).
bool is_paper_map_scenario(const Scenario& scenario);
/// Whether a time map of `angle_deg` draws the paper's Fig. 7: the paper's map scenario (is_paper_map_scenario) at
/// one of the angles of its Table 3.
bool is_paper_timemap(const Scenario& scenario, double angle_deg);

/// The bundled model-viewer script (npm @google/model-viewer, installed by scripts/setup.sh), or "" when missing;
/// `override` (ReportHooks::model_viewer_js): that file instead, or "" when it does not exist.
std::filesystem::path model_viewer_script(const std::optional<std::string>& override);

}  // namespace cmgatlas::atlas
