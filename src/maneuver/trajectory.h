#pragma once

#include <array>
#include <vector>

#include "cmg/attitude.h"
#include "cmg/spacecraft.h"
#include "maneuver/approximate.h"

namespace cmgatlas {

/// The approximate trajectory of Section 4.4 for an array of n CMGs (3 to 8): each gimbal drives θ0 → θc in T_gimbal
/// (triangle or trapezoid rate profile, Eqs. 48–51), holds θc for T_c, then retraces the drive back to θ0. The body
/// rate follows from zero total momentum, ω = -J⁻¹ h_cmg(θ) (Eq. 52).
class ApproximateTrajectory {
 public:
  ApproximateTrajectory(const Spacecraft& spacecraft, const ManeuverEstimate& estimate);

  double duration_s() const { return T_; }
  double coast_start_s() const { return T_gimbal_; }       ///< [s] the gimbals hold θc from here (Eq. 30)
  double coast_end_s() const { return T_gimbal_ + T_c_; }  ///< [s] to here
  int size() const { return n_; }                          ///< the CMGs, one entry each in the vectors below
  GimbalVector theta_rad(double t_s) const;                ///< [rad]
  GimbalVector theta_rate_rad_s(double t_s) const;         ///< [rad/s]
  GimbalVector theta_accel_rad_s2(double t_s) const;       ///< [rad/s^2]
  Eigen::Vector3d omega_rad_s(double t_s) const;           ///< [rad/s] body rate, Eq. 52
  /// Times [s] where some gimbal's acceleration switches, sorted, from 0 to T inclusive.
  std::vector<double> breakpoints_s() const;

 private:
  struct Profile {       // one gimbal over the drive [0, T_gimbal]
    double delta = 0.0;  // [rad] θc - θ0, the short way
    double accel = 0.0;  // [rad/s^2] signed a_i (Eq. 48 or Eq. 50)
    double t_acc = 0.0;  // [s]
    double t_cst = 0.0;  // [s] constant-rate time (0 for a triangle)
  };
  double drive_angle(int i, double tau) const;  // θi - θ0i at drive time tau ∈ [0, T_gimbal]
  double drive_rate(int i, double tau) const;
  double drive_accel(int i, double tau) const;

  Spacecraft spacecraft_;
  Eigen::Matrix3d J_inv_;
  double T_ = 0.0, T_gimbal_ = 0.0, T_c_ = 0.0;
  int n_ = 0;                       // the array's CMGs
  std::array<Profile, 8> profile_;  // the first n_ are used
};

/// Attitude along a trajectory, integrated from Eq. 5 with RK4 between breakpoints (the rate is smooth inside).
struct AttitudeHistory {
  std::vector<double> t_s;
  std::vector<Quaternion> q;
};

/// Integrates q̇ = ½ Ω(ω) q from q(0) = [0, 0, 0, 1] with at most max_step_s per RK4 step and at least
/// min_steps_per_segment per smooth segment. The coast, where ω is constant, is one exact rotation
/// (q ⊗ [ω̂ sin(|ω|t/2), cos(|ω|t/2)]), in steps only when `history` is given; every step is recorded in it.
Quaternion integrate_attitude(const ApproximateTrajectory& trajectory, double max_step_s, int min_steps_per_segment,
                              AttitudeHistory* history = nullptr);

/// The final attitude q(T) alone (body to inertial, scalar last) of Eq. 5 with ω = -J⁻¹ h_cmg(θ(t)) (Eq. 52), from
/// q(0) = [0, 0, 0, 1]: fourth-order Magnus steps over the drive (at most
/// max_step_s, at least min_steps_per_segment per smooth segment), the coast as one exact rotation, and the return
/// (the drive retraced) from the drive's own rates, so that ω is evaluated only during the drive.
Quaternion final_attitude(const ApproximateTrajectory& trajectory, double max_step_s, int min_steps_per_segment);

/// Final attitude error [rad] of the approximate trajectory against q_f = q(α̂, φf) (Eq. 4). Needs status kOk.
double approximate_final_attitude_error(const Spacecraft& spacecraft, const ManeuverEstimate& estimate);

}  // namespace cmgatlas
