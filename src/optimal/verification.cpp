// The independent verification of a solved trajectory (Verification) and its pass/fail judgement.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "cmg/attitude.h"
#include "cmg/roof_array.h"
#include "optimal/time_optimal.h"

namespace cmgatlas {
namespace {

// One Dormand–Prince 5(4) integration of q̇ = ½ Ω(ω(θ(t))) q over [0, len] with θ(t) given; adaptive steps.
template <typename OmegaFn>
Eigen::Vector4d dopri5(const OmegaFn& omega, Eigen::Vector4d q, double len, double tol) {
  static const double c[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
  static const double a[7][6] = {{0},
                                 {1.0 / 5},
                                 {3.0 / 40, 9.0 / 40},
                                 {44.0 / 45, -56.0 / 15, 32.0 / 9},
                                 {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
                                 {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
                                 {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
  static const double b5[7] = {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84, 0};
  static const double b4[7] = {5179.0 / 57600, 0,       7571.0 / 16695, 393.0 / 640, -92097.0 / 339200,
                               187.0 / 2100,   1.0 / 40};
  auto f = [&](double t, const Eigen::Vector4d& x) { return quaternion_rate(x, omega(t)); };
  double t = 0.0, h = std::min(len, 0.01);
  while (t < len) {
    h = std::min(h, len - t);
    Eigen::Vector4d k[7];
    for (int s = 0; s < 7; ++s) {
      Eigen::Vector4d y = q;
      for (int j = 0; j < s; ++j) y += h * a[s][j] * k[j];
      k[s] = f(t + c[s] * h, y);
    }
    Eigen::Vector4d y5 = q, y4 = q;
    for (int s = 0; s < 7; ++s) y5 += h * b5[s] * k[s], y4 += h * b4[s] * k[s];
    const double err = (y5 - y4).cwiseAbs().maxCoeff() / (tol * (1.0 + q.cwiseAbs().maxCoeff()));
    if (err <= 1.0) {
      t += h;
      q = y5;
    }
    h *= std::clamp(0.9 * std::pow(std::max(err, 1e-10), -0.2), 0.2, 5.0);
  }
  return q;
}

}  // namespace

Eigen::Vector3d eigen_axis_momentum_direction(const Spacecraft& sc, const Eigen::Vector3d& axis) {
  return (sc.J_kgm2 * axis.normalized()).normalized();
}

double off_axis_momentum(const Spacecraft& sc, GimbalAngles theta_rad, const Eigen::Vector3d& e) {
  const Eigen::Vector3d h0 = cmg_momentum(sc, theta_rad, 1.0);
  return (h0 - h0.dot(e) * e).norm();
}

Verification verify_trajectory(const Spacecraft& sc, const Eigen::Vector3d& axis, double angle,
                               const OptimalTrajectory& tr, FinalGimbals final_gimbals) {
  Verification v;
  const int n = static_cast<int>(tr.accel_rad_s2.size());
  const double h = tr.T_s / n;
  const Eigen::Matrix3d J_inv = sc.J_kgm2.inverse();
  // Only the control is taken from the solution; the states are propagated from the initial state.
  GimbalVector th = sc.theta0_rad, rt = GimbalVector::Zero(sc.array.size()), point;
  Eigen::Vector4d q(0, 0, 0, 1);
  const Eigen::Vector3d e = eigen_axis_momentum_direction(sc, axis);
  for (int k = 0; k < n; ++k) {
    const GimbalVector& u = tr.accel_rad_s2[k];
    for (int s = 1; s <= 8; ++s) {
      const double tau = s * h / 8.0;
      point = th + tau * rt + 0.5 * tau * tau * u;
      v.max_off_axis_momentum = std::max(v.max_off_axis_momentum, off_axis_momentum(sc, point, e));
    }
    v.max_bound_violation = std::max(v.max_bound_violation, (u.cwiseAbs().maxCoeff() - sc.gimbal_accel_max_rad_s2) /
                                                                std::max(1.0, sc.gimbal_accel_max_rad_s2));
    auto omega = [&](double tau) {
      point = th + tau * rt + 0.5 * tau * tau * u;
      return Eigen::Vector3d(-J_inv * cmg_momentum(sc, point, sc.hw_Nms));
    };
    q = dopri5(omega, q, h, 1e-12);
    q.normalize();
    th += h * rt + 0.5 * h * h * u;
    rt += h * u;
    // θ̇ is linear on the segment, so its extremes are at the nodes.
    v.max_bound_violation = std::max(v.max_bound_violation, (rt.cwiseAbs().maxCoeff() - sc.gimbal_rate_max_rad_s) /
                                                                std::max(1.0, sc.gimbal_rate_max_rad_s));
  }
  v.max_bound_violation = std::max(0.0, v.max_bound_violation);
  v.final_attitude_error_rad = attitude_error_angle(quaternion_from_axis_angle(axis, angle), q);
  v.final_momentum_Nms = cmg_momentum(sc, th, sc.hw_Nms).norm();
  v.final_rate_rad_s = rt.cwiseAbs().maxCoeff();
  if (final_gimbals == FinalGimbals::kInitial) {
    for (int i = 0; i < th.size(); ++i)
      v.final_gimbal_error_rad = std::max(v.final_gimbal_error_rad, std::abs(wrap_angle(th[i] - sc.theta0_rad[i])));
  }
  return v;
}

VerificationCheck check_verification(const Verification& v, const OptimalOptions& o, double hw, FinalGimbals fg,
                                     double rate_max) {
  constexpr double kDeg = 180.0 / 3.141592653589793;
  auto fmt = [](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", x);
    return std::string(b);
  };
  using F = VerificationFailure;
  if (!(v.final_attitude_error_rad <= o.attitude_tolerance_rad))
    return {F::kAttitude, "final attitude error " + fmt(v.final_attitude_error_rad * kDeg) + " deg > " +
                              fmt(o.attitude_tolerance_rad * kDeg)};
  if (!(v.max_bound_violation <= o.bound_tolerance))
    return {F::kBounds, "bound violation " + fmt(v.max_bound_violation) + " > " + fmt(o.bound_tolerance)};
  const double rate_tolerance = o.final_rate_tolerance_rad_s * std::max(1.0, rate_max);
  if (!(v.final_rate_rad_s <= rate_tolerance))
    return {F::kFinalRate, "final gimbal rate " + fmt(v.final_rate_rad_s) + " rad/s > " + fmt(rate_tolerance)};
  const double momentum_tolerance = o.final_momentum_tolerance * 4.0 * hw;
  if (!(v.final_momentum_Nms <= momentum_tolerance))
    return {F::kFinalMomentum, "final momentum " + fmt(v.final_momentum_Nms) + " Nms > " + fmt(momentum_tolerance)};
  if (fg == FinalGimbals::kInitial && !(v.final_gimbal_error_rad <= o.final_gimbal_tolerance_rad))
    return {F::kFinalGimbals, "final gimbals " + fmt(v.final_gimbal_error_rad) + " rad from theta0 > " +
                                  fmt(o.final_gimbal_tolerance_rad)};
  return {};
}

}  // namespace cmgatlas
