#include <iostream>

#include "app/commands.h"
#include "app/options.h"
#include "cmgatlas/version.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

constexpr const char* kUsage = R"(cmgatlas: time-optimal maneuver atlas of a roof-array CMG spacecraft

usage: cmgatlas COMMAND [options]     (cmgatlas COMMAND --help for a command's options; cmgatlas --version)

commands:
  report [--preset paper|quick|full] [--out DIR] [--baseline DIR|last|COMMIT] [--quiet]
                                the whole reproduction as one HTML folder (the main job); stages come from
                                the stage cache when their inputs did not change, and the run is recorded
                                in the history (exit 0 ok, 1 regression, 2 bad input, 3 a stage failed)
  cache --list|--prune          show or trim the stage cache
  envelope --dir X,Y,Z          CMG momentum envelope in a direction (Table 1)
  maneuver --axis X,Y,Z --angle-deg A
                                approximate minimum-time maneuver (Section 4)
  map [--angles-deg 5,10,30,60] [--grid latlong:10]
                                all-direction maps and the Table 3 summary
  optimal --axis X,Y,Z --angle-deg A [--final-gimbals free|initial] [--path free|eigenaxis]
                                time-optimal maneuver with IPOPT, verified
  modify --axis X,Y,Z --angle-deg A --out DIR
                                approximate and modified trajectories (Fig. 9 data)
  simulate [--reference modified|approximate]
                                closed-loop attitude control (Section 5, Fig. 10)
  merge --out DIR SHARD_DIR...  join `map --shard K/N` outputs into one map
  mesh envelope|singular|timemap|all [--map DIR] [--format glb,obj,stl,ply,vtp]
                                meshes with checks, exported through assimp
  render envelope|singular|timemap|fig7 [--view iso] [--column single|double] [--font-pt 8] [--dpi 300]
         [--out FILE.png|.pdf]
                                offscreen figures (OSMesa, Dear ImGui)
  plot fig9|fig10|heatmap|histogram [--out FILE.svg|.pdf|.png]
                                2-D figures (PLplot)
  bench approx|optimal|render   speed against Table 4 and same-run baselines
  bench robust [--count 200] [--seed 1]
                                optimal solves over seeded random scenarios: the share that verifies
  config --print [--preset table2|table5]
                                print a built-in scenario as TOML
)";

}  // namespace

cxxopts::ParseResult parse_options(cxxopts::Options& options, const std::string& program,
                                   const std::vector<std::string>& args) {
  std::vector<std::string> storage = {program};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : storage) argv.push_back(s.data());
  auto result = options.parse(static_cast<int>(argv.size()), argv.data());
  if (!result.unmatched().empty())
    throw InputError(program + ": unexpected argument \"" + result.unmatched()[0] + "\"");
  return result;
}

int run(int argc, char** argv, std::ostream& out) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    out << kUsage;
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version" || args[0] == "version") {
    out << "cmgatlas " << kVersion << "\n";
    return 0;
  }
  const std::string command = args[0];
  args.erase(args.begin());
  if (command == "envelope") return envelope_command(args, out);
  if (command == "maneuver") return maneuver_command(args, out);
  if (command == "map") return map_command(args, out);
  if (command == "bench") return bench_command(args, out);
  if (command == "config") return config_command(args, out);
  if (command == "mesh") return mesh_command(args, out);
  if (command == "optimal") return optimal_command(args, out);
  if (command == "merge") return merge_command(args, out);
  if (command == "modify") return modify_command(args, out);
  if (command == "simulate") return simulate_command(args, out);
  if (command == "render") return render_command(args, out);
  if (command == "plot") return plot_command(args, out);
  if (command == "report") return report_command(args, out);
  if (command == "cache") return cache_command(args, out);
  throw InputError(
      "command \"" + command +
      "\": unknown; expected report, cache, envelope, maneuver, map, optimal, modify, simulate, merge, mesh, "
      "render, plot, bench or config");
}

}  // namespace cmgatlas::app
