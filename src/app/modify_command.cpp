#include <cstdio>
#include <filesystem>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/common.h"
#include "atlas/stages.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

using FlagNames = std::vector<std::pair<std::string, std::string>>;

cxxopts::Options modify_options() {
  cxxopts::Options options(
      "cmgatlas modify",
      "Approximate and modified trajectories (Section 5.1, Fig. 9): the nearest gimbal-rate profile "
      "that reaches the target exactly");
  options.add_options()("axis", "rotation axis X,Y,Z (default: the config's maneuver.axis)",
                        cxxopts::value<std::string>())(
      "angle-deg", "rotation angle (default: the config's maneuver.angle_deg)", cxxopts::value<std::string>())(
      "nodes", "segments N", cxxopts::value<int>()->default_value("48"))(
      "config", "scenario TOML (default: built-in Table 5)", cxxopts::value<std::string>())(
      "out", "output folder", cxxopts::value<std::string>()->default_value("out/modify"))("json", "print JSON")(
      "h,help", "this help");
  return options;
}

// The text summary: times to 1 ms, attitude errors and the bound violation to 3 significant digits (the JSON keeps
// every digit).
void print_modification(const atlas::ModificationOutput& m, const std::filesystem::path& dir, std::ostream& out) {
  auto g = [](double v, const char* format = "%#.3g") {  // '#': 2 deg reads "2.00"
    char b[32];
    std::snprintf(b, sizeof b, format, v);
    return std::string(b);
  };
  const ModifiedTrajectory& res = m.run.result;
  out << "modified trajectory: " << m.json["status"].get<std::string>() << " (" << res.T_case << "), T "
      << time_text(res.T_s) << " s (approximate " << time_text(res.T_approx_s)
      << " s)\n  final attitude error: approximate " << g(m.run.approx_final_attitude_error_deg) << " deg, modified "
      << g(m.json["final_attitude_error_deg"].get<double>()) << " deg (integrated independently), bound violation "
      << g(res.verification.max_bound_violation, "%.3g") << "\n  wrote " << dir.string()
      << "/{approximate,modified}.csv\n";
}

// The request of the flags, and the library's names of what they set: a value from the config keeps its key.
atlas::ModificationRequest modify_request(const cxxopts::ParseResult& r, FlagNames& flags) {
  atlas::ModificationRequest q;
  Scenario& s = q.scenario;
  s = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt, "table5");
  if (r.count("axis")) s.maneuver.axis = parse_vector3(r["axis"].as<std::string>(), "--axis");
  if (r.count("angle-deg"))
    s.maneuver.angle_deg = parse_number_list(r["angle-deg"].as<std::string>(), "--angle-deg").at(0);
  q.nodes = r["nodes"].as<int>();
  q.out = r["out"].as<std::string>();
  flags = {{"nodes", "--nodes"}, {"out", "--out"}};
  if (r.count("axis")) flags.push_back({"maneuver.axis", "--axis"});
  if (r.count("angle-deg")) flags.push_back({"maneuver.angle_deg", "--angle-deg"});
  return q;
}

}  // namespace

int modify_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = modify_options();
  const auto r = parse_options(options, "cmgatlas modify", args);
  if (r.count("help")) return out << options.help(), 0;
  FlagNames flags;
  const atlas::ModificationRequest q = modify_request(r, flags);
  const atlas::ModificationOutput m = with_flags(flags, [&] { return atlas::run_modification(q); });
  if (r.count("json"))
    out << m.json.dump(2) << "\n";
  else
    print_modification(m, q.out, out);
  return m.failure.empty() ? 0 : failure_status("modify: " + m.failure);
}

}  // namespace cmgatlas::app
