#include "control/attitude_control.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

#include "cmg/roof_array.h"

namespace cmgatlas {
namespace {

// Cofactor-based adjugate of a 3×3 matrix (defined also when it is singular).
Eigen::Matrix3d adjugate(const Eigen::Matrix3d& m) {
  Eigen::Matrix3d adj;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      const int r1 = (r + 1) % 3, r2 = (r + 2) % 3, c1 = (c + 1) % 3, c2 = (c + 2) % 3;
      adj(c, r) = m(r1, c1) * m(r2, c2) - m(r1, c2) * m(r2, c1);  // transposed cofactor
    }
  }
  return adj;
}

struct PlantState {
  Vector4d theta;
  Eigen::Vector3d omega;
  Quaternion q;
};

// The spacecraft with its actual inertia J_r, driven by the applied gimbal rate.
struct Plant {
  const Spacecraft& sc;  // its CMG array (the roof's Eq. 7 when none)
  double hw;             // [N*m*s]
  Eigen::Matrix3d J_r, J_r_inv;

  PlantState derivative(const PlantState& s, const Vector4d& th_dot) const {
    PlantState d;
    d.theta = th_dot;
    const Eigen::Vector3d h = cmg_momentum(sc, s.theta, hw);
    d.omega = J_r_inv * (-hw * cmg_jacobian(sc, s.theta) * th_dot - s.omega.cross(J_r * s.omega + h));  // Eq. 3, 8
    d.q = quaternion_rate(s.q, s.omega);                                                                // Eq. 5
    return d;
  }

  // One classical RK4 step of dt with the gimbal rate held; the quaternion renormalised.
  void rk4_step(PlantState& x, const Vector4d& rate, double dt) const {
    auto axpy = [](const PlantState& a, double h, const PlantState& d) {
      return PlantState{a.theta + h * d.theta, a.omega + h * d.omega, a.q + h * d.q};
    };
    const PlantState k1 = derivative(x, rate), k2 = derivative(axpy(x, 0.5 * dt, k1), rate),
                     k3 = derivative(axpy(x, 0.5 * dt, k2), rate), k4 = derivative(axpy(x, dt, k3), rate);
    x.theta += dt / 6 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta);
    x.omega += dt / 6 * (k1.omega + 2 * k2.omega + 2 * k3.omega + k4.omega);
    x.q += dt / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q);
    x.q.normalize();
  }
};

struct GimbalCommand {
  Vector4d rate_cmd;  // [rad/s] Eq. 54
  double det;         // [-] det(AAᵀ) at the current gimbal angles
};

// The PD torque on the body-frame attitude error (Eq. 53, sign corrected) turned into a gimbal rate command (Eq. 54).
GimbalCommand gimbal_command(const Spacecraft& sc, const PlantState& x, const Quaternion& q_ref,
                             const Eigen::Vector3d& w_ref, const Vector4d& rate_ref, const ControlOptions& opt) {
  const double hw = sc.hw_Nms;
  Quaternion q_e = quaternion_multiply(quaternion_conjugate(q_ref), x.q);  // body-frame attitude error
  if (q_e[3] < 0.0) q_e = -q_e;
  const Eigen::Vector3d w_e = x.omega - w_ref;
  const Eigen::Vector3d pd = opt.kp_Nm * q_e.head<3>() + opt.kd_Nms_rad * w_e;
  const Eigen::Vector3d tau_c = opt.printed_sign ? Eigen::Vector3d(pd) : Eigen::Vector3d(-pd);  // Eq. 53 (corrected)
  const Matrix34d A = cmg_jacobian(sc, x.theta);
  const double det = (A * A.transpose()).determinant();
  const Vector4d rate_cmd = rate_ref - singularity_robust_inverse(A, opt.epsilon) * tau_c / hw;  // Eq. 54
  return {rate_cmd, det};
}

// Gimbal servo: the applied rate follows the command within θ̈max and θ̇max.
Vector4d servo_rate(Vector4d rate, const Vector4d& rate_cmd, const Spacecraft& sc, double dt) {
  rate += (rate_cmd - rate).cwiseMax(-sc.gimbal_accel_max_rad_s2 * dt).cwiseMin(sc.gimbal_accel_max_rad_s2 * dt);
  rate = rate.cwiseMax(-sc.gimbal_rate_max_rad_s).cwiseMin(sc.gimbal_rate_max_rad_s);
  return rate;
}

// Updates the result's running statistics at time t: extremes, near-singular intervals and the settling time.
class StepMonitor {
 public:
  StepMonitor(const ControlOptions& opt, ControlResult& out) : opt_(opt), out_(out) {}

  void record(double t, double det, double track, double to_target, const Vector4d& rate, bool last) {
    out_.max_tracking_error_rad = std::max(out_.max_tracking_error_rad, track);
    out_.max_gimbal_rate_rad_s = std::max(out_.max_gimbal_rate_rad_s, rate.cwiseAbs().maxCoeff());
    if (det < out_.min_det_AAT) out_.min_det_AAT = det, out_.t_min_det_s = t;
    if (det < opt_.singular_threshold && !in_singular_) in_singular_ = true, singular_start_ = t;
    if ((det >= opt_.singular_threshold || last) && in_singular_) {
      in_singular_ = false;
      out_.singular_intervals_s.emplace_back(singular_start_, t);
    }
    if (to_target <= kSettleTol) {
      if (!out_.settled_at_s) out_.settled_at_s = t;
    } else {
      out_.settled_at_s.reset();
    }
  }

 private:
  static constexpr double kSettleTol = 0.01 * std::numbers::pi / 180.0;  // [rad] the 0.01° of settled_at_s
  const ControlOptions& opt_;
  ControlResult& out_;
  bool in_singular_ = false;
  double singular_start_ = 0.0;
};

}  // namespace

Eigen::Matrix<double, 4, 3> singularity_robust_inverse(const Matrix34d& A, double epsilon) {
  const Eigen::Matrix3d M = A * A.transpose();
  return A.transpose() * adjugate(M) / std::max(M.determinant(), epsilon);  // Eq. 55
}

long long simulation_steps(double duration_s, const ControlOptions& options) {
  return static_cast<long long>(std::ceil(duration_s / options.dt_s));
}

ControlResult simulate_attitude_control(const Spacecraft& sc, const Eigen::Matrix3d& J_r, const ReferenceSamples& ref,
                                        const Quaternion& q_target, const ControlOptions& opt, const Quaternion& q0) {
  ControlResult out;
  const double hw = sc.hw_Nms, dt = opt.dt_s;
  const Plant plant{sc, hw, J_r, J_r.inverse()};
  PlantState x{sc.theta0_rad, Eigen::Vector3d::Zero(), q0.normalized()};
  Quaternion q_last = x.q;           // the last finite attitude, for the final error
  Vector4d rate = Vector4d::Zero();  // applied gimbal rate, held over each step
  const long long steps = simulation_steps(ref.duration_s() + opt.settle_s, opt);
  assert(steps >= 0 && steps <= kMaxSimulationSteps && "simulate_attitude_control: too many steps");
  const long long every = std::max(1, opt.record_every);
  out.samples.reserve(static_cast<size_t>(steps / every + 2));
  out.min_det_AAT = INFINITY;
  StepMonitor monitor(opt, out);
  for (long long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * dt;
    Vector4d th_ref, rate_ref;
    Quaternion q_ref;
    Eigen::Vector3d w_ref;
    ref.at(t, th_ref, rate_ref, q_ref, w_ref);
    const GimbalCommand cmd = gimbal_command(sc, x, q_ref, w_ref, rate_ref, opt);
    rate = servo_rate(rate, cmd.rate_cmd, sc, dt);
    // A state that is no longer finite ends the run before it reaches the samples or the statistics.
    if (!x.theta.allFinite() || !x.omega.allFinite() || !x.q.allFinite() || !cmd.rate_cmd.allFinite() ||
        !std::isfinite(cmd.det)) {
      out.diverged = true;
      break;
    }
    q_last = x.q;
    const double track = attitude_error_angle(q_ref, x.q), to_target = attitude_error_angle(q_target, x.q);
    monitor.record(t, cmd.det, track, to_target, rate, k == steps);
    if (k % every == 0 || k == steps)
      out.samples.push_back(
          {t, x.theta, cmd.rate_cmd, rate, x.q, q_ref, track * 180.0 / std::numbers::pi, x.omega, w_ref, cmd.det});
    if (track > std::numbers::pi / 2) {
      out.diverged = true;
      break;
    }
    if (k == steps) break;
    plant.rk4_step(x, rate, dt);
  }
  out.final_attitude_error_rad = attitude_error_angle(q_target, q_last);
  if (!std::isfinite(out.min_det_AAT)) out.min_det_AAT = 0.0;  // no step was recorded
  return out;
}

}  // namespace cmgatlas
