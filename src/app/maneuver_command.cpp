#include <iomanip>
#include <iostream>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/common.h"
#include "atlas/stages.h"
#include "config/array_config.h"
#include "errors/input_error.h"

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
void print_maneuver(const Scenario& s, const atlas::ManeuverPoint& p, std::ostream& out) {
  const ManeuverEstimate& e = p.estimate;
  out << std::fixed << std::setprecision(4);
  out << "maneuver " << shortest(s.maneuver.angle_deg) << " deg about [" << e.axis.transpose() << "], "
      << to_string(s.maneuver.mode) << " mode: " << to_string(e.status) << "\n";
  if (e.status != EstimateStatus::kOk) return;
  const Eigen::VectorXd theta_c_deg = e.theta_c_rad * kRadToDeg;
  out << "  T        " << time_text(e.T_s) << " s  (2 T_gimbal + T_c, Eq. 30)\n"
      << "  T_gimbal " << time_text(e.T_gimbal_s) << " s  (Eq. 35)\n"
      << "  T_c      " << time_text(e.T_c_s) << " s  (Eq. 31)\n"
      << "  \u03c9_c      " << e.omega_c_rad_s << " rad/s\n"
      << "  h_mag    " << e.h_mag_Nms << " Nms of h_env " << e.h_env_Nms << " Nms ("
      << (e.envelope_type == EnvelopeType::kNotRoof ? array_label(s.array) + " array"
                                                    : std::string(to_string(e.envelope_type)))
      << ")\n"
      << std::setprecision(2) << "  \u03b8_c      [" << theta_c_deg.transpose() << "] deg, travel "
      << e.gimbal_travel_rad * kRadToDeg << " deg\n"
      << std::setprecision(3) << "  final attitude error of the approximate trajectory " << *p.final_attitude_error_deg
      << " deg\n";
}

// The request of the flags: the scenario with --axis, --angle-deg and --mode (the library checks their values).
atlas::ManeuverRequest maneuver_request(const cxxopts::ParseResult& r) {
  atlas::ManeuverRequest q;
  Scenario& s = q.scenario;
  s = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt, "table2");
  if (r.count("axis")) s.maneuver.axis = parse_vector3(r["axis"].as<std::string>(), "--axis");
  if (r.count("angle-deg"))
    s.maneuver.angle_deg = parse_number_list(r["angle-deg"].as<std::string>(), "--angle-deg").at(0);
  if (r.count("mode")) s.maneuver.mode = parse_mode(r["mode"].as<std::string>(), "--mode");
  return q;
}

}  // namespace

int maneuver_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = maneuver_options();
  const auto r = parse_options(options, "cmgatlas maneuver", args);
  if (r.count("help")) return out << options.help(), 0;
  const atlas::ManeuverRequest q = maneuver_request(r);
  const atlas::ManeuverPoint p = with_flags({{"maneuver.axis", "--axis"}, {"maneuver.angle_deg", "--angle-deg"}},
                                            [&] { return atlas::maneuver_point(q); });
  const std::vector<atlas::SingularStateWarning> warnings = atlas::singular_state_warnings(q.scenario, p.estimate);
  for (const atlas::SingularStateWarning& w : warnings) std::cerr << w.message << "\n";
  if (r.count("json")) {
    nlohmann::json j = p.json;
    if (!warnings.empty()) j["warnings"] = atlas::singular_state_json(warnings);  // as simulation.json has them
    out << j.dump(2) << "\n";
  } else {
    print_maneuver(q.scenario, p, out);
  }
  return p.failure.empty() ? 0 : failure_status("maneuver: " + p.failure);
}

}  // namespace cmgatlas::app
