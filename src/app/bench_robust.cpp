#include <algorithm>
#include <cstdio>
#include <iostream>
#include <map>
#include <numbers>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "errors/input_error.h"
#include "optimal/random_maneuvers.h"
#include "optimal/time_optimal.h"

namespace cmgatlas::app {

// `cmgatlas bench robust`: the share of verified solves over seeded random scenarios, with each failure's reason.
int bench_robust(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas bench robust",
                           "Time-optimal solves over seeded random valid scenarios and maneuvers (J with off-diagonal "
                           "terms, hw, bounds, theta0, axes anywhere, angles in (0, 180]): the share that verifies");
  options.add_options()("count", "scenarios", cxxopts::value<int>()->default_value("200"))(
      "seed", "random seed", cxxopts::value<unsigned long long>()->default_value("1"))(
      "case", "solve only this case of the set (with every start's outcome)", cxxopts::value<int>())(
      "json", "print JSON")("h,help", "this help");
  add_optimal_options(options);
  const auto r = parse_options(options, "cmgatlas bench robust", args);
  if (r.count("help")) return out << options.help(), 0;
  const int count = r["count"].as<int>();
  if (count < 1 || count > 100000) throw InputError("--count = " + std::to_string(count) + ": must be in [1, 100000]");
  const OptimalOptions opt = optimal_options_from(r);
  const std::vector<RandomManeuver> cases = random_maneuvers(r["seed"].as<unsigned long long>(), count);
  nlohmann::json rows = nlohmann::json::array();
  std::vector<double> wall;
  std::map<int, int> segments_used;
  int verified = 0;
  const int only = r.count("case") ? r["case"].as<int>() : -1;
  if (only >= count) throw InputError("--case = " + std::to_string(only) + ": must be below --count");
  for (size_t i = 0; i < cases.size(); ++i) {
    if (only >= 0 && static_cast<int>(i) != only) continue;
    const RandomManeuver& m = cases[i];
    const OptimalResult res = solve_time_optimal(m.spacecraft, m.axis, m.angle_rad, opt);
    const bool ok = res.status == OptimalStatus::kOk;
    verified += ok;
    wall.push_back(res.wall_time_s);
    ++segments_used[static_cast<int>(res.trajectory.accel_rad_s2.size())];
    const std::string reason = ok                                 ? ""
                               : res.verification_message.empty() ? res.solver_status
                                                                  : res.verification_message;
    rows.push_back({{"case", i},
                    {"scenario", m.description},
                    {"status", std::string(to_string(res.status))},
                    {"reason", reason},
                    {"T_s", res.T_s},
                    {"T_approx_s", res.T_approx_s},
                    {"segments", res.trajectory.accel_rad_s2.size()},
                    {"wall_time_s", res.wall_time_s},
                    {"starts_tried", starts_json(res.outcomes)}});
    std::fprintf(stderr, "\rbench robust: %zu/%zu solved, %d verified", i + 1, cases.size(), verified);
    if (!ok)
      std::fprintf(stderr, "\ncase %zu %s: %s\n  %s\n", i, std::string(to_string(res.status)).c_str(), reason.c_str(),
                   m.description.c_str());
  }
  std::fprintf(stderr, "\n");
  std::sort(wall.begin(), wall.end());
  const int solved = static_cast<int>(rows.size());
  nlohmann::json seg = nlohmann::json::object();
  for (const auto& [n, k] : segments_used) seg[std::to_string(n)] = k;
  const nlohmann::json j = {{"count", count},
                            {"seed", r["seed"].as<unsigned long long>()},
                            {"final_gimbals", std::string(to_string(opt.final_gimbals))},
                            {"path", std::string(to_string(opt.path))},
                            {"starts", opt.starts},
                            {"verified", verified},
                            {"solved", solved},
                            {"verified_share", static_cast<double>(verified) / solved},
                            {"median_wall_s", wall[wall.size() / 2]},
                            {"segments_used", seg},
                            {"cases", rows}};
  if (r.count("json")) {
    out << j.dump(2) << "\n";
    return 0;
  }
  char line[200];
  std::snprintf(line, sizeof line, "bench robust: %d of %d verified (%.1f%%), median %.3f s per solve, seed %llu\n",
                verified, solved, 100.0 * verified / solved, wall[wall.size() / 2], r["seed"].as<unsigned long long>());
  out << line << "  segments used:";
  for (const auto& [n, k] : segments_used) out << " " << n << " (" << k << "x)";
  out << "\n";
  for (const auto& row : rows)
    if (row["status"] != "ok" || only >= 0)
      out << "  case " << row["case"] << " " << row["status"].get<std::string>() << ": "
          << row["reason"].get<std::string>() << "\n    " << row["scenario"].get<std::string>() << "\n";
  if (only >= 0)
    for (const auto& st : rows[0]["starts_tried"])
      out << "    " << st["start"].get<std::string>() << ", N " << st["segments"] << ": "
          << st["outcome"].get<std::string>() << ", " << st["iterations"] << " iterations, " << st["wall_time_s"]
          << " s\n";
  return 0;
}

}  // namespace cmgatlas::app
