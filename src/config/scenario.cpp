#include "config/scenario.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "errors/input_error.h"

namespace cmgatlas {

std::vector<std::string> preset_names() { return {"table2", "table5"}; }

Scenario builtin_scenario(const std::string& preset) {
  Scenario s;  // the member defaults are Table 2, with the Table 5 control gains and Eq. 58
  if (preset == "table2") return s;
  if (preset == "table5") {
    s.preset = "table5";
    s.spacecraft.J_kgm2 = Eigen::Vector3d(0.66, 0.66, 1.0).asDiagonal();
    s.spacecraft.hw_Nms = 0.0576;
    s.spacecraft.gimbal_rate_max_rad_s = 4.0;
    s.spacecraft.gimbal_accel_max_rad_s2 = 4.0;
    s.maneuver.axis = Eigen::Vector3d::UnitZ();
    s.maneuver.angle_deg = 30.0;
    return s;
  }
  throw InputError("preset = \"" + preset + "\": unknown preset; expected table2 or table5");
}

double gimbal_angle_rad(double angle_deg) { return std::remainder(angle_deg, 360.0) * (std::numbers::pi / 180.0); }

Spacecraft to_spacecraft(const SpacecraftConfig& c) {
  Spacecraft sc;
  sc.J_kgm2 = c.J_kgm2;
  sc.hw_Nms = c.hw_Nms;
  sc.gimbal_rate_max_rad_s = c.gimbal_rate_max_rad_s;
  sc.gimbal_accel_max_rad_s2 = c.gimbal_accel_max_rad_s2;
  sc.theta0_rad.resize(static_cast<Eigen::Index>(c.theta0_deg.size()));
  for (Eigen::Index i = 0; i < sc.theta0_rad.size(); ++i)
    sc.theta0_rad[i] = gimbal_angle_rad(c.theta0_deg[static_cast<size_t>(i)]);
  return sc;
}

Spacecraft to_spacecraft(const Scenario& s) { return to_spacecraft(s.spacecraft, s.array); }

Spacecraft to_spacecraft(const SpacecraftConfig& config, const ArrayConfig& array_config) {
  Spacecraft sc = to_spacecraft(config);
  sc.array = to_cmg_array(array_config);
  sc.theta0_rad = array_theta0_rad(config, array_config);
  return sc;
}

std::vector<double> rest_theta0_deg(const Scenario& s) {
  std::vector<double> deg = s.spacecraft.theta0_deg;
  if (s.array.kind == ArrayKind::kCustom) return deg;
  const CmgArray array = to_cmg_array(s.array);
  if (deg.size() != static_cast<size_t>(built_count(s.array)))
    deg.assign(static_cast<size_t>(built_count(s.array)), 0.0);
  std::vector<size_t> working;
  for (size_t i = 0; i < deg.size(); ++i)
    if (std::find(s.array.failed.begin(), s.array.failed.end(), static_cast<int>(i) + 1) == s.array.failed.end())
      working.push_back(i);
  Eigen::VectorXd theta(static_cast<Eigen::Index>(working.size()));
  for (size_t k = 0; k < working.size(); ++k) theta[static_cast<Eigen::Index>(k)] = gimbal_angle_rad(deg[working[k]]);
  if (array.momentum(theta, 1.0).norm() <= 1e-6) return deg;
  const std::optional<Eigen::VectorXd> rest = array.rest_state_near(theta);
  if (!rest) return deg;  // validate() then says why
  for (size_t k = 0; k < working.size(); ++k)
    deg[working[k]] = (*rest)[static_cast<Eigen::Index>(k)] * 180.0 / std::numbers::pi;
  return deg;
}

const std::vector<double>& built_theta0_deg(const Scenario& s) {
  return s.array.kind == ArrayKind::kCustom ? s.array.theta0_deg : s.spacecraft.theta0_deg;
}

Eigen::VectorXd array_theta0_rad(const Scenario& s) { return array_theta0_rad(s.spacecraft, s.array); }

Eigen::VectorXd array_theta0_rad(const SpacecraftConfig& c, const ArrayConfig& a) {
  const std::vector<double>& deg = a.kind == ArrayKind::kCustom ? a.theta0_deg : c.theta0_deg;
  std::vector<double> rad;
  for (size_t i = 0; i < deg.size(); ++i)
    if (std::find(a.failed.begin(), a.failed.end(), static_cast<int>(i) + 1) == a.failed.end())
      rad.push_back(gimbal_angle_rad(deg[i]));
  return Eigen::Map<const Eigen::VectorXd>(rad.data(), static_cast<Eigen::Index>(rad.size()));
}

}  // namespace cmgatlas
