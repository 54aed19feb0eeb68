#include "optimal/rest_to_rest_estimate.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "cmg/roof_array.h"
#include "maneuver/drive_time.h"

namespace cmgatlas {
namespace {

// Continuation steps along the momentum line, Newton iterations per step, and the final residual |h0 - target| [-]
// to accept (h0 = h_cmg / hw): far below what the NLP's first guess needs, and cheap at these sizes.
constexpr int kLineSteps = 16;
constexpr int kNewtonIterations = 30;
constexpr double kResidual = 1e-10;
// Damping of the least-squares step Aᵀ (AAᵀ + λI)⁻¹ r near singular states [-].
constexpr double kDamping = 1e-10;

// The gimbal angles with h0(θ) = s h0_target at s = 1, followed from θ0 (h0 = 0) by continuation in s. A step that
// does not converge (a fold of the momentum map on the line: a singular state) is left to the next ones, which may
// land on another branch: any solution at s = 1 serves as a first guess.
std::optional<GimbalVector> angles_along_line(const Spacecraft& sc, const Eigen::Vector3d& h0_target) {
  GimbalVector theta = sc.theta0_rad;
  for (int step = 1; step <= kLineSteps; ++step) {
    const Eigen::Vector3d target = (static_cast<double>(step) / kLineSteps) * h0_target;
    Eigen::Vector3d r = target - cmg_momentum(sc, theta, 1.0);
    for (int it = 0; it < kNewtonIterations && r.norm() > kResidual; ++it) {
      const GimbalJacobian A = cmg_jacobian(sc, theta);
      const Eigen::Matrix3d AAt = A * A.transpose() + kDamping * Eigen::Matrix3d::Identity();
      const GimbalVector d = A.transpose() * AAt.ldlt().solve(r);
      double t = 1.0;  // halved until the residual falls
      for (int half = 0; half < 20; ++half, t *= 0.5) {
        const GimbalVector trial = theta + t * d;
        const Eigen::Vector3d r_trial = target - cmg_momentum(sc, trial, 1.0);
        if (r_trial.norm() < r.norm()) {
          theta = trial;
          r = r_trial;
          break;
        }
      }
    }
    if (step == kLineSteps && !(r.norm() <= kResidual)) return std::nullopt;
  }
  return theta;
}

}  // namespace

ManeuverEstimate rest_to_rest_estimate(const Spacecraft& sc, const Eigen::Vector3d& axis_in, double angle) {
  ManeuverEstimate best;
  const Eigen::Vector3d axis = axis_in.normalized();
  best.axis = axis;
  best.angle_rad = angle;
  best.theta_c_rad = sc.theta0_rad;
  if (!(angle > 0.0)) return best;
  const Eigen::Vector3d Ja = sc.J_kgm2 * axis;
  const Eigen::Vector3d e = -Ja.normalized();
  const EnvelopeRadius env = sc.array.envelope(e, sc.hw_Nms);
  for (double f : kRestToRestFractions) {
    const double h_mag = f * env.h_env_Nms;
    const std::optional<GimbalVector> theta_c = angles_along_line(sc, (h_mag / sc.hw_Nms) * e);
    if (!theta_c) continue;
    double travel = 0.0;
    for (int i = 0; i < theta_c->size(); ++i)
      travel = std::max(travel, std::abs(wrap_angle((*theta_c)[i] - sc.theta0_rad[i])));
    ManeuverEstimate c = best;
    c.status = EstimateStatus::kOk;
    c.h_mag_Nms = h_mag;
    c.h_env_Nms = env.h_env_Nms;
    c.envelope_type = env.type;
    c.omega_c_rad_s = h_mag / Ja.norm();                                                             // Eq. 32
    c.T_gimbal_s = gimbal_drive_time(travel, sc.gimbal_rate_max_rad_s, sc.gimbal_accel_max_rad_s2);  // Eq. 35
    c.T_c_s = angle / c.omega_c_rad_s - c.T_gimbal_s;                                                // Eq. 31
    c.T_s = c.T_gimbal_s + angle / c.omega_c_rad_s;                                                  // Eq. 33
    c.theta_c_rad = sc.theta0_rad;
    for (int i = 0; i < theta_c->size(); ++i) c.theta_c_rad[i] += wrap_angle((*theta_c)[i] - sc.theta0_rad[i]);
    c.gimbal_travel_rad = travel;
    if (c.T_c_s >= 0.0 && (best.status != EstimateStatus::kOk || c.T_s < best.T_s)) best = c;
  }
  return best;
}

ManeuverEstimate solver_estimate(const Spacecraft& sc, const Eigen::Vector3d& axis, double angle) {
  const ManeuverEstimate e = approximate_minimum_time(sc, axis, angle);
  if (e.status == EstimateStatus::kOk || sc.array.size() == 4) return e;
  return rest_to_rest_estimate(sc, axis, angle);
}

}  // namespace cmgatlas
