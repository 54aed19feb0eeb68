#include <algorithm>
#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include "cmg/roof_array.h"
#include "maneuver/approximate.h"
#include "maneuver/drive_time.h"
#include "maneuver/trajectory.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

TEST_CASE("The Section 4.4 profile starts and ends at θ0, holds θc, and respects the rate and acceleration bounds") {
  const Spacecraft sc = test::table2_spacecraft();
  const ManeuverPlanner planner(sc, ApproximateOptions{});
  for (int k = 0; k < 60; ++k) {
    const Eigen::Vector3d axis = test::random_unit_vector();
    const ManeuverEstimate e = planner.estimate(axis, test::uniform(2, 120) * kDeg);
    REQUIRE(e.status == EstimateStatus::kOk);
    const ApproximateTrajectory tr(sc, e);
    CHECK((tr.theta_rad(0.0) - sc.theta0_rad).norm() < 1e-12);
    CHECK((tr.theta_rad(e.T_gimbal_s) - e.theta_c_rad).norm() < 1e-9);
    CHECK((tr.theta_rad(e.T_gimbal_s + 0.5 * e.T_c_s) - e.theta_c_rad).norm() < 1e-9);
    CHECK((tr.theta_rad(e.T_s) - sc.theta0_rad).norm() < 1e-9);
    CHECK(tr.theta_rate_rad_s(e.T_s).norm() < 1e-9);
    const int n = 2000;
    double worst_fd = 0.0;
    for (int i = 1; i < n; ++i) {
      const double t = e.T_s * i / n, h = 1e-6;
      const Vector4d rate = tr.theta_rate_rad_s(t), accel = tr.theta_accel_rad_s2(t);
      REQUIRE(rate.cwiseAbs().maxCoeff() <= sc.gimbal_rate_max_rad_s * (1 + 1e-12));
      REQUIRE(accel.cwiseAbs().maxCoeff() <= sc.gimbal_accel_max_rad_s2 * (1 + 1e-12));
      const Vector4d fd = (tr.theta_rad(t + h) - tr.theta_rad(t - h)) / (2 * h);
      worst_fd = std::max(worst_fd, (fd - rate).cwiseAbs().maxCoeff());
    }
    CHECK(worst_fd < 1e-5);  // θ̇ is the derivative of θ
    // The governing gimbal uses its bounds: the profile is time-optimal for the largest travel (Eq. 35).
    double peak_accel = 0.0;
    for (int i = 0; i < n; ++i)
      peak_accel = std::max(peak_accel, tr.theta_accel_rad_s2(e.T_gimbal_s * i / n).cwiseAbs().maxCoeff());
    CHECK(peak_accel == doctest::Approx(sc.gimbal_accel_max_rad_s2).epsilon(1e-9));
  }
}

TEST_CASE("During the coast the body turns about α̂ at ω_c (Eq. 32, Eq. 52)") {
  const Spacecraft sc = test::table2_spacecraft();
  const Eigen::Vector3d axis = Eigen::Vector3d(0.2, 0.5, -0.8).normalized();
  const ManeuverEstimate e = approximate_minimum_time(sc, axis, 60 * kDeg);
  const ApproximateTrajectory tr(sc, e);
  const Eigen::Vector3d w = tr.omega_rad_s(e.T_gimbal_s + 0.5 * e.T_c_s);
  CHECK((w - e.omega_c_rad_s * axis).norm() < 1e-9);
}

TEST_CASE("The attitude integration has converged, and the approximate trajectory misses q_f by a few degrees") {
  const Spacecraft sc = test::table2_spacecraft();
  const ManeuverEstimate e = approximate_minimum_time(sc, Eigen::Vector3d::UnitZ(), 30 * kDeg);
  const ApproximateTrajectory tr(sc, e);
  const Quaternion coarse = integrate_attitude(tr, 0.02, 4), fine = integrate_attitude(tr, 0.0005, 16);
  CHECK(attitude_error_angle(coarse, fine) < 1e-8);
  const double err_deg = approximate_final_attitude_error(sc, e) / kDeg;
  MESSAGE("final attitude error about z, 30 deg: " << err_deg << " deg");
  CHECK(err_deg > 0.1);  // the approximation of Eq. 31 does not land exactly (why Section 5 modifies it)
  CHECK(err_deg < 10.0);
  // The recorded history ends where the integration does, and the rotation angle from the start grows steadily:
  // about z the spacecraft turns one way throughout (ω = -J⁻¹ h_cmg keeps its sign along z).
  AttitudeHistory hist;
  const Quaternion end = integrate_attitude(tr, 0.01, 4, &hist);
  CHECK(hist.t_s.back() == doctest::Approx(e.T_s));
  CHECK(attitude_error_angle(hist.q.back(), end) < 1e-12);
  CHECK(attitude_error_angle(hist.q.back(), fine) < 1e-6);
  for (size_t k = 1; k < hist.q.size(); ++k) {
    const double before = attitude_error_angle(hist.q[k - 1], Quaternion(0, 0, 0, 1));
    const double now = attitude_error_angle(hist.q[k], Quaternion(0, 0, 0, 1));
    REQUIRE(now >= before - 1e-12);
  }
  CHECK(attitude_error_angle(hist.q.back(), Quaternion(0, 0, 0, 1)) / kDeg ==
        doctest::Approx(30.0).epsilon(err_deg / 30.0));
}

TEST_CASE("The final attitude from Magnus steps over the drive alone matches a fine RK4 over the whole maneuver") {
  // A spacecraft other than the paper's (off-diagonal inertia, a round hw), axes off the principal ones, angles from
  // 5° to 180°. The return phase is not integrated but taken from the drive's steps in reverse order with the sign
  // of the commutator flipped; a wrong sign, a wrong order or a missing coast misses by far more than the bound.
  Spacecraft sc = test::table2_spacecraft();
  sc.J_kgm2 << 1.2, 0.1, 0.0, 0.1, 1.0, 0.05, 0.0, 0.05, 1.4;
  sc.hw_Nms = 0.02;
  sc.gimbal_accel_max_rad_s2 = 3.0;
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(0.3, -0.5, 0.8),
                                      Eigen::Vector3d(1, 0.2, 0), Eigen::Vector3d(0, 0, 1)}) {
    for (double angle_deg : {5.0, 30.0, 90.0, 180.0}) {
      const ManeuverEstimate e = approximate_minimum_time(sc, axis, angle_deg * kDeg);
      REQUIRE(e.status == EstimateStatus::kOk);
      const ApproximateTrajectory tr(sc, e);
      const Quaternion fine = integrate_attitude(tr, 0.0005, 16);
      CAPTURE(angle_deg);
      CHECK(attitude_error_angle(final_attitude(tr, 0.1, 1), fine) / kDeg < 1e-5);
      CHECK(attitude_error_angle(final_attitude(tr, 0.01, 1), fine) / kDeg < 1e-9);  // fourth order
    }
  }
}

TEST_CASE("The Section 4.4 profile for 3 to 8 CMGs: one profile per CMG, θ0 → θc → θ0 within the bounds") {
  // Random arrays (the profile needs no zero momentum) and a random coast state within ±3 rad of θ0: every CMG drives
  // in the common T_gimbal of the largest travel (Eq. 35), as for the roof.
  for (int n = 3; n <= 8; ++n) {
    CAPTURE(n);
    Spacecraft sc = test::table2_spacecraft();
    sc.J_kgm2 << 1.4, 0.1, 0.05, 0.1, 1.1, 0.0, 0.05, 0.0, 0.9;
    sc.hw_Nms = 0.02;
    sc.array = test::random_cmg_array(n);
    sc.theta0_rad = GimbalVector(n);
    ManeuverEstimate e;
    e.theta_c_rad = GimbalVector(n);
    for (int i = 0; i < n; ++i) {
      sc.theta0_rad[i] = test::uniform(-3.0, 3.0);
      e.theta_c_rad[i] = sc.theta0_rad[i] + test::uniform(-3.0, 3.0);
      e.gimbal_travel_rad = std::max(e.gimbal_travel_rad, std::abs(e.theta_c_rad[i] - sc.theta0_rad[i]));
    }
    e.status = EstimateStatus::kOk;
    e.T_gimbal_s = gimbal_drive_time(e.gimbal_travel_rad, sc.gimbal_rate_max_rad_s, sc.gimbal_accel_max_rad_s2);
    e.T_c_s = 1.5;
    e.T_s = 2 * e.T_gimbal_s + e.T_c_s;
    const ApproximateTrajectory tr(sc, e);
    REQUIRE(tr.size() == n);
    REQUIRE(tr.theta_rad(0.3).size() == n);
    CHECK((tr.theta_rad(0.0) - sc.theta0_rad).norm() < 1e-12);
    CHECK((tr.theta_rad(e.T_gimbal_s + 0.5 * e.T_c_s) - e.theta_c_rad).norm() < 1e-9);
    CHECK((tr.theta_rad(e.T_s) - sc.theta0_rad).norm() < 1e-9);
    double worst_fd = 0.0, peak_rate = 0.0;
    for (int k = 1; k < 1000; ++k) {
      const double t = e.T_s * k / 1000, h = 1e-6;
      const GimbalVector rate = tr.theta_rate_rad_s(t), accel = tr.theta_accel_rad_s2(t);
      REQUIRE(accel.size() == n);
      REQUIRE(accel.cwiseAbs().maxCoeff() <= sc.gimbal_accel_max_rad_s2 * (1 + 1e-12));
      peak_rate = std::max(peak_rate, rate.cwiseAbs().maxCoeff());
      worst_fd =
          std::max(worst_fd, ((tr.theta_rad(t + h) - tr.theta_rad(t - h)) / (2 * h) - rate).cwiseAbs().maxCoeff());
    }
    CHECK(worst_fd < 1e-5);
    CHECK(peak_rate <= sc.gimbal_rate_max_rad_s * (1 + 1e-12));
    // The body rate of zero total momentum (Eq. 52), for the array's n CMGs.
    const double t = 0.4 * e.T_gimbal_s;
    CHECK((sc.J_kgm2 * tr.omega_rad_s(t) + cmg_momentum(sc, tr.theta_rad(t), sc.hw_Nms)).norm() < 1e-15);
    // Each CMG switches at its own times: every jump of some CMG's acceleration lies at a breakpoint.
    const std::vector<double> b = tr.breakpoints_s();
    const double step = e.T_s / 4000;
    for (int k = 1; k < 4000; ++k) {
      const double t0 = step * (k - 0.5), t1 = step * (k + 0.5);
      if (tr.theta_accel_rad_s2(t0) == tr.theta_accel_rad_s2(t1)) continue;
      CHECK(std::any_of(b.begin(), b.end(), [&](double x) { return x >= t0 && x <= t1; }));
    }
  }
}
