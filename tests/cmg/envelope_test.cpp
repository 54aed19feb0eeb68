#include <algorithm>
#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include "cmg/envelope.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

// Radius of the Minkowski sum of the y–z disk (CMGs 1, 3) and the x–z disk (CMGs 2, 4), radius R = 2hw each, along
// the unit vector u, by bisection on membership: t u = p + q with p = (0, p2, p3) and q = (q1, 0, q3) forces p2 = t u2
// and q1 = t u1, and p3 + q3 = t u3 has a solution iff |t u3| <= √(R² − t² u2²) + √(R² − t² u1²). The
// body is convex and holds the origin, so the members of the ray form one interval [0, r].
double brute_force_radius(const Eigen::Vector3d& u, double hw) {
  const double R = 2.0 * hw;
  auto inside = [&](double t) {
    const double a = R * R - t * t * u[1] * u[1], b = R * R - t * t * u[0] * u[0];
    return a >= 0.0 && b >= 0.0 && std::abs(t * u[2]) <= std::sqrt(a) + std::sqrt(b);
  };
  double lo = 0.0, hi = 2.0 * R;  // every point of the sum is within R + R of the origin
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (lo + hi);
    (inside(mid) ? lo : hi) = mid;
  }
  return lo;
}

}  // namespace

TEST_CASE("Table 1 matches a brute-force radius of the Minkowski sum of the two pair disks over 1000 directions") {
  const double hw = 0.05;
  int counts[3] = {0, 0, 0};
  double worst = 0.0;
  for (int i = 0; i < 1200; ++i) {
    const Eigen::Vector3d u = test::random_unit_vector();
    const EnvelopeRadius env = envelope_radius(u, hw);
    const double ref = brute_force_radius(u, hw);
    worst = std::max(worst, std::abs(env.h_env_Nms - ref) / ref);
    ++counts[static_cast<int>(env.type)];
    REQUIRE(env.h_env_Nms == doctest::Approx(ref).epsilon(1e-12));
  }
  MESSAGE("worst relative difference " << worst);
  // All three faces of Table 1 were exercised.
  CHECK(counts[0] > 100);
  CHECK(counts[1] > 100);
  CHECK(counts[2] > 100);
}

TEST_CASE("Table 1 types and values on the axes and on the 2H/4H border") {
  const double hw = 0.05;
  CHECK(envelope_radius({1, 0, 0}, hw).type == EnvelopeType::k2Hx);
  CHECK(envelope_radius({-3, 0, 0}, hw).h_env_Nms == doctest::Approx(2 * hw));
  CHECK(envelope_radius({0, 1, 0}, hw).type == EnvelopeType::k2Hy);
  const EnvelopeRadius z = envelope_radius({0, 0, -2}, hw);
  CHECK(z.type == EnvelopeType::k4H);
  CHECK(z.h_env_Nms == doctest::Approx(4 * hw));  // all four CMGs along z
  // On the border |ĥ1| = √2/2 the 2H-x and 4H formulas agree (the envelope is continuous).
  const Eigen::Vector3d b(1.0, 0.0, 1.0);
  const double r_2h = 2 * hw / (1 / std::sqrt(2.0));
  const double r_4h = 4 * hw * (1 / std::sqrt(2.0)) / std::sqrt(1.0);
  CHECK(r_2h == doctest::Approx(r_4h));
  CHECK(envelope_radius(b, hw).h_env_Nms == doctest::Approx(r_2h));
}

TEST_CASE(
    "Eq. 19 as printed (ĥ2² + ĥ3³ ≤ ĥ1²) misclassifies directions that Eq. 20 and Table 1 place on the 4H "
    "sheet") {
  // Erratum: with the cube, ĥ = (0.6, 0, -0.8) satisfies the printed inequality (0 - 0.512 ≤ 0.36), although
  // ĥ1² = 0.36 < 1/2; the 2H formula there would give 2hw/0.6 > the true radius.
  const double hw = 1.0;
  const Eigen::Vector3d u(0.6, 0.0, -0.8);
  CHECK(u[1] * u[1] + std::pow(u[2], 3) <= u[0] * u[0]);  // printed Eq. 19 holds
  CHECK_FALSE(u[1] * u[1] + u[2] * u[2] <= u[0] * u[0]);  // corrected Eq. 19 does not
  const double truth = brute_force_radius(u, hw);
  CHECK(std::abs(envelope_radius(u, hw).h_env_Nms / truth - 1) < 1e-6);
  CHECK(2 * hw / 0.6 > truth * 1.02);  // 3.33 hw against 3.2 hw
}

TEST_CASE("Near the corner edges |ĥ1| = |ĥ2| = √2/2 the radius stays 2√2 hw, where Eq. 29 as printed cancels") {
  const double hw = 0.05;
  for (double eps : {0.0, 1e-17, 1e-12, 1e-8, 1e-5}) {
    for (double sx : {1.0, -1.0}) {
      const Eigen::Vector3d u = Eigen::Vector3d(sx, 1.0, eps).normalized();
      CAPTURE(eps);
      const double r = envelope_radius(u, hw).h_env_Nms;
      CHECK(r == doctest::Approx(2.0 * std::sqrt(2.0) * hw).epsilon(1e-9));
      CHECK(r <= brute_force_radius(u, hw) * (1 + 1e-12));
    }
  }
}

TEST_CASE("The envelope encloses 32π hw³: the radial integral (1/3)∮ r³ dΩ of Table 1") {
  const double hw = 0.05;
  // Gauss–Legendre-free midpoint rule in (cos colatitude, longitude); r is smooth enough piecewise for 1e-4.
  const int n_mu = 800, n_phi = 800;
  double v = 0.0;
  for (int i = 0; i < n_mu; ++i) {
    const double mu = -1.0 + (i + 0.5) * 2.0 / n_mu, s = std::sqrt(1.0 - mu * mu);
    for (int j = 0; j < n_phi; ++j) {
      const double phi = (j + 0.5) * 2.0 * std::numbers::pi / n_phi;
      const double r = envelope_radius({s * std::cos(phi), s * std::sin(phi), mu}, hw).h_env_Nms;
      v += r * r * r / 3.0;
    }
  }
  v *= (2.0 / n_mu) * (2.0 * std::numbers::pi / n_phi);
  CHECK(v == doctest::Approx(momentum_set_volume(hw)).epsilon(1e-4));
  CHECK(momentum_set_volume(hw) == doctest::Approx(32.0 * std::numbers::pi * hw * hw * hw));
}

TEST_CASE("Membership: sums of points of the two disks are inside, and points just past the envelope are outside") {
  const double hw = 0.05, r = 2 * hw;
  for (int i = 0; i < 2000; ++i) {
    const double a = test::uniform(0, 2 * std::numbers::pi), ra = r * std::sqrt(test::uniform(0, 1));
    const double b = test::uniform(0, 2 * std::numbers::pi), rb = r * std::sqrt(test::uniform(0, 1));
    const Eigen::Vector3d p(0.0, ra * std::cos(a), ra * std::sin(a)), q(rb * std::cos(b), 0.0, rb * std::sin(b));
    REQUIRE(is_in_momentum_set(p + q, hw));
    const Eigen::Vector3d u = test::random_unit_vector();
    const double h_env = envelope_radius(u, hw).h_env_Nms;
    REQUIRE(is_in_momentum_set(u * h_env * (1 - 1e-9), hw));
    REQUIRE_FALSE(is_in_momentum_set(u * h_env * (1 + 1e-9), hw));
  }
}
