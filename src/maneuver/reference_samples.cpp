#include "maneuver/reference_samples.h"

#include <algorithm>
#include <cmath>

#include "maneuver/trajectory.h"

namespace cmgatlas {

void ReferenceSamples::at(double t, GimbalVector& theta, GimbalVector& rate, Quaternion& q_out,
                          Eigen::Vector3d& omega) const {
  if (t >= t_s.back()) {
    theta = theta_rad.back();
    rate = GimbalVector::Zero(theta.size());
    q_out = q.back();
    omega = Eigen::Vector3d::Zero();
    return;
  }
  t = std::max(t, 0.0);
  const size_t i = std::min<size_t>(std::upper_bound(t_s.begin(), t_s.end(), t) - t_s.begin(), t_s.size() - 1);
  const size_t j = i == 0 ? 0 : i - 1;
  const double span = t_s[i] - t_s[j], f = span > 0 ? (t - t_s[j]) / span : 0.0;
  theta = (1 - f) * theta_rad[j] + f * theta_rad[i];
  rate = (1 - f) * rate_rad_s[j] + f * rate_rad_s[i];
  q_out = ((1 - f) * q[j] + f * q[i]).normalized();
  omega = (1 - f) * omega_rad_s[j] + f * omega_rad_s[i];
}

ReferenceSamples sample_reference(const Spacecraft&, const ApproximateTrajectory& traj, double dt) {
  ReferenceSamples r;
  const double T = traj.duration_s();
  const int n = std::max(1, static_cast<int>(std::ceil(T / dt)));
  const double h = T / n;
  Quaternion q(0, 0, 0, 1);
  for (int k = 0; k <= n; ++k) {
    const double t = k * h;
    r.t_s.push_back(t);
    r.theta_rad.push_back(traj.theta_rad(t));
    r.rate_rad_s.push_back(traj.theta_rate_rad_s(t));
    r.omega_rad_s.push_back(traj.omega_rad_s(t));
    r.q.push_back(q);
    if (k == n) break;
    q = attitude_rk4_step(q, t, h, [&](double tt) { return traj.omega_rad_s(tt); });
  }
  return r;
}

}  // namespace cmgatlas
