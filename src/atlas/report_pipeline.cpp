#include "atlas/report_pipeline.h"

#include <chrono>
#include <memory>

#include "atlas/maps.h"
#include "atlas/meshes.h"
#include "atlas/report_model_builder.h"
#include "atlas/simulation.h"
#include "atlas/stage_runner.h"
#include "errors/input_error.h"
#include "io/base64.h"

namespace cmgatlas::atlas {
namespace {

namespace fs = std::filesystem;

// The maps, in this process (the optimal solves in worker processes); each is written once and kept in memory.
void run_maps(const ReportRequest& q, StageRunner& runner, const fs::path& dir, ReportRuns& runs) {
  MapRequest base = map_request(q.maps_scenario);
  base.with_attitude = false;
  base.progress = q.progress;
  MapRequest approx = base;
  approx.grid = q.preset.approx_grid;
  runs.approx = runner.compute<MapRun>(kApproxStage, {}, [&] {
    MapRun r = compute_map(approx);
    write_map_folder(r, dir / "data/map_approx", Times::kWithout);
    return r;
  });
  for (const FinalGimbals fg : {FinalGimbals::kFree, FinalGimbals::kInitial}) {
    const bool free = fg == FinalGimbals::kFree;
    const std::string name = free ? kFreeStage : kInitialStage;
    MapRequest o = base;
    o.grid = q.preset.optimal_grid;
    o.optimal = OptimalOptions{};
    o.optimal->final_gimbals = fg;
    o.optimal->starts = q.preset.starts;
    o.optimal->segments = q.preset.nodes;
    o.jobs = q.jobs;
    o.inject_worker_fault = StageRunner::fault_injected(name);
    std::optional<MapRun>& slot = free ? runs.free : runs.initial;
    slot = runner.compute<MapRun>(
        name, {},
        [&] {
          MapRun r = compute_map(o);
          write_map_folder(r, dir / (free ? "data/map_optimal_free" : "data/map_optimal_initial"), Times::kWithout);
          return r;
        },
        map_failure, true);
  }
  if (runs.approx) runs.approx_slices = timemap_slices(*runs.approx);
  if (runs.free) runs.free_slices = timemap_slices(*runs.free);
  if (runs.initial) runs.initial_slices = timemap_slices(*runs.initial);
}

void run_meshes(const ReportRequest& q, StageRunner& runner, const fs::path& dir, const ReportRuns& runs) {
  MeshSetRequest m;
  m.hw_Nms = q.maps_scenario.spacecraft.hw_Nms;
  m.level = q.preset.mesh_level;
  m.timemaps = runs.free_slices;
  runner.run(kMeshStage,
             [&](std::ostream&) {
               const MeshSet set = write_mesh_set(m, dir / "meshes");
               write_file_atomically((dir / "meshes/meshes.json").string(),
                                     mesh_set_json(set, m.level, Times::kWithout).dump(2) + "\n");
               if (!set.all_read_back)
                 throw std::runtime_error("a file does not read back as written: " + set.first_bad);
               return 0;
             },
             {kFreeStage});
}

void run_control(const ReportRequest& q, StageRunner& runner, const fs::path& dir, ReportRuns& runs) {
  runs.modification = runner.compute<ModificationRun>(
      kModifyStage, {},
      [&] {
        ModificationRun m = run_modification(q.control_scenario);
        write_modification_folder(m, dir / "data/modify", Times::kWithout);
        return m;
      },
      modification_failure);
  runs.simulation = runner.compute<SimulationRun>(
      kSimulateStage, {kModifyStage},
      [&] {
        SimulationRun s = run_simulation(q.control_scenario, &*runs.modification);
        write_simulation_folder(s, dir / "data/simulate");
        return s;
      },
      simulation_failure);
}

// Every figure in one child process with one GL context (created by the first 3-D figure).
void run_figures(const ReportRequest& q, StageRunner& runner, const fs::path& dir, ReportRuns& runs) {
  auto renderer = std::make_shared<std::unique_ptr<render::FigureRenderer>>();
  FigureContext ctx{q, runs, dir, [renderer]() -> render::FigureRenderer& {
                      if (!*renderer) *renderer = std::make_unique<render::FigureRenderer>();
                      return **renderer;
                    }};
  runner.run_batch(figure_jobs(ctx));
  for (const StageRecord& r : runner.records())
    if (r.name == kEnvelopeFigure && r.ok) runs.gl_renderer = r.output;
}

}  // namespace

ReportPreset report_preset(const std::string& name) {
  if (name == "paper") return {"paper", "latlong:10", "latlong:20", 3, 32, 5, 1600, 1200, 200.0};
  if (name == "quick") return {"quick", "latlong:30", "latlong:90", 1, 24, 3, 640, 480, 100.0};
  if (name == "full") return {"full", "latlong:5", "latlong:10", 3, 32, 6, 2400, 1800, 300.0};
  throw InputError("preset = " + name + ": must be paper, quick or full");
}

ReportOutcome build_report(const ReportRequest& q, const fs::path& dir) {
  const auto t0 = std::chrono::steady_clock::now();
  for (const char* sub : {"data", "figures", "meshes", "tables"}) fs::create_directories(dir / sub);
  StageRunner runner(q.quiet);
  ReportRuns runs;
  run_maps(q, runner, dir, runs);
  run_meshes(q, runner, dir, runs);
  run_control(q, runner, dir, runs);
  run_figures(q, runner, dir, runs);
  ReportOutcome outcome;
  outcome.total_wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  write_report_files(q, runs, runner, dir, outcome);
  outcome.failed_stages = runner.failed_count();
  return outcome;
}

}  // namespace cmgatlas::atlas
