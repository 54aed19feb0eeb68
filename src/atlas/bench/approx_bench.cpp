#include "atlas/bench/approx_bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <numbers>
#include <vector>

#include "atlas/bench/bench_support.h"
#include "atlas/common/machine.h"
#include "atlas/common/paper_values.h"
#include "atlas/common/text_format.h"
#include "cmg/cmg_array.h"
#include "config/scenario.h"
#include "errors/input_error.h"
#include "maneuver/approximate.h"
#include "maneuver/direction_set.h"
#include "maneuver/maneuver_map.h"

namespace cmgatlas::atlas {
namespace {

constexpr double kPyramidSkewDeg = 54.74;  // [deg] the standard pyramid's skew angle

// [ms] the planner's mean wall and CPU time per direction at one angle, over repeats for at least `min_time_s`.
struct PlannerTime {
  double wall_ms = 0.0, cpu_ms = 0.0;
};

// The planner's time per direction; T of each direction.
PlannerTime planner_time(const ManeuverPlanner& planner, const DirectionSet& set, double angle, double min_time_s,
                         std::vector<double>& T) {
  const size_t n = set.directions.size();
  T.resize(n);
  size_t calls = 0;
  const double t0 = bench::now_s();
  const std::clock_t c0 = std::clock();
  double elapsed = 0.0;
  do {
    for (size_t d = 0; d < n; ++d) T[d] = planner.estimate(set.directions[d], angle).T_s;
    calls += n;
    elapsed = bench::now_s() - t0;
  } while (elapsed < min_time_s);
  const double cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
  return {1e3 * elapsed / static_cast<double>(calls), 1e3 * cpu_s / static_cast<double>(calls)};
}

// The planners of one run: the roof's (Table 2) and the standard pyramid's on the same spacecraft.
struct Planners {
  const Spacecraft& roof_sc;
  const ManeuverPlanner& roof;
  const ManeuverPlanner& pyramid;
};

// One angle: the roof's planner over every direction, repeated for at least `min_time_s`, then the straightforward
// implementation once over the same directions (the same-run baseline and the accuracy check), then the pyramid's
// planner as the roof's.
ApproxBenchAngle time_angle(const Planners& p, const DirectionSet& set, double angle_deg, double min_time_s) {
  const size_t n = set.directions.size();
  const double angle = angle_deg * std::numbers::pi / 180.0;
  std::vector<double> T_fast, T_pyramid;
  ApproxBenchAngle t;
  t.angle_deg = angle_deg;
  const PlannerTime roof = planner_time(p.roof, set, angle, min_time_s, T_fast);
  t.ms_per_direction = roof.wall_ms, t.cpu_ms_per_direction = roof.cpu_ms;
  const double b0 = bench::now_s();
  for (size_t d = 0; d < n; ++d) {
    const double T_ref = approximate_minimum_time_reference(p.roof_sc, set.directions[d], angle).T_s;
    if (T_ref > 0.0) t.max_rel_diff = std::max(t.max_rel_diff, std::abs(T_fast[d] - T_ref) / T_ref);
  }
  t.baseline_ms_per_direction = 1e3 * (bench::now_s() - b0) / static_cast<double>(n);
  const PlannerTime pyramid = planner_time(p.pyramid, set, angle, min_time_s, T_pyramid);
  t.pyramid_ms_per_direction = pyramid.wall_ms, t.pyramid_cpu_ms_per_direction = pyramid.cpu_ms;
  if (const auto paper = paper_approx_time_s(angle_deg)) t.paper_ms = *paper * 1e3;
  return t;
}

std::optional<double> speedup_vs_paper(const ApproxBenchAngle& a) {
  if (!a.paper_ms) return std::nullopt;
  return *a.paper_ms / a.ms_per_direction;
}

}  // namespace

double pyramid_vs_roof(const ApproxBenchAngle& a) { return a.pyramid_cpu_ms_per_direction / a.cpu_ms_per_direction; }

void validate(const ApproxBenchRequest& q) {
  validate_direction_set_spec(q.grid, "approx_bench.grid");
  bench::validate_angles_deg(q.angles_deg, "approx_bench.angles_deg");
  // The range is the message's (no value, as the CLI has always said it).
  if (!(q.min_time_s > 0.0 && q.min_time_s < 600.0)) throw InputError("approx_bench.min_time_s: must be in (0, 600)");
  if (q.threads < 0) throw InputError("approx_bench.threads = " + std::to_string(q.threads) + ": must be >= 0");
}

ApproxBenchResult run_approx_bench(const ApproxBenchRequest& q) {
  validate(q);
  const DirectionSet set = make_direction_set(q.grid, "approx_bench.grid");
  const Spacecraft sc = to_spacecraft(builtin_scenario("table2").spacecraft);
  Spacecraft pyramid_sc = sc;
  pyramid_sc.array = CmgArray::pyramid(kPyramidSkewDeg * std::numbers::pi / 180.0);
  const ManeuverPlanner planner(sc, ApproximateOptions{}), pyramid(pyramid_sc, ApproximateOptions{});
  ApproxBenchResult r;
  r.grid = set.spec;
  r.directions = set.directions.size();
  for (double angle_deg : q.angles_deg)
    r.angles.push_back(time_angle({sc, planner, pyramid}, set, angle_deg, q.min_time_s));
  MapOptions mo;
  mo.threads = q.threads;
  mo.with_attitude_error = false;
  const double m0 = bench::now_s();
  const ManeuverMap map = maneuver_time_map(sc, set, q.angles_deg, mo);
  r.map_directions_per_s = static_cast<double>(map.entries.size()) / (bench::now_s() - m0);
  r.threads = map.threads;
  r.cpu = cpu_model();
  return r;
}

nlohmann::json bench_json(const ApproxBenchResult& r) {
  nlohmann::json single, paper, speedup, baseline, speedup_base, accuracy, pyramid, pyramid_ratio, cpu, pyramid_cpu;
  for (const ApproxBenchAngle& a : r.angles) {
    const std::string k = bench::angle_key(a.angle_deg);
    single[k] = a.ms_per_direction;
    baseline[k] = a.baseline_ms_per_direction;
    speedup_base[k] = a.baseline_ms_per_direction / a.ms_per_direction;
    accuracy[k] = a.max_rel_diff;
    paper[k] = bench::json_or_null(a.paper_ms);
    speedup[k] = bench::json_or_null(speedup_vs_paper(a));
    pyramid[k] = a.pyramid_ms_per_direction;
    pyramid_ratio[k] = pyramid_vs_roof(a);
    cpu[k] = a.cpu_ms_per_direction;
    pyramid_cpu[k] = a.pyramid_cpu_ms_per_direction;
  }
  return {{"grid", r.grid},
          {"directions", r.directions},
          {"single_thread_ms_per_direction", single},
          {"paper_ms_per_direction", paper},
          {"speedup_vs_paper", speedup},
          {"baseline_ms_per_direction", baseline},
          {"speedup_vs_baseline", speedup_base},
          {"max_rel_diff_vs_baseline", accuracy},
          {"pyramid_skew_deg", kPyramidSkewDeg},
          {"pyramid_ms_per_direction", pyramid},
          {"cpu_ms_per_direction", cpu},
          {"pyramid_cpu_ms_per_direction", pyramid_cpu},
          {"pyramid_vs_roof", pyramid_ratio},
          {"threads", r.threads},
          {"map_directions_per_s", r.map_directions_per_s},
          {"cpu", r.cpu}};
}

std::string bench_text(const ApproxBenchResult& r) {
  std::string out = "bench approx: paper mode, grid " + r.grid + " (" + std::to_string(r.directions) +
                    " directions), CPU " + r.cpu + "\n";
  char line[240];
  std::snprintf(line, sizeof line, "%9s %12s %12s %10s %14s %10s %12s %13s %8s\n", "φ_f", "ours [ms]", "paper [ms]",
                "vs paper", "baseline [ms]", "vs base", "max rel dT", "pyramid [ms]", "/roof");  // /roof: CPU time
  out += line;
  double ratio_max = 0.0;
  for (const ApproxBenchAngle& a : r.angles) {
    std::snprintf(line, sizeof line, "%8s %12.5f %12s %9.0fx %14.4f %9.1fx %12.2e %13.5f %7.1fx\n",
                  bench::angle_key(a.angle_deg).c_str(), a.ms_per_direction,
                  a.paper_ms ? shortest(*a.paper_ms).c_str() : "-",  // as published
                  speedup_vs_paper(a).value_or(0.0), a.baseline_ms_per_direction,
                  a.baseline_ms_per_direction / a.ms_per_direction, a.max_rel_diff, a.pyramid_ms_per_direction,
                  pyramid_vs_roof(a));
    out += line;
    ratio_max = std::max(ratio_max, pyramid_vs_roof(a));
  }
  std::snprintf(line, sizeof line,
                "standard pyramid (skew %.2f°, same spacecraft) against the roof: at most %.1fx per direction "
                "(CPU time)\n",
                kPyramidSkewDeg, ratio_max);
  return out + line + "map throughput: " + std::to_string(static_cast<long>(r.map_directions_per_s)) +
         " directions/s with " + count_text(r.threads, "thread") + "\n" +
         "(paper: Table 4 on an i7-6700; baseline: the straightforward implementation timed in this run)\n";
}

}  // namespace cmgatlas::atlas
