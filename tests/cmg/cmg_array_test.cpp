#include <cmath>
#include <limits>
#include <numbers>

#include <doctest/doctest.h>

#include "cmg/cmg_array.h"
#include "cmg/envelope.h"
#include "cmg/roof_array.h"
#include "errors/input_error.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// min over u with u·d > 0 of f(u) / (u·d), for a support function f (convex, positively homogeneous): the radius
// along d of the convex body it supports. By brute force: the best of `samples` random u, then a random search in the
// plane u·d = 1 whose step shrinks while it fails, which gets past the kinks where the minimiser sits on a seam.
template <class F>
double radius_by_search(const F& f, const Eigen::Vector3d& d, int samples) {
  Eigen::Vector3d best_u = d;
  double best = f(d);
  for (int j = 0; j < samples; ++j) {
    Eigen::Vector3d w = test::random_unit_vector();
    if (w.dot(d) < 0.0) w = -w;
    if (w.dot(d) < 1e-3) continue;
    w /= w.dot(d);
    if (const double v = f(w); v < best) best = v, best_u = w;
  }
  const Eigen::Vector3d b1 = d.unitOrthogonal(), b2 = d.cross(b1);
  for (double step = 0.1; step > 1e-9;) {
    bool improved = false;
    for (int j = 0; j < 40 && !improved; ++j) {
      const double a = test::uniform(0, 2 * std::numbers::pi);
      const Eigen::Vector3d w = best_u + step * (std::cos(a) * b1 + std::sin(a) * b2);
      if (const double v = f(w); v < best) best = v, best_u = w, improved = true;
    }
    if (!improved) step *= 0.5;
  }
  return best;
}

}  // namespace

TEST_CASE("The pyramid at 90° is the paper's roof: the same momentum and Jacobian for every θ (Eqs. 7, 9)") {
  const CmgArray roof = CmgArray::pyramid(90 * kDeg);
  for (int k = 0; k < 200; ++k) {
    const Vector4d th(test::uniform(-4, 4), test::uniform(-4, 4), test::uniform(-4, 4), test::uniform(-4, 4));
    CHECK((roof.momentum(th, 0.07) - cmg_momentum(th, 0.07)).norm() < 1e-14);
    CHECK((roof.jacobian(th) - cmg_jacobian(th)).norm() < 1e-14);
  }
  // θ0 = [30, -30, 30, -30]° has zero momentum for every skew angle.
  const Eigen::Vector4d theta0(30 * kDeg, -30 * kDeg, 30 * kDeg, -30 * kDeg);
  for (double beta : {30.0, 54.74, 70.0, 90.0})
    CHECK(CmgArray::pyramid(beta * kDeg).momentum(theta0, 1).norm() < 1e-15);
}

TEST_CASE("The envelope by support function agrees with the roof's Table 1 in every direction") {
  const CmgArray roof = CmgArray::roof();
  for (int k = 0; k < 300; ++k) {
    const Eigen::Vector3d d = test::random_unit_vector();
    CAPTURE(d.transpose());
    CHECK(roof.envelope_radius(d, 0.05) == doctest::Approx(envelope_radius(d, 0.05).h_env_Nms).epsilon(1e-9));
  }
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 0, 1),
                                   Eigen::Vector3d(1, 1, 0), Eigen::Vector3d(1, 1, 1)})
    CHECK(roof.envelope_radius(d, 1.0) == doctest::Approx(envelope_radius(d, 1.0).h_env_Nms).epsilon(1e-9));
}

TEST_CASE("The standard pyramid's envelope: r(z) = 4 hw sin β = 3.266 hw and r(x) = 3.155 hw at β = 54.74°") {
  const CmgArray p = CmgArray::pyramid(54.74 * kDeg);
  CHECK(p.envelope_radius(Eigen::Vector3d::UnitZ(), 1.0) == doctest::Approx(4 * std::sin(54.74 * kDeg)).epsilon(1e-9));
  CHECK(p.envelope_radius(Eigen::Vector3d::UnitZ(), 1.0) == doctest::Approx(3.266).epsilon(2e-4));
  CHECK(p.envelope_radius(Eigen::Vector3d::UnitX(), 1.0) == doctest::Approx(3.155).epsilon(2e-4));
}

TEST_CASE("On random arrays the envelope point is a reachable momentum with every gimbal at its support") {
  // Optimality of the minimiser u: the momentum with each CMG along P_i u (its largest u-component) is r(d) d, a sum
  // of disk points, so reachable; and a brute-force search over u finds no smaller bound.
  for (int k = 0; k < 40; ++k) {
    const int n = 3 + k % 4;
    std::vector<Eigen::Vector3d> g(n), a(n);
    for (int i = 0; i < n; ++i) {
      g[i] = test::random_unit_vector();
      a[i] = g[i].unitOrthogonal();
    }
    const CmgArray arr = CmgArray::custom(g, a, "array");
    const Eigen::Vector3d d = test::random_unit_vector();
    Eigen::Vector3d u;
    const double r = arr.envelope_radius(d, 0.3, &u);
    CHECK(u.dot(d) == doctest::Approx(1.0));
    // A CMG whose gimbal axis is along u (|P_i u| = 0, a seam) may point anywhere in its disk: the rest must then
    // leave a remainder that those CMGs can make, at most hw each.
    Eigen::Vector3d h = Eigen::Vector3d::Zero();
    int seams = 0;
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d pu = u - arr.gimbal_axis(i) * arr.gimbal_axis(i).dot(u);
      if (pu.norm() > 1e-5)
        h += 0.3 * pu.normalized();
      else
        ++seams;
    }
    CAPTURE(k);
    CAPTURE(seams);
    if (seams == 0)
      CHECK((h - r * d).norm() < 1e-6 * r);
    else
      CHECK((h - r * d).norm() <= 0.3 * seams * (1 + 1e-6));
    // Brute force over u: s(u)/(u·d) ≥ r(d) for every u with u·d > 0 (the radial function of a convex body from its
    // support function), and a search comes close to the minimum.
    const double searched = radius_by_search([&](const Eigen::Vector3d& w) { return arr.support(w, 0.3); }, d, 2000);
    CHECK(r <= searched * (1 + 1e-12));
    CHECK(r >= searched * (1 - 1e-6));
  }
}

TEST_CASE("Envelope radii against a brute-force Minkowski sum of sampled gimbal circles, for random arrays") {
  // Brute force, sharing nothing with the solver: each CMG's circle sampled at 720 angles, the support of their
  // Minkowski sum along u the sum of each circle's largest sample along u, and the radius along d the least
  // s(u) / (u·d) found by a random search over u. Sampling the circles lowers s by at most 1 - cos(0.25°) ≈ 1e-5,
  // and the search may stop above the minimum: the solver's radius must lie between the two within their errors.
  // Random arrays, then the 6-CMG pyramid, the pyramid with CMG 1 failed and the mixed-skew pyramid, twice each.
  const std::vector<CmgArray> flown = test::flown_arrays();
  for (int k = 0; k < 18; ++k) {
    const CmgArray arr = k < 12 ? test::random_cmg_array(3 + k % 4) : flown[static_cast<size_t>(k - 12) % 3];
    const int n = arr.size();
    const double hw = 0.7;
    std::vector<std::vector<Eigen::Vector3d>> circle(n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < 720; ++j) {
        const double t = 2 * std::numbers::pi * j / 720;
        circle[i].push_back(
            hw * (std::cos(t) * arr.reference_dir(i) + std::sin(t) * arr.gimbal_axis(i).cross(arr.reference_dir(i))));
      }
    const Eigen::Vector3d d = test::random_unit_vector();
    auto sampled_support = [&](const Eigen::Vector3d& u) {
      double s = 0.0;
      for (int i = 0; i < n; ++i) {
        double best = -1e300;
        for (const Eigen::Vector3d& p : circle[i]) best = std::max(best, p.dot(u));
        s += best;
      }
      return s;
    };
    const double brute = radius_by_search(sampled_support, d, 4000);
    const double r = arr.envelope_radius(d, hw);
    CAPTURE(k);
    MESSAGE(n << " CMGs: radius " << r / hw << " hw, brute force " << brute / hw << " hw");
    CHECK(r <= brute * (1 + 2e-5));
    CHECK(r >= brute * (1 - 1e-4));
  }
}

TEST_CASE("A custom array is validated field by field") {
  const std::vector<Eigen::Vector3d> g3 = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                           Eigen::Vector3d::UnitZ()};
  const std::vector<Eigen::Vector3d> a3 = {Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),
                                           Eigen::Vector3d::UnitX()};
  CHECK(CmgArray::custom(g3, a3, "array").size() == 3);
  CHECK_THROWS_WITH_AS(CmgArray::custom({g3[0], g3[1]}, {a3[0], a3[1]}, "array"),
                       "array.gimbal_axes: 2 rows; an array has 3 to 8 CMGs", InputError);
  CHECK_THROWS_WITH_AS(CmgArray::custom(g3, {a3[0], a3[1]}, "array"),
                       "array.reference_dirs: 2 rows for 3 gimbal axes; give one per CMG", InputError);
  std::vector<Eigen::Vector3d> bad = a3;
  bad[1] = Eigen::Vector3d(0, 1, 1);
  CHECK_THROWS_AS(CmgArray::custom(g3, bad, "array"), InputError);
  const std::vector<Eigen::Vector3d> parallel(3, Eigen::Vector3d::UnitZ());
  const std::vector<Eigen::Vector3d> in_plane = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                                 Eigen::Vector3d(1, 1, 0)};
  CHECK_THROWS_WITH_AS(CmgArray::custom(parallel, in_plane, "array"),
                       "array.gimbal_axes: all parallel; the array cannot produce momentum along them", InputError);
}

TEST_CASE("Singular states S_ε(u) have det(AAᵀ) ≤ 1e-9 hw⁶: the pyramid at 54.74° and 70°, a random array") {
  std::vector<CmgArray> arrays = {CmgArray::pyramid(54.74 * kDeg), CmgArray::pyramid(70 * kDeg)};
  std::vector<Eigen::Vector3d> g(5), a(5);
  for (int i = 0; i < 5; ++i) g[i] = test::random_unit_vector(), a[i] = g[i].unitOrthogonal();
  arrays.push_back(CmgArray::custom(g, a, "array"));
  const double hw = 0.4;
  for (const CmgArray& arr : arrays) {
    const int n = arr.size();
    for (int k = 0; k < 300; ++k) {
      const Eigen::Vector3d u = test::random_unit_vector();
      std::vector<int> signs(n);
      for (int i = 0; i < n; ++i) signs[i] = test::uniform(0, 1) < 0.5 ? -1 : 1;
      const Eigen::VectorXd th = arr.singular_angles(u, signs);
      // The state's momentum is S_ε(u), and A(θ) loses rank along u.
      CHECK((arr.momentum(th, hw) - arr.singular_momentum(u, signs, hw)).norm() < 1e-12);
      const Eigen::Matrix3Xd A = hw * arr.jacobian(th);
      CHECK((A * A.transpose()).determinant() <= 1e-9 * std::pow(hw, 6));
      CHECK((A.transpose() * u).norm() < 1e-12);
    }
  }
}

TEST_CASE("The envelope is elliptic everywhere, and the standard pyramid has internal elliptic and hyperbolic states") {
  // All ε_i = +1 makes diag(h_i·u) = diag(hw |P_i u|) positive: definite on any subspace (elliptic). One ε_i = -1
  // gives the pyramid's inner surfaces, known to hold both classes (Kurokawa): elliptic states there are the ones
  // null motion cannot escape.
  const CmgArray p = CmgArray::pyramid(54.74 * kDeg);
  int inner_elliptic = 0, inner_hyperbolic = 0;
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d u = test::random_unit_vector();
    CHECK(p.singular_class(p.singular_angles(u, {1, 1, 1, 1}), u) == CmgArray::SingularClass::kElliptic);
    std::vector<int> one_minus = {1, 1, 1, 1};
    one_minus[k % 4] = -1;
    const CmgArray::SingularClass c = p.singular_class(p.singular_angles(u, one_minus), u);
    inner_elliptic += c == CmgArray::SingularClass::kElliptic;
    inner_hyperbolic += c == CmgArray::SingularClass::kHyperbolic;
  }
  MESSAGE("one sign -1: " << inner_elliptic << " elliptic, " << inner_hyperbolic << " hyperbolic of 2000");
  CHECK(inner_elliptic > 50);
  CHECK(inner_hyperbolic > 50);
}

TEST_CASE("A rest state near a start: zero momentum, and the start itself when it is one") {
  const CmgArray p = CmgArray::pyramid(54.74 * kDeg);
  const Eigen::Vector4d rest(30 * kDeg, -30 * kDeg, 30 * kDeg, -30 * kDeg);
  CHECK(*p.rest_state_near(rest) == Eigen::VectorXd(rest));
  // CMGs 2 to 4 of it: their rest states are isolated; from any start the one found has h = 0 and is the nearest of
  // those the 65 starts reach (no start ends closer).
  const CmgArray three = p.without({1}, "array.failed");
  for (int k = 0; k < 20; ++k) {
    const Eigen::Vector3d start(test::uniform(-3, 3), test::uniform(-3, 3), test::uniform(-3, 3));
    const std::optional<Eigen::VectorXd> r = three.rest_state_near(start);
    REQUIRE(r);
    CHECK(three.momentum(*r, 1.0).norm() < 1e-12);
    CHECK(r->cwiseAbs().maxCoeff() <= std::numbers::pi);
  }
}
