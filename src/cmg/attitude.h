#pragma once

#include <Eigen/Dense>

namespace cmgatlas {

/// Quaternion, scalar last: q = [α̂ sin(φ/2), cos(φ/2)] (Eq. 4).
using Quaternion = Eigen::Vector4d;

/// q for a rotation by angle_rad [rad] about `axis` (normalised here), Eq. 4.
Quaternion quaternion_from_axis_angle(const Eigen::Vector3d& axis, double angle_rad);

/// q for the rotation vector ρ [rad] (angle |ρ| about ρ̂; the identity for ρ = 0).
Quaternion quaternion_from_rotation_vector(const Eigen::Vector3d& rho_rad);

/// Hamilton product p ⊗ q, scalar last. With it Eq. 5 reads q̇ = ½ q ⊗ [ω, 0].
Quaternion quaternion_multiply(const Quaternion& p, const Quaternion& q);

/// Conjugate q† = [-v, s].
Quaternion quaternion_conjugate(const Quaternion& q);

/// q̇ = ½ Ω(ω) q (Eqs. 5–6) for body rate omega [rad/s], with
/// Ω = [[0, ω3, -ω2, ω1], [-ω3, 0, ω1, ω2], [ω2, -ω1, 0, ω3], [-ω1, -ω2, -ω3, 0]].
/// Erratum: row 2 of Eq. 6 as printed starts with +ω3; it must be -ω3 for Ω to be skew and q to stay unit.
Quaternion quaternion_rate(const Quaternion& q, const Eigen::Vector3d& omega_rad_s);

/// One classical RK4 step of Eq. 5 over [t, t + h] for a body rate omega(t) [rad/s], renormalised. ω is evaluated
/// three times (t, t + h/2, t + h): the two midpoint stages share one evaluation.
template <typename OmegaFn>
Quaternion attitude_rk4_step(const Quaternion& q, double t, double h, const OmegaFn& omega) {
  const Eigen::Vector3d w0 = omega(t), wm = omega(t + 0.5 * h), w1 = omega(t + h);
  const Quaternion k1 = quaternion_rate(q, w0), k2 = quaternion_rate(q + 0.5 * h * k1, wm),
                   k3 = quaternion_rate(q + 0.5 * h * k2, wm), k4 = quaternion_rate(q + h * k3, w1);
  return (q + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)).normalized();
}

/// Rotation angle [rad] in [0, π] between two attitudes: 2 atan2(|v(q1† ⊗ q2)|, |s(q1† ⊗ q2)|).
double attitude_error_angle(const Quaternion& q1, const Quaternion& q2);

}  // namespace cmgatlas
