#include "atlas/stages/modification.h"

#include <numbers>

#include "atlas/runner/output_folder.h"
#include "cmg/roof_array.h"
#include "errors/input_error.h"
#include "io/csv.h"
#include "maneuver/trajectory.h"

namespace cmgatlas::atlas {
namespace {

std::vector<std::string> trajectory_columns() {
  std::vector<std::string> c = {"t_s"};
  for (const char* p : {"theta%_rad", "rate%_rad_s", "accel%_rad_s2", "q%"})
    for (int i = 1; i <= 4; ++i) {
      std::string name = p;
      name.replace(name.find('%'), 1, std::to_string(i));
      c.push_back(name);
    }
  for (int i = 1; i <= 3; ++i) c.push_back("omega" + std::to_string(i) + "_rad_s");
  return c;
}

void add_sample(TrajectoryTable& t, double time, const Vector4d& th, const Vector4d& rt, const Vector4d& ac,
                const Eigen::Vector4d& q, const Eigen::Vector3d& w) {
  t.t_s.push_back(time);
  t.theta_rad.push_back(th), t.rate_rad_s.push_back(rt), t.accel_rad_s2.push_back(ac);
  t.q.push_back(q), t.omega_rad_s.push_back(w);
}

TrajectoryTable approximate_table(const Spacecraft& sc, const ManeuverEstimate& e) {
  const ApproximateTrajectory approx(sc, e);
  AttitudeHistory hist;
  integrate_attitude(approx, 0.002, 4, &hist);
  TrajectoryTable t;
  for (size_t k = 0; k < hist.t_s.size(); ++k) {
    const double time = hist.t_s[k];
    add_sample(t, time, approx.theta_rad(time), approx.theta_rate_rad_s(time), approx.theta_accel_rad_s2(time),
               hist.q[k], approx.omega_rad_s(time));
  }
  return t;
}

void check_modification(const Scenario& s, int nodes) {
  validate_axis(s.maneuver.axis, "maneuver.axis");
  validate_rotation_angle_deg(s.maneuver.angle_deg, "maneuver.angle_deg");
  if (nodes < 4 || nodes > 400) throw InputError("nodes = " + std::to_string(nodes) + ": must be in [4, 400]");
}

}  // namespace

void validate(const ModificationRequest& request) { check_modification(request.scenario, request.nodes); }

ModificationOutput run_modification(const ModificationRequest& request) {
  ModificationOutput m;
  m.run = run_modification(request.scenario, request.nodes);
  OutputFolder folder(request.out, "modify");
  write_modification_folder(m.run, folder.dir());
  folder.commit();
  m.json = modification_json(m.run);
  m.failure = modification_failure(m.run);
  return m;
}

ModificationRun run_modification(const Scenario& s, int nodes) {
  check_modification(s, nodes);
  ModificationRun run;
  run.scenario = s;
  run.nodes = nodes;
  const Spacecraft sc = to_spacecraft(s);
  run.result = modify_trajectory(sc, s.maneuver.axis, s.maneuver.angle_deg * std::numbers::pi / 180.0, nodes);
  if (run.result.estimate.status == EstimateStatus::kOk && !run.result.trajectory.theta_rad.empty()) {
    run.modified = trajectory_table(sc, run.result.trajectory);
    run.approximate = approximate_table(sc, run.result.estimate);
  }
  if (run.result.estimate.status == EstimateStatus::kOk)
    run.approx_final_attitude_error_deg = approximate_final_attitude_error(sc, run.result.estimate) * kRadToDeg;
  return run;
}

std::string modification_failure(const ModificationRun& run) {
  if (run.result.status == OptimalStatus::kOk) return "";
  if (run.result.status == OptimalStatus::kFailed && !run.result.message.empty())
    return "failed: the modified trajectory was not verified (no trajectory: " + run.result.message + ")";
  return std::string(to_string(run.result.status)) + ": the modified trajectory was not verified (" +
         check_verification(run.result.verification, OptimalOptions{}, run.scenario.spacecraft.hw_Nms,
                            FinalGimbals::kInitial, run.scenario.spacecraft.gimbal_rate_max_rad_s)
             .message +
         ")";
}

nlohmann::json modification_json(const ModificationRun& run, Times times) {
  const ModifiedTrajectory& m = run.result;
  nlohmann::json files = nlohmann::json::array();
  if (!run.modified.t_s.empty()) files = {"approximate.csv", "modified.csv"};
  nlohmann::json j = {
      {"status", std::string(to_string(m.status))},
      {"axis", {run.scenario.maneuver.axis[0], run.scenario.maneuver.axis[1], run.scenario.maneuver.axis[2]}},
      {"angle_deg", run.scenario.maneuver.angle_deg},
      {"nodes", run.nodes},
      {"T_case", m.T_case},
      {"T_approx_s", m.T_approx_s},
      {"T_s", m.T_s},
      {"rate_distance", m.rate_distance},
      {"iterations", m.iterations},
      {"wall_time_s", m.wall_time_s},
      {"approx_final_attitude_error_deg", run.approx_final_attitude_error_deg},
      {"final_attitude_error_deg", m.verification.final_attitude_error_rad * kRadToDeg},
      {"max_bound_violation", m.verification.max_bound_violation},
      {"max_defect", m.verification.max_defect},
      {"files", files}};
  return times == Times::kWith ? j : without_times(j);
}

void write_modification_folder(const ModificationRun& run, const std::filesystem::path& dir, Times times) {
  std::filesystem::create_directories(dir);
  if (!run.modified.t_s.empty()) {
    io::write_file_atomically((dir / "modified.csv").string(), trajectory_csv(run.modified));
    io::write_file_atomically((dir / "approximate.csv").string(), trajectory_csv(run.approximate));
  }
  io::write_file_atomically((dir / "modify.json").string(), modification_json(run, times).dump(2) + "\n");
}

TrajectoryTable trajectory_table(const Spacecraft& sc, const OptimalTrajectory& tr) {
  TrajectoryTable t;
  const Eigen::Matrix3d J_inv = sc.J_kgm2.inverse();
  for (size_t k = 0; k < tr.theta_rad.size(); ++k) {
    const Vector4d ac = k < tr.accel_rad_s2.size() ? tr.accel_rad_s2[k] : Vector4d::Zero();
    add_sample(t, k * tr.T_s / tr.accel_rad_s2.size(), tr.theta_rad[k], tr.rate_rad_s[k], ac, tr.q[k],
               -J_inv * cmg_momentum(sc, tr.theta_rad[k], sc.hw_Nms));
  }
  return t;
}

std::string trajectory_csv(const TrajectoryTable& t) {
  std::string s = io::csv_line(trajectory_columns());
  for (size_t k = 0; k < t.t_s.size(); ++k) {
    std::vector<std::string> f = {shortest(t.t_s[k])};
    for (const auto* v : {&t.theta_rad[k], &t.rate_rad_s[k], &t.accel_rad_s2[k]})
      for (int i = 0; i < 4; ++i) f.push_back(shortest((*v)[i]));
    for (int i = 0; i < 4; ++i) f.push_back(shortest(t.q[k][i]));
    for (int i = 0; i < 3; ++i) f.push_back(shortest(t.omega_rad_s[k][i]));
    io::append_csv_line(s, f);
  }
  return s;
}

TrajectoryTable read_trajectory_csv(const std::filesystem::path& path) {
  const io::CsvTable table = io::read_csv_file(path.string());
  const io::CsvReader in(table);
  const std::vector<std::string> cols = trajectory_columns();
  std::vector<size_t> at;
  for (const std::string& c : cols) at.push_back(in.column(c));
  TrajectoryTable t;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    auto v4 = [&](size_t first) {
      return Vector4d(in.number(r, at[first]), in.number(r, at[first + 1]), in.number(r, at[first + 2]),
                      in.number(r, at[first + 3]));
    };
    const Eigen::Vector3d w(in.number(r, at[17]), in.number(r, at[18]), in.number(r, at[19]));
    add_sample(t, in.number(r, at[0]), v4(1), v4(5), v4(9), Eigen::Vector4d(v4(13)), w);
  }
  return t;
}

}  // namespace cmgatlas::atlas
