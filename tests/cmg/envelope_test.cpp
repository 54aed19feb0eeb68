#include <algorithm>
#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include "cmg/envelope.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

// Support function of the Minkowski sum of the y–z disk (CMGs 1, 3) and the x–z disk (CMGs 2, 4), radius 2hw each:
// the sum of the disks' support functions, 2hw(√(n2² + n3²) + √(n1² + n3²)).
double support(const Eigen::Vector3d& n, double hw) {
  return 2.0 * hw * (std::hypot(n[1], n[2]) + std::hypot(n[0], n[2]));
}

// Radial function of a convex body from its support function: r(u) = min over n with n·u = 1 of h(n), since h is
// positively homogeneous. h is a sum of norms, so this is a convex problem on the plane n = u + a t1 + b t2: a grid
// search that zooms in on its best cell finds the global minimum.
double brute_force_radius(const Eigen::Vector3d& u, double hw) {
  const Eigen::Vector3d t1 = u.unitOrthogonal(), t2 = u.cross(t1);
  double ca = 0.0, cb = 0.0, span = 4.0, best = support(u, hw);
  const int m = 20;
  while (span > 1e-12) {
    double ba = ca, bb = cb;
    for (int i = 0; i <= m; ++i) {
      for (int j = 0; j <= m; ++j) {
        const double a = ca + span * (i - m / 2) / m, b = cb + span * (j - m / 2) / m;
        if (const double v = support(u + a * t1 + b * t2, hw); v < best) best = v, ba = a, bb = b;
      }
    }
    ca = ba, cb = bb, span *= 0.5;
  }
  return best;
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
    // Any normal bounds the radius from above, so Table 1 may not exceed the brute force; the search converges to 1e-6.
    REQUIRE(env.h_env_Nms <= ref * (1 + 1e-12));
    REQUIRE(ref <= env.h_env_Nms * (1 + 1e-6));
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

TEST_CASE("Eq. 19 as printed (ĥ2² + ĥ3³ ≤ ĥ1²) misclassifies directions that Eq. 20 and Table 1 place on the 4H sheet") {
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
