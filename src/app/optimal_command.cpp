#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <optional>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/common.h"
#include "atlas/runner.h"
#include "atlas/stages.h"
#include "errors/input_error.h"
#include "optimal/time_optimal.h"

namespace cmgatlas::app {

nlohmann::json starts_json(const std::vector<StartOutcome>& outcomes) {
  nlohmann::json a = nlohmann::json::array();
  for (const StartOutcome& o : outcomes)
    a.push_back({{"start", o.start},
                 {"segments", o.segments},
                 {"solver_status", o.solver_status},
                 {"iterations", o.iterations},
                 {"T_s", o.T_s > 0.0 ? nlohmann::json(o.T_s) : nlohmann::json(nullptr)},
                 {"outcome", o.outcome},
                 {"wall_time_s", o.wall_time_s}});
  return a;
}

nlohmann::json optimal_json(const OptimalResult& r, double angle_deg) {
  const double deg = 180.0 / std::numbers::pi;
  // A failed solve has no T, ratio or verification: null, never a number.
  const bool solved = r.status != OptimalStatus::kFailed;
  auto value = [&](double v) { return solved ? nlohmann::json(v) : nlohmann::json(nullptr); };
  return {{"status", std::string(to_string(r.status))},
          {"solver_status", r.solver_status},
          {"verification_message", r.verification_message},
          {"final_gimbals", std::string(to_string(r.final_gimbals))},
          {"path", std::string(to_string(r.path))},
          {"angle_deg", angle_deg},
          {"T_s", value(r.T_s)},
          {"T_approx_s", r.T_approx_s > 0.0 ? nlohmann::json(r.T_approx_s) : nlohmann::json(nullptr)},
          {"ratio", value(r.ratio)},
          {"iterations", r.iterations},
          {"total_iterations", r.total_iterations},
          {"starts", r.starts},
          {"best_start", r.best_start},
          {"wall_time_s", r.wall_time_s},
          {"final_attitude_error_deg", value(r.verification.final_attitude_error_rad * deg)},
          {"max_bound_violation", value(r.verification.max_bound_violation)},
          {"max_defect", value(r.verification.max_defect)},
          {"final_momentum_Nms", value(r.verification.final_momentum_Nms)},
          {"final_rate_rad_s", value(r.verification.final_rate_rad_s)},
          {"final_gimbal_error_rad", value(r.verification.final_gimbal_error_rad)},
          {"max_off_axis_momentum", value(r.verification.max_off_axis_momentum)},
          {"segments", r.segments},
          {"refinements", r.refinements},
          {"starts_tried", starts_json(r.outcomes)}};
}

namespace {

// A whole number in [lo, hi] typed as `text`; InputError naming `flag` otherwise (cxxopts' own message for "1e20" or
// "99999999999" named no flag).
int whole_number(const std::string& text, const std::string& flag, int lo, int hi) {
  const std::vector<double> v = parse_number_list(text, flag);
  if (v.size() != 1 || v[0] != std::floor(v[0]) || v[0] < lo || v[0] > hi)
    throw InputError(flag + " = " + text + ": must be a whole number in [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]");
  return static_cast<int>(v[0]);
}

// Verification numbers: 3 significant digits, enough to read them against their tolerances.
std::string check_text(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

// The text summary: T to 1 ms and the ratio to 4 digits (JSON keeps every digit); the momentum off the eigen axis
// only for the eigen-axis path, whose constraint it measures.
void print_optimal(const OptimalResult& res, double angle_deg, const OptimalOptions& o,
                   const std::filesystem::path* written, std::ostream& out) {
  const bool solved = res.status != OptimalStatus::kFailed;
  out << "optimal " << shortest(angle_deg) << " deg, final gimbals " << to_string(o.final_gimbals) << ", path "
      << to_string(o.path) << ": " << to_string(res.status) << " (" << res.solver_status << ")\n"
      << "  T " << (solved ? time_text(res.T_s) : "-") << " s, approximate "
      << (res.T_approx_s > 0.0 ? time_text(res.T_approx_s) : "-") << " s, ratio "
      << (solved ? ratio_text(res.ratio) : "-") << "\n"
      << "  " << count_text(res.iterations, "iteration") << " (" << res.total_iterations << " over "
      << count_text(res.starts, "start")
      << (res.refinements ? " and " + count_text(res.refinements, "refinement") : std::string()) << "), "
      << count_text(res.segments, "segment") << ", " << fixed_text(res.wall_time_s, 3) << " s\n";
  if (solved) {
    const Verification& v = res.verification;
    out << "  verified: final attitude error " << check_text(v.final_attitude_error_rad * kRadToDeg)
        << " deg, bound violation " << check_text(v.max_bound_violation) << ", max defect " << check_text(v.max_defect);
    if (o.path == PathConstraint::kEigenaxis)
      out << ", momentum off the eigen axis " << check_text(v.max_off_axis_momentum) << " h_w";
    out << "\n";
  }
  for (size_t i = 0; i < res.outcomes.size(); ++i) {
    const StartOutcome& so = res.outcomes[i];
    out << (static_cast<int>(i) == res.best_start ? "  * " : "    ") << so.start << ", N " << so.segments << ": "
        << so.outcome << (so.T_s > 0.0 ? ", T " + time_text(so.T_s) + " s" : std::string()) << ", "
        << count_text(so.iterations, "iteration") << ", " << fixed_text(so.wall_time_s, 3) << " s\n";
  }
  if (written)
    out << "wrote " << (*written / "optimal.json").string()
        << (solved ? " and " + (*written / "trajectory.csv").string() : "") << "\n";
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
  OptimalOptions o;
  o.final_gimbals = parse_final_gimbals(r["final-gimbals"].as<std::string>(), "--final-gimbals");
  o.path = parse_path(r["path"].as<std::string>(), "--path");
  o.starts = whole_number(r["starts"].as<std::string>(), "--starts", 1, 50);
  const std::string nodes = r["nodes"].as<std::string>();
  if (nodes != "auto") {
    const std::vector<double> n = parse_number_list(nodes, "--nodes");
    if (n.size() != 1 || n[0] != std::floor(n[0]) || n[0] < 4 || n[0] > 400)
      throw InputError("--nodes = " + nodes + ": must be auto or a whole number in [4, 400]");
    o.segments = static_cast<int>(n[0]);
  }
  o.max_segments = whole_number(r["max-nodes"].as<std::string>(), "--max-nodes", 4, 1024);
  if (o.segments > o.max_segments)
    throw InputError("--nodes = " + nodes + ": must not exceed --max-nodes = " + std::to_string(o.max_segments));
  return o;
}

int optimal_command(const std::vector<std::string>& args, std::ostream& out) {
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
  const auto r = parse_options(options, "cmgatlas optimal", args);
  if (r.count("help")) return out << options.help(), 0;
  Scenario s = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt, "table2");
  if (r.count("axis")) s.maneuver.axis = parse_vector3(r["axis"].as<std::string>(), "--axis");
  if (r.count("angle-deg"))
    s.maneuver.angle_deg = parse_number_list(r["angle-deg"].as<std::string>(), "--angle-deg").at(0);
  validate_axis(s.maneuver.axis, "--axis");
  validate_angle_deg(s.maneuver.angle_deg, "--angle-deg");
  const OptimalOptions o = optimal_options_from(r);
  // The folder is claimed before the solve, so that a bad --out fails at once; written whole or not at all.
  std::optional<atlas::OutputFolder> folder;
  if (r.count("out")) with_flag("--out", [&] { folder.emplace(r["out"].as<std::string>(), "optimal"); });
  const Spacecraft sc = to_spacecraft(s);
  const OptimalResult res = solve_time_optimal(sc, s.maneuver.axis, s.maneuver.angle_deg * std::numbers::pi / 180.0, o);
  const nlohmann::json j = optimal_json(res, s.maneuver.angle_deg);
  // A failed solve's missing values are nulls by design; a NaN or an infinity is never written as one.
  if (const std::string at = atlas::first_non_finite(j); !at.empty())
    throw std::runtime_error("optimal: the result's value at " + at + " is not finite; nothing written");
  if (folder) {
    io::write_file_atomically((folder->dir() / "optimal.json").string(), j.dump(2) + "\n");
    if (res.status != OptimalStatus::kFailed)
      io::write_file_atomically((folder->dir() / "trajectory.csv").string(),
                                atlas::trajectory_csv(atlas::trajectory_table(sc, res.trajectory)));
    folder->commit();
  }
  if (r.count("json"))
    out << j.dump(2) << "\n";
  else
    print_optimal(res, s.maneuver.angle_deg, o, folder ? &folder->final_dir() : nullptr, out);
  if (res.status == OptimalStatus::kFailed) return failure_status("optimal: no solution: " + res.solver_status);
  if (res.status == OptimalStatus::kUnverified)
    return failure_status("optimal: the best solution is not verified: " + res.verification_message);
  return 0;
}

}  // namespace cmgatlas::app
