#pragma once

#include "cmg/spacecraft.h"

namespace cmgatlas {

/// CMG momentum h_cmg(θ) [N*m*s] of the roof array, Eq. 7: hw [-c2 + c4, c1 - c3, s1 + s2 + s3 + s4].
Eigen::Vector3d cmg_momentum(const Vector4d& theta_rad, double hw_Nms);

/// Jacobian A(θ) [-] = ∂h_cmg/∂θ / hw, 3×4, Eq. 9. The CMG torque is τ_cmg = -hw A θ̇ (Eq. 8).
Matrix34d cmg_jacobian(const Vector4d& theta_rad);

/// Singularity measure det(A Aᵀ) [-], Eq. 10 (printed as A Aᴵ). Zero exactly at singular states.
double singularity_measure(const Vector4d& theta_rad);

/// ∂²h0/∂θ_i² [-] of Eq. 7 (h0 = h_cmg / hw): minus CMG i's unit momentum.
Eigen::Vector3d cmg_second_derivative(const Vector4d& theta_rad, int i);

/// The closed form of det(A Aᵀ) from Eq. 12 (Binet–Cauchy, Eq. 11, applied to Eq. 9).
double singularity_measure_eq12(const Vector4d& theta_rad);

/// Wraps an angle [rad] into (-π, π].
double wrap_angle(double angle_rad);

/// ‖wrap(θ - θ0)‖∞ [rad]: the largest gimbal travel when each gimbal moves the short way.
double gimbal_travel_inf(const Vector4d& theta_rad, const Vector4d& theta0_rad);

}  // namespace cmgatlas
