#include <cmath>
#include <stdexcept>

#include <doctest/doctest.h>

#include "maneuver/direction_set.h"
#include "maneuver/sphere_spline.h"

using namespace cmgatlas;

namespace {

double smooth_field(const Eigen::Vector3d& u) { return 3.0 + u.x() * u.x() - 0.5 * u.z() + 0.3 * u.x() * u.y(); }

}  // namespace

TEST_CASE("SphereSpline: exact at its nodes, exact for linear fields, close to a smooth field between the nodes") {
  const DirectionSet nodes = make_direction_set("latlong:20");
  std::vector<double> f, lin;
  for (const auto& u : nodes.directions) f.push_back(smooth_field(u)), lin.push_back(1.0 + 2.0 * u.x() - u.z());
  const SphereSpline s(nodes.directions, f), l(nodes.directions, lin);
  for (size_t i = 0; i < nodes.directions.size(); ++i)
    REQUIRE(s(nodes.directions[i]) == doctest::Approx(f[i]).epsilon(1e-9));
  const DirectionSet fine = make_direction_set("icosphere:4");
  double worst = 0.0, worst_lin = 0.0;
  for (const auto& u : fine.directions) {
    worst = std::max(worst, std::abs(s(u) - smooth_field(u)));
    worst_lin = std::max(worst_lin, std::abs(l(u) - (1.0 + 2.0 * u.x() - u.z())));
  }
  CHECK(worst_lin < 1e-9);
  CHECK(worst < 2e-3);  // nodes 20° apart
  CHECK_THROWS_AS(
      SphereSpline({Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()}, {1.0, 2.0, 3.0}),
      std::invalid_argument);
}
