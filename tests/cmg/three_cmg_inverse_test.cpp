#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include "cmg/array_inverse_kinematics.h"
#include "cmg/three_cmg_inverse.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kPi = std::numbers::pi;

double wrapped(double a) { return std::abs(std::remainder(a, 2.0 * kPi)); }

// A custom array of no symmetry: gimbal axes and reference directions of no pattern.
CmgArray lopsided_array() {
  std::vector<Eigen::Vector3d> g = {{0.9, 0.2, 0.4}, {-0.1, 0.8, 0.5}, {-0.7, -0.3, 0.6}, {0.2, -0.9, 0.3}};
  std::vector<Eigen::Vector3d> a;
  for (Eigen::Vector3d& gi : g) {
    gi.normalize();
    const Eigen::Vector3d t = gi.unitOrthogonal();
    a.push_back(std::cos(0.7) * t + std::sin(0.7) * gi.cross(t));
  }
  return CmgArray::custom(g, a, "array");
}

}  // namespace

TEST_CASE("The exact three-CMG roots are the sampled inverse kinematics' solutions, within any travel bound") {
  // CMG 4 held at a random angle, as the approximate method holds it; the other three solved for a momentum that a
  // random state makes (half the cases) or a random point within reach. The sampled search (1024 a branch) is the
  // reference: every one of its solutions within the bound, and no other, must be among the exact roots.
  const Eigen::VectorXd theta0 = (Eigen::VectorXd(4) << 20, -40, 35, -10).finished() * kDeg;
  int cases = 0, solutions = 0;
  for (const CmgArray& arr : {CmgArray::pyramid(60 * kDeg), CmgArray::pyramid(30 * kDeg), lopsided_array()}) {
    const std::array<int, 3> abc = ThreeCmgInverse::conditioned_order(arr, {0, 1, 2});
    const ThreeCmgInverse inverse(arr, abc, Eigen::Vector3d(theta0[abc[0]], theta0[abc[1]], theta0[abc[2]]));
    for (int it = 0; it < 300; ++it) {
      Eigen::VectorXd state(4);
      for (int i = 0; i < 4; ++i) state[i] = test::uniform(-kPi, kPi);
      const Eigen::Vector3d h0 =
          it % 2 ? arr.momentum(state, 1.0)
                 : Eigen::Vector3d(test::uniform(-2, 2), test::uniform(-2, 2), test::uniform(-2, 2));
      const double tau = it % 3 == 0 ? kPi : test::uniform(0.2, 3.0);  // [rad] the travel bound
      const ArrayIkResult ik = array_inverse_kinematics(arr, h0, {3}, state.tail(1), 1024, &theta0);
      REQUIRE_FALSE(ik.continuum);
      const Eigen::Vector3d r = h0 - arr.cmg_direction(3, state[3]);
      std::vector<Eigen::Vector3d> exact;
      REQUIRE(inverse.solve(r, tau, exact) == ThreeCmgInverse::Outcome::kSolved);
      auto travel = [&](auto&& angle_of) {
        double t = 0.0;
        for (int k = 0; k < 3; ++k) t = std::max(t, wrapped(angle_of(k) - theta0[abc[k]]));
        return t;
      };
      size_t within = 0;
      for (const Eigen::VectorXd& s : ik.solutions) {
        if (travel([&](int k) { return s[abc[k]]; }) > tau) continue;
        ++within;
        bool found = false;
        for (const Eigen::Vector3d& e : exact)
          found = found ||
                  std::max({wrapped(e[0] - s[abc[0]]), wrapped(e[1] - s[abc[1]]), wrapped(e[2] - s[abc[2]])}) < 1e-8;
        CHECK(found);
      }
      CHECK(exact.size() == within);
      for (const Eigen::Vector3d& e : exact) {
        CHECK(travel([&](int k) { return e[k]; }) <= tau + ThreeCmgInverse::kTravelSlackRad);
        Eigen::Vector3d made = Eigen::Vector3d::Zero();
        for (int k = 0; k < 3; ++k) made += arr.cmg_direction(abc[k], e[k]);
        CHECK((made - r).norm() < 1e-9);
      }
      if (it % 2 && tau >= kPi) {  // the state itself is among the solutions
        bool own = false;
        for (const Eigen::Vector3d& e : exact)
          own = own || std::max({wrapped(e[0] - state[abc[0]]), wrapped(e[1] - state[abc[1]]),
                                 wrapped(e[2] - state[abc[2]])}) < 1e-7;
        CHECK(own);
      }
      ++cases, solutions += static_cast<int>(exact.size());
    }
  }
  MESSAGE(cases << " momenta, " << solutions << " solutions within their bounds");
  CHECK(solutions > cases / 2);  // most cases have solutions to compare
}

TEST_CASE("Where two CMGs' momenta cancel for every angle, the closed form declines and says so") {
  // The pyramid at 90° is the roof: CMGs 1 and 3 have opposite gimbal axes, and with r = CMG 2's momentum every θ1
  // with θ3 opposite solves (the roof's free pair, a continuum that array_inverse_kinematics samples).
  const CmgArray roof = CmgArray::pyramid(90 * kDeg);
  const std::array<int, 3> abc = ThreeCmgInverse::conditioned_order(roof, {0, 1, 2});
  REQUIRE(abc[1] == 1);
  const ThreeCmgInverse inverse(roof, abc, Eigen::Vector3d(0.5, -0.5, 0.5));
  std::vector<Eigen::Vector3d> out;
  CHECK(inverse.solve(roof.cmg_direction(1, 0.3), kPi, out) == ThreeCmgInverse::Outcome::kDegenerate);
  CHECK(out.empty());
  // Nearby, the momentum has isolated solutions again, and the closed form finds them.
  const Eigen::Vector3d r = roof.cmg_direction(1, 0.3) + Eigen::Vector3d(0.05, 0.02, -0.03);
  CHECK(inverse.solve(r, kPi, out) == ThreeCmgInverse::Outcome::kSolved);
  for (const Eigen::Vector3d& e : out) {
    Eigen::Vector3d made = Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) made += roof.cmg_direction(abc[k], e[k]);
    CHECK((made - r).norm() < 1e-9);
  }
  CHECK(!out.empty());
}
