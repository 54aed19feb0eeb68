#include <algorithm>
#include <cmath>
#include <numbers>
#include <span>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "cmg/envelope.h"
#include "control/attitude_control.h"
#include "control/eigen_axis_slew.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The other spacecraft: a full inertia, hw = 0.02 N m s and the standard 4-CMG pyramid at θ0 = 0.
Spacecraft other_spacecraft() {
  Spacecraft sc;
  sc.J_kgm2 << 1.4, 0.1, 0.05, 0.1, 1.1, 0.0, 0.05, 0.0, 0.9;
  sc.hw_Nms = 0.02;
  sc.gimbal_rate_max_rad_s = 1.0;
  sc.gimbal_accel_max_rad_s2 = 2.0;
  sc.array = CmgArray::pyramid(54.74 * kDeg);
  sc.theta0_rad = GimbalVector::Zero(4);
  return sc;
}

// How the array's momentum h enters J ω̇ = τ - ω × (J ω + h): a rigid body (h = 0), or a CMG spacecraft from rest
// whose array holds the opposite of the body's momentum (h = -J ω, the gyroscopic term is zero).
enum class Momentum { kRigidBody, kCmgFromRest };

struct SlewRun {
  double settle_s = -1.0;  // last time the error was above 0.01°, plus one step; -1: never settled
  double final_error_deg = 0.0;
  double peak_rate_rad_s = 0.0;           // max |ω|
  double peak_torque_saturated_Nm = 0.0;  // max |τ - ω × (J ω + h)| while the rate loop is saturated
  double peak_torque_Nm = 0.0;            // the same over the whole slew
  double peak_axis_deviation_deg = 0.0;   // max angle between the axis of q_e and ê, while |e| > 1e-3 |e(0)|
};

// A torque added to the law's until a time.
struct Disturbance {
  Eigen::Vector3d torque_Nm = Eigen::Vector3d::Zero();
  double until_s = 0.0;
};

struct RigidState {
  Quaternion q;
  Eigen::Vector3d omega;
};

// RK4 at dt of q̇ = ½ Ω(ω) q and J ω̇ = τ - ω × (J ω + h), the law's torque held over each step (the target
// at the identity, so q_e = q).
SlewRun simulate_slew(const EigenAxisSlew& law, const Eigen::Matrix3d& J, const Quaternion& q0, Momentum m,
                      double duration_s, const Disturbance& d = {}, double dt = 1e-3) {
  const Eigen::Matrix3d J_inv = J.inverse();
  auto h_of = [&](const Eigen::Vector3d& w) -> Eigen::Vector3d {
    return m == Momentum::kRigidBody ? Eigen::Vector3d::Zero() : Eigen::Vector3d(-J * w);
  };
  auto f = [&](const RigidState& s, const Eigen::Vector3d& tau) {
    return RigidState{quaternion_rate(s.q, s.omega), J_inv * (tau - s.omega.cross(J * s.omega + h_of(s.omega)))};
  };
  auto axpy = [](const RigidState& a, double h, const RigidState& d) {
    return RigidState{a.q + h * d.q, a.omega + h * d.omega};
  };
  const Eigen::Vector3d e_hat = law.axis();
  const double e0 = q0.head<3>().norm();
  SlewRun r;
  RigidState x{q0, Eigen::Vector3d::Zero()};
  const long steps = std::lround(duration_s / dt);
  for (long i = 0; i < steps; ++i) {
    const double err_deg = attitude_error_angle(x.q, Quaternion(0, 0, 0, 1)) / kDeg;
    if (err_deg > 0.01) r.settle_s = (i + 1) * dt;
    const Eigen::Vector3d h = h_of(x.omega);
    const Eigen::Vector3d tau = law(x.q, x.omega, h) + (i * dt < d.until_s ? d.torque_Nm : Eigen::Vector3d::Zero());
    const double accel_torque = (tau - x.omega.cross(J * x.omega + h)).norm();
    const Eigen::Vector3d e = (x.q(3) < 0 ? -1.0 : 1.0) * x.q.head<3>();
    if (std::abs(e_hat.dot(e + law.c() / law.k() * x.omega)) >= law.saturation_level()) {  // clamped along ê
      r.peak_torque_saturated_Nm = std::max(r.peak_torque_saturated_Nm, accel_torque);
    }
    r.peak_torque_Nm = std::max(r.peak_torque_Nm, accel_torque);
    r.peak_rate_rad_s = std::max(r.peak_rate_rad_s, x.omega.norm());
    if (e.norm() > 1e-2 * e0) {  // the axis of q_e up to its sign (it flips on an overshoot)
      const double perp = (e - e.dot(e_hat) * e_hat).norm() / e.norm();
      r.peak_axis_deviation_deg = std::max(r.peak_axis_deviation_deg, std::asin(std::min(perp, 1.0)) / kDeg);
    }
    const RigidState k1 = f(x, tau), k2 = f(axpy(x, 0.5 * dt, k1), tau), k3 = f(axpy(x, 0.5 * dt, k2), tau),
                     k4 = f(axpy(x, dt, k3), tau);
    x.q = (x.q + dt / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q)).normalized();
    x.omega += dt / 6 * (k1.omega + 2 * k2.omega + 2 * k3.omega + k4.omega);
  }
  r.final_error_deg = attitude_error_angle(x.q, Quaternion(0, 0, 0, 1)) / kDeg;
  return r;
}

// The least time of a rest-to-rest rotation by φ with |ω| ≤ ω_max and |ω̇| ≤ a_max about a fixed axis:
// bang-coast-bang φ/ω_max + ω_max/a_max when φ ≥ ω_max²/a_max, else bang-bang 2√(φ/a_max).
double bang_coast_bang_s(double phi_rad, const EigenAxisSlewLimits& l) {
  const double w = l.rate_max_rad_s, a = l.accel_max_rad_s2;
  return phi_rad >= w * w / a ? phi_rad / w + w / a : 2.0 * std::sqrt(phi_rad / a);
}

// The law with the CMG array in the loop, as simulate_attitude_control runs it: θ̇_c = -A# τ_c / hw (Eq. 54 without
// a reference, A# of Eq. 55 with ε = 0.05) scaled to the gimbal rate bound, the applied rate slewed at θ̈max, and
// J ω̇ = -hw A θ̇ - ω × (J ω + h) (Eq. 3), RK4 at 1 ms with the rate held. Returns the settle time (-1: never)
// and writes the final error.
double simulate_cmg_slew(const Spacecraft& sc, const EigenAxisSlew& law, const Quaternion& q0, double duration_s,
                         double* final_error_deg) {
  struct State {
    GimbalVector theta;
    Eigen::Vector3d omega;
    Quaternion q;
  };
  const double dt = 1e-3, hw = sc.hw_Nms;
  const Eigen::Matrix3d J = sc.J_kgm2, J_inv = J.inverse();
  auto f = [&](const State& s, const GimbalVector& rate) {
    const Eigen::Vector3d h = sc.array.momentum(s.theta, hw);
    const Eigen::Vector3d w_dot = J_inv * (-hw * sc.array.jacobian(s.theta) * rate - s.omega.cross(J * s.omega + h));
    return State{rate, w_dot, quaternion_rate(s.q, s.omega)};
  };
  auto axpy = [](const State& a, double h, const State& d) {
    return State{a.theta + h * d.theta, a.omega + h * d.omega, a.q + h * d.q};
  };
  State x{sc.theta0_rad, Eigen::Vector3d::Zero(), q0};
  GimbalVector rate = GimbalVector::Zero(sc.theta0_rad.size());
  double settle_s = -1.0;
  for (long i = 0; i < std::lround(duration_s / dt); ++i) {
    if (attitude_error_angle(x.q, Quaternion(0, 0, 0, 1)) / kDeg > 0.01) settle_s = (i + 1) * dt;
    const Eigen::Vector3d tau = law(x.q, x.omega, sc.array.momentum(x.theta, hw));
    GimbalVector cmd = -singularity_robust_inverse(sc.array.jacobian(x.theta), 0.05) * tau / hw;
    cmd *= std::min(1.0, sc.gimbal_rate_max_rad_s / cmd.cwiseAbs().maxCoeff());
    const double step = sc.gimbal_accel_max_rad_s2 * dt;
    rate += (cmd - rate).cwiseMax(-step).cwiseMin(step);
    const State k1 = f(x, rate), k2 = f(axpy(x, 0.5 * dt, k1), rate), k3 = f(axpy(x, 0.5 * dt, k2), rate),
                k4 = f(axpy(x, dt, k3), rate);
    x.theta += dt / 6 * (k1.theta + 2 * k2.theta + 2 * k3.theta + k4.theta);
    x.omega += dt / 6 * (k1.omega + 2 * k2.omega + 2 * k3.omega + k4.omega);
    x.q = (x.q + dt / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q)).normalized();
  }
  *final_error_deg = attitude_error_angle(x.q, Quaternion(0, 0, 0, 1)) / kDeg;
  return settle_s;
}
}  // namespace

TEST_CASE("eigen_axis_slew_limits scale with hw, the gimbal rate bound and J as derived") {
  for (const Spacecraft& sc : {test::table2_spacecraft(), other_spacecraft()}) {
    const Eigen::Vector3d axis(1.0, -2.0, 0.5);
    const EigenAxisSlewLimits l = eigen_axis_slew_limits(sc, sc.J_kgm2, axis);
    Spacecraft sc2 = sc;
    sc2.hw_Nms *= 2.0;
    const EigenAxisSlewLimits l_hw = eigen_axis_slew_limits(sc2, sc2.J_kgm2, axis);
    CHECK(l_hw.momentum_max_Nms == doctest::Approx(2.0 * l.momentum_max_Nms).epsilon(1e-9));
    CHECK(l_hw.rate_max_rad_s == doctest::Approx(2.0 * l.rate_max_rad_s).epsilon(1e-9));
    CHECK(l_hw.torque_max_Nm == doctest::Approx(2.0 * l.torque_max_Nm).epsilon(1e-9));
    CHECK(l_hw.accel_max_rad_s2 == doctest::Approx(2.0 * l.accel_max_rad_s2).epsilon(1e-9));
    Spacecraft sc3 = sc;
    sc3.gimbal_rate_max_rad_s *= 3.0;  // torque only
    const EigenAxisSlewLimits l_rate = eigen_axis_slew_limits(sc3, sc3.J_kgm2, axis);
    CHECK(l_rate.torque_max_Nm == doctest::Approx(3.0 * l.torque_max_Nm).epsilon(1e-9));
    CHECK(l_rate.momentum_max_Nms == doctest::Approx(l.momentum_max_Nms).epsilon(1e-12));
    // J scaled by 2: the same direction J ê, the same array limits, half the body rate and acceleration.
    const EigenAxisSlewLimits l_J = eigen_axis_slew_limits(sc, 2.0 * sc.J_kgm2, axis);
    CHECK(l_J.momentum_max_Nms == doctest::Approx(l.momentum_max_Nms).epsilon(1e-9));
    CHECK(l_J.torque_max_Nm == doctest::Approx(l.torque_max_Nm).epsilon(1e-9));
    CHECK(l_J.rate_max_rad_s == doctest::Approx(0.5 * l.rate_max_rad_s).epsilon(1e-9));
    CHECK(l_J.accel_max_rad_s2 == doctest::Approx(0.5 * l.accel_max_rad_s2).epsilon(1e-9));
    // The margin scales all four.
    const EigenAxisSlewLimits l_full = eigen_axis_slew_limits(sc, sc.J_kgm2, axis, 1.0);
    CHECK(l_full.momentum_max_Nms == doctest::Approx(l.momentum_max_Nms / kEigenAxisSlewMargin).epsilon(1e-9));
    CHECK(l_full.torque_max_Nm == doctest::Approx(l.torque_max_Nm / kEigenAxisSlewMargin).epsilon(1e-9));
  }
}

TEST_CASE("eigen_axis_slew_limits: the coast momentum is the envelope by the margin (roof, Table 1 set)") {
  const Spacecraft sc = test::table2_spacecraft();
  for (const Eigen::Vector3d& axis :
       {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(-0.3, 1, 0.2)}) {
    const EigenAxisSlewLimits l = eigen_axis_slew_limits(sc, sc.J_kgm2, axis, 1.0);
    const Eigen::Vector3d h_coast = -sc.J_kgm2 * (l.rate_max_rad_s * axis.normalized());  // h = -J ω
    CAPTURE(axis.transpose());
    CHECK(is_in_momentum_set(0.999 * h_coast, sc.hw_Nms));
    CHECK_FALSE(is_in_momentum_set(1.001 * h_coast, sc.hw_Nms));
  }
}

TEST_CASE("eigen_axis_slew_limits: the torque capacity is reached by gimbal rates within the bound") {
  // An independent check of hw θ̇max / ‖A⁺ d̂‖∞: the rates that give torque_max / margin along J ê at θ0 by
  // a complete orthogonal decomposition reach the gimbal rate bound and no more; 2% more torque breaks it.
  for (const Spacecraft& sc : {test::table2_spacecraft(), other_spacecraft()}) {
    const Eigen::Vector3d axis = Eigen::Vector3d(0.4, 1.0, -0.7).normalized();
    const EigenAxisSlewLimits l = eigen_axis_slew_limits(sc, sc.J_kgm2, axis, 1.0);
    const Eigen::MatrixXd A = cmg_jacobian(sc, sc.theta0_rad);
    const Eigen::Vector3d tau = l.torque_max_Nm * (sc.J_kgm2 * axis).normalized();
    const Eigen::VectorXd rates = A.completeOrthogonalDecomposition().solve(tau / sc.hw_Nms);
    CHECK((sc.hw_Nms * A * rates - tau).norm() < 1e-12 * tau.norm() + 1e-15);
    CHECK(rates.cwiseAbs().maxCoeff() == doctest::Approx(sc.gimbal_rate_max_rad_s).epsilon(1e-9));
  }
}

TEST_CASE("EigenAxisSlew: from rest it accelerates at a_max along the axis, coasts at the rate limit") {
  const Spacecraft sc = other_spacecraft();
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, 2.0, -1.0).normalized();
  const Quaternion q0 = quaternion_from_axis_angle(axis, 120 * kDeg);
  const EigenAxisSlewLimits l = eigen_axis_slew_limits(sc, sc.J_kgm2, axis);
  const EigenAxisSlew law(sc.J_kgm2, q0, l, {});
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  // At rest (ii): J⁻¹ τ = -c ω_c ê = -a_max ê for a 120° slew (coast at ω_max, c = a_max / ω_max).
  const Eigen::Vector3d acc0 = sc.J_kgm2.inverse() * law(q0, zero, zero);
  CHECK((acc0 + l.accel_max_rad_s2 * axis).norm() < 1e-12 * l.accel_max_rad_s2);
  CHECK(law.coast_rate_rad_s() == doctest::Approx(l.rate_max_rad_s).epsilon(1e-12));
  // At the coast rate (i), still far from the target: no acceleration; and the gyroscopic term of Eq. W1 is
  // ω × (Jω + h).
  const Eigen::Vector3d w_coast = -l.rate_max_rad_s * axis, h(0.01, -0.02, 0.005);
  const Eigen::Vector3d tau_coast = law(q0, w_coast, h);
  CHECK((tau_coast - w_coast.cross(sc.J_kgm2 * w_coast + h)).norm() < 1e-12 * l.torque_max_Nm);
  // Near the target (iii), the linear law J ω̇ = -J (2k e + 3c ω), with ωn = √k, ζ = 3c / (2ωn) = 0.9.
  const Quaternion q_small = quaternion_from_axis_angle(Eigen::Vector3d(0.2, -1, 0.4), 1e-4);
  const Eigen::Vector3d w_small(1e-6, -2e-6, 0.5e-6);
  const Eigen::Vector3d lin =
      -sc.J_kgm2 * (2 * law.k() * q_small.head<3>() + 3 * law.c() * w_small) + w_small.cross(sc.J_kgm2 * w_small);
  CHECK((law(q_small, w_small, zero) - lin).norm() < 1e-12 * lin.norm());
  CHECK(3 * law.c() / (2 * std::sqrt(law.k())) == doctest::Approx(0.9).epsilon(1e-12));
  // The error's sign: q and -q are one attitude.
  CHECK((law(-q_small, w_small, zero) - lin).norm() < 1e-12 * lin.norm());
}

TEST_CASE("EigenAxisSlew: 5, 30 and 120 deg slews stay on the eigen-axis within the limits and settle to 0.01 deg") {
  struct Case {
    std::string name;
    Spacecraft sc;
  };
  for (const Case& cs : {Case{"table2 roof", test::table2_spacecraft()}, Case{"other pyramid", other_spacecraft()}}) {
    const std::vector<Eigen::Vector3d> axes = {Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0, 1),
                                               Eigen::Vector3d(-1, 1, 0.5)};
    for (const Eigen::Vector3d& axis_raw : std::span(axes).first(test::kSanitized ? 1 : 3)) {
      for (double angle_deg : {5.0, 30.0, 120.0}) {
        for (Momentum m : {Momentum::kCmgFromRest, Momentum::kRigidBody}) {
          // The default gains on the CMG spacecraft, the paper's β = 4 on its body axes (Eq. W2) on the rigid body.
          EigenAxisSlewGains gains;
          if (m == Momentum::kRigidBody) {
            gains.rate_reach_factor = 4.0;
            gains.saturation_axes = SaturationAxes::kBodyAxes;
          }
          const Eigen::Vector3d axis = axis_raw.normalized();
          const Quaternion q0 = quaternion_from_axis_angle(axis, angle_deg * kDeg);
          const EigenAxisSlew law = eigen_axis_slew(cs.sc, cs.sc.J_kgm2, q0, gains);
          const EigenAxisSlewLimits l = eigen_axis_slew_limits(cs.sc, cs.sc.J_kgm2, axis);
          const double t_min = bang_coast_bang_s(angle_deg * kDeg, l);
          const SlewRun r = simulate_slew(law, cs.sc.J_kgm2, q0, m, 5.0 * t_min + 1.0);
          MESSAGE(cs.name << " axis " << axis_raw.transpose() << " " << angle_deg << " deg h " << static_cast<int>(m)
                          << " beta " << gains.rate_reach_factor << ": settle " << r.settle_s << " s, bang-coast-bang "
                          << t_min << " s, peak rate " << r.peak_rate_rad_s / l.rate_max_rad_s << " of max, torque "
                          << r.peak_torque_saturated_Nm / l.torque_max_Nm << " (saturated) "
                          << r.peak_torque_Nm / l.torque_max_Nm << " (all) of max, axis " << r.peak_axis_deviation_deg
                          << " deg");
          CHECK(r.final_error_deg < 0.01);
          CHECK(r.settle_s > 0.97 * t_min);  // no faster than the limits allow: they hold
          CHECK(r.settle_s < 3.0 * t_min);   // measured at most 2.2
          CHECK(r.peak_rate_rad_s < 1.01 * l.rate_max_rad_s);
          if (angle_deg == 120.0) CHECK(r.peak_rate_rad_s > 0.99 * l.rate_max_rad_s);  // it coasts at the limit
          CHECK(r.peak_torque_saturated_Nm < 1.001 * l.torque_max_Nm);                 // (ii): exact while saturated
          CHECK(r.peak_torque_Nm < 1.01 * l.torque_max_Nm);                            // (iii): to first order after
          CHECK(r.peak_axis_deviation_deg < 0.1);
        }
      }
    }
  }
}

TEST_CASE("EigenAxisSlew: the slew frame corrects an error off the axis that the body-axis levels leave") {
  // A slew about x: the paper's levels L_i = Λ |ê_i| are 0 on y and z, where only rate damping is left. A torque
  // pulse about y (10% of torque_max for 1 s) leaves an attitude error there that the body-axis law never removes.
  const Spacecraft sc = test::table2_spacecraft();
  const Quaternion q0 = quaternion_from_axis_angle(Eigen::Vector3d::UnitX(), 30 * kDeg);
  const EigenAxisSlewLimits l = eigen_axis_slew_limits(sc, sc.J_kgm2, Eigen::Vector3d::UnitX());
  const Disturbance pulse{Eigen::Vector3d(0, 0.1 * l.torque_max_Nm, 0), 1.0};
  const double T = 5.0 * bang_coast_bang_s(30 * kDeg, l);
  EigenAxisSlewGains body;
  body.saturation_axes = SaturationAxes::kBodyAxes;
  const SlewRun r_body =
      simulate_slew(EigenAxisSlew(sc.J_kgm2, q0, l, body), sc.J_kgm2, q0, Momentum::kCmgFromRest, T, pulse);
  const SlewRun r_frame =
      simulate_slew(EigenAxisSlew(sc.J_kgm2, q0, l, {}), sc.J_kgm2, q0, Momentum::kCmgFromRest, T, pulse);
  CAPTURE(r_body.final_error_deg);
  CAPTURE(r_frame.final_error_deg);
  CHECK(r_body.final_error_deg > 0.1);  // ∫∫ of the pulse / J_yy: 0.5 × 0.1 a_max-ish × 1 s², damped by c
  CHECK(r_frame.final_error_deg < 0.01);
  // Without the pulse the two laws are one on the eigen-axis (x ∥ ê clamps alike).
  const SlewRun a = simulate_slew(EigenAxisSlew(sc.J_kgm2, q0, l, body), sc.J_kgm2, q0, Momentum::kCmgFromRest, T);
  const SlewRun b = simulate_slew(EigenAxisSlew(sc.J_kgm2, q0, l, {}), sc.J_kgm2, q0, Momentum::kCmgFromRest, T);
  CHECK(a.settle_s == doctest::Approx(b.settle_s).epsilon(1e-9));
}

TEST_CASE("EigenAxisSlew with the CMG array in the loop settles on both spacecraft within 3 times the limits' time") {
  // The limits hold with the array's steering (a cmd rate over the bound is scaled, the torque lags the gimbal
  // ramp): measured 1.2 to 2.7 times the bang-coast-bang time, the slowest about the roof's z axis, through
  // singular states (det(AAᵀ) → 0).
  for (const Spacecraft& sc : {test::table2_spacecraft(), other_spacecraft()}) {
    for (const Eigen::Vector3d& axis :
         {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 2, 3).normalized()}) {
      for (double angle_deg : {5.0, 30.0}) {
        const Quaternion q0 = quaternion_from_axis_angle(axis, angle_deg * kDeg);
        const double t_min = bang_coast_bang_s(angle_deg * kDeg, eigen_axis_slew_limits(sc, sc.J_kgm2, axis));
        double final_deg = 0.0;
        const double settle_s =
            simulate_cmg_slew(sc, eigen_axis_slew(sc, sc.J_kgm2, q0), q0, 3.0 * t_min + 1.0, &final_deg);
        CAPTURE(axis.transpose());
        CAPTURE(angle_deg);
        CAPTURE(t_min);
        CHECK(final_deg < 0.01);
        CHECK(settle_s > 0.97 * t_min);
        CHECK(settle_s < 3.0 * t_min);
      }
    }
  }
}

TEST_CASE("EigenAxisSlew: without a slew the linear law holds the attitude") {
  const Spacecraft sc = test::table2_spacecraft();
  const EigenAxisSlew law = eigen_axis_slew(sc, sc.J_kgm2, Quaternion(0, 0, 0, 1));
  CHECK(law.axis().norm() == 0.0);
  CHECK(law(Quaternion(0, 0, 0, 1), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()).norm() == 0.0);
  // A small offset (not a planned slew: L = ∞) decays at the capped bandwidth, 2 rad/s at ζ = 0.9.
  const Quaternion q_off = quaternion_from_axis_angle(Eigen::Vector3d(1, 1, 0), 0.05 * kDeg);
  const SlewRun r = simulate_slew(law, sc.J_kgm2, q_off, Momentum::kRigidBody, 10.0);
  CHECK(r.final_error_deg < 1e-4);
  CHECK(r.settle_s > 0.0);
  CHECK(r.settle_s < 5.0);
}

TEST_CASE("EigenAxisSlew and its limits reject bad input naming the quantity") {
  const Spacecraft sc = test::table2_spacecraft();
  const Eigen::Vector3d x(1, 0, 0);
  CHECK(test::input_error_of([&] { eigen_axis_slew_limits(sc, sc.J_kgm2, x, 0.0); }) ==
        "margin = 0: must be in (0, 1]");
  CHECK(test::input_error_of([&] { eigen_axis_slew_limits(sc, sc.J_kgm2, Eigen::Vector3d::Zero()); }) ==
        "axis: must be non-zero");
  Eigen::Matrix3d J_bad = sc.J_kgm2;
  J_bad(2, 2) = -1.0;
  CHECK(test::input_error_of([&] { eigen_axis_slew_limits(sc, J_bad, x); }) ==
        "J_kgm2: must be symmetric positive definite");
  Spacecraft singular = sc;
  singular.theta0_rad = Eigen::Vector4d(0.3, 0.4, std::numbers::pi - 0.3, std::numbers::pi - 0.4);  // Eq. 25
  CHECK(test::input_error_of([&] { eigen_axis_slew_limits(singular, sc.J_kgm2, x); }).rfind("theta0_rad: det", 0) == 0);
  EigenAxisSlewLimits l = eigen_axis_slew_limits(sc, sc.J_kgm2, x);
  l.rate_max_rad_s = -1.0;
  CHECK(test::input_error_of([&] { EigenAxisSlew(sc.J_kgm2, Quaternion(0, 0, 0, 1), l, {}); }) ==
        "rate_max_rad_s = -1: must be > 0");
  EigenAxisSlewGains g;
  g.damping = 0.0;
  CHECK(test::input_error_of([&] { eigen_axis_slew(sc, sc.J_kgm2, Quaternion(0, 0, 0, 1), g); }) ==
        "damping = 0: must be > 0");
}
