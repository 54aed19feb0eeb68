#include "atlas/bench/timemap_figure_bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <thread>

#include "atlas/bench/bench_support.h"
#include "atlas/common/machine.h"
#include "atlas/common/text_format.h"
#include "atlas/maps/map_compute.h"
#include "atlas/stages/figures.h"
#include "atlas/stages/timemap_surface.h"
#include "config/scenario.h"
#include "errors/input_error.h"
#include "maneuver/approximate.h"
#include "maneuver/direction_set.h"

namespace cmgatlas::atlas {
namespace {

// The pyramid's computed T of a figure against the search with sampled inverse kinematics (the search before the
// exact roots) on `checks` evenly spaced directions of the icosphere.
void check_against_sampled(const Spacecraft& sc, const std::vector<double>& T, double angle_deg, int level,
                           size_t checks, FigureTiming& t) {
  const DirectionSet set = make_direction_set("icosphere:" + std::to_string(level), "timemap_figure_bench.level");
  for (size_t d = 0; d < set.directions.size(); d += std::max<size_t>(1, set.directions.size() / checks)) {
    const ManeuverEstimate e =
        approximate_minimum_time_sampled(sc, set.directions[d], angle_deg * std::numbers::pi / 180.0);
    if (e.status != EstimateStatus::kOk || !std::isfinite(T[d])) continue;
    t.max_rel_dT = std::max(t.max_rel_dT, std::abs(T[d] - e.T_s) / e.T_s);
    ++t.checked;
  }
}

FigureTiming time_figure(const Scenario& s, double angle_deg, int level, int threads, size_t checks,
                         render::FigureRenderer& renderer) {
  FigureTiming t;
  t.array = array_label(s.array);
  MapRequest q = map_request(s);
  q.angles_deg = {angle_deg};
  q.with_attitude = false;
  q.threads = threads;
  double t0 = bench::now_s();
  const std::vector<TimemapSlice> slices = timemap_slices(compute_map(q));
  t.map_s = bench::now_s() - t0;
  SurfaceSampling sampling{level, q, std::make_shared<std::map<double, std::vector<double>>>()};
  t0 = bench::now_s();
  SurfaceFigure figure = timemap_figure(slices.front(), TimemapKind::kApprox, Colormap::by_name("viridis"), &sampling);
  t.surface_s = bench::now_s() - t0;
  const std::string path = (std::filesystem::temp_directory_path() / "cmgatlas_bench_timemap.png").string();
  t0 = bench::now_s();
  draw_surface_figure(renderer, std::move(figure), figure_style(render::PrintSize{}), path);
  t.draw_s = bench::now_s() - t0;
  std::filesystem::remove(path);
  const std::vector<double>& T = sampling.memo->at(angle_deg);
  for (double v : T) t.computed += std::isfinite(v);
  const Spacecraft sc = to_spacecraft(s.spacecraft, s.array);
  if (has_sampled_baseline(sc) && checks > 0) check_against_sampled(sc, T, angle_deg, level, checks, t);
  return t;
}

// The standard pyramid (β = 54.74°) on the paper's spacecraft: another array than the roof, nothing else changed.
Scenario standard_pyramid() {
  Scenario s = builtin_scenario("table2");
  s.array = parse_array_spec("pyramid:54.74", "bench.array");
  validate(s);
  return s;
}

nlohmann::json timing_json(const FigureTiming& t) {
  nlohmann::json a = {{"array", t.array},   {"map_s", t.map_s},         {"surface_s", t.surface_s},
                      {"draw_s", t.draw_s}, {"figure_s", t.figure_s()}, {"computed_directions", t.computed}};
  if (t.checked > 0) a["max_rel_dT_vs_sampled"] = t.max_rel_dT, a["checked_directions"] = t.checked;
  return a;
}

std::string timing_line(double angle_deg, const FigureTiming& t) {
  char check[32] = "-", line[200];
  if (t.checked > 0) std::snprintf(check, sizeof check, "%.1e", t.max_rel_dT);
  std::snprintf(line, sizeof line, "%7g %-16s %8.2f %12.2f %9.2f %11.2f %12s\n", angle_deg, t.array.c_str(), t.map_s,
                t.surface_s, t.draw_s, t.figure_s(), check);
  return line;
}

}  // namespace

void validate(const TimemapFigureBenchRequest& q) {
  if (q.level < 1 || q.level > 7)
    throw InputError("timemap_figure_bench.level = " + std::to_string(q.level) + ": must be in [1, 7]");
  if (q.threads < 0) throw InputError("timemap_figure_bench.threads = " + std::to_string(q.threads) + ": must be >= 0");
  if (q.checks < 0) throw InputError("timemap_figure_bench.checks = " + std::to_string(q.checks) + ": must be >= 0");
  bench::validate_angles_deg(q.angles_deg, "timemap_figure_bench.angles_deg");
}

TimemapFigureBenchResult run_timemap_figure_bench(const TimemapFigureBenchRequest& q) {
  validate(q);
  const Scenario roof = builtin_scenario("table2"), pyramid = standard_pyramid();
  render::FigureRenderer renderer;
  TimemapFigureBenchResult r;
  r.level = q.level;
  r.directions = direction_count("icosphere:" + std::to_string(q.level));
  r.threads = q.threads > 0 ? q.threads : static_cast<int>(std::thread::hardware_concurrency());
  r.checks = q.checks;
  for (double angle : q.angles_deg) {
    TimemapFigureBenchAngle a{angle, time_figure(roof, angle, q.level, q.threads, 0, renderer), {}};
    a.pyramid = time_figure(pyramid, angle, q.level, q.threads, static_cast<size_t>(q.checks), renderer);
    r.slowest_pyramid_figure_s = std::max(r.slowest_pyramid_figure_s, a.pyramid.figure_s());
    r.angles.push_back(std::move(a));
  }
  if (q.level == 5) r.meets_target = r.slowest_pyramid_figure_s <= kTimemapFigureTargetS;
  r.cpu = cpu_model();
  return r;
}

nlohmann::json bench_json(const TimemapFigureBenchResult& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (const TimemapFigureBenchAngle& a : r.angles)
    rows.push_back({{"angle_deg", a.angle_deg},
                    {"roof", timing_json(a.roof)},
                    {"pyramid", timing_json(a.pyramid)},
                    {"pyramid_over_roof", a.pyramid_over_roof()}});
  return {{"level", r.level},
          {"directions", r.directions},
          {"threads", r.threads},
          {"checks", r.checks},
          {"rows", rows},
          {"slowest_pyramid_figure_s", r.slowest_pyramid_figure_s},
          {"target_s", kTimemapFigureTargetS},
          {"meets_target", r.meets_target ? nlohmann::json(*r.meets_target) : nlohmann::json()},
          {"cpu", r.cpu}};
}

std::string bench_text(const TimemapFigureBenchResult& r) {
  std::string out = "bench timemap-figure: approximate T on icosphere " + std::to_string(r.level) + " (" +
                    std::to_string(r.directions) + " directions), as `render timemap --kind approx`, " +
                    count_text(r.threads, "thread") + ", CPU " + r.cpu + "\n";
  char line[200];
  std::snprintf(line, sizeof line, "%8s %-16s %8s %12s %9s %11s %12s\n", "φ_f", "array", "map [s]", "surface [s]",
                "draw [s]", "figure [s]", "max rel dT");
  out += line;
  for (const TimemapFigureBenchAngle& a : r.angles) {
    out += timing_line(a.angle_deg, a.roof) + timing_line(a.angle_deg, a.pyramid);
    std::snprintf(line, sizeof line, "%7s pyramid / roof: %.1fx\n", "", a.pyramid_over_roof());
    out += line;
  }
  out += "slowest pyramid figure: " + fixed_text(r.slowest_pyramid_figure_s, 2) + " s";
  if (r.meets_target)
    out +=
        "; target at level 5: " + fixed_text(kTimemapFigureTargetS, 0) + " s, " + (*r.meets_target ? "met" : "NOT met");
  return out + "\n(max rel dT: the pyramid's computed T against the search with sampled inverse kinematics, on " +
         std::to_string(r.checks) + " directions an angle)\n";
}

}  // namespace cmgatlas::atlas
