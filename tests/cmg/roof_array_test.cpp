#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include "cmg/roof_array.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

Vector4d random_theta() {
  return Vector4d(test::uniform(-4, 4), test::uniform(-4, 4), test::uniform(-4, 4), test::uniform(-4, 4));
}

}  // namespace

TEST_CASE("Binet–Cauchy: det(AAᵀ) = Σ det(A_i)² (Eq. 11) = the closed form of Eq. 12") {
  for (int k = 0; k < 500; ++k) {
    const Vector4d th = random_theta();
    const Matrix34d A = cmg_jacobian(th);
    double sum = 0.0;
    for (int drop = 0; drop < 4; ++drop) {
      Eigen::Matrix3d Ai;
      for (int c = 0, j = 0; c < 4; ++c)
        if (c != drop) Ai.col(j++) = A.col(c);
      sum += std::pow(Ai.determinant(), 2);
    }
    const double det = singularity_measure(th);
    REQUIRE(det == doctest::Approx(sum).epsilon(1e-10).scale(1.0));
    REQUIRE(singularity_measure_eq12(th) == doctest::Approx(det).epsilon(1e-10).scale(1.0));
  }
}

TEST_CASE("A (Eq. 9) equals central differences of h_cmg (Eq. 7) divided by hw") {
  const double hw = 0.05, step = 1e-6;
  for (int k = 0; k < 200; ++k) {
    const Vector4d th = random_theta();
    const Matrix34d A = cmg_jacobian(th);
    for (int i = 0; i < 4; ++i) {
      Vector4d p = th, m = th;
      p[i] += step;
      m[i] -= step;
      const Eigen::Vector3d fd = (cmg_momentum(p, hw) - cmg_momentum(m, hw)) / (2 * step * hw);
      REQUIRE((fd - A.col(i)).norm() < 1e-8);
    }
  }
}

TEST_CASE("The singular states of Eq. 13 have det(AAᵀ) = 0, and θ0 of Table 2 is not singular") {
  const double pi = std::numbers::pi;
  for (int k = 0; k < 100; ++k) {
    const double a = test::uniform(-pi, pi), b = test::uniform(-pi, pi);
    CHECK(std::abs(singularity_measure(Vector4d(a, b, pi - a, pi - b))) < 1e-12);  // Eq. 13 case 1
    CHECK(std::abs(singularity_measure(Vector4d(0.0, a, pi, b))) < 1e-12);         // case 2
    CHECK(std::abs(singularity_measure(Vector4d(a, 0.0, b, 0.0))) < 1e-12);        // case 3
  }
  const Vector4d theta0 = Vector4d(30, -30, 30, -30) * pi / 180;
  CHECK(singularity_measure(theta0) > 0.1);
  CHECK(cmg_momentum(theta0, 0.05).norm() < 1e-15);
}

TEST_CASE("wrap_angle maps into the half-open interval from -π to π, and the travel is the short way round") {
  const double pi = std::numbers::pi;
  CHECK(wrap_angle(pi) == doctest::Approx(pi));
  CHECK(wrap_angle(-pi) == doctest::Approx(pi));
  CHECK(wrap_angle(3 * pi / 2) == doctest::Approx(-pi / 2));
  CHECK(wrap_angle(-7.0) == doctest::Approx(-7.0 + 2 * pi));
  CHECK(gimbal_travel_inf(Vector4d(pi - 0.1, 0, 0, 0), Vector4d(-pi + 0.1, 0, 0, 0)) == doctest::Approx(0.2));
}
