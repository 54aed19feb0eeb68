#include "control/attitude_control.h"

#include <algorithm>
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

}  // namespace

Eigen::Matrix<double, 4, 3> singularity_robust_inverse(const Matrix34d& A, double epsilon) {
  const Eigen::Matrix3d M = A * A.transpose();
  return A.transpose() * adjugate(M) / std::max(M.determinant(), epsilon);  // Eq. 55
}

ControlResult simulate_attitude_control(const Spacecraft& sc, const Eigen::Matrix3d& J_r, const ReferenceSamples& ref,
                                        const Quaternion& q_target, const ControlOptions& opt, const Quaternion& q0) {
  ControlResult out;
  const double hw = sc.hw_Nms, dt = opt.dt_s;
  const Eigen::Matrix3d J_r_inv = J_r.inverse();
  PlantState x{sc.theta0_rad, Eigen::Vector3d::Zero(), q0.normalized()};
  Vector4d rate = Vector4d::Zero();  // applied gimbal rate, held over each step
  const double t_end = ref.duration_s() + opt.settle_s;
  const int steps = static_cast<int>(std::ceil(t_end / dt));
  auto deriv = [&](const PlantState& s, const Vector4d& th_dot) {
    PlantState d;
    d.theta = th_dot;
    const Eigen::Vector3d h = cmg_momentum(s.theta, hw);
    d.omega = J_r_inv * (-hw * cmg_jacobian(s.theta) * th_dot - s.omega.cross(J_r * s.omega + h));  // Eq. 3, Eq. 8
    d.q = quaternion_rate(s.q, s.omega);                                                            // Eq. 5
    return d;
  };
  auto axpy = [](const PlantState& a, double h, const PlantState& d) {
    return PlantState{a.theta + h * d.theta, a.omega + h * d.omega, a.q + h * d.q};
  };
  bool in_singular = false;
  double singular_start = 0.0;
  out.min_det_AAT = INFINITY;
  const double settle_tol = 0.01 * std::numbers::pi / 180.0;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * dt;
    Vector4d th_ref, rate_ref;
    Quaternion q_ref;
    Eigen::Vector3d w_ref;
    ref.at(t, th_ref, rate_ref, q_ref, w_ref);
    Quaternion q_e = quaternion_multiply(quaternion_conjugate(q_ref), x.q);  // body-frame attitude error
    if (q_e[3] < 0.0) q_e = -q_e;
    const Eigen::Vector3d w_e = x.omega - w_ref;
    const Eigen::Vector3d pd = opt.kp_Nm * q_e.head<3>() + opt.kd_Nms_rad * w_e;
    const Eigen::Vector3d tau_c = opt.printed_sign ? Eigen::Vector3d(pd) : Eigen::Vector3d(-pd);  // Eq. 53 (corrected)
    const Matrix34d A = cmg_jacobian(x.theta);
    const double det = (A * A.transpose()).determinant();
    const Vector4d rate_cmd = rate_ref - singularity_robust_inverse(A, opt.epsilon) * tau_c / hw;  // Eq. 54
    // Gimbal servo: the applied rate follows the command within θ̈max and θ̇max.
    rate += (rate_cmd - rate).cwiseMax(-sc.gimbal_accel_max_rad_s2 * dt).cwiseMin(sc.gimbal_accel_max_rad_s2 * dt);
    rate = rate.cwiseMax(-sc.gimbal_rate_max_rad_s).cwiseMin(sc.gimbal_rate_max_rad_s);

    const double track = attitude_error_angle(q_ref, x.q), to_target = attitude_error_angle(q_target, x.q);
    out.max_tracking_error_rad = std::max(out.max_tracking_error_rad, track);
    out.max_gimbal_rate_rad_s = std::max(out.max_gimbal_rate_rad_s, rate.cwiseAbs().maxCoeff());
    if (det < out.min_det_AAT) out.min_det_AAT = det, out.t_min_det_s = t;
    if (det < opt.singular_threshold && !in_singular) in_singular = true, singular_start = t;
    if ((det >= opt.singular_threshold || k == steps) && in_singular) {
      in_singular = false;
      out.singular_intervals_s.emplace_back(singular_start, t);
    }
    if (to_target <= settle_tol) {
      if (!out.settled_at_s) out.settled_at_s = t;
    } else {
      out.settled_at_s.reset();
    }
    if (k % std::max(1, opt.record_every) == 0 || k == steps)
      out.samples.push_back({t, x.theta, rate_cmd, rate, x.q, q_ref, track * 180.0 / std::numbers::pi, x.omega, w_ref, det});
    if (track > std::numbers::pi / 2 || !x.q.allFinite()) {
      out.diverged = true;
      break;
    }
    if (k == steps) break;
    const PlantState k1 = deriv(x, rate), k2 = deriv(axpy(x, 0.5 * dt, k1), rate), k3 = deriv(axpy(x, 0.5 * dt, k2), rate),
                     k4 = deriv(axpy(x, dt, k3), rate);
    x.theta += dt / 6 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta);
    x.omega += dt / 6 * (k1.omega + 2 * k2.omega + 2 * k3.omega + k4.omega);
    x.q += dt / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q);
    x.q.normalize();
  }
  out.final_attitude_error_rad = attitude_error_angle(q_target, x.q);
  return out;
}

}  // namespace cmgatlas
