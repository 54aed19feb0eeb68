#include "atlas/stages/modification.h"

#include <numbers>
#include <stdexcept>

#include "atlas/runner/output_folder.h"
#include "cmg/roof_array.h"
#include "errors/input_error.h"
#include "io/csv.h"
#include "maneuver/trajectory.h"

namespace cmgatlas::atlas {
namespace {

// The columns of an array of `cmgs` CMGs, named by the CMG's index from 1.
std::vector<std::string> trajectory_columns(int cmgs) {
  std::vector<std::string> c = {"t_s"};
  for (const char* p : {"theta%_rad", "rate%_rad_s", "accel%_rad_s2", "q%"})
    for (int i = 1; i <= (p[0] == 'q' ? 4 : cmgs); ++i) {
      std::string name = p;
      name.replace(name.find('%'), 1, std::to_string(i));
      c.push_back(name);
    }
  for (int i = 1; i <= 3; ++i) c.push_back("omega" + std::to_string(i) + "_rad_s");
  return c;
}

void add_sample(TrajectoryTable& t, double time, const GimbalVector& th, const GimbalVector& rt, const GimbalVector& ac,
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
    const GimbalVector ac =
        k < tr.accel_rad_s2.size() ? GimbalVector(tr.accel_rad_s2[k]) : GimbalVector::Zero(tr.theta_rad[k].size());
    add_sample(t, k * tr.T_s / tr.accel_rad_s2.size(), tr.theta_rad[k], tr.rate_rad_s[k], ac, tr.q[k],
               -J_inv * cmg_momentum(sc, tr.theta_rad[k], sc.hw_Nms));
  }
  return t;
}

std::string trajectory_csv(const TrajectoryTable& t) {
  const Eigen::Index cmgs = t.theta_rad.empty() ? 4 : t.theta_rad.front().size();
  std::string s = io::csv_line(trajectory_columns(static_cast<int>(cmgs)));
  for (size_t k = 0; k < t.t_s.size(); ++k) {
    std::vector<std::string> f = {shortest(t.t_s[k])};
    for (const GimbalVector* v : {&t.theta_rad[k], &t.rate_rad_s[k], &t.accel_rad_s2[k]}) {
      if (v->size() != cmgs)
        throw std::runtime_error("trajectory table: the row at t = " + shortest(t.t_s[k]) + " s does not have " +
                                 std::to_string(cmgs) + " gimbals");
      for (Eigen::Index i = 0; i < cmgs; ++i) f.push_back(shortest((*v)[i]));
    }
    for (int i = 0; i < 4; ++i) f.push_back(shortest(t.q[k][i]));
    for (int i = 0; i < 3; ++i) f.push_back(shortest(t.omega_rad_s[k][i]));
    io::append_csv_line(s, f);
  }
  return s;
}

TrajectoryTable read_trajectory_csv(const std::filesystem::path& path) {
  const io::CsvTable table = io::read_csv_file(path.string());
  const io::CsvReader in(table);
  const int cmgs = gimbal_column_count(in, table.source, "theta", "_rad");
  std::vector<size_t> at;
  for (const std::string& c : trajectory_columns(cmgs)) at.push_back(in.column(c));
  TrajectoryTable t;
  for (size_t r = 0; r < table.rows.size(); ++r) {
    size_t k = 1;
    auto next = [&](int n) {
      GimbalVector v(n);
      for (int i = 0; i < n; ++i) v[i] = in.number(r, at[k++]);
      return v;
    };
    const GimbalVector th = next(cmgs), rt = next(cmgs), ac = next(cmgs);
    const Eigen::Vector4d q = next(4);
    const Eigen::Vector3d w = next(3);
    add_sample(t, in.number(r, at[0]), th, rt, ac, q, w);
  }
  return t;
}

int gimbal_column_count(const io::CsvReader& in, const std::string& source, const std::string& stem,
                        const std::string& unit) {
  auto name = [&](int i) { return stem + std::to_string(i) + unit; };
  int n = 0;
  while (n < 9 && in.has_column(name(n + 1))) ++n;
  if (n < 3)
    throw InputError(source + ":1: column \"" + name(n + 1) +
                     "\" is missing from the header (one per CMG, 3 to 8 of them)");
  if (n > 8) throw InputError(source + ":1: column \"" + name(n) + "\": an array has at most 8 CMGs");
  return n;
}

}  // namespace cmgatlas::atlas
