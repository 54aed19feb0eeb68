#include "atlas/report/report_internal.h"

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "atlas/build_info.h"
#include "atlas/report/report_history.h"
#include "atlas/report/report_text.h"
#include "cmgatlas/version.h"
#include "errors/input_error.h"
#include "io/base64.h"
#include "reports/report_model.h"

#ifndef CMGATLAS_SOURCE_DIR
#define CMGATLAS_SOURCE_DIR "."
#endif
#ifndef CMGATLAS_LIBRARY_VERSIONS
#define CMGATLAS_LIBRARY_VERSIONS "unknown"
#endif

namespace cmgatlas::atlas {

namespace {

// The report's maps: the label of their numbers, their stage and the run they fill.
struct MapKind {
  const char* label;
  const std::string* stage;
  std::optional<MapRun> ReportRuns::*run;
};
const MapKind kMapKinds[] = {{"approx", &kApproxStage, &ReportRuns::approx},
                             {"free", &kFreeStage, &ReportRuns::free},
                             {"initial", &kInitialStage, &ReportRuns::initial},
                             {"eigen_free", &kEigenFreeStage, &ReportRuns::eigen_free},
                             {"eigen_initial", &kEigenInitialStage, &ReportRuns::eigen_initial}};

}  // namespace

const std::string& map_stage_of(const std::string& label) {
  for (const MapKind& k : kMapKinds)
    if (label == k.label) return *k.stage;
  throw std::logic_error("not a map label: " + label);
}

std::optional<MapRun>& map_run_of(ReportRuns& runs, const std::string& stage) {
  for (const MapKind& k : kMapKinds)
    if (stage == *k.stage) return runs.*k.run;
  return runs.compared[stage];
}

const std::optional<MapRun>& map_run_of(const ReportRuns& runs, const std::string& stage) {
  static const std::optional<MapRun> none;
  for (const MapKind& k : kMapKinds)
    if (stage == *k.stage) return runs.*k.run;
  const auto it = runs.compared.find(stage);
  return it == runs.compared.end() ? none : it->second;
}
namespace {

namespace fs = std::filesystem;
using reports::ReportFigure;
using reports::ReportModel;
using reports::ReportSection;
using reports::ReportTable;

std::string matrix_text(const Eigen::Matrix3d& m) {
  std::string s = "[";
  for (int i = 0; i < 3; ++i)
    s += std::string(i ? "; " : "") + shortest(m(i, 0)) + " " + shortest(m(i, 1)) + " " + shortest(m(i, 2));
  return s + "]";
}

// θ0 [deg] of the scenario's array as built (a custom array's own, else spacecraft.theta0_deg).
std::string theta0_text(const Scenario& s) {
  std::string t;
  for (double v : built_theta0_deg(s)) t += (t.empty() ? "[" : ", ") + shortest(v);
  return t + "]";
}

std::vector<std::string> parameter_row(const std::string& name, const Scenario& s) {
  const SpacecraftConfig& c = s.spacecraft;
  return {name,
          matrix_text(c.J_kgm2),
          shortest(c.hw_Nms),
          shortest(c.gimbal_rate_max_rad_s),
          shortest(c.gimbal_accel_max_rad_s2),
          theta0_text(s),
          array_label(s.array)};
}

// The spacecraft of each stage and, in a second table, its settings: two compact tables of one line per stage.
ReportSection parameters_section(const ReportRequest& q) {
  const Scenario& m = q.maps_scenario;
  const Scenario& c = q.control_scenario;
  std::string angles;
  for (double a : m.map.angles_deg) angles += (angles.empty() ? "" : ", ") + shortest(a);
  const Eigen::Vector3d& ax = c.maneuver.axis;
  const std::string maps = "grids " + q.preset.approx_grid + " (approximate), " + q.preset.optimal_grid +
                           " (optimal); phi_f " + angles + " deg; " + std::string(to_string(m.maneuver.mode)) + " mode";
  const std::string control = "axis [" + shortest(ax[0]) + ", " + shortest(ax[1]) + ", " + shortest(ax[2]) +
                              "], phi_f " + shortest(c.maneuver.angle_deg) + " deg; kp " + shortest(c.control.kp_Nm) +
                              ", kd " + shortest(c.control.kd_Nms_rad) + ", epsilon " + shortest(c.control.epsilon) +
                              ", reference " + c.control.reference + "; J_r = J + " +
                              matrix_text(c.control.J_actual_offset_kgm2) + " (Eq. 58)";
  const std::string control_name = "modification and control";
  ReportSection s{"parameters", "Parameters", {}, {}, {}};
  s.paragraphs.push_back(scenario_sentence(q));
  s.tables.push_back(
      {"parameters",
       "The spacecraft and CMG array of each stage, as it ran",
       "The maps' row drives the maps, meshes and their figures; the control row the modification, "
       "the simulation and their figures.",
       {"stages", "J [kg m^2]", "hw [Nms]", "rate max [rad/s]", "accel max [rad/s^2]", "theta0 [deg]", "CMG array"},
       {parameter_row("maps", m), parameter_row(control_name, c)},
       true});
  s.tables.push_back({"settings",
                      "The settings of each stage",
                      "The full scenarios, as resolved TOML, are in the run metadata.",
                      {"stages", "settings"},
                      {{"maps", maps}, {control_name, control}},
                      true});
  return s;
}

ReportSection envelope_section(const ReportRequest& q, const fs::path& dir, ReportModel& model, bool meshes_ok) {
  const ArrayConfig& array = q.maps_scenario.array;
  const bool roof = to_cmg_array(array).has_paper_values();
  ReportSection s{"envelope", "Envelope and singular surfaces" + std::string(roof ? " (Fig. 2)" : ""), {}, {}, {}};
  s.figures.push_back({"fig-envelope",
                       roof ? "Momentum envelope (Table 1)"
                            : "Momentum envelope of the " + array_label(array) + " (its support function)",
                       "axes in hw",
                       "figures/envelope.png",
                       {},
                       {"meshes/envelope.glb", "meshes/envelope.vtp", "meshes/envelope.ply", "meshes/envelope.obj",
                        "meshes/envelope.stl"}});
  s.figures.push_back({"fig-singular",
                       roof ? "Singular surfaces: external (the envelope) blue, internal orange"
                            : "Singular surfaces of the " + array_label(array) +
                                  ": elliptic orange, hyperbolic blue (translucent), one surface per sign set",
                       "axes in hw",
                       "figures/singular.png",
                       {},
                       {"meshes/singular.glb", "meshes/singular.vtp", "meshes/singular.ply", "meshes/singular.obj"}});
  // Interactive views: model-viewer bundled into the folder, each GLB inlined as a data URI (works from file://).
  const fs::path mv = model_viewer_script(q.hooks.model_viewer_js);
  if (mv.empty()) {
    model.failures.push_back(
        "interactive views: the model-viewer script is missing (scripts/setup.sh installs it into tools/js)");
    return s;
  }
  fs::create_directories(dir / "assets");
  fs::copy_file(mv, dir / "assets/model-viewer-umd.min.js", fs::copy_options::overwrite_existing);
  model.model_viewer_script = "assets/model-viewer-umd.min.js";
  if (meshes_ok) {
    s.figures[0].interactive_glb_base64 = io::base64_of_file((dir / "meshes/envelope.glb").string());
    s.figures[1].interactive_glb_base64 = io::base64_of_file((dir / "meshes/singular.glb").string());
  }
  return s;
}

// Per angle: Fig. 7 (approximate | optimal | ratio) and its heat maps, each single figure linked.
void add_angle_figures(ReportSection& s, const ReportRequest& q, const ReportRuns& runs, double angle) {
  const std::string as = shortest(angle);
  const std::string fr = "data/map_optimal_free/map.csv", in = "data/map_optimal_initial/map.csv";
  const std::string tm = "meshes/timemap_", fig = "figures/timemap_";
  const int level = q.preset.mesh_level;
  std::string caption;
  for (const TimemapSlice& sl : runs.free_slices)
    if (sl.angle_deg == angle && sl.ratio.directions.size() >= 4)
      caption =
          "Approximate and optimal share one colour range. " +
          timemap_surface_description(sl, TimemapKind::kOptimal, level, report_sampling(q).approximate.has_value());
  std::vector<std::string> meshes;
  for (const char* k : {"approx", "optimal", "ratio"})
    for (const char* ext : {".glb", ".vtp", ".ply"}) meshes.push_back(tm + k + "_" + as + "deg" + ext);
  s.figures.push_back({"fig7-" + as,
                       "Approximate | optimal (free/free) | T_opt / T_approx, phi_f = " + as + " deg" +
                           (is_paper_timemap(q.maps_scenario, angle) ? " (Fig. 7)" : ""),
                       caption,
                       "figures/fig7_" + as + "deg.png",
                       {fr},
                       meshes});
  s.figures.back().links = {{"approximate", fig + "approx_" + as + "deg.png"},
                            {"optimal", fig + "optimal_" + as + "deg.png"},
                            {"ratio", fig + "ratio_" + as + "deg.png"},
                            {"optimal with the gimbals back to theta0", fig + "optimal_initial_" + as + "deg.png"},
                            {"its ratio", fig + "ratio_initial_" + as + "deg.png"}};
  s.figures.push_back({"heat-" + as,
                       "The same as latitude-longitude heat maps, phi_f = " + as + " deg",
                       "On the optimal map's grid, " + q.preset.optimal_grid + ".",
                       "figures/heatmaps_" + as + "deg.png",
                       {fr, in},
                       {}});
  s.figures.back().links = {{"approximate on " + q.preset.approx_grid, "figures/heatmap_approx_" + as + "deg.png"},
                            {"ratio", "figures/heatmap_ratio_" + as + "deg.png"}};
}

// An interactive view of the time-map meshes, one angle and kind at a time (the mesh stage's GLBs).
void add_interactive_timemaps(const ReportRequest& q, const fs::path& dir, ReportSection& s) {
  ReportFigure f{"interactive-timemaps",
                 "Time maps, interactive: every angle's approximate, optimal and ratio mesh",
                 "The meshes of the figures' smooth surfaces (icosphere " + std::to_string(q.preset.mesh_level) +
                     ", from the finest of the report's maps), coloured as in the figures, z up, axes x red, y green,"
                     " z blue; drag to turn, scroll to zoom.",
                 "",
                 {},
                 {}};
  for (double a : q.maps_scenario.map.angles_deg)
    for (const char* k : {"approx", "optimal", "ratio"}) {
      const fs::path glb = dir / ("meshes/timemap_" + std::string(k) + "_" + shortest(a) + "deg.glb");
      if (fs::exists(glb))
        f.interactive_choices.push_back(
            {std::string(k) + ", phi_f = " + shortest(a) + " deg", io::base64_of_file(glb.string())});
    }
  if (!f.interactive_choices.empty()) s.figures.push_back(std::move(f));
}

ReportSection timemaps_section(const ReportRequest& q, const ReportRuns& runs, const fs::path& dir,
                               const ReportModel& model, bool meshes_ok) {
  const bool paper = is_paper_map_scenario(q.maps_scenario);
  ReportSection s{
      "timemaps", "Minimum time over all rotation axes" + std::string(paper ? " (Figs. 6-7)" : ""), {}, {}, {}};
  if (meshes_ok && !model.model_viewer_script.empty()) add_interactive_timemaps(q, dir, s);
  s.figures.push_back({"fig7-overview",
                       "Every angle: approximate | optimal | T_opt / T_approx",
                       "One row per angle; each row's first two panels share a colour range.",
                       "figures/fig7_overview.png",
                       {},
                       {}});
  s.figures.back().links = {{"heat maps", "figures/heatmaps_overview.png"}};
  for (double a : q.maps_scenario.map.angles_deg) add_angle_figures(s, q, runs, a);
  return s;
}

ReportSection trajectories_section(const ReportRequest& q, const ReportRuns& runs) {
  const bool paper = is_paper_control_scenario(q.control_scenario);
  ReportSection s{
      "trajectories", "Approximate and modified trajectories" + std::string(paper ? " (Fig. 9)" : ""), {}, {}, {}};
  if (runs.modification) s.paragraphs.push_back(modification_sentence(*runs.modification));
  s.figures.push_back({"fig9",
                       "Gimbal rates, approximate (dashed) and modified",
                       "",
                       "figures/fig9.png",
                       {"data/modify/approximate.csv", "data/modify/modified.csv"},
                       {}});
  return s;
}

ReportSection control_section(const ReportRequest& q, const ReportRuns& runs) {
  const bool paper = is_paper_control_scenario(q.control_scenario);
  ReportSection s{"control", "Attitude control simulation" + std::string(paper ? " (Fig. 10)" : ""), {}, {}, {}};
  if (runs.simulation) s.paragraphs.push_back(simulation_sentence(*runs.simulation));
  // Each panel as its figure titles it, with the paper's panel only where the paper's scenario ran.
  struct Panel {
    const char *id, *title, *paper_panel;
  };
  for (const Panel& p : {Panel{"rates", "Applied gimbal rates", "a"}, Panel{"omega", "Body rates and reference", "b"},
                         Panel{"error", "Tracking error", "c"}, Panel{"det", "Singularity measure det(AAT)", "d"}})
    s.figures.push_back({std::string("fig10-") + p.id,
                         std::string(p.title) + (paper ? std::string(" (Fig. 10 ") + p.paper_panel + ")" : ""),
                         "",
                         std::string("figures/fig10_") + p.id + ".png",
                         {"data/simulate/simulation.csv"},
                         {}});
  return s;
}

// The commit a run records and shows: CMGATLAS_COMMIT's (request.commit) when set, else the build's.
std::string recorded_commit(const ReportRequest& q) { return q.commit.empty() ? build_git_commit() : q.commit; }

void add_metadata(const ReportRequest& q, const ReportRuns& runs, const StageRunner& runner, ReportModel& model) {
  model.metadata = {{"cmgatlas version", kVersion},
                    {"git commit", recorded_commit(q)},
                    {"date", utc_date_text(q.date, true) + " UTC"},
                    {"preset", q.preset.name},
                    {"libraries", CMGATLAS_LIBRARY_VERSIONS},
                    {"GL_RENDERER", runs.gl_renderer},
                    {"CPU", cpu_model()},
                    {"wall times", "timings.js (Table 4, every stage, the total)"}};
  // ok whether computed or read from the cache, so that both give the same page (timings.js tells them apart).
  for (const StageRecord& st : runner.records()) model.metadata.push_back({"stage: " + st.name, st.status(false)});
  model.metadata.push_back({"maps scenario (resolved)", scenario_to_toml(q.maps_scenario)});
  model.metadata.push_back({"control scenario (resolved)", scenario_to_toml(q.control_scenario)});
}

// Every figure's PDF twins (of its image and its single figures) that its stage wrote: no link to a missing file.
void link_vector_twins(ReportModel& model, const fs::path& dir) {
  for (ReportSection& s : model.sections)
    for (ReportFigure& f : s.figures) {
      std::vector<std::string> images{f.image};
      for (const auto& link : f.links) images.push_back(link.second);
      for (const std::string& image : images)
        if (fs::path(image).extension() == ".png" && fs::is_regular_file(dir / pdf_twin(image)))
          f.vector_files.push_back(pdf_twin(image));
    }
}

void write_tables(const ReportModel& model, const fs::path& dir) {
  for (const ReportSection& s : model.sections)
    for (const ReportTable& t : s.tables) {
      io::write_file_atomically((dir / "tables" / (t.id + ".csv")).string(), reports::table_csv(t));
      io::write_file_atomically((dir / "tables" / (t.id + ".tex")).string(), reports::table_latex(t));
    }
}

// For tests: ReportHooks::perturb_metric (CMGATLAS_PERTURB_METRIC) = NAME*FACTOR multiplies this run's metric NAME (an
// injected regression, as fault_stage injects a fault). Only report.json, the baseline comparison and the history see
// it.
void perturb_for_tests(std::map<std::string, Metric>& metrics, const std::string& v) {
  if (v.empty()) return;
  const size_t star = v.rfind('*');
  const auto it = star == std::string::npos ? metrics.end() : metrics.find(v.substr(0, star));
  if (it == metrics.end())
    throw InputError("CMGATLAS_PERTURB_METRIC = " + v + ": expected NAME*FACTOR with NAME a metric of this run");
  char* end = nullptr;
  const double factor = std::strtod(v.c_str() + star + 1, &end);
  if (end == v.c_str() + star + 1 || *end)
    throw InputError("CMGATLAS_PERTURB_METRIC = " + v + ": FACTOR is not a number");
  it->second.value *= factor;
}

// Which stage measured a timing metric ("table4.LABEL.*"): its value is this run's only when that stage computed.
bool measured_now(const std::string& metric, const StageRunner& runner) {
  const std::string& stage = map_stage_of(metric.substr(7, metric.find('.', 7) - 7));
  for (const StageRecord& r : runner.records())
    if (r.name == stage) return r.cache != CacheUse::kHit && r.cache != CacheUse::kImported;
  return false;
}

// Records the run in the history and returns the runs the History section shows (oldest first, this one last).
std::vector<HistoryRun> record_run(const ReportRequest& q, const StageRunner& runner, const ReportNumbers& numbers,
                                   const ReportModel& model, ReportOutcome& outcome) {
  HistoryRun run;
  run.commit = recorded_commit(q);
  run.version = kVersion;
  run.date = std::time(nullptr);
  run.preset = q.preset.name;
  run.scenario_hash = report_scenario_hash(q);
  run.total_wall_time_s = outcome.total_wall_time_s;
  run.failed_stages = runner.failed_count();
  run.failures = static_cast<int>(model.failures.size());
  run.regressions = static_cast<int>(outcome.regressions.size());
  run.metrics = numbers.metrics;
  for (const auto& [k, m] : parse_report_metrics(numbers.timings.dump(), "timings")) {
    run.metrics[k] = m;
    run.measured[k] = measured_now(k, runner);
  }
  for (const StageRecord& r : runner.records()) {
    run.stages.push_back({r.name, r.status(), r.wall_time_s, r.computed_wall_time_s});
    run.cache_hits += r.cache == CacheUse::kHit;
  }
  outcome.history_run = q.history->record(run);
  return q.history->recent(kHistoryRuns, run.preset, run.scenario_hash, outcome.history_run);
}

// The History section's static line and, with a history, history.js and its figures (drawn in a child process).
void add_history(const ReportRequest& q, StageRunner& runner, const ReportNumbers& numbers, const fs::path& dir,
                 ReportModel& model, ReportOutcome& outcome) {
  if (!q.history) {
    model.history_note = "No run history: this run was made with --no-history.";
    return;
  }
  model.history_note = "Trends over the last runs of this preset and scenario, from the run history (" +
                       q.history->file().filename().string() +
                       "): history.js and history/, which change with "
                       "every run.";
  // Recording is a stage: a history that cannot be written (a full disk, a lock held past the busy timeout) fails it,
  // and the report still completes.
  ComputeStage<std::vector<HistoryRun>> record;
  record.name = kHistoryStage;
  record.compute = [&] { return record_run(q, runner, numbers, model, outcome); };
  record.emit = [](const std::vector<HistoryRun>&) { return std::vector<std::string>{}; };
  const std::optional<std::vector<HistoryRun>> runs = runner.compute(record);
  if (!runs) {
    model.failures.push_back("stage " + kHistoryStage + ": " + runner.records().back().message);
    model.history_note += " This run could not be recorded (see Failures).";
    return;
  }
  model.history_script = "history.js";
  const HistoryView view = history_view(*runs, dir);
  runner.run_batch(view.figures);
  const size_t recorded = model.failures.size();
  for (const StageRecord& r : runner.records())
    if (r.name.rfind("plot: history", 0) == 0 && !r.ok) model.failures.push_back("stage " + r.name + ": " + r.message);
  if (model.failures.size() > recorded) {  // the row counts what failed after it was written
    try {
      q.history->amend_failures(outcome.history_run, runner.failed_count(), static_cast<int>(model.failures.size()));
    } catch (const std::exception& e) {
      model.failures.push_back("stage " + kHistoryStage + ": the failure counts were not amended: " + e.what());
    }
  }
  io::write_file_atomically((dir / "history.js").string(), history_js(view.document));
}

}  // namespace

void write_report_files(const ReportRequest& q, const ReportRuns& runs, StageRunner& runner, const fs::path& dir,
                        ReportOutcome& outcome) {
  ReportModel model;
  const ArrayConfig& array = q.maps_scenario.array;
  model.title = "cmgatlas: time-optimal maneuvers of a " +
                (to_cmg_array(array).has_paper_values() ? "roof-array" : array_label(array)) +
                " CMG spacecraft (preset " + q.preset.name + ")";
  for (const std::string& f : runner.failure_messages()) model.failures.push_back(f);
  model.sections.push_back(parameters_section(q));
  model.sections.push_back(envelope_section(q, dir, model, runner.succeeded(kMeshStage)));
  model.sections.push_back(timemaps_section(q, runs, dir, model, runner.succeeded(kMeshStage)));
  ReportNumbers numbers = report_numbers(q, runs, runner, outcome.total_wall_time_s);
  for (const std::string& f : numbers.failures) model.failures.push_back(f);
  // Every failure is known now: the stages', the missing script's and the solves'.
  numbers.metrics["report.failures"] = {static_cast<double>(model.failures.size()), 0.0, false};
  perturb_for_tests(numbers.metrics, q.hooks.perturb_metric);
  model.sections.push_back(table3_section(q, numbers));
  if (!q.arrays.empty()) model.sections.push_back(comparison_section(q, runs, numbers));
  if (!q.laws.empty()) model.sections.push_back(laws_section(q, runs));
  if (q.agility) model.sections.push_back(agility_section(q, runs));
  if (q.baseline || !q.baseline_name.empty())
    model.sections.push_back(baseline_section(q, numbers, outcome.regressions));
  model.sections.push_back(trajectories_section(q, runs));
  model.sections.push_back(control_section(q, runs));
  model.timings_script = "timings.js";
  link_vector_twins(model, dir);
  add_metadata(q, runs, runner, model);
  add_history(q, runner, numbers, dir, model, outcome);
  write_tables(model, dir);
  io::write_file_atomically((dir / "index.html").string(), reports::report_html(model));
  io::write_file_atomically((dir / "report.json").string(),
                            report_metrics_json(q.preset.name, numbers.metrics).dump(2) + "\n");
  io::write_file_atomically((dir / "timings.js").string(), timings_js(numbers.timings));
  outcome.failures = model.failures;
}

}  // namespace cmgatlas::atlas
