#pragma once

#include <Eigen/Dense>

namespace cmgatlas {

using Vector4d = Eigen::Matrix<double, 4, 1>;
using Matrix34d = Eigen::Matrix<double, 3, 4>;

/// A spacecraft with a roof-array CMG system (paper Table 2). SI units throughout.
struct Spacecraft {
  Eigen::Matrix3d J_kgm2 = Eigen::Matrix3d::Identity();  ///< [kg*m^2] inertia, body frame
  double hw_Nms = 1.0;                                    ///< [N*m*s] wheel momentum of each CMG
  double gimbal_rate_max_rad_s = 1.0;                     ///< [rad/s] gimbal rate bound
  double gimbal_accel_max_rad_s2 = 1.0;                   ///< [rad/s^2] gimbal acceleration bound
  Vector4d theta0_rad = Vector4d::Zero();                 ///< [rad] initial (and final) gimbal angles
};

}  // namespace cmgatlas
