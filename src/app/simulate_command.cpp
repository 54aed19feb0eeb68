#include <charconv>
#include <filesystem>
#include <numbers>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "cmg/input_error.h"
#include "control/attitude_control.h"
#include "maneuver/trajectory.h"
#include "optimal/trajectory_modification.h"

namespace cmgatlas::app {
namespace {

std::string control_csv(const ControlResult& r) {
  std::string s =
      "t_s,theta1_rad,theta2_rad,theta3_rad,theta4_rad,rate_cmd1_rad_s,rate_cmd2_rad_s,rate_cmd3_rad_s,rate_cmd4_rad_s,"
      "rate1_rad_s,rate2_rad_s,rate3_rad_s,rate4_rad_s,q1,q2,q3,q4,q_ref1,q_ref2,q_ref3,q_ref4,error_deg,omega1_rad_s,"
      "omega2_rad_s,omega3_rad_s,omega_ref1_rad_s,omega_ref2_rad_s,omega_ref3_rad_s,det_AAT\n";
  for (const ControlSample& c : r.samples) {
    s += shortest(c.t_s);
    for (const auto* v : {&c.theta_rad, &c.rate_cmd_rad_s, &c.rate_rad_s})
      for (int i = 0; i < 4; ++i) s += "," + shortest((*v)[i]);
    for (const auto* v : {&c.q, &c.q_ref})
      for (int i = 0; i < 4; ++i) s += "," + shortest((*v)[i]);
    s += "," + shortest(c.error_deg);
    for (const auto* v : {&c.omega_rad_s, &c.omega_ref_rad_s})
      for (int i = 0; i < 3; ++i) s += "," + shortest((*v)[i]);
    s += "," + shortest(c.det_AAT) + "\n";
  }
  return s;
}

}  // namespace

int simulate_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas simulate",
                           "Closed-loop attitude control along the reference (Section 5, Fig. 10)");
  options.add_options()("config", "scenario TOML (default: built-in Table 5)", cxxopts::value<std::string>())(
      "reference", "modified | approximate (default: the config's control.reference)", cxxopts::value<std::string>())(
      "epsilon", "floor of det(AAᵀ) in A# (default: the config's control.epsilon)", cxxopts::value<double>())(
      "out", "output folder", cxxopts::value<std::string>()->default_value("out/simulate"))("json", "print JSON")(
      "h,help", "this help");
  const auto r = parse_options(options, "cmgatlas simulate", args);
  if (r.count("help")) return out << options.help(), 0;
  Scenario s = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt, "table5");
  if (r.count("reference")) s.control.reference = r["reference"].as<std::string>();
  if (r.count("epsilon")) s.control.epsilon = r["epsilon"].as<double>();
  if (s.control.reference != "modified" && s.control.reference != "approximate")
    throw InputError("--reference = " + s.control.reference + ": must be modified or approximate");
  if (!(s.control.epsilon > 0.0)) throw InputError("--epsilon = " + shortest(s.control.epsilon) + ": must be > 0");

  validate_rotation_angle_deg(s.maneuver.angle_deg, "maneuver.angle_deg");
  const Spacecraft sc = to_spacecraft(s.spacecraft);
  const double angle = s.maneuver.angle_deg * std::numbers::pi / 180.0;
  const Eigen::Vector3d axis = s.maneuver.axis.normalized();
  ControlOptions co;
  co.kp_Nm = s.control.kp_Nm;
  co.kd_Nms_rad = s.control.kd_Nms_rad;
  co.epsilon = s.control.epsilon;
  co.settle_s = s.control.settle_time_s;
  co.singular_threshold = s.control.singular_threshold;
  ReferenceSamples ref;
  std::string reference_note;
  if (s.control.reference == "modified") {
    const ModifiedTrajectory m = modify_trajectory(sc, axis, angle);
    if (m.status != OptimalStatus::kOk)
      throw std::runtime_error("the trajectory modification failed: " + std::string(to_string(m.status)));
    ref = sample_reference(sc, m.trajectory, co.dt_s);
    reference_note = "modified (" + m.T_case + ")";
  } else {
    const ManeuverEstimate e = approximate_minimum_time(sc, axis, angle);
    if (e.status != EstimateStatus::kOk) throw std::runtime_error("no approximate maneuver for this axis and angle");
    ref = sample_reference(sc, ApproximateTrajectory(sc, e), co.dt_s);
    reference_note = "approximate";
  }
  const ControlResult res = simulate_attitude_control(sc, sc.J_kgm2 + s.control.J_actual_offset_kgm2, ref,
                                                      quaternion_from_axis_angle(axis, angle), co);
  const std::filesystem::path dir = r["out"].as<std::string>();
  std::filesystem::create_directories(dir);
  write_file_atomically((dir / "simulation.csv").string(), control_csv(res));
  const double deg = 180.0 / std::numbers::pi;
  nlohmann::json intervals = nlohmann::json::array();
  for (const auto& [a, b] : res.singular_intervals_s) intervals.push_back({a, b});
  const nlohmann::json j = {{"reference", s.control.reference},
                            {"reference_duration_s", ref.duration_s()},
                            {"simulated_s", res.samples.empty() ? 0.0 : res.samples.back().t_s},
                            {"final_attitude_error_deg", res.final_attitude_error_rad * deg},
                            {"max_tracking_error_deg", res.max_tracking_error_rad * deg},
                            {"settled_at_s", opt(res.settled_at_s)},
                            {"singular_intervals_s", intervals},
                            {"singular_threshold", co.singular_threshold},
                            {"min_det_AAT", res.min_det_AAT},
                            {"t_min_det_s", res.t_min_det_s},
                            {"max_gimbal_rate_rad_s", res.max_gimbal_rate_rad_s},
                            {"epsilon", co.epsilon},
                            {"kp_Nm", co.kp_Nm},
                            {"kd_Nms_rad", co.kd_Nms_rad},
                            {"diverged", res.diverged},
                            {"csv", (dir / "simulation.csv").string()}};
  write_file_atomically((dir / "simulation.json").string(), j.dump(2) + "\n");
  if (r.count("json")) {
    out << j.dump(2) << "\n";
  } else {
    out << "simulation: reference " << reference_note << " (" << ref.duration_s() << " s) + " << co.settle_s
        << " s, J_r = J + Eq. 58, kp " << co.kp_Nm << ", kd " << co.kd_Nms_rad << ", epsilon " << co.epsilon << "\n"
        << "  final attitude error " << j["final_attitude_error_deg"].get<double>() << " deg, max tracking error "
        << j["max_tracking_error_deg"].get<double>() << " deg\n"
        << "  within 0.01 deg of the target from t = "
        << (res.settled_at_s ? shortest(*res.settled_at_s) + " s" : "never") << "\n"
        << "  min det(AAT) " << res.min_det_AAT << " at t = " << res.t_min_det_s << " s; below "
        << co.singular_threshold << ":";
    for (const auto& [a, b] : res.singular_intervals_s) out << " [" << a << ", " << b << "] s";
    out << "\n  max gimbal rate " << res.max_gimbal_rate_rad_s << " rad/s; wrote " << (dir / "simulation.csv").string()
        << "\n";
  }
  return res.diverged ? failure_status("simulate: diverged: the attitude error grew past 90 deg") : 0;
}

}  // namespace cmgatlas::app
