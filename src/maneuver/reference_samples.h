#pragma once

#include <vector>

#include "cmg/attitude.h"
#include "cmg/spacecraft.h"

namespace cmgatlas {

class ApproximateTrajectory;

/// A reference trajectory sampled densely in time, for tracking: gimbal angles and rates (one per CMG), attitude and
/// body rate.
struct ReferenceSamples {
  std::vector<double> t_s;
  std::vector<GimbalVector> theta_rad, rate_rad_s;  ///< [rad], [rad/s]
  std::vector<Quaternion> q;
  std::vector<Eigen::Vector3d> omega_rad_s;

  double duration_s() const { return t_s.empty() ? 0.0 : t_s.back(); }
  /// Linear interpolation at t (q renormalised); past the end, the final attitude held with zero rates.
  /// `theta` and `rate` take the reference's size.
  void at(double t, GimbalVector& theta, GimbalVector& rate, Quaternion& q_out, Eigen::Vector3d& omega) const;
};

/// The Section 4.4 trajectory sampled every dt_s, with q integrated from Eq. 5 (RK4).
ReferenceSamples sample_reference(const Spacecraft& spacecraft, const ApproximateTrajectory& trajectory, double dt_s);

}  // namespace cmgatlas
