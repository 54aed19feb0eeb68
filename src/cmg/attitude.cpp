#include "cmg/attitude.h"

#include <cmath>

namespace cmgatlas {

Quaternion quaternion_from_axis_angle(const Eigen::Vector3d& axis, double angle) {
  Quaternion q;
  q.head<3>() = axis.normalized() * std::sin(0.5 * angle);
  q[3] = std::cos(0.5 * angle);
  return q;
}

Quaternion quaternion_from_rotation_vector(const Eigen::Vector3d& rho) {
  const double angle = rho.norm();
  return angle > 0.0 ? quaternion_from_axis_angle(rho, angle) : Quaternion(0.0, 0.0, 0.0, 1.0);
}

Quaternion quaternion_multiply(const Quaternion& p, const Quaternion& q) {
  const Eigen::Vector3d pv = p.head<3>(), qv = q.head<3>();
  Quaternion r;
  r.head<3>() = p[3] * qv + q[3] * pv + pv.cross(qv);
  r[3] = p[3] * q[3] - pv.dot(qv);
  return r;
}

Quaternion quaternion_conjugate(const Quaternion& q) { return Quaternion(-q[0], -q[1], -q[2], q[3]); }

Quaternion quaternion_rate(const Quaternion& q, const Eigen::Vector3d& w) {
  Eigen::Matrix4d omega;  // Eq. 6, row 2 corrected
  omega << 0.0, w[2], -w[1], w[0], -w[2], 0.0, w[0], w[1], w[1], -w[0], 0.0, w[2], -w[0], -w[1], -w[2], 0.0;
  return 0.5 * omega * q;
}

double attitude_error_angle(const Quaternion& q1, const Quaternion& q2) {
  const Quaternion e = quaternion_multiply(quaternion_conjugate(q1), q2);
  return 2.0 * std::atan2(e.head<3>().norm(), std::abs(e[3]));
}

}  // namespace cmgatlas
