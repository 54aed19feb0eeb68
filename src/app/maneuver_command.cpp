#include <chrono>
#include <iomanip>
#include <numbers>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/runner.h"
#include "errors/input_error.h"
#include "maneuver/approximate.h"
#include "maneuver/trajectory.h"

namespace cmgatlas::app {
namespace {

cxxopts::Options maneuver_options() {
  cxxopts::Options options("cmgatlas maneuver", "Approximate minimum-time rest-to-rest maneuver (Section 4)");
  options.add_options()("axis", "rotation axis X,Y,Z (default: the config's maneuver.axis)",
                        cxxopts::value<std::string>())(
      "angle-deg", "rotation angle in [0, 180] (default: the config's maneuver.angle_deg)",
      cxxopts::value<std::string>())("mode", "paper | exact (default: the config's maneuver.mode)",
                                     cxxopts::value<std::string>())(
      "config", "scenario TOML (default: built-in Table 2)", cxxopts::value<std::string>())("json", "print JSON")(
      "h,help", "this help");
  return options;
}

// The text summary: times to 1 ms (the JSON keeps every digit), angles to 0.01 deg, the rest to 4 decimals.
void print_maneuver(const Scenario& s, const Spacecraft& sc, const ManeuverEstimate& e,
                    const std::optional<double>& err_deg, std::ostream& out) {
  out << std::fixed << std::setprecision(4);
  out << "maneuver " << shortest(s.maneuver.angle_deg) << " deg about [" << e.axis.transpose() << "], "
      << to_string(s.maneuver.mode) << " mode: " << to_string(e.status) << "\n";
  if (e.status != EstimateStatus::kOk) return;
  const Eigen::Vector4d theta_c_deg = e.theta_c_rad * kRadToDeg;
  out << "  T        " << time_text(e.T_s) << " s  (2 T_gimbal + T_c, Eq. 30)\n"
      << "  T_gimbal " << time_text(e.T_gimbal_s) << " s  (Eq. 35)\n"
      << "  T_c      " << time_text(e.T_c_s) << " s  (Eq. 31)\n"
      << "  \u03c9_c      " << e.omega_c_rad_s << " rad/s\n"
      << "  h_mag    " << e.h_mag_Nms << " Nms of h_env " << e.h_env_Nms << " Nms ("
      << (sc.array ? array_label(s.array) + " array" : std::string(to_string(e.envelope_type))) << ")\n"
      << std::setprecision(2) << "  \u03b8_c      [" << theta_c_deg.transpose() << "] deg, travel "
      << e.gimbal_travel_rad * kRadToDeg << " deg\n"
      << std::setprecision(3) << "  final attitude error of the approximate trajectory " << *err_deg << " deg\n";
}

}  // namespace

int maneuver_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = maneuver_options();
  const auto r = parse_options(options, "cmgatlas maneuver", args);
  if (r.count("help")) return out << options.help(), 0;
  Scenario s = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt, "table2");
  if (r.count("axis")) s.maneuver.axis = parse_vector3(r["axis"].as<std::string>(), "--axis");
  if (r.count("angle-deg"))
    s.maneuver.angle_deg = parse_number_list(r["angle-deg"].as<std::string>(), "--angle-deg").at(0);
  if (r.count("mode")) s.maneuver.mode = parse_mode(r["mode"].as<std::string>(), "--mode");
  validate_axis(s.maneuver.axis, "--axis");
  validate_angle_deg(s.maneuver.angle_deg, "--angle-deg");

  const Spacecraft sc = to_spacecraft(s);
  ApproximateOptions opts;
  opts.mode = s.maneuver.mode;
  const auto t0 = std::chrono::steady_clock::now();
  const ManeuverEstimate e =
      approximate_minimum_time(sc, s.maneuver.axis, s.maneuver.angle_deg * std::numbers::pi / 180.0, opts);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::optional<double> err_deg;
  if (e.status == EstimateStatus::kOk) err_deg = approximate_final_attitude_error(sc, e) * 180.0 / std::numbers::pi;

  const std::string infeasible_reason =
      "maneuver: infeasible: no momentum along the axis gives a coast (T_c >= 0) within the envelope";
  {
    const nlohmann::json j = {
        {"status", std::string(to_string(e.status))},
        {"mode", std::string(to_string(opts.mode))},
        {"axis", {e.axis[0], e.axis[1], e.axis[2]}},
        {"angle_deg", s.maneuver.angle_deg},
        {"T_s", e.T_s},
        {"T_gimbal_s", e.T_gimbal_s},
        {"T_c_s", e.T_c_s},
        {"omega_c_rad_s", e.omega_c_rad_s},
        {"h_mag_Nms", e.h_mag_Nms},
        {"h_env_Nms", e.h_env_Nms},
        {"array", array_label(s.array)},
        {"envelope_type", sc.array ? nlohmann::json(nullptr) : nlohmann::json(std::string(to_string(e.envelope_type)))},
        {"theta_c_rad", {e.theta_c_rad[0], e.theta_c_rad[1], e.theta_c_rad[2], e.theta_c_rad[3]}},
        {"gimbal_travel_rad", e.gimbal_travel_rad},
        {"final_attitude_error_deg", opt(err_deg)},
        {"evaluations", e.evaluations},
        {"wall_time_s", wall}};
    // Never a NaN or an infinity printed as null (or as a number) with exit 0.
    if (const std::string at = atlas::first_non_finite(j); e.status == EstimateStatus::kOk && !at.empty())
      throw std::runtime_error("maneuver: the estimate's value at " + at + " is not finite");
    if (r.count("json")) {
      out << j.dump(2) << "\n";
      return e.status == EstimateStatus::kOk ? 0 : failure_status(infeasible_reason);
    }
  }
  print_maneuver(s, sc, e, err_deg, out);
  if (e.status != EstimateStatus::kOk) return failure_status(infeasible_reason);
  return 0;
}

}  // namespace cmgatlas::app
