#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/common.h"
#include "atlas/runner.h"
#include "atlas/stages.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

using FlagNames = std::vector<std::pair<std::string, std::string>>;

// The whole number `text` of `flag`, an int; InputError naming the flag and `rule` otherwise (cxxopts' own message
// for "1e20" or "99999999999" named no flag). Its range is the library's to check (validate(OptimalOptions)).
int whole_number(const std::string& text, const std::string& flag, const std::string& rule) {
  const std::vector<double> v = parse_number_list(text, flag);
  if (v.size() != 1 || v[0] != std::floor(v[0]) || v[0] < std::numeric_limits<int>::min() ||
      v[0] > std::numeric_limits<int>::max())
    throw InputError(flag + " = " + text + ": must be " + rule);
  return static_cast<int>(v[0]);
}

// The options as the flags give them, unchecked.
OptimalOptions parse_optimal_flags(const cxxopts::ParseResult& r) {
  OptimalOptions o;
  o.final_gimbals = parse_final_gimbals(r["final-gimbals"].as<std::string>(), "--final-gimbals");
  o.path = parse_path(r["path"].as<std::string>(), "--path");
  const std::string counts = "a whole number in ";
  o.starts = whole_number(r["starts"].as<std::string>(), "--starts", counts + kOptimalStarts.text);
  const std::string nodes = r["nodes"].as<std::string>(), nodes_rule = "auto or " + counts + kOptimalSegments.text;
  // The library's auto is 0, which the flag spells "auto".
  if (nodes != "auto" && (o.segments = whole_number(nodes, "--nodes", nodes_rule)) == 0)
    throw InputError("--nodes = " + nodes + ": must be " + nodes_rule);
  o.max_segments = whole_number(r["max-nodes"].as<std::string>(), "--max-nodes", counts + kOptimalMaxSegments.text);
  return o;
}

// The library's names of the counts with their values, as the flags with the text typed: "optimal.starts = 100: ..."
// reads "--starts = 1e2: ..." when 1e2 was typed, and the rule that relates two counts names --max-nodes.
FlagNames optimal_flag_names(const cxxopts::ParseResult& r, const OptimalOptions& o) {
  auto as_typed = [&](const std::string& name, int value, const std::string& flag) {
    return std::pair(name + " = " + std::to_string(value), "--" + flag + " = " + r[flag].as<std::string>());
  };
  const std::pair<std::string, std::string> segments = as_typed("optimal.segments", o.segments, "nodes");
  return {
      {segments.first + ": must not exceed optimal.max_segments", segments.second + ": must not exceed --max-nodes"},
      segments,
      as_typed("optimal.starts", o.starts, "starts"),
      as_typed("optimal.max_segments", o.max_segments, "max-nodes")};
}

// Verification numbers: 3 significant digits, enough to read them against their tolerances.
std::string check_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

// The verification line; the momentum off the eigen axis only for the eigen-axis path, whose constraint it measures.
void print_verification(const Verification& v, PathConstraint path, std::ostream& out) {
  out << "  verified: final attitude error " << check_text(v.final_attitude_error_rad * kRadToDeg)
      << " deg, bound violation " << check_text(v.max_bound_violation) << ", max defect " << check_text(v.max_defect);
  if (path == PathConstraint::kEigenaxis)
    out << ", momentum off the eigen axis " << check_text(v.max_off_axis_momentum) << " h_w";
  out << "\n";
}

// The text summary: T to 1 ms and the ratio to 4 digits (JSON keeps every digit), then a line per start.
void print_optimal(const atlas::OptimalSolve& solve, std::ostream& out) {
  const OptimalResult& res = solve.result;
  const bool solved = res.status != OptimalStatus::kFailed;
  out << "optimal " << shortest(solve.angle_deg) << " deg, final gimbals " << to_string(solve.options.final_gimbals)
      << ", path " << to_string(solve.options.path) << ": " << to_string(res.status) << " (" << res.solver_status
      << ")\n"
      << "  T " << (solved ? time_text(res.T_s) : "-") << " s, approximate "
      << (res.T_approx_s > 0.0 ? time_text(res.T_approx_s) : "-") << " s, ratio "
      << (solved ? ratio_text(res.ratio) : "-") << "\n"
      << "  " << count_text(res.iterations, "iteration") << " (" << res.total_iterations << " over "
      << count_text(res.starts, "start")
      << (res.refinements ? " and " + count_text(res.refinements, "refinement") : std::string()) << "), "
      << count_text(res.segments, "segment") << ", " << fixed_text(res.wall_time_s, 3) << " s\n";
  if (solved) print_verification(res.verification, solve.options.path, out);
  for (size_t i = 0; i < res.outcomes.size(); ++i) {
    const StartOutcome& so = res.outcomes[i];
    out << (static_cast<int>(i) == res.best_start ? "  * " : "    ") << so.start << ", N " << so.segments << ": "
        << so.outcome << (so.T_s > 0.0 ? ", T " + time_text(so.T_s) + " s" : std::string()) << ", "
        << count_text(so.iterations, "iteration") << ", " << fixed_text(so.wall_time_s, 3) << " s\n";
  }
  if (solve.written)
    out << "wrote " << (*solve.written / "optimal.json").string()
        << (solved ? " and " + (*solve.written / "trajectory.csv").string() : "") << "\n";
}

cxxopts::Options optimal_cli_options() {
  cxxopts::Options options("cmgatlas optimal",
                           "Time-optimal maneuver with IPOPT (Section 4.6), verified independently");
  options.add_options()("axis", "rotation axis X,Y,Z (default: the config's maneuver.axis)",
                        cxxopts::value<std::string>())(
      "angle-deg", "rotation angle in [0, 180] (default: the config's maneuver.angle_deg)",
      cxxopts::value<std::string>())("config", "scenario TOML (default: built-in Table 2)",
                                     cxxopts::value<std::string>())(
      "out",
      "write the result there: optimal.json (as --json prints it) and, when solved, trajectory.csv (per node: t, "
      "gimbal angles, rates and accelerations, attitude quaternion, body rate)",
      cxxopts::value<std::string>())("json", "print JSON")("h,help", "this help");
  add_optimal_options(options);
  return options;
}

// The request of the flags: the scenario with --axis and --angle-deg, the options as typed (the library checks both),
// --out.
atlas::OptimalRequest optimal_request(const cxxopts::ParseResult& r) {
  atlas::OptimalRequest q;
  q.scenario = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt, "table2");
  if (r.count("axis")) q.scenario.maneuver.axis = parse_vector3(r["axis"].as<std::string>(), "--axis");
  if (r.count("angle-deg"))
    q.scenario.maneuver.angle_deg = parse_number_list(r["angle-deg"].as<std::string>(), "--angle-deg").at(0);
  q.options = parse_optimal_flags(r);
  if (r.count("out")) q.out = r["out"].as<std::string>();
  return q;
}

}  // namespace

void add_optimal_options(cxxopts::Options& options) {
  options.add_options()("final-gimbals", "free | initial", cxxopts::value<std::string>()->default_value("free"))(
      "path", "free | eigenaxis", cxxopts::value<std::string>()->default_value("free"))(
      "starts", "multi-start count in [1, 50]", cxxopts::value<std::string>()->default_value("3"))(
      "nodes", "segments N of the first solves: auto (from the maneuver) or a number in [4, 400]",
      cxxopts::value<std::string>()->default_value("auto"))(
      "max-nodes",
      "the refinement's cap on N in [4, 1024] (a solution missing the attitude tolerance is solved again finer)",
      cxxopts::value<std::string>()->default_value("256"));
}

OptimalOptions optimal_options_from(const cxxopts::ParseResult& r) {
  const OptimalOptions o = parse_optimal_flags(r);
  with_flags(optimal_flag_names(r, o), [&] { validate(o); });
  return o;
}

int optimal_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = optimal_cli_options();
  const auto r = parse_options(options, "cmgatlas optimal", args);
  if (r.count("help")) return out << options.help(), 0;
  const atlas::OptimalRequest q = optimal_request(r);
  FlagNames flags = optimal_flag_names(r, q.options);
  flags.insert(flags.end(), {{"maneuver.axis", "--axis"}, {"maneuver.angle_deg", "--angle-deg"}, {"out", "--out"}});
  const atlas::OptimalSolve solve = with_flags(flags, [&] { return atlas::run_optimal_solve(q); });
  if (r.count("json"))
    out << solve.json.dump(2) << "\n";
  else
    print_optimal(solve, out);
  return solve.failure.empty() ? 0 : failure_status("optimal: " + solve.failure);
}

}  // namespace cmgatlas::app
