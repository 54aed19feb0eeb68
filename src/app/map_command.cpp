#include <filesystem>
#include <tuple>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/common.h"
#include "atlas/maps.h"
#include "atlas/runner.h"
#include "errors/input_error.h"
#include "maneuver/maneuver_map.h"

namespace cmgatlas::app {

std::vector<std::string> map_command_args(const MapRequest& q, bool name_array) {
  std::string angles;
  for (const double a : q.angles_deg) angles += (angles.empty() ? "" : ",") + shortest(a);
  std::vector<std::string> args = {"--grid", q.grid, "--angles-deg", angles, "--mode", std::string(to_string(q.mode))};
  if (name_array) args.insert(args.end(), {"--array", array_spec(q.array)});
  if (!q.with_attitude) args.push_back("--no-attitude");
  if (q.optimal) {
    const OptimalOptions& o = *q.optimal;
    for (const std::string& a :
         {std::string("--optimal"), std::string("--final-gimbals"), std::string(to_string(o.final_gimbals)),
          std::string("--path"), std::string(to_string(o.path)), std::string("--starts"), std::to_string(o.starts),
          std::string("--nodes"), o.segments ? std::to_string(o.segments) : std::string("auto"),
          std::string("--max-nodes"), std::to_string(o.max_segments)})
      args.push_back(a);
  }
  return args;
}

int map_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas map", "Approximate minimum time over all rotation axes (Figs. 6-7, Table 3)");
  options.add_options()("angles-deg", "angles, comma-separated (default: the config's map.angles_deg, 5,10,30,60)",
                        cxxopts::value<std::string>())(
      "grid", "latlong:STEP_DEG | fibonacci:N | icosphere:LEVEL (default: the config's map.grid, latlong:10)",
      cxxopts::value<std::string>())("mode", "paper | exact (default: the config's maneuver.mode)",
                                     cxxopts::value<std::string>())(
      "threads", "worker threads, 0 for all cores (default: all cores)", cxxopts::value<int>())(
      "out", "output folder for map.csv and summary.json", cxxopts::value<std::string>()->default_value("out/map"))(
      "config", "scenario TOML (default: built-in Table 2)", cxxopts::value<std::string>())(
      "array", "roof | pyramid | pyramid:SKEW_DEG, in place of the config's [array] (pyramid: skew 54.74 deg)",
      cxxopts::value<std::string>())("no-attitude", "skip integrating each trajectory for its final attitude error")(
      "json", "print the summary as JSON")("quiet", "no progress output")(
      "optimal", "also solve the time-optimal problem for every direction (IPOPT)")(
      "jobs", "worker processes for the optimal solves", cxxopts::value<int>()->default_value("1"))(
      "shard", "compute shard K of N (whole continuation chains c with c % N == K), e.g. 0/4",
      cxxopts::value<std::string>()->default_value("0/1"))("h,help", "this help");
  add_optimal_options(options);
  const auto r = parse_options(options, "cmgatlas map", args);
  if (r.count("help")) return out << options.help(), 0;
  Scenario s = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt, "table2");
  if (r.count("array")) {
    s.array = parse_array_spec(r["array"].as<std::string>(), "--array");
    with_flag("--array", [&] { validate(s); });  // θ0 must still be a rest state of this array
  }
  if (r.count("angles-deg")) s.map.angles_deg = parse_number_list(r["angles-deg"].as<std::string>(), "--angles-deg");
  if (r.count("grid")) s.map.grid = r["grid"].as<std::string>();
  if (r.count("mode")) s.maneuver.mode = parse_mode(r["mode"].as<std::string>(), "--mode");
  MapRequest q = map_request(s);
  q.threads = r.count("threads") ? r["threads"].as<int>() : 0;  // 0: all cores
  if (q.threads < 0 || q.threads > 1024)
    throw InputError("--threads = " + std::to_string(q.threads) + ": must be in [0, 1024]");
  q.with_attitude = !r.count("no-attitude");
  std::tie(q.shard_index, q.shard_count) = parse_shard(r["shard"].as<std::string>(), "--shard");
  if (r.count("optimal")) {
    q.optimal = optimal_options_from(r);
    q.jobs = r["jobs"].as<int>();
    if (q.jobs < 1 || q.jobs > 256) throw InputError("--jobs = " + std::to_string(q.jobs) + ": must be in [1, 256]");
  }
  const std::filesystem::path dir = r["out"].as<std::string>();
  ProgressBars bars(r.count("quiet") > 0);
  q.progress = bars.callback();
  std::vector<std::pair<std::string, std::string>> flags = {{"map.grid", r.count("grid") ? "--grid" : "map.grid"}};
  if (r.count("angles-deg")) flags.push_back({"map.angles_deg", "--angles-deg"});
  with_flags(flags, [&] {
    validate_map_angles_deg(q.angles_deg, "map.angles_deg");
    validate_direction_set_spec(q.grid, "map.grid");  // before any work
    const atlas::MemoryLimit limit = atlas::memory_limit();
    validate_map_memory(q.grid, q.angles_deg.size(), q.optimal.has_value(), limit.bytes, limit.name, "map.grid");
  });
  // Written whole or not at all: a killed run (a Slurm task past its time) leaves the folder as it was.
  atlas::OutputFolder folder = with_flag("--out", [&] { return atlas::OutputFolder(dir, "map"); });
  const MapRun run = compute_map(q);
  bars.finish();
  const nlohmann::json summary = write_map_folder(run, folder.dir());
  folder.commit();
  if (r.count("json")) {
    out << summary.dump(2) << "\n";
  } else {
    print_map_table(run.map, run.optimal ? &*run.optimal : nullptr, out);
    out << "wrote " << (dir / "map.csv").string() << " and " << (dir / "summary.json").string() << "\n";
  }
  return 0;
}

}  // namespace cmgatlas::app
