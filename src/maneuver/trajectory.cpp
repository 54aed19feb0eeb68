#include "maneuver/trajectory.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "cmg/roof_array.h"

namespace cmgatlas {

ApproximateTrajectory::ApproximateTrajectory(const Spacecraft& sc, const ManeuverEstimate& e)
    : spacecraft_(sc),
      J_inv_(sc.J_kgm2.inverse()),
      T_(e.T_s),
      T_gimbal_(e.T_gimbal_s),
      T_c_(e.T_c_s),
      n_(sc.array.size()) {
  assert(sc.theta0_rad.size() == n_ && e.theta_c_rad.size() == n_ && "ApproximateTrajectory: one angle per CMG");
  const double rate_max = sc.gimbal_rate_max_rad_s;
  for (int i = 0; i < n_; ++i) {
    Profile& p = profile_[i];
    p.delta = wrap_angle(e.theta_c_rad[i] - sc.theta0_rad[i]);
    const double d = std::abs(p.delta);
    const double sign = p.delta >= 0.0 ? 1.0 : -1.0;
    if (T_gimbal_ <= 0.0 || d == 0.0) continue;
    if (d <= 0.5 * T_gimbal_ * rate_max) {  // triangle, Eqs. 48–49
      p.t_acc = 0.5 * T_gimbal_;
      p.t_cst = 0.0;
      p.accel = 4.0 * p.delta / (T_gimbal_ * T_gimbal_);
    } else {  // trapezoid, Eqs. 50–51
      p.t_cst = 2.0 * d / rate_max - T_gimbal_;
      p.t_acc = 0.5 * (T_gimbal_ - p.t_cst);
      p.accel = sign * rate_max / p.t_acc;
    }
  }
}

double ApproximateTrajectory::drive_angle(int i, double tau) const {
  const Profile& p = profile_[i];
  if (p.accel == 0.0) return 0.0;
  const double v = p.accel * p.t_acc;  // cruise rate
  if (tau <= p.t_acc) return 0.5 * p.accel * tau * tau;
  if (tau <= p.t_acc + p.t_cst) return 0.5 * p.accel * p.t_acc * p.t_acc + v * (tau - p.t_acc);
  const double r = T_gimbal_ - tau;
  return p.delta - 0.5 * p.accel * r * r;
}

double ApproximateTrajectory::drive_rate(int i, double tau) const {
  const Profile& p = profile_[i];
  if (tau <= p.t_acc) return p.accel * tau;
  if (tau <= p.t_acc + p.t_cst) return p.accel * p.t_acc;
  return p.accel * (T_gimbal_ - tau);
}

double ApproximateTrajectory::drive_accel(int i, double tau) const {
  const Profile& p = profile_[i];
  if (tau < p.t_acc) return p.accel;
  if (tau < p.t_acc + p.t_cst) return 0.0;
  return tau < T_gimbal_ ? -p.accel : 0.0;
}

GimbalVector ApproximateTrajectory::theta_rad(double t) const {
  t = std::clamp(t, 0.0, T_);
  const double tau = t <= T_gimbal_ ? t : (t >= T_gimbal_ + T_c_ ? T_ - t : T_gimbal_);
  GimbalVector th(n_);
  for (int i = 0; i < n_; ++i) th[i] = spacecraft_.theta0_rad[i] + drive_angle(i, tau);
  return th;
}

GimbalVector ApproximateTrajectory::theta_rate_rad_s(double t) const {
  GimbalVector r = GimbalVector::Zero(n_);
  if (t < 0.0 || t > T_) return r;
  for (int i = 0; i < n_; ++i) {
    if (t <= T_gimbal_)
      r[i] = drive_rate(i, t);
    else if (t >= T_gimbal_ + T_c_)
      r[i] = -drive_rate(i, T_ - t);  // the drive retraced
  }
  return r;
}

GimbalVector ApproximateTrajectory::theta_accel_rad_s2(double t) const {
  GimbalVector a = GimbalVector::Zero(n_);
  if (t < 0.0 || t >= T_) return a;
  for (int i = 0; i < n_; ++i) {
    if (t < T_gimbal_)
      a[i] = drive_accel(i, t);
    else if (t >= T_gimbal_ + T_c_)
      a[i] = drive_accel(i, T_ - t);
  }
  return a;
}

Eigen::Vector3d ApproximateTrajectory::omega_rad_s(double t) const {
  return -J_inv_ * cmg_momentum(spacecraft_, theta_rad(t), spacecraft_.hw_Nms);  // Eq. 52
}

std::vector<double> ApproximateTrajectory::breakpoints_s() const {
  std::vector<double> b = {0.0, T_gimbal_, T_gimbal_ + T_c_, T_};
  for (int i = 0; i < n_; ++i) {
    const Profile& p = profile_[i];
    for (double tau : {p.t_acc, p.t_acc + p.t_cst}) {
      b.push_back(tau);
      b.push_back(T_ - tau);
    }
  }
  for (double& x : b) x = std::clamp(x, 0.0, T_);
  std::sort(b.begin(), b.end());
  b.erase(std::unique(b.begin(), b.end(), [](double x, double y) { return std::abs(x - y) < 1e-12; }), b.end());
  return b;
}

Quaternion integrate_attitude(const ApproximateTrajectory& traj, double max_step, int min_steps,
                              AttitudeHistory* history) {
  Quaternion q(0.0, 0.0, 0.0, 1.0);
  const std::vector<double> b = traj.breakpoints_s();
  if (history) {
    history->t_s.assign(1, 0.0);
    history->q.assign(1, q);
  }
  for (size_t s = 0; s + 1 < b.size(); ++s) {
    const double t0 = b[s], len = b[s + 1] - b[s];
    if (len <= 0.0) continue;
    const bool coast = t0 >= traj.coast_start_s() && b[s + 1] <= traj.coast_end_s();
    const int n = coast && !history ? 1 : std::max(min_steps, static_cast<int>(std::ceil(len / max_step)));
    const double h = len / n;
    // The coast's constant rate, one exact rotation per step.
    const Quaternion coast_step =
        coast ? quaternion_from_rotation_vector(h * traj.omega_rad_s(t0 + 0.5 * len)) : Quaternion(0.0, 0.0, 0.0, 1.0);
    // RK4 as attitude_rk4_step(), with ω at the end of a step kept as the start of the next (2 evaluations a step).
    Eigen::Vector3d w_start = coast ? Eigen::Vector3d::Zero() : traj.omega_rad_s(t0);
    for (int k = 0; k < n; ++k) {
      const double t = t0 + k * h;
      if (coast) {
        q = quaternion_multiply(q, coast_step).normalized();  // Eq. 5 with constant ω: q̇ = ½ q ⊗ [ω, 0]
      } else {
        const Eigen::Vector3d wm = traj.omega_rad_s(t + 0.5 * h), w_end = traj.omega_rad_s(t + h);
        const Quaternion k1 = quaternion_rate(q, w_start), k2 = quaternion_rate(q + 0.5 * h * k1, wm),
                         k3 = quaternion_rate(q + 0.5 * h * k2, wm), k4 = quaternion_rate(q + h * k3, w_end);
        q = (q + (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4)).normalized();
        w_start = w_end;
      }
      if (history) {
        history->t_s.push_back(t + h);
        history->q.push_back(q);
      }
    }
  }
  return q;
}

Quaternion final_attitude(const ApproximateTrajectory& traj, double max_step_s, int min_steps_per_segment) {
  // Eq. 5 is linear in q with ω(t) = -J⁻¹ h_cmg(θ(t)) known (Eq. 52), so each step is one rotation: the
  // fourth-order Magnus step at the two Gauss points t± = t + (1/2 ± √3/6) h,
  // ρ = h/2 (ω₋ + ω₊) + (√3/12) h² (ω₋ × ω₊), and q ← q ⊗ [ρ̂ sin(|ρ|/2), cos(|ρ|/2)]
  // (unit by construction).
  // The return retraces the drive, θ(T - τ) = θ(τ), so its rates are the drive's in reverse time order: the same
  // steps taken last to first, each with its Gauss points swapped, which flips the sign of the commutator term.
  // The return thus costs no evaluation of ω:
  // q_f = (Π_k E(a_k + c_k)) ⊗ E_coast ⊗ (Π_k from n to 1 of E(a_k - c_k)).
  constexpr double kGauss = 0.28867513459481287;       // √3/6
  constexpr double kCommutator = 0.14433756729740643;  // √3/12
  Quaternion drive(0.0, 0.0, 0.0, 1.0), back(0.0, 0.0, 0.0, 1.0);
  std::vector<double> b = traj.breakpoints_s();
  const double t_drive_end = traj.coast_start_s();
  for (size_t s = 0; s + 1 < b.size() && b[s + 1] <= t_drive_end; ++s) {
    const double t0 = b[s], len = b[s + 1] - b[s];
    if (len <= 0.0) continue;
    const int n = std::max(min_steps_per_segment, static_cast<int>(std::ceil(len / max_step_s)));
    const double h = len / n;
    for (int k = 0; k < n; ++k) {
      const double t = t0 + k * h;
      const Eigen::Vector3d w1 = traj.omega_rad_s(t + (0.5 - kGauss) * h),
                            w2 = traj.omega_rad_s(t + (0.5 + kGauss) * h);
      const Eigen::Vector3d a = 0.5 * h * (w1 + w2), c = kCommutator * h * h * w1.cross(w2);
      drive = quaternion_multiply(drive, quaternion_from_rotation_vector(a + c));
      back = quaternion_multiply(quaternion_from_rotation_vector(a - c), back);
    }
  }
  const Quaternion coast =
      quaternion_from_rotation_vector((traj.coast_end_s() - t_drive_end) * traj.omega_rad_s(t_drive_end));
  return quaternion_multiply(quaternion_multiply(drive, coast), back).normalized();
}

double approximate_final_attitude_error(const Spacecraft& sc, const ManeuverEstimate& e) {
  assert(e.status == EstimateStatus::kOk &&
         "approximate_final_attitude_error: no trajectory for an infeasible estimate");
  const ApproximateTrajectory traj(sc, e);
  // Magnus steps of at most 0.1 s inside each smooth piece of the drive (between the gimbals' switching times): more
  // accurate than the RK4 of 0.1 s steps over drive and return that it replaces, in far less time
  // (docs/performance.md).
  const Quaternion q_end = final_attitude(traj, 0.1, 1);
  return attitude_error_angle(quaternion_from_axis_angle(e.axis, e.angle_rad), q_end);
}

}  // namespace cmgatlas
