#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include "cmg/envelope.h"
#include "cmg/inverse_kinematics.h"
#include "cmg/roof_array.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

void require_round_trip(const IkSolutions& ik, const Eigen::Vector3d& h0, double theta4) {
  for (int s = 0; s < ik.count; ++s) {
    const Vector4d& th = ik.solutions[s].theta_rad;
    REQUIRE((cmg_momentum(th, 1.0) - h0).norm() < 1e-12);
    REQUIRE(th[3] == doctest::Approx(theta4));
  }
}

}  // namespace

TEST_CASE("IK round trip h_cmg(ik(h)) = h over random h inside the envelope and random θ4") {
  int solved = 0, total = 0, four = 0;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d u = test::random_unit_vector();
    const Eigen::Vector3d h0 = u * envelope_radius(u, 1.0).h_env_Nms * std::cbrt(test::uniform(0, 1));
    bool any = false;
    for (int j = 0; j < 16; ++j) {
      const double theta4 = test::uniform(-std::numbers::pi, std::numbers::pi);
      const IkSolutions ik = inverse_kinematics(h0, theta4);
      require_round_trip(ik, h0, theta4);
      any |= ik.count > 0;
      four += ik.count == 4;
    }
    solved += any;
    ++total;
  }
  CHECK(four > 1000);            // the generic case has four branch solutions
  CHECK(solved > 0.95 * total);  // most interior momenta are reached with some sampled θ4
}

TEST_CASE("Every reachable h is reached by some θ4: a fine θ4 scan finds a solution") {
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d u = test::random_unit_vector();
    const Eigen::Vector3d h0 = u * envelope_radius(u, 1.0).h_env_Nms * 0.999 * std::cbrt(test::uniform(0, 1));
    bool any = false;
    for (int j = 0; j < 20000 && !any; ++j)
      any = inverse_kinematics(h0, -std::numbers::pi + j * 2 * std::numbers::pi / 20000).count > 0;
    REQUIRE(any);
  }
}

TEST_CASE("h2 = 0 (Eq. 47): θ3 = θ1 and the round trip holds") {
  const Eigen::Vector3d h0(0.3, 0.0, 0.5);
  for (double theta4 : {-2.0, -0.7, 0.4, 1.3, 2.9}) {
    const IkSolutions ik = inverse_kinematics(h0, theta4);
    require_round_trip(ik, h0, theta4);
    for (int s = 0; s < ik.count; ++s)
      CHECK(std::abs(wrap_angle(ik.solutions[s].theta_rad[2] - ik.solutions[s].theta_rad[0])) < 1e-12);
  }
  CHECK(inverse_kinematics(h0, 0.4).count == 4);  // two s2 signs × two c1 signs
}

TEST_CASE("|v| = 0: CMGs 1 and 3 cancel, θ3 = -θ1, the members nearest θ0 are returned") {
  // h0 = (1, 0, 1) at θ4 = 0: h1 = 0, so s2 = ±1, and for s2 = +1 the pair must give (h2, h3 - s2) = (0, 0).
  const Eigen::Vector3d h0(1.0, 0.0, 1.0);
  const Vector4d theta0 = Vector4d(30, -30, 30, -30) * std::numbers::pi / 180;
  const IkSolutions ik = inverse_kinematics(h0, 0.0, &theta0);
  CHECK(ik.has_free_pair);
  require_round_trip(ik, h0, 0.0);
  int free_members = 0;
  for (int s = 0; s < ik.count; ++s) {
    const Vector4d& th = ik.solutions[s].theta_rad;
    if (ik.solutions[s].s2_sign > 0) {
      ++free_members;
      CHECK(std::abs(wrap_angle(th[2] + th[0])) < 1e-12);
    }
  }
  CHECK(free_members == 2);
  // The best member balances gimbals 1 and 3 about θ0 = 30°: θ1 = 0, θ3 = 0 (30° each).
  bool found_balanced = false;
  for (int s = 0; s < ik.count; ++s)
    found_balanced |= std::abs(ik.solutions[s].theta_rad[0]) < 1e-12 && std::abs(ik.solutions[s].theta_rad[2]) < 1e-12;
  CHECK(found_balanced);
}

TEST_CASE("Out of reach for this θ4: |h1| > 1 or D < 0 give no solution") {
  CHECK(inverse_kinematics(Eigen::Vector3d(2.5, 0.0, 0.0), 0.0).count == 0);   // h1 = 1.5
  CHECK(inverse_kinematics(Eigen::Vector3d(0.0, 0.0, 3.9), -1.5).count == 0);  // h3 - s2 too large
}

TEST_CASE(
    "Eqs. 44–46 as printed agree with the geometric solution, and Eq. 42 with +(h3 - s2) s1 does not round-trip") {
  const Eigen::Vector3d h0(0.4, -0.7, 1.1);
  const double theta4 = 0.3;
  const IkSolutions ik = inverse_kinematics(h0, theta4);
  REQUIRE(ik.count == 4);
  const double h1 = h0[0] - std::cos(theta4), h2 = h0[1], h3 = h0[2] - std::sin(theta4);
  for (int s = 0; s < ik.count; ++s) {
    const IkSolution& sol = ik.solutions[s];
    const double s2 = sol.s2_sign * std::sqrt(1 - h1 * h1), b = h3 - s2;
    const double D = h2 * h2 * (4 / (h2 * h2 + b * b) - 1);                            // Eq. 43
    const double s1 = b / 2 + sol.branch_sign * (h2 > 0 ? 1 : -1) * std::sqrt(D) / 2;  // Eq. 44
    const double c1 = (h2 * h2 + b * b - 2 * s1 * b) / (2 * h2);                       // Eq. 45
    const double c3 = (-h2 * h2 + b * b - 2 * s1 * b) / (2 * h2);                      // Eq. 46
    CHECK(std::sin(sol.theta_rad[0]) == doctest::Approx(s1));
    CHECK(std::cos(sol.theta_rad[0]) == doctest::Approx(c1));
    CHECK(std::cos(sol.theta_rad[2]) == doctest::Approx(c3));
    // Erratum: Eq. 42 prints the linear term as +(h3 - s2) s1. Its roots are -(our roots), and they fail Eq. 38.
    const double s1_printed = -b / 2 + std::sqrt(D) / 2;
    const double c1_printed = (h2 * h2 + b * b - 2 * s1_printed * b) / (2 * h2);
    CHECK(std::abs(s1_printed * s1_printed + c1_printed * c1_printed - 1.0) > 1e-3);
  }
}
