// The time-optimal problem for arrays of 3 to 8 CMGs (issue 33): exact derivatives, solves that verify, and the
// rest-to-rest first guess where the planner has none.
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "optimal/rest_to_rest_estimate.h"
#include "optimal/test_arrays.h"
#include "optimal/time_optimal.h"
#include "optimal/trajectory_modification.h"
#include "test_support.h"

using namespace cmgatlas;
using test_arrays::kDeg;

namespace {

// A random state of the transcription: a random control integrated from a random θ0, then every variable perturbed.
std::vector<double> random_point(const TranscriptionSetup& s) {
  const int m = s.spacecraft.array.size();
  std::vector<GimbalVector> u(s.segments, GimbalVector(m));
  for (GimbalVector& uk : u)
    for (int i = 0; i < m; ++i) uk[i] = test::uniform(-1.0, 1.0) * s.spacecraft.gimbal_accel_max_rad_s2;
  std::vector<Eigen::Vector4d> q_mid;
  const OptimalTrajectory g = trajectory_from_control(s.spacecraft, u, 3.0, &q_mid);
  const TimeOptimalProblem layout(s, std::vector<double>(TimeOptimalProblem::variable_count(m, s.segments)));
  std::vector<double> x = pack_trajectory(layout, g, q_mid);
  for (double& v : x) v += test::uniform(-0.05, 0.05);  // away from any special point
  return x;
}

std::vector<double> random_multipliers(int count) {
  std::vector<double> l(count);
  for (double& v : l) v = test::uniform(-1, 1);
  return l;
}

}  // namespace

TEST_CASE("Transcription derivatives for 3, 5 and 6 CMGs (Jacobian and Hessian) match central differences") {
  for (int n : {3, 5, 6}) {
    GimbalVector theta0(n);
    for (int i = 0; i < n; ++i) theta0[i] = test::uniform(-1.0, 1.0);
    const Spacecraft sc = test_arrays::other_spacecraft(test::random_cmg_array(n), theta0);
    for (FinalGimbals fg : {FinalGimbals::kFree, FinalGimbals::kInitial}) {
      for (PathConstraint path : {PathConstraint::kFree, PathConstraint::kEigenaxis}) {
        CAPTURE(n);
        CAPTURE(static_cast<int>(fg));
        CAPTURE(static_cast<int>(path));
        TranscriptionSetup s;
        s.spacecraft = sc;
        s.axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
        s.angle_rad = 30 * kDeg;
        s.final_gimbals = fg;
        s.path = path;
        s.segments = 4;
        const std::vector<double> x = random_point(s);
        const TimeOptimalProblem p(s, x);
        // (3n + 8) N + 2n + 5 variables; (2n + 8) N defect rows, 3 attitude rows, 3 momentum rows when free, 2 per
        // interior node on the eigen-axis path.
        CHECK(p.num_variables() == (3 * n + 8) * 4 + 2 * n + 5);
        CHECK(p.num_constraints() == (2 * n + 8) * 4 + 3 + (fg == FinalGimbals::kFree ? 3 : 0) +
                                         (path == PathConstraint::kEigenaxis ? 2 * 3 : 0));
        const DerivativeCheck c = check_derivatives(p, x, random_multipliers(p.num_constraints()), 0.9);
        CHECK(c.jacobian_max_error < 1e-7);
        CHECK(c.hessian_max_error < 1e-6);
        // The tracking objective of the trajectory modification too.
        TranscriptionSetup t = s;
        GimbalVector reference(n);
        for (int i = 0; i < n; ++i) reference[i] = 0.1 * (i + 1) * (i % 2 ? -1.0 : 1.0);
        t.rate_reference.assign(s.segments + 1, reference);
        const TimeOptimalProblem pt(t, x);
        const DerivativeCheck ct = check_derivatives(pt, x, random_multipliers(pt.num_constraints()), 1.3);
        CHECK(ct.jacobian_max_error < 1e-7);
        CHECK(ct.hessian_max_error < 1e-6);
      }
    }
  }
}

TEST_CASE("The arrays' initial states have zero momentum, and the 3-CMG one is not singular") {
  for (const Spacecraft& sc :
       {test_arrays::pyramid6(), test_arrays::failed_cmg_pyramid(), test_arrays::mixed_skew_pyramid()}) {
    CHECK(sc.array.momentum(sc.theta0_rad, sc.hw_Nms).norm() < 1e-14 * sc.hw_Nms);
    const GimbalJacobian A = sc.array.jacobian(sc.theta0_rad);
    CHECK((A * A.transpose()).determinant() > 0.1);
  }
  CHECK(test_arrays::failed_cmg_pyramid().array.size() == 3);
}

TEST_CASE("The rest-to-rest estimate reaches its coast momentum from theta0 and its T holds Eqs. 31 to 35") {
  const Spacecraft sc = test_arrays::pyramid6();
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  const ManeuverEstimate e = rest_to_rest_estimate(sc, axis, 60 * kDeg);
  REQUIRE(e.status == EstimateStatus::kOk);
  // The coast momentum is h_mag along -Jα̂, inside the envelope.
  const Eigen::Vector3d h = sc.array.momentum(e.theta_c_rad, sc.hw_Nms);
  CHECK((h - e.h_mag_Nms * -(sc.J_kgm2 * axis).normalized()).norm() < 1e-9 * sc.hw_Nms);
  CHECK(e.h_mag_Nms < e.h_env_Nms);
  CHECK(e.T_c_s >= 0.0);
  CHECK(e.T_s == doctest::Approx(e.T_gimbal_s + 60 * kDeg * (sc.J_kgm2 * axis).norm() / e.h_mag_Nms));
  CHECK(rest_to_rest_estimate(sc, axis, 0.0).status == EstimateStatus::kInfeasible);
}

TEST_CASE("The rest-to-rest first guess leads IPOPT to a verified optimum for 3 and 6 CMGs") {
  // The fallback where the planner has no estimate: its guess, the transcription solve_time_optimal() sets up (T in
  // [0.2, 4] T_approx), one IPOPT solve, the independent verification.
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  for (const Spacecraft& sc : {test_arrays::pyramid6(), test_arrays::failed_cmg_pyramid()}) {
    CAPTURE(sc.array.size());
    const ManeuverEstimate e = rest_to_rest_estimate(sc, axis, 40 * kDeg);
    REQUIRE(e.status == EstimateStatus::kOk);
    TranscriptionSetup s;
    s.spacecraft = sc;
    s.axis = axis;
    s.angle_rad = 40 * kDeg;
    s.segments = initial_segments(e);
    s.T_min_s = 0.2 * e.T_s;
    s.T_max_s = 4.0 * e.T_s;
    std::vector<Eigen::Vector4d> q_mid;
    const OptimalTrajectory guess = approximate_guess(sc, e, s.segments, 1.0, &q_mid);
    const TimeOptimalProblem layout(
        s, std::vector<double>(TimeOptimalProblem::variable_count(sc.array.size(), s.segments)));
    const TimeOptimalProblem p(s, pack_trajectory(layout, guess, q_mid));
    const NlpSolution sol = solve_nlp(p, SolverOptions{});
    REQUIRE(sol.status == SolveStatus::kConverged);
    const OptimalTrajectory tr = unpack_trajectory(p, sol.x);
    const Verification v = verify_trajectory(sc, axis, 40 * kDeg, tr, FinalGimbals::kFree);
    const VerificationCheck check =
        check_verification(v, OptimalOptions{}, sc.hw_Nms, FinalGimbals::kFree, sc.gimbal_rate_max_rad_s);
    CAPTURE(check.message);
    CHECK(check.passed());
    CHECK(tr.T_s < e.T_s);  // the guess's own T is no optimum: the coast holds a fraction of the envelope
  }
}

TEST_CASE("Time-optimal solves verify for a 6-CMG pyramid, a pyramid with CMG 1 failed and a mixed-skew pyramid") {
  // A reduced version of the latlong:30 × (10, 30, 60, 120°) sweep: one direction at each angle, default options.
  const Eigen::Vector3d axes[] = {Eigen::Vector3d(0.3, -0.5, 0.8), Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(0, 1, 0)};
  const double angles_deg[] = {10, 30, 60, 120};
  const struct {
    std::string name;
    Spacecraft sc;
  } arrays[] = {{"6-CMG pyramid", test_arrays::pyramid6()},
                {"pyramid, CMG 1 failed", test_arrays::failed_cmg_pyramid()},
                {"mixed-skew pyramid", test_arrays::mixed_skew_pyramid()}};
  for (const auto& [array_name, sc] : arrays) {
    const std::string name = array_name;  // not the binding: clang 14 refuses one in CAPTURE (the sanitizer build)
    for (int k = 0; k < 4; ++k) {
      const double angle = angles_deg[k] * kDeg;
      CAPTURE(name);
      CAPTURE(k);
      const OptimalResult r = solve_time_optimal(sc, axes[k % 3], angle, OptimalOptions{});
      MESSAGE(name << ": " << angle / kDeg << " deg, T " << r.T_s << " s, first guess " << r.T_approx_s << " s, "
                   << r.segments << " segments, " << r.wall_time_s << " s");
      REQUIRE(r.status == OptimalStatus::kOk);
      CHECK(r.trajectory.theta_rad.front().size() == sc.array.size());
      CHECK(r.verification.final_attitude_error_rad <= OptimalOptions{}.attitude_tolerance_rad);
      CHECK(r.verification.final_momentum_Nms < 1e-6 * sc.hw_Nms * sc.array.size());
      CHECK(r.verification.max_bound_violation <= 1e-6);
    }
  }
}

TEST_CASE("The trajectory modification for 3, 4 (mixed skews) and 6 CMGs reaches q_f and returns the gimbals") {
  const Eigen::Vector3d axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  for (const Spacecraft& sc :
       {test_arrays::pyramid6(), test_arrays::failed_cmg_pyramid(), test_arrays::mixed_skew_pyramid()}) {
    CAPTURE(sc.array.size());
    const ModifiedTrajectory m = modify_trajectory(sc, axis, 30 * kDeg);
    REQUIRE(m.status == OptimalStatus::kOk);
    CHECK(m.trajectory.accel_rad_s2.front().size() == sc.array.size());
    CHECK(m.verification.final_attitude_error_rad <= OptimalOptions{}.attitude_tolerance_rad);
    CHECK(m.verification.final_gimbal_error_rad <= 1e-6);
    CHECK(m.verification.max_bound_violation <= 1e-6);
    CHECK(m.T_s >= m.T_approx_s * (1.0 - 1e-9));  // T kept, or raised to the smallest feasible one
  }
}
