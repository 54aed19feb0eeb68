#include "atlas/report/report_pipeline.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <tuple>

#include "atlas/common.h"
#include "atlas/maps/map_compute.h"
#include "atlas/report/report_history.h"
#include "atlas/report/report_internal.h"
#include "atlas/runner/result_codec.h"
#include "atlas/runner/stage_runner.h"
#include "atlas/stages/meshes.h"
#include "atlas/stages/simulation.h"
#include "errors/input_error.h"
#include "io/base64.h"
#include "io/sha256.h"
#include "maneuver/direction_set.h"

namespace cmgatlas::atlas {
namespace {

namespace fs = std::filesystem;

nlohmann::json map_inputs(const MapRequest& m) {
  nlohmann::json j = {{"spacecraft", to_key_json(m.spacecraft)},
                      {"grid", m.grid},
                      {"angles_deg", m.angles_deg},
                      {"mode", to_string(m.mode)},
                      {"attitude", m.with_attitude}};
  if (m.optimal) j["optimal"] = to_key_json(*m.optimal);
  add_array_key(j, m.array);
  return j;
}

// What the free-path cells of an eigen-axis map are, for the cache key of the free-path map that adopts them.
// The grid and angles give each cell index its maneuver; wall times do not change what is adopted.
std::string free_paths_digest(const MapRun& eigen_map) {
  std::string text = eigen_map.map.directions.spec + "\n";
  for (double a : eigen_map.map.angles_deg) text += shortest(a) + " ";
  text += "\n";
  if (eigen_map.optimal)
    for (size_t i = 0; i < eigen_map.optimal->cells.size(); ++i)
      if (const auto& c = eigen_map.optimal->cells[i]; c && !c->free_path.empty()) {
        OptimalCell f = c->free_path.front();
        f.wall_time_s = 0.0;
        text += std::to_string(i) + " " + serialize_cell(f) + "\n";
      }
  return io::sha256_hex(text);
}

// A map stage: computed (or read from the cache, or taken from the maps given), written once, kept in memory. A
// free-path map adopts the free-path solves of `eigen_map` (the eigen-axis map of its final-gimbal condition) where
// they are shorter (adopt_free_paths), so that no eigen-axis T is below the free path's.
std::optional<MapRun> map_stage(StageRunner& runner, const ReportMap& m, const ImportedMap* imported,
                                const MapRun* eigen_map) {
  ComputeStage<MapRun> s;
  s.name = m.stage;
  s.compute = [&] {
    MapRun run = imported ? imported->run : compute_map(m.request);
    if (eigen_map) adopt_free_paths(run, *eigen_map);
    return run;
  };
  s.failure = map_failure;
  const std::string folder = "data/" + m.name;
  s.emit = [&](const MapRun& r) {
    write_map_folder(r, runner.dir() / folder, Times::kWithout);
    return std::vector<std::string>{folder};
  };
  s.inputs = map_inputs(m.request);
  if (eigen_map) s.inputs["free_paths_from"] = free_paths_digest(*eigen_map);
  s.encode = [](const MapRun& r) { return encode_result(r); };
  s.decode = [](std::string_view b) { return decode_map_run(b); };
  s.body_takes_fault = m.request.optimal.has_value();
  if (imported) s.imported_from = imported->source;
  return runner.compute(s);
}

// The maps, in this process (the optimal solves in worker processes). The eigen-axis maps come before the free-path
// maps, which adopt their free-path solves.
void run_maps(const ReportRequest& q, StageRunner& runner, ReportRuns& runs) {
  for (ReportMap& m : report_maps(q)) {
    m.request.progress = runner.work_progress(m.stage);
    m.request.inject_worker_fault = m.request.optimal && runner.fault_injected(m.stage);
    const auto imported = q.imported_maps.find(m.stage);
    const std::optional<MapRun>* eigen = m.stage == kFreeStage      ? &runs.eigen_free
                                         : m.stage == kInitialStage ? &runs.eigen_initial
                                                                    : nullptr;
    std::optional<MapRun> run = map_stage(runner, m, imported == q.imported_maps.end() ? nullptr : &imported->second,
                                          eigen && *eigen ? &**eigen : nullptr);
    map_run_of(runs, m.stage) = std::move(run);
  }
  for (const ComparedArray& c : compared_arrays(q))
    if (const std::optional<MapRun>& run = map_run_of(runs, c.free_stage); run && !c.is_main)
      runs.compared_slices[c.free_stage] = timemap_slices(*run);
  if (runs.approx) runs.approx_slices = timemap_slices(*runs.approx);
  if (runs.free) runs.free_slices = timemap_slices(*runs.free);
  if (runs.initial) runs.initial_slices = timemap_slices(*runs.initial);
}

void run_meshes(const ReportRequest& q, StageRunner& runner, const ReportRuns& runs) {
  MeshSetRequest m;
  m.hw_Nms = q.maps_scenario.spacecraft.hw_Nms;
  m.array = to_cmg_array(q.maps_scenario.array);
  m.level = q.preset.mesh_level;
  // The time maps on the figures' icosphere, from the finest of the report's maps (its approximate map where the
  // optimal grid is coarser), the approximate T computed there as for the figures.
  m.timemaps = runs.free_slices;
  m.finer_approximate = runs.approx_slices;
  m.approximate = report_sampling(q).approximate;
  const fs::path dir = runner.dir();
  FileStage s;
  s.name = kMeshStage;
  s.needs = {kApproxStage, kFreeStage};
  s.body = [m, dir](std::ostream&) {
    const MeshSet set = write_mesh_set(m, dir / "meshes");
    io::write_file_atomically((dir / "meshes/meshes.json").string(),
                              mesh_set_json(set, m.level, Times::kWithout).dump(2) + "\n");
    if (!set.all_read_back) throw std::runtime_error("a file does not read back as written: " + set.first_bad);
    return 0;
  };
  s.outputs = {"meshes"};
  s.inputs = {{"hw_Nms", m.hw_Nms}, {"level", m.level}, {"timemaps", "icosphere"}};
  if (m.approximate) s.inputs["approximate"] = map_inputs(*m.approximate);
  add_array_key(s.inputs, q.maps_scenario.array);
  runner.run(s);
}

nlohmann::json control_inputs(const Scenario& c) {
  nlohmann::json j = {{"spacecraft", to_key_json(c.spacecraft)},
                      {"maneuver", to_key_json(c.maneuver)},
                      {"control", to_key_json(c.control)},
                      {"nodes", kModificationNodes}};
  add_array_key(j, c.array);
  return j;
}

void run_control(const ReportRequest& q, StageRunner& runner, ReportRuns& runs) {
  const Scenario& c = q.control_scenario;
  ComputeStage<ModificationRun> m;
  m.name = kModifyStage;
  m.compute = [&] { return run_modification(c); };
  m.failure = modification_failure;
  m.emit = [&](const ModificationRun& r) {
    write_modification_folder(r, runner.dir() / "data/modify", Times::kWithout);
    return std::vector<std::string>{"data/modify"};
  };
  m.inputs = control_inputs(c);
  m.inputs.erase("control");  // the modification does not read [control]
  m.encode = [](const ModificationRun& r) { return encode_result(r); };
  m.decode = [&](std::string_view b) { return decode_modification_run(b, c); };
  runs.modification = runner.compute(m);
  ComputeStage<SimulationRun> s;
  s.name = kSimulateStage;
  s.needs = {kModifyStage};
  s.compute = [&] { return run_simulation(c, &*runs.modification); };
  s.failure = simulation_failure;
  s.emit = [&](const SimulationRun& r) {
    write_simulation_folder(r, runner.dir() / "data/simulate");
    return std::vector<std::string>{"data/simulate"};
  };
  s.inputs = control_inputs(c);
  s.encode = [](const SimulationRun& r) { return encode_result(r); };
  s.decode = [&](std::string_view b) { return decode_simulation_run(b, c); };
  runs.simulation = runner.compute(s);
}

// The expected wall time of each stage: what computing it took in the last run of the same preset and scenario (a
// stage read from the cache takes far less, but one that computes again takes that long, and it is the one to wait
// for).
std::map<std::string, double> expected_times(const ReportRequest& q) {
  std::map<std::string, double> out;
  if (!q.history) return out;
  const std::vector<HistoryRun> last = q.history->recent(1, q.preset.name, report_scenario_hash(q));
  if (!last.empty())
    for (const HistoryStage& s : last.back().stages) out[s.name] = s.computed_wall_time_s;
  return out;
}

}  // namespace

void set_history_baseline(ReportRequest& q, const std::string& which, const std::string& field) {
  const std::string scenario = report_scenario_hash(q);
  if (which == "last" && q.history->recent(1, q.preset.name, scenario).empty()) {
    q.baseline_name = "none (the first run of preset " + q.preset.name + " and this scenario in the history)";
    return;
  }
  const HistoryRun run = q.history->find(which, q.preset.name, scenario, field);
  q.baseline = run.metrics;
  q.baseline_name = "run " + std::to_string(run.id) + " of the history (commit " + run.commit + ", " +
                    utc_date_text(run.date) + " UTC)";
}

std::string report_scenario_hash(const ReportRequest& q) {
  const std::string eigen = "eigen " + (q.preset.eigen_grid.empty() ? "none" : q.preset.eigen_grid) + "\n";
  std::string arrays;  // none: the hash as before --arrays
  for (const ArrayChoice& a : q.arrays) {
    arrays += (arrays.empty() ? "arrays " : ", ") + array_key(a.array).dump();
    if (a.theta0_deg != q.maps_scenario.spacecraft.theta0_deg)  // none: the hash as before per-array θ0
      arrays += " theta0 " + nlohmann::json(a.theta0_deg).dump();
  }
  std::string laws;  // none: the hash as before --laws
  for (SteeringLaw l : q.laws) laws += (laws.empty() ? "laws " : ",") + std::string(to_string(l));
  if (!laws.empty()) arrays += (arrays.empty() ? "" : "\n") + laws;
  if (q.agility) arrays += (arrays.empty() ? "" : "\n") + std::string("agility");  // none: the hash as before
  return io::sha256_hex("preset " + q.preset.name + "\n" + eigen + (arrays.empty() ? "" : arrays + "\n") + "maps\n" +
                        scenario_to_toml(q.maps_scenario) + "control\n" + scenario_to_toml(q.control_scenario));
}

std::vector<ComparedArray> compared_arrays(const ReportRequest& q) {
  std::vector<ComparedArray> out;
  for (const ArrayChoice& choice : q.arrays) {
    const ArrayConfig& a = choice.array;
    std::string key = array_spec(a).empty() ? "custom" : array_spec(a);  // a config file's own array
    std::replace(key.begin(), key.end(), '=', '-');
    std::replace(key.begin(), key.end(), '+', '-');
    std::replace(key.begin(), key.end(), ':', '_');
    ComparedArray c{
        a, choice.theta0_deg, array_label(a), key, same_array(a, q.maps_scenario.array), kApproxStage, kFreeStage};
    if (!c.is_main) {
      c.approx_stage = kApproxStage + " (" + c.label + ")";
      c.free_stage = "optimal map (final gimbals free, " + c.label + ")";
    }
    out.push_back(std::move(c));
  }
  return out;
}

void set_arrays(ReportRequest& q, const std::vector<std::string>& names, const std::string& field) {
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ",") + n;
  q.arrays.clear();
  for (const std::string& token : names) {
    ArrayConfig a = q.maps_scenario.array;
    try {
      if (token != "config") a = parse_array_spec(token, field);
    } catch (const InputError& e) {  // the list of choices names config too
      throw InputError(std::string(e.what()) + ", or config (the array of --config)");
    }
    for (const ArrayChoice& b : q.arrays)
      if (same_array(a, b.array)) throw InputError(field + " = " + list + ": " + array_label(a) + " is named twice");
    Scenario s = q.maps_scenario;
    s.array = a;
    s.spacecraft.theta0_deg = rest_theta0_deg(s);
    try {
      validate(s);
    } catch (const InputError& e) {
      throw InputError(field + " = " + list + ": " + token + ": " + e.what());
    }
    q.arrays.push_back({a, s.spacecraft.theta0_deg});
  }
  if (q.arrays.size() < 2 || q.arrays.size() > 4)
    throw InputError(field + " = " + list +
                     ": name two to four arrays to set side by side (roof, pyramid, "
                     "pyramid:SKEW_DEG:count=N:failed=K, config)");
}

std::vector<ReportMap> report_maps(const ReportRequest& q) {
  MapRequest base = map_request(q.maps_scenario);
  base.with_attitude = false;
  std::vector<ReportMap> out;
  out.push_back({kApproxStage, "map_approx", base});
  out.back().request.grid = q.preset.approx_grid;
  for (const PathConstraint path : {PathConstraint::kEigenaxis, PathConstraint::kFree}) {  // see run_maps
    if (path == PathConstraint::kEigenaxis && q.preset.eigen_grid.empty()) continue;
    for (const FinalGimbals fg : {FinalGimbals::kFree, FinalGimbals::kInitial}) {
      const bool free = fg == FinalGimbals::kFree, eigen = path == PathConstraint::kEigenaxis;
      ReportMap m{eigen ? (free ? kEigenFreeStage : kEigenInitialStage) : (free ? kFreeStage : kInitialStage),
                  std::string(eigen ? "map_eigenaxis_" : "map_optimal_") + (free ? "free" : "initial"), base};
      m.request.grid = eigen ? q.preset.eigen_grid : q.preset.optimal_grid;
      m.request.optimal = OptimalOptions{};
      m.request.optimal->final_gimbals = fg;
      m.request.optimal->path = path;
      m.request.optimal->starts = q.preset.starts;
      m.request.optimal->segments = q.preset.nodes;
      m.request.jobs = q.jobs;
      out.push_back(std::move(m));
    }
  }
  // Another array's maps: the report's approximate and free-path requests with that array.
  const ReportMap approx = out.front(),
                  free = *std::find_if(out.begin(), out.end(), [](const ReportMap&m) { return m.stage == kFreeStage; });
  for (const ComparedArray& c : compared_arrays(q)) {
    if (c.is_main) continue;
    for (const auto& [from, stage, name] : {std::tuple{&approx, c.approx_stage, "map_approx_" + c.key},
                                            std::tuple{&free, c.free_stage, "map_optimal_free_" + c.key}}) {
      ReportMap m{stage, name, from->request, true};
      m.request.array = c.array;
      m.request.spacecraft.theta0_deg = c.theta0_deg;
      out.push_back(std::move(m));
    }
  }
  return out;
}

void import_maps(ReportRequest& q, const fs::path& dir, const std::string& field) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(field + " = " + dir.string() + ": no such folder");
  const std::vector<ReportMap> maps = report_maps(q);
  std::string names;
  for (const ReportMap& m : maps) names += (names.empty() ? "" : ", ") + m.name;
  for (const auto& e : fs::directory_iterator(dir, ec)) {  // a map folder the report would not read is a mistake
    const std::string f = e.path().filename().string();
    if (f.find(".tmp-") != std::string::npos || f.find(".old-") != std::string::npos) continue;  // a killed merge's
    const bool known = std::any_of(maps.begin(), maps.end(), [&](const ReportMap& m) { return m.name == f; });
    if (!known && fs::is_directory(e.path(), ec))  // an empty or half-copied folder too (exit 2, docs/commands.md)
      throw InputError(field + " = " + dir.string() + ": " + f + " is not a map of the report (its maps are " + names +
                       ")");
  }
  for (const ReportMap& m : maps) {
    const fs::path folder = dir / m.name;
    if (!fs::exists(folder, ec)) continue;
    ImportedMap imported = read_map_folders({folder}, field + " = " + dir.string() + ": ");
    const nlohmann::json expected = map_provenance(m.request);
    if (imported.provenance_hash != provenance_hash(expected))
      throw InputError(field + " = " + dir.string() + ": " + m.name +
                       " was computed for another scenario or options than this report's " + m.stage + ": " +
                       provenance_differences(imported.provenance, expected, "there", "here"));
    q.imported_maps.emplace(m.stage, std::move(imported));
  }
  if (q.imported_maps.empty())
    throw InputError(field + " = " + dir.string() + ": holds none of the report's maps (" + names + ")");
}

ReportPreset report_preset(const std::string& name) {
  // One journal column with 8 pt text; the quick preset's rasters at 100 dpi, the full preset's at 600. The
  // eigen-axis grid is a subset of the free path's, so that Table 3 can set the two paths side by side direction by
  // direction. Only the full preset has eigen-axis maps: each of their solves is the free path and its
  // continuation, several times the free path's time (set_eigen_grid() adds them to any preset).
  if (name == "paper") return {"paper", "latlong:10", "latlong:20", "", 3, 0, 5, {85.0, 64.0, 300.0, 8.0}};
  if (name == "quick") return {"quick", "latlong:30", "latlong:90", "", 1, 0, 3, {85.0, 64.0, 100.0, 8.0}};
  if (name == "full") return {"full", "latlong:5", "latlong:10", "latlong:20", 3, 0, 6, {85.0, 64.0, 600.0, 8.0}};
  throw InputError("preset = " + name + ": must be paper, quick or full");
}

void set_eigen_grid(ReportPreset& preset, const std::string& spec, const std::string& field) {
  if (spec == "none") {
    preset.eigen_grid.clear();
    return;
  }
  const DirectionSet eigen = make_direction_set(spec, field), free_path = make_direction_set(preset.optimal_grid);
  for (size_t d = 0; d < eigen.directions.size(); ++d) {
    const bool shared = std::any_of(free_path.directions.begin(), free_path.directions.end(),
                                    [&](const Eigen::Vector3d& f) { return same_direction(f, eigen.directions[d]); });
    if (!shared) {
      const Eigen::Vector3d& a = eigen.directions[d];
      throw InputError(field + " = " + spec + ": direction " + std::to_string(d) + " (" + shortest(a[0]) + ", " +
                       shortest(a[1]) + ", " + shortest(a[2]) + ") is not on the optimal maps' grid " +
                       preset.optimal_grid + "; the eigen-axis grid must be part of it");
    }
  }
  preset.eigen_grid = spec;
}

ReportOutcome build_report(const ReportRequest& q, const fs::path& dir) {
  const auto t0 = std::chrono::steady_clock::now();
  for (const char* sub : {"data", "figures", "meshes", "tables"}) fs::create_directories(dir / sub);
  ReportRuns runs;
  // Every figure in one child process with one GL context (created by the first 3-D figure that is not cached).
  auto renderer = std::make_shared<std::unique_ptr<render::FigureRenderer>>();
  const FigureContext ctx{q, runs, dir, [renderer]() -> render::FigureRenderer& {
                            if (!*renderer) *renderer = std::make_unique<render::FigureRenderer>();
                            return **renderer;
                          }};
  const std::vector<BatchJob> figures = figure_jobs(ctx);
  RunnerOptions options;
  options.dir = dir;
  options.cache = q.cache;
  options.events = q.events;
  options.fault_stage = q.hooks.fault_stage;
  for (const ReportMap& m : report_maps(q)) options.plan.push_back(m.stage);
  for (const std::string& s : {kMeshStage, kModifyStage, kSimulateStage}) options.plan.push_back(s);
  for (const BatchJob& j : figures) options.plan.push_back(j.name);
  if (q.history) {
    options.plan.push_back(kHistoryStage);
    // This run and those recorded before it: the trend figures' stages run from the second run on.
    const size_t shown = 1 + q.history->recent(1, q.preset.name, report_scenario_hash(q)).size();
    for (const std::string& n : history_stage_names(shown)) options.plan.push_back(n);
  }
  options.expected_s = expected_times(q);
  StageRunner runner(options);
  run_maps(q, runner, runs);
  run_laws(q, runner, runs);
  run_agility(q, runner, runs);
  run_meshes(q, runner, runs);
  run_control(q, runner, runs);
  runner.run_batch(figures);
  for (const StageRecord& r : runner.records())
    if (r.name == kEnvelopeFigure && r.ok) runs.gl_renderer = r.output;
  ReportOutcome outcome;
  outcome.total_wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_report_files(q, runs, runner, dir, outcome);
  outcome.failed_stages = runner.failed_count();
  outcome.stages = static_cast<int>(runner.records().size());
  for (const StageRecord& r : runner.records()) outcome.cache_hits += r.cache == CacheUse::kHit;
  outcome.cache_notes = runner.cache_notes();
  outcome.store_notes = runner.store_notes();
  return outcome;
}

}  // namespace cmgatlas::atlas
