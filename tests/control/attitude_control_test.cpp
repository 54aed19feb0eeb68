#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include "cmg/roof_array.h"
#include "control/attitude_control.h"
#include "maneuver/approximate.h"
#include "maneuver/trajectory.h"
#include "optimal/trajectory_modification.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::Matrix3d J_actual(const Spacecraft& sc) {  // Eq. 58
  return sc.J_kgm2 + (Eigen::Matrix3d() << 0.03, 0.01, 0.02, 0.01, 0.03, 0.01, 0.02, 0.01, 0.03).finished();
}

// Hold the identity attitude with the gimbals at θ0.
ReferenceSamples hold(const Spacecraft& sc) {
  ReferenceSamples r;
  for (double t : {0.0, 1.0}) {
    r.t_s.push_back(t);
    r.theta_rad.push_back(sc.theta0_rad);
    r.rate_rad_s.push_back(Vector4d::Zero());
    r.q.push_back(Quaternion(0, 0, 0, 1));
    r.omega_rad_s.push_back(Eigen::Vector3d::Zero());
  }
  return r;
}

}  // namespace

TEST_CASE("A# (Eq. 55) is the pseudo-inverse away from singularity and stays bounded at it") {
  const Vector4d th = Vector4d(30, -30, 30, -30) * kDeg;
  const Matrix34d A = cmg_jacobian(th);
  CHECK((A * singularity_robust_inverse(A, 1e-6) - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  const Matrix34d S = cmg_jacobian(Vector4d(0.3, 0.4, std::numbers::pi - 0.3, std::numbers::pi - 0.4));  // Eq. 25
  CHECK(singularity_robust_inverse(S, 0.05).norm() < 100.0);
}

TEST_CASE("Regulation from a small error converges for several axes (corrected sign of Eq. 53)") {
  const Spacecraft sc = test::table5_spacecraft();
  ControlOptions o;
  o.settle_s = 15.0;
  for (const Eigen::Vector3d& axis :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, -2, 0.5)}) {
    const Quaternion q0 = quaternion_from_axis_angle(axis, 1.0 * kDeg);
    const ControlResult r = simulate_attitude_control(sc, J_actual(sc), hold(sc), Quaternion(0, 0, 0, 1), o, q0);
    CAPTURE(axis.transpose());
    CHECK_FALSE(r.diverged);
    CHECK(r.final_attitude_error_rad / kDeg < 1e-3);  // from 1°, time constant ~1.8 s (V(q_e) ≈ φ/2)
  }
}

TEST_CASE("Eq. 53 with its printed sign is positive feedback: the same regulation diverges") {
  const Spacecraft sc = test::table5_spacecraft();
  ControlOptions o;
  o.settle_s = 15.0;
  o.printed_sign = true;
  const Quaternion q0 = quaternion_from_axis_angle(Eigen::Vector3d(0, 0, 1), 1.0 * kDeg);
  const ControlResult r = simulate_attitude_control(sc, J_actual(sc), hold(sc), Quaternion(0, 0, 0, 1), o, q0);
  CHECK((r.diverged || r.final_attitude_error_rad > 10 * kDeg));
}

TEST_CASE(
    "Table 5: tracking the modified reference reaches the target within 0.01° in 5 s, through a near-singular state") {
  const Spacecraft sc = test::table5_spacecraft();
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  const double angle = 30 * kDeg;
  const Quaternion q_f = quaternion_from_axis_angle(axis, angle);
  ControlOptions o;
  o.settle_s = 15.0;  // long enough that settling within 5 s of the reference's end is a finding, not the run's length
  const ModifiedTrajectory m = modify_trajectory(sc, axis, angle);
  REQUIRE(m.status == OptimalStatus::kOk);
  const ReferenceSamples ref = sample_reference(sc, m.trajectory, o.dt_s);
  const ControlResult mod = simulate_attitude_control(sc, J_actual(sc), ref, q_f, o);
  MESSAGE("modified: final " << mod.final_attitude_error_rad / kDeg << " deg, max tracking "
                             << mod.max_tracking_error_rad / kDeg << " deg, min det " << mod.min_det_AAT << " at "
                             << mod.t_min_det_s << " s");
  CHECK_FALSE(mod.diverged);
  CHECK(mod.final_attitude_error_rad / kDeg <= 0.01);
  REQUIRE(mod.settled_at_s.has_value());
  CHECK(*mod.settled_at_s <= ref.duration_s() + 5.0);
  CHECK_FALSE(mod.singular_intervals_s.empty());
  CHECK(mod.min_det_AAT < o.singular_threshold);
  // No external torque (Eq. 3): the total momentum J_r ω + h_cmg(θ) stays zero along the whole run.
  double worst_momentum = 0.0;
  for (const ControlSample& s : mod.samples)
    worst_momentum =
        std::max(worst_momentum, (J_actual(sc) * s.omega_rad_s + cmg_momentum(s.theta_rad, sc.hw_Nms)).norm());
  CHECK(worst_momentum < 1e-6 * sc.hw_Nms);
  // The approximate reference misses q_f by degrees, and so does the spacecraft that follows it.
  const ManeuverEstimate e = approximate_minimum_time(sc, axis, angle);
  const ControlResult app =
      simulate_attitude_control(sc, J_actual(sc), sample_reference(sc, ApproximateTrajectory(sc, e), o.dt_s), q_f, o);
  MESSAGE("approximate: final " << app.final_attitude_error_rad / kDeg << " deg");
  CHECK(mod.final_attitude_error_rad < app.final_attitude_error_rad);
  CHECK(app.final_attitude_error_rad / kDeg > 0.5);
}

TEST_CASE("The simulation keeps one sample per record_every steps and nothing non-finite") {
  const Spacecraft sc = test::table5_spacecraft();
  const Quaternion q0 = quaternion_from_axis_angle(Eigen::Vector3d(1, 0, 0), 2.0 * kDeg);
  ControlOptions o;
  o.settle_s = 2.0;  // with the 1 s hold: 3 s, 3000 steps of 1 ms and the state at t = 0
  for (int every : {1, 7, 10, 1000, 5000}) {
    CAPTURE(every);
    o.record_every = every;
    const ControlResult r = simulate_attitude_control(sc, J_actual(sc), hold(sc), Quaternion(0, 0, 0, 1), o, q0);
    const long long steps = simulation_steps(3.0, o);
    REQUIRE(steps == 3000);
    // Every multiple of `every` from 0 to 3000, and the last step when it is not one of them.
    const size_t expected = static_cast<size_t>(steps / every + 1 + (steps % every != 0));
    CHECK(r.samples.size() == expected);
    CHECK(r.samples.back().t_s == doctest::Approx(3.0));
    for (size_t i = 1; i + 1 < r.samples.size(); ++i)
      CHECK(r.samples[i].t_s - r.samples[i - 1].t_s == doctest::Approx(every * o.dt_s));
  }
  // A plant far beyond what the step resolves (an actual inertia of 1e-300 kg·m²): its body rate overflows within a
  // few steps. The run stops as diverged with every recorded value, and the final error, finite.
  o.record_every = 1;
  const ControlResult r =
      simulate_attitude_control(sc, 1e-300 * Eigen::Matrix3d::Identity(), hold(sc), Quaternion(0, 0, 0, 1), o, q0);
  CHECK(r.diverged);
  CHECK(std::isfinite(r.final_attitude_error_rad));
  CHECK(std::isfinite(r.max_tracking_error_rad));
  CHECK(std::isfinite(r.min_det_AAT));
  for (const ControlSample& s : r.samples) {
    CHECK(s.theta_rad.allFinite());
    CHECK(s.omega_rad_s.allFinite());
    CHECK(s.q.allFinite());
    CHECK(s.rate_cmd_rad_s.allFinite());
    CHECK(std::isfinite(s.det_AAT));
  }
}
