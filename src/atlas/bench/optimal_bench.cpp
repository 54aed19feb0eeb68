#include "atlas/bench/optimal_bench.h"

#include <cmath>
#include <cstdio>
#include <numbers>

#include "atlas/bench/bench_support.h"
#include "atlas/common/machine.h"
#include "atlas/common/paper_values.h"
#include "config/scenario.h"
#include "maneuver/direction_set.h"

namespace cmgatlas::atlas {
namespace {

// Table 4's optimal time per direction [s] at the angle, if it lists the angle.
std::optional<double> paper_optimal_time_s(double angle_deg) {
  for (const auto& row : published_values()["table4_computation_time_per_direction_s"]["rows"])
    if (std::abs(row["angle_deg"].get<double>() - angle_deg) < 1e-9) return row["optimal_s"].get<double>();
  return std::nullopt;
}

// One angle: every direction solved with the options and, with the baseline, with a limited-memory Hessian.
OptimalBenchAngle time_angle(const Spacecraft& sc, const DirectionSet& set, double angle_deg, const OptimalOptions& opt,
                             bool with_baseline) {
  const double angle = angle_deg * std::numbers::pi / 180.0;
  OptimalOptions lbfgs = opt;
  lbfgs.limited_memory_hessian = true;
  std::vector<double> wall, base_wall, ratio;
  OptimalBenchAngle a;
  a.angle_deg = angle_deg;
  int base_failed = 0;
  for (const auto& d : set.directions) {
    const OptimalResult res = solve_time_optimal(sc, d, angle, opt);
    wall.push_back(res.wall_time_s);
    if (res.status == OptimalStatus::kOk)
      ratio.push_back(res.ratio);
    else
      ++a.failed;
    if (!with_baseline) continue;
    const OptimalResult br = solve_time_optimal(sc, d, angle, lbfgs);
    base_wall.push_back(br.wall_time_s);
    base_failed += br.status != OptimalStatus::kOk;
  }
  a.solves = wall.size();
  const bench::MedianP90 t = bench::median_p90(wall);
  a.median_wall_s = t.median;
  a.p90_wall_s = t.p90;
  if (!ratio.empty()) a.ratio_median = bench::median_p90(ratio).median;
  a.paper_s = paper_optimal_time_s(angle_deg);
  if (!base_wall.empty()) a.baseline = OptimalBenchBaseline{bench::median_p90(base_wall).median, base_failed};
  return a;
}

nlohmann::json angle_json(const OptimalBenchAngle& a) {
  nlohmann::json row = {{"angle_deg", a.angle_deg},
                        {"solves", a.solves},
                        {"failed", a.failed},
                        {"median_wall_s", a.median_wall_s},
                        {"p90_wall_s", a.p90_wall_s}};
  if (a.ratio_median) row["ratio_median"] = *a.ratio_median;
  if (a.paper_s) {
    row["paper_s"] = *a.paper_s;
    row["speedup_vs_paper"] = *a.paper_s / a.median_wall_s;
  }
  if (a.baseline) {
    row["baseline_limited_memory_median_wall_s"] = a.baseline->median_wall_s;
    row["baseline_failed"] = a.baseline->failed;
    row["speedup_vs_baseline"] = a.baseline->median_wall_s / a.median_wall_s;
  }
  return row;
}

std::string nodes_text(const OptimalOptions& o) { return o.segments > 0 ? std::to_string(o.segments) : "auto"; }

}  // namespace

void validate(const OptimalBenchRequest& q) {
  validate_direction_set_spec(q.directions, "optimal_bench.directions");
  bench::validate_angles_deg(q.angles_deg, "optimal_bench.angles_deg");
  validate(q.options);
}

OptimalBenchResult run_optimal_bench(const OptimalBenchRequest& q) {
  validate(q);
  const DirectionSet set = make_direction_set(q.directions, "optimal_bench.directions");
  const Spacecraft sc = to_spacecraft(builtin_scenario("table2").spacecraft);
  OptimalBenchResult r{set.spec, q.options, {}, cpu_model()};
  for (double angle_deg : q.angles_deg) r.angles.push_back(time_angle(sc, set, angle_deg, q.options, q.with_baseline));
  return r;
}

nlohmann::json bench_json(const OptimalBenchResult& r) {
  nlohmann::json rows = nlohmann::json::array();
  for (const OptimalBenchAngle& a : r.angles) rows.push_back(angle_json(a));
  return {{"directions", r.directions},
          {"starts", r.options.starts},
          {"nodes", r.options.segments > 0 ? nlohmann::json(r.options.segments) : nlohmann::json("auto")},
          {"final_gimbals", std::string(to_string(r.options.final_gimbals))},
          {"path", std::string(to_string(r.options.path))},
          {"rows", rows},
          {"cpu", r.cpu}};
}

std::string bench_text(const OptimalBenchResult& r) {
  std::string out = "bench optimal: " + r.directions + ", final gimbals " +
                    std::string(to_string(r.options.final_gimbals)) + ", path " +
                    std::string(to_string(r.options.path)) + ", " + std::to_string(r.options.starts) +
                    " starts, N = " + nodes_text(r.options) + ", one process, CPU " + r.cpu + "\n";
  char line[200];
  std::snprintf(line, sizeof line, "%8s %11s %9s %10s %9s %15s %9s %7s\n", "φ_f", "median [s]", "p90 [s]", "paper [s]",
                "vs paper", "L-BFGS med [s]", "vs base", "failed");
  out += line;
  for (const OptimalBenchAngle& a : r.angles) {
    // The baseline's columns as std::to_string gives them: six decimals, and the speedup cut to five characters.
    const std::string base = a.baseline ? std::to_string(a.baseline->median_wall_s) : "-";
    const std::string speedup =
        a.baseline ? std::to_string(a.baseline->median_wall_s / a.median_wall_s).substr(0, 5) + "x" : "-";
    std::snprintf(line, sizeof line, "%7g %11.3f %9.3f %10.2f %8.1fx %15s %9s %7d\n", a.angle_deg, a.median_wall_s,
                  a.p90_wall_s, a.paper_s.value_or(0.0), a.paper_s ? *a.paper_s / a.median_wall_s : 0.0, base.c_str(),
                  speedup.c_str(), a.failed);
    out += line;
  }
  return out;
}

}  // namespace cmgatlas::atlas
