#pragma once

#include <optional>

#include <Eigen/Dense>

#include "cmg/cmg_array.h"

namespace cmgatlas {

using Vector4d = Eigen::Matrix<double, 4, 1>;
using Matrix34d = Eigen::Matrix<double, 3, 4>;

/// A spacecraft with a four-CMG system: the roof array (paper Table 2) unless `array` names another. SI units
/// throughout.
struct Spacecraft {
  Eigen::Matrix3d J_kgm2 = Eigen::Matrix3d::Identity();  ///< [kg*m^2] inertia, body frame
  double hw_Nms = 1.0;                                   ///< [N*m*s] wheel momentum of each CMG
  double gimbal_rate_max_rad_s = 1.0;                    ///< [rad/s] gimbal rate bound
  double gimbal_accel_max_rad_s2 = 1.0;                  ///< [rad/s^2] gimbal acceleration bound
  Vector4d theta0_rad = Vector4d::Zero();                ///< [rad] initial (and final) gimbal angles
  /// Another array of 4 CMGs (the pyramid family, or given by its axes); none: the roof by Eqs. 7 and 9, the fast
  /// path with its analytic inverse kinematics.
  std::optional<CmgArray> array;
};

/// h_cmg(θ) [N*m*s] of the spacecraft's array (Eq. 7 for the roof).
Eigen::Vector3d cmg_momentum(const Spacecraft& spacecraft, const Vector4d& theta_rad, double hw_Nms);
/// A(θ) [-] of the spacecraft's array (Eq. 9 for the roof).
Matrix34d cmg_jacobian(const Spacecraft& spacecraft, const Vector4d& theta_rad);
/// ∂²h0/∂θ_i² [-] (h0 = h_cmg / hw): minus CMG i's unit momentum, for every array.
Eigen::Vector3d cmg_second_derivative(const Spacecraft& spacecraft, const Vector4d& theta_rad, int i);

}  // namespace cmgatlas
