#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>

#include <doctest/doctest.h>

#include "maneuver/approximate.h"
#include "maneuver/trajectory.h"
#include "optimal/double_integrator.h"
#include "optimal/time_optimal.h"
#include "optimal/trajectory_modification.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::vector<double> random_multipliers(int m) {
  std::vector<double> l(m);
  for (double& v : l) v = test::uniform(-1, 1);
  return l;
}

}  // namespace

TEST_CASE("Double integrator: minimum time through the IPOPT path is tf = 2 (bang-bang, 2√(d/u_max))") {
  const DoubleIntegratorProblem p(20, 1.0, 1.0);
  const NlpSolution s = solve_nlp(p, SolverOptions{});
  REQUIRE(s.status == SolveStatus::kConverged);
  CHECK(s.objective == doctest::Approx(2.0).epsilon(1e-7));
  // The control is +u_max then -u_max.
  CHECK(s.x[p.ctl(0)] == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(s.x[p.ctl(19)] == doctest::Approx(-1.0).epsilon(1e-6));
  const DoubleIntegratorProblem q(20, 9.0, 4.0);
  CHECK(solve_nlp(q, SolverOptions{}).objective == doctest::Approx(2.0 * std::sqrt(9.0 / 4.0)).epsilon(1e-7));
}

TEST_CASE("Double integrator derivatives match central differences") {
  const DoubleIntegratorProblem p(6, 1.0, 1.0);
  std::vector<double> x = p.starting_point();
  for (double& v : x) v += test::uniform(-0.3, 0.3);
  const DerivativeCheck c = check_derivatives(p, x, random_multipliers(p.num_constraints()), 0.7);
  CHECK(c.jacobian_max_error < 1e-7);
  CHECK(c.hessian_max_error < 1e-6);
}

TEST_CASE("CMG transcription derivatives (Jacobian and Hessian of the Lagrangian) match central differences") {
  // The roof (Eqs. 7, 9) and the standard pyramid (its CmgArray): exact derivatives for either.
  Spacecraft pyramid = test::table2_spacecraft();
  pyramid.array = CmgArray::pyramid(54.74 * kDeg);
  for (const Spacecraft& sc : {test::table2_spacecraft(), pyramid})
    for (FinalGimbals fg : {FinalGimbals::kFree, FinalGimbals::kInitial}) {
      for (PathConstraint path : {PathConstraint::kFree, PathConstraint::kEigenaxis}) {
        TranscriptionSetup s;
        s.spacecraft = sc;
        s.axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
        s.angle_rad = 30 * kDeg;
        s.final_gimbals = fg;
        s.path = path;
        s.segments = 4;
        const ManeuverEstimate e = approximate_minimum_time(sc, s.axis, s.angle_rad);
        std::vector<Eigen::Vector4d> q_mid;
        const OptimalTrajectory g = approximate_guess(sc, e, s.segments, 1.0, &q_mid);
        const TimeOptimalProblem layout(s, std::vector<double>(TimeOptimalProblem::variable_count(4, s.segments)));
        std::vector<double> x = pack_trajectory(layout, g, q_mid);
        for (double& v : x) v += test::uniform(-0.05, 0.05);  // away from any special point
        const TimeOptimalProblem p(s, x);
        const DerivativeCheck c = check_derivatives(p, x, random_multipliers(p.num_constraints()), 0.9);
        CAPTURE(static_cast<int>(fg));
        CAPTURE(static_cast<int>(path));
        const bool roof = sc.array.analytic_roof();
        CAPTURE(roof);
        CHECK(c.jacobian_max_error < 1e-7);
        CHECK(c.hessian_max_error < 1e-6);
        // The tracking objective of the trajectory modification too.
        TranscriptionSetup t = s;
        t.rate_reference.assign(s.segments + 1, Vector4d(0.1, -0.2, 0.3, 0.05));
        const TimeOptimalProblem pt(t, x);
        const DerivativeCheck ct = check_derivatives(pt, x, random_multipliers(pt.num_constraints()), 1.3);
        CHECK(ct.hessian_max_error < 1e-6);
      }
    }
}

TEST_CASE("A time-optimal CMG maneuver is found, verified independently, and no slower than the approximation") {
  const Spacecraft sc = test::table2_spacecraft();
  OptimalOptions o;
  o.starts = 1;
  const OptimalResult r = solve_time_optimal(sc, Eigen::Vector3d(0.2, 0.4, 0.9), 30 * kDeg, o);
  MESSAGE("T " << r.T_s << " s, approx " << r.T_approx_s << " s, ratio " << r.ratio << ", iterations " << r.iterations
               << ", final error " << r.verification.final_attitude_error_rad / kDeg << " deg, wall " << r.wall_time_s);
  REQUIRE(r.status == OptimalStatus::kOk);
  CHECK(r.verification.final_attitude_error_rad / kDeg <= 0.01);
  CHECK(r.verification.max_bound_violation <= 1e-6);
  CHECK(r.verification.final_momentum_Nms < 1e-6);
  CHECK(r.ratio < 1.0);
}

TEST_CASE(
    "An eigen-axis solve shorter than the free path it continued from solves the free path again from its solution, "
    "which is then at most as long") {
  // The fixture: an eigen-axis solution of the latlong:20 map (the paper's spacecraft, gimbals back at θ0), reached
  // there from a neighbour's seed, and shorter than the free path from the approximate guess. Its first line: the
  // axis, the angle [rad], its T, the approximate T and that free path's T [s]; then θ̈ of each segment [rad/s²].
  std::ifstream in(std::string(CMGATLAS_SOURCE_DIR) + "/tests/optimal/data/eigenaxis_below_free_path.txt");
  REQUIRE(in);
  Eigen::Vector3d axis;
  double angle = 0, T_eigen = 0, T_approx = 0, T_free_map = 0;
  in >> axis[0] >> axis[1] >> axis[2] >> angle >> T_eigen >> T_approx >> T_free_map;
  OptimalSeed seed;
  seed.trajectory.T_s = T_eigen;
  seed.T_approx_s = T_approx;
  seed.label = "the map's neighbour";
  for (Vector4d u; in >> u[0] >> u[1] >> u[2] >> u[3];) seed.trajectory.accel_rad_s2.push_back(u);
  REQUIRE(seed.trajectory.accel_rad_s2.size() >= 28);
  const Spacecraft sc = test::table2_spacecraft();
  OptimalOptions o;
  o.final_gimbals = FinalGimbals::kInitial;
  o.starts = 1;
  const OptimalResult free_alone = solve_time_optimal(sc, axis, angle, o);
  o.path = PathConstraint::kEigenaxis;
  const OptimalResult r = solve_time_optimal(sc, axis, angle, o, {seed});
  REQUIRE(free_alone.status == OptimalStatus::kOk);
  REQUIRE(r.status == OptimalStatus::kOk);
  MESSAGE("free path alone " << free_alone.T_s << " s (the map's " << T_free_map << " s), eigen-axis " << r.T_s
                             << " s, its free path " << (r.free_path ? r.free_path->T_s : 0.0) << " s");
  // The case this is about: the free path from the approximate guess is not the optimum.
  CHECK(r.T_s < free_alone.T_s * (1.0 - 1e-3));
  REQUIRE(r.free_path);
  REQUIRE(r.free_path->status == OptimalStatus::kOk);
  CHECK(r.free_path->T_s <= r.T_s * (1.0 + 1e-6));
  // Verified against the independent integration, with the gimbals back at θ0.
  CHECK(r.free_path->verification.final_attitude_error_rad / kDeg <= 0.01);
  CHECK(r.free_path->verification.max_bound_violation <= 1e-6);
  CHECK(r.free_path->verification.final_gimbal_error_rad <= 1e-6);
  const bool told = std::any_of(r.outcomes.begin(), r.outcomes.end(), [](const StartOutcome& s) {
    return s.start == "free path from the eigen-axis solution" && s.outcome == "verified";
  });
  CHECK(told);
}

TEST_CASE(
    "The modified trajectory (Section 5.1) keeps T, reaches q_f within 0.01° verified, and respects the "
    "bounds") {
  // Table 5's spacecraft and maneuver: 30° about z.
  const Spacecraft sc = test::table5_spacecraft();
  const ModifiedTrajectory m = modify_trajectory(sc, Eigen::Vector3d::UnitZ(), 30 * kDeg);
  REQUIRE(m.status == OptimalStatus::kOk);
  CHECK(m.T_case == "kept_T");
  // T kept: the solved trajectory's own duration (the NLP's T) is the approximate T, here computed the straightforward
  // way (every θ4 of the grid, atan2 IK) and not the T the modification was handed.
  const ManeuverEstimate approx = approximate_minimum_time_reference(sc, Eigen::Vector3d::UnitZ(), 30 * kDeg);
  REQUIRE(approx.status == EstimateStatus::kOk);
  CHECK(m.trajectory.T_s == doctest::Approx(approx.T_s).epsilon(1e-6));
  CHECK(m.T_s == doctest::Approx(approx.T_s).epsilon(1e-6));
  CHECK(m.verification.final_attitude_error_rad / kDeg <= 0.01);
  CHECK(m.verification.max_bound_violation <= 1e-6);
  CHECK(m.verification.final_rate_rad_s < 1e-6);  // θ̇(T) = 0 up to the solver tolerance
  // It is a modification: the approximate trajectory misses by degrees, this one does not, with rates close to it.
  CHECK(approximate_final_attitude_error(sc, m.estimate) / kDeg > 0.5);
  CHECK(m.rate_distance < 0.5);
}

TEST_CASE("Verification checks every end condition of the formulation: θ(T) = θ0, zero final rate and momentum") {
  const Spacecraft sc = test::table2_spacecraft();
  const Eigen::Vector3d axis = Eigen::Vector3d(1, 2, 3).normalized();
  OptimalOptions o;
  o.starts = 1;
  const OptimalResult free = solve_time_optimal(sc, axis, 30 * kDeg, o);
  REQUIRE(free.status == OptimalStatus::kOk);
  const VerificationCheck passed = check_verification(free.verification, o, sc.hw_Nms, FinalGimbals::kFree);
  CHECK(passed.failure == VerificationFailure::kNone);
  CHECK(passed.message.empty());
  // The free/free solution ends with the gimbals elsewhere: as an "initial" solution it must fail, and say why.
  const Verification as_initial = verify_trajectory(sc, axis, 30 * kDeg, free.trajectory, FinalGimbals::kInitial);
  CHECK(as_initial.final_gimbal_error_rad > 1e-3);
  const VerificationCheck gimbals = check_verification(as_initial, o, sc.hw_Nms, FinalGimbals::kInitial);
  CHECK(gimbals.failure == VerificationFailure::kFinalGimbals);
  CHECK(gimbals.message.find("final gimbals") == 0);
  // A gimbal still turning at T, or momentum left in the wheels, fails even with the attitude on target.
  OptimalTrajectory spinning = free.trajectory;
  spinning.accel_rad_s2.back()[0] += 1e-3;
  const Verification v = verify_trajectory(sc, axis, 30 * kDeg, spinning, FinalGimbals::kFree);
  CHECK(v.final_rate_rad_s > 1e-6);
  const VerificationCheck turning = check_verification(v, o, sc.hw_Nms, FinalGimbals::kFree);
  CHECK(turning.failure != VerificationFailure::kNone);
  CHECK_FALSE(turning.message.empty());
  Verification momentum = free.verification;
  momentum.final_momentum_Nms = 1e-3 * sc.hw_Nms;
  const VerificationCheck left = check_verification(momentum, o, sc.hw_Nms, FinalGimbals::kFree);
  CHECK(left.failure == VerificationFailure::kFinalMomentum);
  CHECK(left.message.find("final momentum") == 0);
  // The "initial" formulation solved as such passes its own check.
  o.final_gimbals = FinalGimbals::kInitial;
  const OptimalResult initial = solve_time_optimal(sc, axis, 30 * kDeg, o);
  REQUIRE(initial.status == OptimalStatus::kOk);
  CHECK(initial.verification.final_gimbal_error_rad <= o.final_gimbal_tolerance_rad);
  CHECK(initial.T_s >= free.T_s - 1e-6);  // returning the gimbals can only cost time
}

TEST_CASE("The pyramid at 90° gives the roof's approximate and optimal T, and the standard pyramid's solves verify") {
  // The same maneuvers through the general array (numeric inverse kinematics, the array's h(θ) and A(θ)) and through
  // the roof's fast path: T agrees to the golden-section tolerance (1e-6 of h_env) and to the solver's.
  const Spacecraft roof = test::table2_spacecraft();
  Spacecraft p90 = roof, p5474 = roof;
  p90.array = CmgArray::pyramid(90 * kDeg);
  p5474.array = CmgArray::pyramid(54.74 * kDeg);  // θ0 = [30, -30, 30, -30]° has zero momentum for every β
  OptimalOptions o;
  o.starts = 2;
  const Eigen::Vector3d axes[] = {Eigen::Vector3d(0.3, -0.5, 0.8), Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(0, 1, 0)};
  const double angles[] = {10 * kDeg, 60 * kDeg, 150 * kDeg};
  for (int k = 0; k < 3; ++k) {
    CAPTURE(k);
    const ManeuverEstimate er = approximate_minimum_time(roof, axes[k], angles[k]);
    const ManeuverEstimate ea = approximate_minimum_time(p90, axes[k], angles[k]);
    REQUIRE(er.status == EstimateStatus::kOk);
    REQUIRE(ea.status == EstimateStatus::kOk);
    CHECK(ea.T_s == doctest::Approx(er.T_s).epsilon(1e-6));
    CHECK(ea.h_env_Nms == doctest::Approx(er.h_env_Nms).epsilon(1e-9));
    const OptimalResult rr = solve_time_optimal(roof, axes[k], angles[k], o);
    const OptimalResult ra = solve_time_optimal(p90, axes[k], angles[k], o);
    REQUIRE(rr.status == OptimalStatus::kOk);
    REQUIRE(ra.status == OptimalStatus::kOk);
    MESSAGE("roof T " << rr.T_s << " s, pyramid 90° T " << ra.T_s << " s; approximate " << er.T_s << " / " << ea.T_s);
    CHECK(ra.T_s == doctest::Approx(rr.T_s).epsilon(1e-6));
    // The standard pyramid: solved and verified independently (its own h(θ) in the propagation). Its approximate T
    // is no bound (the approximation's own final attitude misses the target by degrees), but a near one.
    const OptimalResult rp = solve_time_optimal(p5474, axes[k], angles[k], o);
    MESSAGE("pyramid 54.74° T " << rp.T_s << " s, approximate " << rp.T_approx_s << " s");
    REQUIRE(rp.status == OptimalStatus::kOk);
    CHECK(rp.verification.final_momentum_Nms < 1e-6);
    CHECK(rp.verification.final_attitude_error_rad / kDeg <= 0.01);
    CHECK(rp.ratio > 0.7);
    CHECK(rp.ratio < 1.2);
  }
}
