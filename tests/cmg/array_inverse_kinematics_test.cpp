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

CmgArray random_array(int n) {
  std::vector<Eigen::Vector3d> g(n), a(n);
  for (int i = 0; i < n; ++i) {
    g[i] = test::random_unit_vector();
    a[i] = g[i].cross(test::random_unit_vector()).normalized();
  }
  return CmgArray::custom(g, a, "array");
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
  std::vector<CmgArray> arrays = {CmgArray::pyramid(54.74 * kDeg), CmgArray::pyramid(70 * kDeg), random_array(4),
                                  random_array(5), random_array(6)};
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
