#include "atlas/bench/robust_bench.h"

#include <algorithm>
#include <cstdio>

#include "atlas/stages/optimal_solve.h"
#include "errors/input_error.h"
#include "optimal/random_maneuvers.h"

namespace cmgatlas::atlas {
namespace {

RobustBenchCase solve_case(const RandomManeuver& m, size_t index, const OptimalOptions& opt) {
  const OptimalResult res = solve_time_optimal(m.spacecraft, m.axis, m.angle_rad, opt);
  RobustBenchCase c{
      index,           m.description, res.status, "", res.T_s, res.T_approx_s, res.trajectory.accel_rad_s2.size(),
      res.wall_time_s, res.outcomes};
  if (res.status != OptimalStatus::kOk)
    c.reason = res.verification_message.empty() ? res.solver_status : res.verification_message;
  return c;
}

nlohmann::json case_json(const RobustBenchCase& c) {
  return {{"case", c.index},
          {"scenario", c.scenario},
          {"status", std::string(to_string(c.status))},
          {"reason", c.reason},
          {"T_s", c.T_s},
          {"T_approx_s", c.T_approx_s},
          {"segments", c.segments},
          {"wall_time_s", c.wall_time_s},
          {"starts_tried", starts_json(c.outcomes)}};
}

// A failed case (every case for only_case): its status, reason and scenario and, for only_case, each start.
void append_case_text(const RobustBenchCase& c, bool with_starts, std::string& out) {
  out += "  case " + std::to_string(c.index) + " " + std::string(to_string(c.status)) + ": " + c.reason + "\n    " +
         c.scenario + "\n";
  if (!with_starts) return;
  // The numbers as the JSON has them.
  for (const StartOutcome& s : c.outcomes)
    out += "    " + s.start + ", N " + std::to_string(s.segments) + ": " + s.outcome + ", " +
           std::to_string(s.iterations) + " iterations, " + nlohmann::json(s.wall_time_s).dump() + " s\n";
}

}  // namespace

void validate(const RobustBenchRequest& q) {
  if (q.count < 1 || q.count > 100000)
    throw InputError("robust_bench.count = " + std::to_string(q.count) + ": must be in [1, 100000]");
  if (q.only_case >= q.count)
    throw InputError("robust_bench.only_case = " + std::to_string(q.only_case) +
                     ": must be below robust_bench.count = " + std::to_string(q.count));
  validate(q.options);
}

RobustBenchResult run_robust_bench(const RobustBenchRequest& q) {
  validate(q);
  const std::vector<RandomManeuver> set = random_maneuvers(q.seed, q.count);
  RobustBenchResult r;
  r.count = q.count;
  r.seed = q.seed;
  r.only_case = q.only_case;
  r.options = q.options;
  std::vector<double> wall;
  for (size_t i = 0; i < set.size(); ++i) {
    if (q.only_case >= 0 && i != static_cast<size_t>(q.only_case)) continue;
    r.cases.push_back(solve_case(set[i], i, q.options));
    const RobustBenchCase& c = r.cases.back();
    r.verified += c.status == OptimalStatus::kOk;
    wall.push_back(c.wall_time_s);
    ++r.segments_used[static_cast<int>(c.segments)];
    if (q.on_case) q.on_case(c, set.size(), r.verified);
  }
  std::sort(wall.begin(), wall.end());
  r.median_wall_s = wall[wall.size() / 2];
  return r;
}

nlohmann::json bench_json(const RobustBenchResult& r) {
  nlohmann::json cases = nlohmann::json::array(), segments = nlohmann::json::object();
  for (const RobustBenchCase& c : r.cases) cases.push_back(case_json(c));
  for (const auto& [n, k] : r.segments_used) segments[std::to_string(n)] = k;
  const int solved = static_cast<int>(r.cases.size());
  return {{"count", r.count},
          {"seed", r.seed},
          {"final_gimbals", std::string(to_string(r.options.final_gimbals))},
          {"path", std::string(to_string(r.options.path))},
          {"starts", r.options.starts},
          {"verified", r.verified},
          {"solved", solved},
          {"verified_share", static_cast<double>(r.verified) / solved},
          {"median_wall_s", r.median_wall_s},
          {"segments_used", segments},
          {"cases", cases}};
}

std::string bench_text(const RobustBenchResult& r) {
  const int solved = static_cast<int>(r.cases.size());
  char line[200];
  std::snprintf(line, sizeof line, "bench robust: %d of %d verified (%.1f%%), median %.3f s per solve, seed %llu\n",
                r.verified, solved, 100.0 * r.verified / solved, r.median_wall_s, r.seed);
  std::string out = std::string(line) + "  segments used:";
  for (const auto& [n, k] : r.segments_used) out += " " + std::to_string(n) + " (" + std::to_string(k) + "x)";
  out += "\n";
  for (const RobustBenchCase& c : r.cases)
    if (c.status != OptimalStatus::kOk || r.only_case >= 0) append_case_text(c, r.only_case >= 0, out);
  return out;
}

}  // namespace cmgatlas::atlas
