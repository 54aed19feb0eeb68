#pragma once

#include <Eigen/Dense>

namespace cmgatlas {

/// Quaternion, scalar last: q = [α̂ sin(φ/2), cos(φ/2)] (Eq. 4).
using Quaternion = Eigen::Vector4d;

/// q for a rotation by angle_rad [rad] about `axis` (normalised here), Eq. 4.
Quaternion quaternion_from_axis_angle(const Eigen::Vector3d& axis, double angle_rad);

/// Hamilton product p ⊗ q, scalar last. With it Eq. 5 reads q̇ = ½ q ⊗ [ω, 0].
Quaternion quaternion_multiply(const Quaternion& p, const Quaternion& q);

/// Conjugate q† = [-v, s].
Quaternion quaternion_conjugate(const Quaternion& q);

/// q̇ = ½ Ω(ω) q (Eqs. 5–6) for body rate omega [rad/s], with
/// Ω = [[0, ω3, -ω2, ω1], [-ω3, 0, ω1, ω2], [ω2, -ω1, 0, ω3], [-ω1, -ω2, -ω3, 0]].
/// Erratum: row 2 of Eq. 6 as printed starts with +ω3; it must be -ω3 for Ω to be skew and q to stay unit.
Quaternion quaternion_rate(const Quaternion& q, const Eigen::Vector3d& omega_rad_s);

/// Rotation angle [rad] in [0, π] between two attitudes: 2 atan2(|v(q1† ⊗ q2)|, |s(q1† ⊗ q2)|).
double attitude_error_angle(const Quaternion& q1, const Quaternion& q2);

}  // namespace cmgatlas
