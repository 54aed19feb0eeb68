#pragma once

#include <Eigen/Dense>

#include "cmg/cmg_array.h"

namespace cmgatlas {

using Vector4d = Eigen::Matrix<double, 4, 1>;
using Matrix34d = Eigen::Matrix<double, 3, 4>;

/// A spacecraft with a CMG array: the roof (paper Table 2) unless `array` is another. SI units throughout.
struct Spacecraft {
  Eigen::Matrix3d J_kgm2 = Eigen::Matrix3d::Identity();  ///< [kg*m^2] inertia, body frame
  double hw_Nms = 1.0;                                   ///< [N*m*s] wheel momentum of each CMG
  double gimbal_rate_max_rad_s = 1.0;                    ///< [rad/s] gimbal rate bound
  double gimbal_accel_max_rad_s2 = 1.0;                  ///< [rad/s^2] gimbal acceleration bound
  CmgArray array = CmgArray::roof();                     ///< the CMG array (its CMGs that have not failed)
  GimbalVector theta0_rad = GimbalVector::Zero(4);       ///< [rad] initial (and final) gimbal angles, one per CMG
};

/// h_cmg(θ) [N*m*s] of the spacecraft's array (Eq. 7 for the roof).
Eigen::Vector3d cmg_momentum(const Spacecraft& spacecraft, GimbalAngles theta_rad, double hw_Nms);
/// A(θ) [-] of the spacecraft's array (Eq. 9 for the roof).
GimbalJacobian cmg_jacobian(const Spacecraft& spacecraft, GimbalAngles theta_rad);
/// ∂²h0/∂θ_i² [-] (h0 = h_cmg / hw): minus CMG i's unit momentum, for every array.
Eigen::Vector3d cmg_second_derivative(const Spacecraft& spacecraft, GimbalAngles theta_rad, int i);

}  // namespace cmgatlas
