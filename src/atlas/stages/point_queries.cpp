#include "atlas/stages/point_queries.h"

#include <chrono>
#include <numbers>
#include <stdexcept>

#include "atlas/common/outputs.h"
#include "atlas/runner/finite_json.h"
#include "config/array_config.h"
#include "maneuver/trajectory.h"

namespace cmgatlas::atlas {
namespace {

nlohmann::json envelope_json(const EnvelopeRequest& q, const EnvelopePoint& p) {
  const Eigen::Vector3d& dir = q.dir;
  const double hw = q.scenario.spacecraft.hw_Nms;
  nlohmann::json j = {{"dir", {dir[0] / dir.norm(), dir[1] / dir.norm(), dir[2] / dir.norm()}},
                      {"h_env_Nms", p.h_env_Nms},
                      {"h_env_over_hw", p.h_env_Nms / hw},
                      {"type", p.type ? nlohmann::json(std::string(to_string(*p.type))) : nlohmann::json(nullptr)},
                      {"array", std::string(to_string(q.scenario.array.kind))},
                      {"hw_Nms", hw}};
  if (!array_spec(q.scenario.array).empty() && q.scenario.array.skew_deg.deg.size() == 1 && j["array"] == "pyramid")
    j["skew_deg"] = q.scenario.array.skew_deg.deg[0];
  return j;
}

nlohmann::json maneuver_json(const Scenario& s, const ManeuverPoint& p) {
  const ManeuverEstimate& e = p.estimate;
  return {{"status", std::string(to_string(e.status))},
          {"mode", std::string(to_string(s.maneuver.mode))},
          {"axis", {e.axis[0], e.axis[1], e.axis[2]}},
          {"angle_deg", s.maneuver.angle_deg},
          {"T_s", e.T_s},
          {"T_gimbal_s", e.T_gimbal_s},
          {"T_c_s", e.T_c_s},
          {"omega_c_rad_s", e.omega_c_rad_s},
          {"h_mag_Nms", e.h_mag_Nms},
          {"h_env_Nms", e.h_env_Nms},
          {"array", array_label(s.array)},
          {"envelope_type", e.envelope_type == EnvelopeType::kNotRoof
                                ? nlohmann::json(nullptr)
                                : nlohmann::json(std::string(to_string(e.envelope_type)))},
          {"theta_c_rad", std::vector<double>(e.theta_c_rad.begin(), e.theta_c_rad.end())},
          {"gimbal_travel_rad", e.gimbal_travel_rad},
          {"final_attitude_error_deg", opt(p.final_attitude_error_deg)},
          {"evaluations", e.evaluations},
          {"wall_time_s", p.wall_time_s}};
}

}  // namespace

void validate(const EnvelopeRequest& q) { validate_axis(q.dir, "envelope.dir"); }

EnvelopePoint envelope_point(const EnvelopeRequest& q) {
  validate(q);
  EnvelopePoint p;
  p.array_kind = std::string(to_string(q.scenario.array.kind));
  const double hw = q.scenario.spacecraft.hw_Nms;
  const EnvelopeRadius env = to_cmg_array(q.scenario.array).envelope(q.dir, hw);
  p.h_env_Nms = env.h_env_Nms;
  if (env.type != EnvelopeType::kNotRoof) p.type = env.type;
  p.json = envelope_json(q, p);
  return p;
}

void validate(const ManeuverRequest& q) {
  validate_axis(q.scenario.maneuver.axis, "maneuver.axis");
  validate_angle_deg(q.scenario.maneuver.angle_deg, "maneuver.angle_deg");
}

ManeuverPoint maneuver_point(const ManeuverRequest& q) {
  validate(q);
  const Scenario& s = q.scenario;
  const Spacecraft sc = to_spacecraft(s);
  ApproximateOptions options;
  options.mode = s.maneuver.mode;
  ManeuverPoint p;
  const auto t0 = std::chrono::steady_clock::now();
  p.estimate = approximate_minimum_time(sc, s.maneuver.axis, s.maneuver.angle_deg * std::numbers::pi / 180.0, options);
  p.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const bool ok = p.estimate.status == EstimateStatus::kOk;
  if (ok) p.final_attitude_error_deg = approximate_final_attitude_error(sc, p.estimate) * 180.0 / std::numbers::pi;
  p.json = maneuver_json(s, p);
  // Never a NaN or an infinity printed as null (or as a number) with exit 0.
  if (const std::string at = first_non_finite(p.json); ok && !at.empty())
    throw std::runtime_error("maneuver: the estimate's value at " + at + " is not finite");
  if (!ok) p.failure = "infeasible: no momentum along the axis gives a coast (T_c >= 0) within the envelope";
  return p;
}

}  // namespace cmgatlas::atlas
