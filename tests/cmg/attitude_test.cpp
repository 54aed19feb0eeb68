#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include "cmg/attitude.h"
#include "test_support.h"

using namespace cmgatlas;

TEST_CASE("q̇ = ½ Ω(ω) q (Eq. 6, corrected) equals ½ q ⊗ (ω, 0) of Eq. 5, and Ω is skew") {
  for (int k = 0; k < 100; ++k) {
    const Quaternion q = quaternion_from_axis_angle(test::random_unit_vector(), test::uniform(0, 3));
    const Eigen::Vector3d w = test::random_unit_vector() * test::uniform(0, 2);
    const Quaternion expected = 0.5 * quaternion_multiply(q, Quaternion(w[0], w[1], w[2], 0.0));
    REQUIRE((quaternion_rate(q, w) - expected).norm() < 1e-14);
    REQUIRE(std::abs(q.dot(quaternion_rate(q, w))) < 1e-14);  // unit norm is kept
  }
}

TEST_CASE("Eq. 6 as printed (row 2 starting +ω3) does not keep q a unit quaternion") {
  // Erratum: the printed row 2 is [ω3, 0, ω1, ω2]; with it Ω is not skew-symmetric and q·q̇ ≠ 0.
  const Eigen::Vector3d w(0.1, 0.2, 0.3);
  Eigen::Matrix4d printed;
  printed << 0, w[2], -w[1], w[0], w[2], 0, w[0], w[1], w[1], -w[0], 0, w[2], -w[0], -w[1], -w[2], 0;
  CHECK((printed + printed.transpose()).norm() > 0.1);
  const Quaternion q = Quaternion(1, 1, 0, 0).normalized();
  CHECK(std::abs(q.dot(0.5 * printed * q)) > 1e-3);
}

TEST_CASE("A constant rate about α̂ for time φ/|ω| gives q(α̂, φ) of Eq. 4") {
  const Eigen::Vector3d axis = Eigen::Vector3d(1, -2, 0.5).normalized();
  const double rate = 0.3, phi = 1.1;
  Quaternion q(0, 0, 0, 1);
  const int n = 2000;
  const double h = phi / rate / n;
  for (int i = 0; i < n; ++i) {
    auto f = [&](const Quaternion& x) { return quaternion_rate(x, axis * rate); };
    const Quaternion k1 = f(q), k2 = f(q + 0.5 * h * k1), k3 = f(q + 0.5 * h * k2), k4 = f(q + h * k3);
    q += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  CHECK(attitude_error_angle(q, quaternion_from_axis_angle(axis, phi)) < 1e-10);
  CHECK(attitude_error_angle(Quaternion(0, 0, 0, 1), quaternion_from_axis_angle(axis, phi)) == doctest::Approx(phi));
}
