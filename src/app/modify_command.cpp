#include <charconv>
#include <filesystem>
#include <numbers>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "cmg/input_error.h"
#include "cmg/roof_array.h"
#include "maneuver/trajectory.h"
#include "optimal/trajectory_modification.h"

namespace cmgatlas::app {
namespace {

constexpr const char* kHeader =
    "t_s,theta1_rad,theta2_rad,theta3_rad,theta4_rad,rate1_rad_s,rate2_rad_s,rate3_rad_s,rate4_rad_s,accel1_rad_s2,"
    "accel2_rad_s2,accel3_rad_s2,accel4_rad_s2,q1,q2,q3,q4,omega1_rad_s,omega2_rad_s,omega3_rad_s\n";

std::string row(double t, const Vector4d& th, const Vector4d& rt, const Vector4d& ac, const Eigen::Vector4d& q,
                const Eigen::Vector3d& w) {
  std::string s = shortest(t);
  for (const auto* v : {&th, &rt, &ac})
    for (int i = 0; i < 4; ++i) s += "," + shortest((*v)[i]);
  for (int i = 0; i < 4; ++i) s += "," + shortest(q[i]);
  for (int i = 0; i < 3; ++i) s += "," + shortest(w[i]);
  return s + "\n";
}

}  // namespace

int modify_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options(
      "cmgatlas modify",
      "Approximate and modified trajectories (Section 5.1, Fig. 9): the nearest gimbal-rate profile "
      "that reaches the target exactly");
  options.add_options()("axis", "rotation axis X,Y,Z (default: the config's maneuver.axis)",
                        cxxopts::value<std::string>())(
      "angle-deg", "rotation angle (default: the config's maneuver.angle_deg)", cxxopts::value<std::string>())(
      "nodes", "segments N", cxxopts::value<int>()->default_value("48"))(
      "config", "scenario TOML (default: built-in Table 5)", cxxopts::value<std::string>())(
      "out", "output folder", cxxopts::value<std::string>()->default_value("out/modify"))("json", "print JSON")(
      "h,help", "this help");
  const auto r = parse_options(options, "cmgatlas modify", args);
  if (r.count("help")) return out << options.help(), 0;
  Scenario s = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt, "table5");
  if (r.count("axis")) s.maneuver.axis = parse_vector3(r["axis"].as<std::string>(), "--axis");
  if (r.count("angle-deg"))
    s.maneuver.angle_deg = parse_number_list(r["angle-deg"].as<std::string>(), "--angle-deg").at(0);
  validate_axis(s.maneuver.axis, "--axis");
  validate_rotation_angle_deg(s.maneuver.angle_deg, r.count("angle-deg") ? "--angle-deg" : "maneuver.angle_deg");
  const int n = r["nodes"].as<int>();
  if (n < 4 || n > 400) throw InputError("--nodes = " + std::to_string(n) + ": must be in [4, 400]");
  const Spacecraft sc = to_spacecraft(s.spacecraft);
  const double angle = s.maneuver.angle_deg * std::numbers::pi / 180.0;
  const ModifiedTrajectory m = modify_trajectory(sc, s.maneuver.axis, angle, n);

  const std::filesystem::path dir = r["out"].as<std::string>();
  std::filesystem::create_directories(dir);
  const Eigen::Matrix3d J_inv = sc.J_kgm2.inverse();
  if (m.estimate.status == EstimateStatus::kOk && !m.trajectory.theta_rad.empty()) {
    std::string mod = kHeader;
    const OptimalTrajectory& tr = m.trajectory;
    for (size_t k = 0; k < tr.theta_rad.size(); ++k) {
      const Vector4d ac = k < tr.accel_rad_s2.size() ? tr.accel_rad_s2[k] : Vector4d::Zero();
      mod += row(k * tr.T_s / tr.accel_rad_s2.size(), tr.theta_rad[k], tr.rate_rad_s[k], ac, tr.q[k],
                 -J_inv * cmg_momentum(tr.theta_rad[k], sc.hw_Nms));
    }
    write_file_atomically((dir / "modified.csv").string(), mod);
    const ApproximateTrajectory approx(sc, m.estimate);
    AttitudeHistory hist;
    integrate_attitude(approx, 0.002, 4, &hist);
    std::string app = kHeader;
    for (size_t k = 0; k < hist.t_s.size(); ++k) {
      const double t = hist.t_s[k];
      app += row(t, approx.theta_rad(t), approx.theta_rate_rad_s(t), approx.theta_accel_rad_s2(t), hist.q[k],
                 approx.omega_rad_s(t));
    }
    write_file_atomically((dir / "approximate.csv").string(), app);
  }
  const double deg = 180.0 / std::numbers::pi;
  const nlohmann::json j = {
      {"status", std::string(to_string(m.status))},
      {"T_case", m.T_case},
      {"T_approx_s", m.T_approx_s},
      {"T_s", m.T_s},
      {"rate_distance", m.rate_distance},
      {"iterations", m.iterations},
      {"wall_time_s", m.wall_time_s},
      {"approx_final_attitude_error_deg",
       m.estimate.status == EstimateStatus::kOk ? approximate_final_attitude_error(sc, m.estimate) * deg : 0.0},
      {"final_attitude_error_deg", m.verification.final_attitude_error_rad * deg},
      {"max_bound_violation", m.verification.max_bound_violation},
      {"max_defect", m.verification.max_defect},
      {"files", {(dir / "approximate.csv").string(), (dir / "modified.csv").string()}}};
  write_file_atomically((dir / "modify.json").string(), j.dump(2) + "\n");
  if (r.count("json"))
    out << j.dump(2) << "\n";
  else
    out << "modified trajectory: " << j["status"].get<std::string>() << " (" << m.T_case << "), T " << m.T_s
        << " s (approximate " << m.T_approx_s << " s)\n  final attitude error: approximate "
        << j["approx_final_attitude_error_deg"].get<double>() << " deg, modified "
        << j["final_attitude_error_deg"].get<double>() << " deg (verified), bound violation "
        << m.verification.max_bound_violation << "\n  wrote " << dir.string() << "/{approximate,modified}.csv\n";
  if (m.status != OptimalStatus::kOk)
    return failure_status("modify: " + j["status"].get<std::string>() + ": the modified trajectory was not verified (" +
                          verification_failure(m.verification, OptimalOptions{}, sc.hw_Nms, FinalGimbals::kInitial) +
                          ")");
  return 0;
}

}  // namespace cmgatlas::app
