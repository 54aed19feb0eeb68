#include <filesystem>
#include <tuple>

#include "app/cli_support.h"
#include "app/commands.h"
#include "atlas/map_output.h"
#include "atlas/map_table.h"
#include "atlas/optimal_map.h"
#include "app/options.h"
#include "cmg/input_error.h"
#include "maneuver/maneuver_map.h"

namespace cmgatlas::app {

int map_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas map", "Approximate minimum time over all rotation axes (Figs. 6-7, Table 3)");
  options.add_options()("angles-deg", "angles, comma-separated (default: the config's map.angles_deg, 5,10,30,60)",
                        cxxopts::value<std::string>())(
      "grid", "latlong:STEP_DEG | fibonacci:N | icosphere:LEVEL (default: the config's map.grid, latlong:10)",
      cxxopts::value<std::string>())("mode", "paper | exact (default: the config's maneuver.mode)",
                                     cxxopts::value<std::string>())("threads", "worker threads (default: all cores)",
                                                                    cxxopts::value<int>()->default_value("0"))(
      "out", "output folder for map.csv and summary.json", cxxopts::value<std::string>()->default_value("out/map"))(
      "config", "scenario TOML (default: built-in Table 2)", cxxopts::value<std::string>())(
      "no-attitude", "skip integrating each trajectory for its final attitude error")(
      "json", "print the summary as JSON")("quiet", "no progress output")(
      "optimal", "also solve the time-optimal problem for every direction (IPOPT)")(
      "jobs", "worker processes for the optimal solves", cxxopts::value<int>()->default_value("1"))(
      "shard", "compute shard K of N (directions d with d % N == K), e.g. 0/4",
      cxxopts::value<std::string>()->default_value("0/1"))("h,help", "this help");
  add_optimal_options(options);
  const auto r = parse_options(options, "cmgatlas map", args);
  if (r.count("help")) return out << options.help(), 0;
  Scenario s = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt);
  if (r.count("angles-deg")) s.map.angles_deg = parse_number_list(r["angles-deg"].as<std::string>(), "--angles-deg");
  validate_map_angles_deg(s.map.angles_deg, r.count("angles-deg") ? "--angles-deg" : "map.angles_deg");
  if (r.count("grid")) s.map.grid = r["grid"].as<std::string>();
  const DirectionSet set = make_direction_set(s.map.grid, "--grid");
  MapOptions mo;
  mo.approximate.mode = r.count("mode") ? parse_mode(r["mode"].as<std::string>(), "--mode") : s.maneuver.mode;
  mo.threads = r["threads"].as<int>();
  if (mo.threads < 0 || mo.threads > 1024)
    throw InputError("--threads = " + std::to_string(mo.threads) + ": must be in [0, 1024]");
  mo.with_attitude_error = !r.count("no-attitude");
  std::tie(mo.shard_index, mo.shard_count) = parse_shard(r["shard"].as<std::string>(), "--shard");

  const bool with_optimal = r.count("optimal") > 0;
  OptimalRun optimal;
  if (with_optimal) {
    optimal.options = optimal_options_from(r);
    optimal.jobs = r["jobs"].as<int>();
    if (optimal.jobs < 1 || optimal.jobs > 256)
      throw InputError("--jobs = " + std::to_string(optimal.jobs) + ": must be in [1, 256]");
  }
  const std::filesystem::path dir = r["out"].as<std::string>();
  if (std::filesystem::exists(dir) && !std::filesystem::is_directory(dir))
    throw InputError("--out = " + dir.string() + ": exists and is not a folder");

  Progress progress("map " + s.map.grid, r.count("quiet") > 0);
  mo.progress = [&](size_t done, size_t total) { progress.update(done, total); };
  const ManeuverMap map = maneuver_time_map(to_spacecraft(s.spacecraft), set, s.map.angles_deg, mo);
  progress.finish();
  if (with_optimal) {
    Progress p2("optimal " + s.map.grid, r.count("quiet") > 0);
    optimal.cells = optimal_map(to_spacecraft(s.spacecraft), map, optimal.options, optimal.jobs,
                                [&](size_t done, size_t total) { p2.update(done, total); });
    p2.finish();
  }
  const OptimalRun* opt_run = with_optimal ? &optimal : nullptr;

  std::filesystem::create_directories(dir);
  write_file_atomically((dir / "map.csv").string(), map_csv(map, opt_run));
  nlohmann::json summary = map_summary_json(map, opt_run);
  summary["provenance"] = map_provenance(s.spacecraft, map, mo.with_attitude_error, opt_run);
  summary["provenance_hash"] = provenance_hash(summary["provenance"]);
  write_file_atomically((dir / "summary.json").string(), summary.dump(2) + "\n");
  if (r.count("json")) {
    out << summary.dump(2) << "\n";
  } else {
    print_map_table(map, opt_run, out);
    out << "wrote " << (dir / "map.csv").string() << " and " << (dir / "summary.json").string() << "\n";
  }
  return 0;
}

}  // namespace cmgatlas::app
