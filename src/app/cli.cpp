#include <iostream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/options.h"
#include "atlas/build_info.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

using CommandFn = int (*)(const std::vector<std::string>&, std::ostream&);

/// One line of the usage text: the synopsis, then what it does (each line of `what` at column 32, the first beside
/// the synopsis when that leaves room).
struct Usage {
  const char* synopsis;
  const char* what;
};

/// A command: the word that names it, its function, and its lines in the usage text. The usage text, the dispatch
/// and the error for an unknown command are all made from kCommands, in this order.
struct Command {
  const char* name;
  CommandFn run;
  std::vector<Usage> usage;
};

const std::vector<Command> kCommands = {
    {"report",
     report_command,
     {{"report [--preset paper|quick|full] [--out DIR] [--baseline DIR|last|COMMIT] [--quiet]",
       "the whole reproduction as one HTML folder (the main job); stages come from\n"
       "the stage cache when their inputs did not change, and the run is recorded\n"
       "in the history (exit 0 ok, 1 regression, 2 bad input, 3 a stage failed)"}}},
    {"cache", cache_command, {{"cache --list|--prune", "show or trim the stage cache"}}},
    {"envelope", envelope_command, {{"envelope --dir X,Y,Z", "CMG momentum envelope in a direction (Table 1)"}}},
    {"maneuver",
     maneuver_command,
     {{"maneuver --axis X,Y,Z --angle-deg A", "approximate minimum-time maneuver (Section 4)"}}},
    {"map",
     map_command,
     {{"map [--angles-deg 5,10,30,60] [--grid latlong:10]", "all-direction maps and the Table 3 summary"}}},
    {"optimal",
     optimal_command,
     {{"optimal --axis X,Y,Z --angle-deg A [--final-gimbals free|initial] [--path free|eigenaxis]",
       "time-optimal maneuver with IPOPT, verified"}}},
    {"modify",
     modify_command,
     {{"modify --axis X,Y,Z --angle-deg A --out DIR", "approximate and modified trajectories (Fig. 9 data)"}}},
    {"simulate",
     simulate_command,
     {{"simulate [--reference modified|approximate]", "closed-loop attitude control (Section 5, Fig. 10)"}}},
    {"agility",
     agility_command,
     {{"agility [--kind approx|optimal] [--grid latlong:3] [--angles-deg 0:180:5] --out FILE.h5",
       "the agility model for planners: minimum slew times over axes x angles (HDF5 and CSV)"}}},
    {"slew-time",
     slew_time_command,
     {{"slew-time --model FILE.h5 --from Q --to Q | --axis X,Y,Z --angle-deg A | --batch FILE|-",
       "slew times from an agility model, with --check the direct computation beside them"}}},
    {"merge", merge_command, {{"merge --out DIR SHARD_DIR...", "join `map --shard K/N` outputs into one map"}}},
    {"mesh",
     mesh_command,
     {{"mesh envelope|singular|timemap|all [--map DIR] [--format glb,obj,stl,ply,vtp]",
       "meshes with checks, exported through assimp"}}},
    {"render",
     render_command,
     {{"render envelope|singular|timemap|fig7|agility [--view iso] [--column single|double] [--font-pt 8] [--dpi 300]\n"
       "       [--out FILE.png|.pdf]",
       "offscreen figures (OSMesa, Dear ImGui)"}}},
    {"plot",
     plot_command,
     {{"plot fig9|fig10|heatmap|histogram|agility|agility-ratio [--out FILE.svg|.pdf|.png]", "2-D figures (PLplot)"}}},
    {"bench",
     bench_command,
     {{"bench approx|optimal|render", "speed against Table 4 and same-run baselines"},
      {"bench robust [--count 200] [--seed 1]",
       "optimal solves over seeded random scenarios: the share that verifies"}}},
    {"config", config_command, {{"config --print [--preset table2|table5]", "print a built-in scenario as TOML"}}},
};

constexpr size_t kWhatColumn = 32;

// "  SYNOPSIS" (each of its lines) and what it does at kWhatColumn, beside a one-line synopsis that leaves two spaces.
std::string usage_lines(const Usage& u) {
  std::string text = "  ";
  for (char c : std::string(u.synopsis)) text += c == '\n' ? std::string("\n  ") : std::string(1, c);
  const bool beside = text.find('\n') == std::string::npos && text.size() + 2 <= kWhatColumn;
  text += beside ? std::string(kWhatColumn - text.size(), ' ') : "\n" + std::string(kWhatColumn, ' ');
  for (char c : std::string(u.what)) text += c == '\n' ? "\n" + std::string(kWhatColumn, ' ') : std::string(1, c);
  return text + "\n";
}

std::string usage_text() {
  std::string text =
      "cmgatlas: time-optimal maneuver atlas of a roof-array CMG spacecraft\n\n"
      "usage: cmgatlas COMMAND [options]     (cmgatlas COMMAND --help for a command's options; cmgatlas --version)\n\n"
      "commands:\n";
  for (const Command& c : kCommands)
    for (const Usage& u : c.usage) text += usage_lines(u);
  return text;
}

// "report, cache, ... bench or config": every command's name, in the table's order.
std::string command_names() {
  std::string names;
  const size_t n = kCommands.size();
  for (size_t i = 0; i < n; ++i) names += (i == 0 ? "" : i + 1 == n ? " or " : ", ") + std::string(kCommands[i].name);
  return names;
}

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
    out << usage_text();
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version" || args[0] == "version") {
    out << "cmgatlas " << kVersion << "\n";
    return 0;
  }
  const std::string command = args[0];
  args.erase(args.begin());
  for (const Command& c : kCommands)
    if (command == c.name) return c.run(args, out);
  throw InputError("command \"" + command + "\": unknown; expected " + command_names());
}

}  // namespace cmgatlas::app
