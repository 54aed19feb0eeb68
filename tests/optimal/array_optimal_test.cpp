// The time-optimal problem for arrays of 3 to 8 CMGs (issue 33): exact derivatives.
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "optimal/test_arrays.h"
#include "optimal/time_optimal.h"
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
