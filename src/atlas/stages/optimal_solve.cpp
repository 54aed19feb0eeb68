#include "atlas/stages/optimal_solve.h"

#include <numbers>
#include <stdexcept>

#include "atlas/runner/finite_json.h"
#include "atlas/runner/output_folder.h"
#include "atlas/stages/modification.h"
#include "io/atomic_file.h"

namespace cmgatlas::atlas {
namespace {

std::string optimal_failure(const OptimalResult& r) {
  if (r.status == OptimalStatus::kFailed) return "no solution: " + r.solver_status;
  if (r.status == OptimalStatus::kUnverified) return "the best solution is not verified: " + r.verification_message;
  return "";
}

// DIR/optimal.json and, when solved, DIR/trajectory.csv (per node: t, gimbal angles, rates and accelerations, attitude
// quaternion, body rate).
void write_optimal_folder(const OptimalSolve& solve, const Spacecraft& sc, const std::filesystem::path& dir) {
  io::write_file_atomically((dir / "optimal.json").string(), solve.json.dump(2) + "\n");
  if (solve.result.status != OptimalStatus::kFailed)
    io::write_file_atomically((dir / "trajectory.csv").string(),
                              trajectory_csv(trajectory_table(sc, solve.result.trajectory)));
}

}  // namespace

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

OptimalSolve run_optimal_solve(const OptimalRequest& q) {
  const ManeuverConfig& m = q.scenario.maneuver;
  validate_axis(m.axis, "maneuver.axis");
  validate_angle_deg(m.angle_deg, "maneuver.angle_deg");
  validate(q.options);
  std::optional<OutputFolder> folder;
  if (q.out) folder.emplace(*q.out, "optimal");
  OptimalSolve solve;
  solve.angle_deg = m.angle_deg;
  solve.options = q.options;
  const Spacecraft sc = to_spacecraft(q.scenario);
  solve.result = solve_time_optimal(sc, m.axis, m.angle_deg * std::numbers::pi / 180.0, q.options);
  solve.json = optimal_json(solve.result, m.angle_deg);
  if (const std::string at = first_non_finite(solve.json); !at.empty())
    throw std::runtime_error("optimal: the result's value at " + at + " is not finite; nothing written");
  solve.failure = optimal_failure(solve.result);
  if (folder) {
    write_optimal_folder(solve, sc, folder->dir());
    folder->commit();
    solve.written = folder->final_dir();
  }
  return solve;
}

}  // namespace cmgatlas::atlas
