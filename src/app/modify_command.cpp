#include <charconv>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/runner.h"
#include "atlas/stages.h"
#include "cmg/roof_array.h"
#include "errors/input_error.h"
#include "maneuver/trajectory.h"
#include "optimal/trajectory_modification.h"

namespace cmgatlas::app {
namespace {

// The text summary: times to 1 ms, attitude errors and the bound violation to 3 significant digits (the JSON keeps
// every digit).
void print_modification(const atlas::ModificationRun& m, const nlohmann::json& j, const std::filesystem::path& dir,
                        std::ostream& out) {
  auto g = [](double v, const char* format = "%#.3g") {  // '#': 2 deg reads "2.00"
    char b[32];
    std::snprintf(b, sizeof b, format, v);
    return std::string(b);
  };
  out << "modified trajectory: " << j["status"].get<std::string>() << " (" << m.result.T_case << "), T "
      << time_text(m.result.T_s) << " s (approximate " << time_text(m.result.T_approx_s)
      << " s)\n  final attitude error: approximate " << g(m.approx_final_attitude_error_deg) << " deg, modified "
      << g(j["final_attitude_error_deg"].get<double>()) << " deg (integrated independently), bound violation "
      << g(m.result.verification.max_bound_violation, "%.3g") << "\n  wrote " << dir.string()
      << "/{approximate,modified}.csv\n";
}

}  // namespace

int modify_command(const std::vector<std::string>& args, std::ostream& out) {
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
  const auto r = parse_options(options, "cmgatlas modify", args);
  if (r.count("help")) return out << options.help(), 0;
  Scenario s = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt, "table5");
  if (r.count("axis")) s.maneuver.axis = parse_vector3(r["axis"].as<std::string>(), "--axis");
  if (r.count("angle-deg"))
    s.maneuver.angle_deg = parse_number_list(r["angle-deg"].as<std::string>(), "--angle-deg").at(0);
  std::vector<std::pair<std::string, std::string>> flags = {{"nodes", "--nodes"}};
  if (r.count("axis")) flags.push_back({"maneuver.axis", "--axis"});
  if (r.count("angle-deg")) flags.push_back({"maneuver.angle_deg", "--angle-deg"});
  const atlas::ModificationRun m = with_flags(flags, [&] { return atlas::run_modification(s, r["nodes"].as<int>()); });
  const std::filesystem::path dir = r["out"].as<std::string>();
  {
    atlas::OutputFolder folder = with_flag("--out", [&] { return atlas::OutputFolder(dir, "modify"); });
    atlas::write_modification_folder(m, folder.dir());
    folder.commit();
  }
  const nlohmann::json j = atlas::modification_json(m);
  if (r.count("json"))
    out << j.dump(2) << "\n";
  else
    print_modification(m, j, dir, out);
  const std::string failure = atlas::modification_failure(m);
  return failure.empty() ? 0 : failure_status("modify: " + failure);
}

}  // namespace cmgatlas::app
