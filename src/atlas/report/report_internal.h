#pragma once

// Internal to atlas/report/: the stages, the model builder and the report's text and figures share these. Outside
// the part, include "atlas/report.h".

#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "agility/agility_model.h"
#include "atlas/maps/map_compute.h"
#include "atlas/report/report_pipeline.h"
#include "atlas/runner/stage_runner.h"
#include "atlas/stages/modification.h"
#include "atlas/stages/simulation.h"
#include "atlas/stages/timemap_surface.h"
#include "render/figure.h"

namespace cmgatlas::atlas {

/// The report's stages by name (a stage's `needs` names these).
inline const std::string kApproxStage = "approximate map";
inline const std::string kFreeStage = "optimal map (final gimbals free)";
inline const std::string kInitialStage = "optimal map (final gimbals initial)";
inline const std::string kEigenFreeStage = "optimal map (eigen-axis path, final gimbals free)";
inline const std::string kEigenInitialStage = "optimal map (eigen-axis path, final gimbals initial)";
inline const std::string kMeshStage = "meshes";
inline const std::string kModifyStage = "trajectory modification";
inline const std::string kSimulateStage = "control simulation";
inline const std::string kEnvelopeFigure = "figure: envelope";
inline const std::string kHistoryStage = "run history";
inline const std::string kLawsStage = "closed-loop steering laws";
inline const std::string kAgilityStage = "agility model";

/// The typed results of a report's stages; empty where a stage failed or was skipped.
struct ReportRuns {
  std::optional<MapRun> approx, free, initial, eigen_free, eigen_initial;
  std::vector<TimemapSlice> approx_slices, free_slices, initial_slices;
  std::optional<ModificationRun> modification;
  std::optional<SimulationRun> simulation;
  /// report --arrays: the other arrays' maps and their free-path slices, by stage (compared_slices_of).
  std::map<std::string, std::optional<MapRun>> compared;
  std::map<std::string, std::vector<TimemapSlice>> compared_slices;
  /// report --laws: the free-path map flown in closed loop by each law, its slices and each law's worst path.
  std::optional<MapRun> laws;
  std::vector<TimemapSlice> laws_slices;
  std::vector<ClosedLoopPath> law_paths;
  /// report --agility: the scenario's approximate agility model (agility_grid of the preset).
  std::optional<AgilityData> agility;
  std::string gl_renderer = "unknown (the envelope figure failed)";
};

/// The map stage of a label of the report's numbers ("approx", "free", "initial", "eigen_free", "eigen_initial").
const std::string& map_stage_of(const std::string& label);
/// The run a map stage fills (a compared array's own map stage: runs.compared).
std::optional<MapRun>& map_run_of(ReportRuns& runs, const std::string& stage);
const std::optional<MapRun>& map_run_of(const ReportRuns& runs, const std::string& stage);

/// What the figure jobs draw from, and the renderer they share.
struct FigureContext {
  const ReportRequest& request;
  const ReportRuns& runs;
  std::filesystem::path dir;
  std::function<render::FigureRenderer&()> renderer;
};

/// How the report draws its time maps: on the icosphere of the preset's mesh level, the approximate T computed there
/// for the report's approximate map.
SurfaceSampling report_sampling(const ReportRequest& request);

/// A compared array's free-path slices: the report's own for the maps' array; empty where its map failed.
const std::vector<TimemapSlice>& compared_slices_of(const ReportRuns& runs, const ComparedArray& array);

/// The one colour range of the compared arrays' time maps at `angle`: over their approximate and optimal T.
ColorRange compared_range(const ReportRuns& runs, const std::vector<ComparedArray>& arrays, double angle);

/// report --laws: the stage that flies the free-path map in closed loop with each law (after the maps).
void run_laws(const ReportRequest& request, StageRunner& runner, ReportRuns& runs);

/// report --agility: the agility model's grid of a preset, latlong:10 for quick and latlong:3 for the others.
std::string agility_grid(const ReportPreset& preset);
/// report --agility: the stage that computes the scenario's approximate agility model and writes it as
/// data/agility.h5 and data/agility.csv.
void run_agility(const ReportRequest& request, StageRunner& runner, ReportRuns& runs);
/// The times [s] of the report's agility envelope (default_envelope_times_s), and the one its surface draws.
std::vector<double> report_agility_times_s(const AgilityModel& model);
double report_agility_surface_time_s(const AgilityModel& model);

/// The report's figures as jobs of one batch, each with the stages it needs.
std::vector<BatchJob> figure_jobs(const FigureContext& context);

/// The report model from the runs, written as index.html, tables/*.csv and *.tex, report.json and timings.js; with a
/// history, the run recorded and history.js and history/ written; the outcome's failures and regressions filled in.
void write_report_files(const ReportRequest& request, const ReportRuns& runs, StageRunner& runner,
                        const std::filesystem::path& dir, ReportOutcome& outcome);

}  // namespace cmgatlas::atlas
