#include <filesystem>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/map_output.h"
#include "app/options.h"
#include "cmg/input_error.h"
#include "maneuver/maneuver_map.h"

namespace cmgatlas::app {

int map_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas map", "Approximate minimum time over all rotation axes (Figs. 6-7, Table 3)");
  options.add_options()
      ("angles-deg", "angles, comma-separated (default: the config's map.angles_deg, 5,10,30,60)", cxxopts::value<std::string>())
      ("grid", "latlong:STEP_DEG | fibonacci:N | icosphere:LEVEL (default: the config's map.grid, latlong:10)", cxxopts::value<std::string>())
      ("mode", "paper | exact (default: the config's maneuver.mode)", cxxopts::value<std::string>())
      ("threads", "worker threads (default: all cores)", cxxopts::value<int>()->default_value("0"))
      ("out", "output folder for map.csv and summary.json", cxxopts::value<std::string>()->default_value("out/map"))
      ("config", "scenario TOML (default: built-in Table 2)", cxxopts::value<std::string>())
      ("no-attitude", "skip integrating each trajectory for its final attitude error")
      ("json", "print the summary as JSON")
      ("quiet", "no progress output")
      ("h,help", "this help");
  const auto r = parse_options(options, "cmgatlas map", args);
  if (r.count("help")) return out << options.help(), 0;
  Scenario s = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt);
  if (r.count("angles-deg")) s.map.angles_deg = parse_number_list(r["angles-deg"].as<std::string>(), "--angles-deg");
  for (size_t i = 0; i < s.map.angles_deg.size(); ++i) validate_angle_deg(s.map.angles_deg[i], "--angles-deg");
  if (r.count("grid")) s.map.grid = r["grid"].as<std::string>();
  const DirectionSet set = make_direction_set(s.map.grid, "--grid");
  MapOptions mo;
  mo.approximate.mode = r.count("mode") ? parse_mode(r["mode"].as<std::string>(), "--mode") : s.maneuver.mode;
  mo.threads = r["threads"].as<int>();
  if (mo.threads < 0 || mo.threads > 1024) throw InputError("--threads = " + std::to_string(mo.threads) + ": must be in [0, 1024]");
  mo.with_attitude_error = !r.count("no-attitude");
  const std::filesystem::path dir = r["out"].as<std::string>();
  if (std::filesystem::exists(dir) && !std::filesystem::is_directory(dir))
    throw InputError("--out = " + dir.string() + ": exists and is not a folder");

  Progress progress("map " + s.map.grid, r.count("quiet") > 0);
  mo.progress = [&](size_t done, size_t total) { progress.update(done, total); };
  const ManeuverMap map = maneuver_time_map(to_spacecraft(s.spacecraft), set, s.map.angles_deg, mo);
  progress.finish();

  std::filesystem::create_directories(dir);
  write_file_atomically((dir / "map.csv").string(), map_csv(map));
  nlohmann::json summary = map_summary_json(map);
  write_file_atomically((dir / "summary.json").string(), summary.dump(2) + "\n");
  if (r.count("json")) {
    out << summary.dump(2) << "\n";
  } else {
    print_map_table(map, out);
    out << "wrote " << (dir / "map.csv").string() << " and " << (dir / "summary.json").string() << "\n";
  }
  return 0;
}

}  // namespace cmgatlas::app
