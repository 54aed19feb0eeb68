#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include "cmg/array_inverse_kinematics.h"
#include "cmg/inverse_kinematics.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double angle_distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  double d = 0.0;
  for (int i = 0; i < a.size(); ++i) d = std::max(d, std::abs(std::remainder(a[i] - b[i], 2 * std::numbers::pi)));
  return d;
}

Eigen::VectorXd random_angles(int n) {
  Eigen::VectorXd th(n);
  for (int i = 0; i < n; ++i) th[i] = test::uniform(-std::numbers::pi, std::numbers::pi);
  return th;
}

}  // namespace

TEST_CASE("At β = 90° the numeric inverse kinematics finds exactly the roof's analytic solutions (Eqs. 41–47)") {
  // For random momenta and θ4, the two solution sets agree one for one to 1e-9 rad. The roof's cases where CMGs 1
  // and 3 cancel (a continuum) are left out: there the numeric solver reports a continuum.
  const CmgArray roof = CmgArray::pyramid(90 * kDeg);
  int compared = 0, solutions = 0;
  for (int k = 0; k < 400; ++k) {
    const Eigen::VectorXd th = random_angles(4);
    const Eigen::Vector3d h0 = roof.momentum(th, 1.0);
    const double theta4 = k % 3 == 0 ? th[3] : test::uniform(-std::numbers::pi, std::numbers::pi);
    const IkSolutions analytic = inverse_kinematics(h0, theta4);
    if (analytic.has_free_pair) continue;
    const ArrayIkResult numeric = array_inverse_kinematics(roof, h0, {3}, Eigen::VectorXd::Constant(1, theta4));
    CAPTURE(k);
    REQUIRE_FALSE(numeric.continuum);
    CHECK(numeric.solutions.size() == static_cast<size_t>(analytic.count));
    for (int s = 0; s < analytic.count; ++s) {
      double nearest = 1e9;
      for (const Eigen::VectorXd& n : numeric.solutions)
        nearest = std::min(nearest, angle_distance(n, Eigen::VectorXd(analytic.solutions[s].theta_rad)));
      CHECK(nearest < 1e-9);
    }
    ++compared;
    solutions += analytic.count;
  }
  MESSAGE(compared << " cases, " << solutions << " analytic solutions");
  CHECK(compared > 300);
}

TEST_CASE("The numeric inverse kinematics finds every branch: a random state is among the solutions of its momentum") {
  // The pyramid at 54.74° and 70° and random arrays of 4, 5 and 6 CMGs: a random θ, its momentum, and the n − 3
  // gimbals beyond three held at θ's values. The solver does not know θ; θ must be among what it returns, and
  // every solution must make the momentum. Near a fold (the three solved CMGs nearly singular) two solutions lie
  // close together; without the solver's search at the residual's extrema, 5 of 1500 states were missed.
  std::vector<CmgArray> arrays = {CmgArray::pyramid(54.74 * kDeg), CmgArray::pyramid(70 * kDeg),
                                  test::random_cmg_array(4), test::random_cmg_array(5), test::random_cmg_array(6)};
  for (const CmgArray& arr : arrays) {
    const int n = arr.size();
    int missed = 0, total = 0;
    size_t most = 0;
    double worst = 0.0;
    for (int k = 0; k < 1000; ++k) {
      const Eigen::VectorXd th = random_angles(n);
      const Eigen::Vector3d h0 = arr.momentum(th, 1.0);
      std::vector<int> free;
      Eigen::VectorXd fixed(n - 3);
      for (int j = 0; j < n - 3; ++j) free.push_back((k + 2 * j) % n), fixed[j] = th[free.back()];
      const ArrayIkResult r = array_inverse_kinematics(arr, h0, free, fixed);
      double nearest = 1e9;
      for (const Eigen::VectorXd& s : r.solutions) {
        nearest = std::min(nearest, angle_distance(s, th));
        worst = std::max(worst, (arr.momentum(s, 1.0) - h0).norm());
      }
      most = std::max(most, r.solutions.size());
      if (nearest > 1e-7) MESSAGE("not found: θ = " << th.transpose() << ", held: CMG " << free[0] + 1);
      missed += nearest > 1e-7;
      ++total;
    }
    MESSAGE(n << " CMGs: " << missed << " of " << total << " states not found, up to " << most
              << " solutions, largest |h(θ) - h0| " << worst);
    CHECK(missed == 0);
    CHECK(worst < 1e-12);
  }
}

TEST_CASE("Where the roof's CMGs 1 and 3 cancel, the continuum's member nearest θ0 is the analytic free pair's") {
  // θ3 = -θ1 makes h_1 + h_3 = 0 for every θ1: a continuum for the θ4 of the state. The roof's analytic solver
  // returns the family's members nearest θ0; the numeric one the member nearest θ0 among its samples. The least
  // travel over each set must agree to the sampling (1024 a branch: 2π/1024 in θ1 at most).
  const CmgArray roof = CmgArray::pyramid(90 * kDeg);
  int cases = 0;
  for (int k = 0; k < 60; ++k) {
    Eigen::VectorXd th = random_angles(4);
    th[2] = -th[0];
    const Eigen::Vector3d h0 = roof.momentum(th, 1.0);
    const Eigen::VectorXd theta0 = random_angles(4);
    const Vector4d theta0_4 = theta0;
    const IkSolutions analytic = inverse_kinematics(h0, th[3], &theta0_4);
    if (!analytic.has_free_pair) continue;
    const ArrayIkResult numeric =
        array_inverse_kinematics(roof, h0, {3}, Eigen::VectorXd::Constant(1, th[3]), 1024, &theta0);
    CAPTURE(k);
    CHECK(numeric.continuum);
    double best_a = 1e9, best_n = 1e9;
    for (int s = 0; s < analytic.count; ++s)
      best_a = std::min(best_a, angle_distance(Eigen::VectorXd(analytic.solutions[s].theta_rad), theta0));
    for (const Eigen::VectorXd& s : numeric.solutions) {
      best_n = std::min(best_n, angle_distance(s, theta0));
      CHECK((roof.momentum(s, 1.0) - h0).norm() < 1e-9);
    }
    CHECK(best_n >= best_a - 1e-9);  // the analytic member is the nearest of the whole family
    CHECK(best_n <= best_a + 2 * std::numbers::pi / 1024);
    ++cases;
  }
  MESSAGE(cases << " continuum cases");
  CHECK(cases > 30);
}
