#include <algorithm>
#include <cmath>
#include <numbers>

#include <doctest/doctest.h>

#include "cmg/envelope.h"
#include "cmg/inverse_kinematics.h"
#include "cmg/roof_array.h"
#include "mesh/mesh_cgal.h"
#include "mesh/surface_meshes.h"
#include "test_support.h"

using namespace cmgatlas;

TEST_CASE("The envelope mesh is closed, outward, free of self-intersection, and its volume converges to 32π hw³") {
  const double hw = 0.05, exact = 32.0 * std::numbers::pi * hw * hw * hw;
  double last_err = 1.0, last_radial = 1.0;
  for (int level : {3, 5}) {
    const MeshData m = envelope_mesh(hw, level);
    const MeshChecks c = check_mesh(m, true);
    CAPTURE(level);
    CHECK(c.is_closed);
    CHECK(c.is_manifold);
    REQUIRE(c.is_outward.has_value());
    CHECK(*c.is_outward);
    REQUIRE(c.self_intersects.has_value());
    CHECK_FALSE(*c.self_intersects);
    REQUIRE(c.volume.has_value());
    const double err = std::abs(*c.volume / exact - 1.0);
    const double radial = envelope_max_radial_rel_error(m, hw);
    MESSAGE("level " << level << ": volume error " << 100 * err << "%, max radial error " << 100 * radial << "%");
    CHECK(err < last_err);  // the error shrinks as the resolution rises
    CHECK(radial < last_radial);
    CHECK(*c.volume < exact);  // an inscribed polyhedron of a convex body has less volume
    last_err = err;
    last_radial = radial;
  }
  CHECK(last_err < 0.005);  // the default resolution (5) is within 0.5%
}

TEST_CASE("A flipped face is caught: the checks can fail") {
  MeshData m = envelope_mesh(0.05, 2);
  std::swap(m.faces[0][1], m.faces[0][2]);
  CHECK_FALSE(check_mesh(m, false).is_manifold);
  MeshData inward = envelope_mesh(0.05, 2);
  for (auto& f : inward.faces) std::swap(f[1], f[2]);
  const MeshChecks c = check_mesh(inward, false);
  CHECK(c.is_closed);
  CHECK_FALSE(*c.is_outward);
}

TEST_CASE("Each sheet vertex lies on a singular state: an IK solution there has det(AAᵀ) = 0") {
  const double hw = 0.05;
  const std::vector<MeshData> parts = singular_meshes(hw, 16);
  int checked = 0;
  for (const MeshData& m : parts) {
    if (m.name.rfind("sheet", 0) != 0) continue;
    for (size_t i = 0; i < m.positions.size(); i += 7) {
      const Eigen::Vector3d h0 = m.positions[i] / hw;
      // Eq. 14 comes from θ2 + θ4 = π with x = -2hw c2: the two θ4 with c4 = x/(2hw) are where to look.
      const double c4 = std::clamp(h0[0] / 2.0, -1.0, 1.0);
      double best = INFINITY;
      for (double theta4 : {std::acos(c4), -std::acos(c4)}) {
        const IkSolutions ik = inverse_kinematics(h0, theta4);
        for (int s = 0; s < ik.count; ++s) {
          REQUIRE((cmg_momentum(ik.solutions[s].theta_rad, 1.0) - h0).norm() < 1e-9);
          best = std::min(best, singularity_measure(ik.solutions[s].theta_rad));
        }
      }
      CAPTURE(m.name);
      CAPTURE(h0.transpose());
      REQUIRE(best < 1e-9);
      ++checked;
    }
  }
  CHECK(checked > 100);
  // A momentum on no singular surface has no singular solution at any θ4.
  const Eigen::Vector3d inside(0.5, 0.3, 0.2);
  double best = INFINITY;
  for (int k = 0; k < 4000; ++k) {
    const IkSolutions ik = inverse_kinematics(inside, -std::numbers::pi + k * 2 * std::numbers::pi / 4000);
    for (int s = 0; s < ik.count; ++s) best = std::min(best, singularity_measure(ik.solutions[s].theta_rad));
  }
  CHECK(best > 1e-3);
}

TEST_CASE("Disks have radius 2hw at x, y ∈ {-2hw, 0, 2hw} and the external sheets lie on the envelope") {
  const double hw = 0.05;
  for (const MeshData& m : singular_meshes(hw, 8)) {
    if (m.name.rfind("disk", 0) == 0) {
      const int axis = m.name[5] == 'x' ? 0 : 1;
      double rmax = 0.0, plane = m.positions[0][axis];
      for (const auto& p : m.positions) {
        CHECK(p[axis] == doctest::Approx(plane));
        Eigen::Vector3d q = p;
        q[axis] = 0;
        rmax = std::max(rmax, q.norm());
      }
      CHECK(rmax == doctest::Approx(2 * hw));
      CHECK((std::abs(plane) < 1e-15 || std::abs(std::abs(plane) - 2 * hw) < 1e-15));
      CHECK(m.is_external == (std::abs(plane) > hw));
    } else if (m.is_external) {
      for (const auto& p : m.positions)
        CHECK(p.norm() == doctest::Approx(envelope_radius(p, hw).h_env_Nms).epsilon(1e-9));
    }
  }
}

TEST_CASE("A time map's vertices sit at T α̂ and the hull of the directions closes it") {
  const DirectionSet set = make_direction_set("fibonacci:300");
  std::vector<double> T;
  for (const auto& d : set.directions) T.push_back(2.0 + d[0] * d[0] + 0.5 * d[2]);
  const MeshData m = timemap_mesh("t", set.directions, T, unit_sphere_triangulation(set.directions),
                                  Colormap::by_name("viridis"), ColorRange{1.5, 3.5}, "T_s");
  for (size_t i = 0; i < T.size(); ++i) CHECK(m.positions[i].norm() == doctest::Approx(T[i]));
  const MeshChecks c = check_mesh(m, true);
  CHECK(c.is_closed);
  CHECK(*c.is_outward);
  CHECK_FALSE(*c.self_intersects);
  CHECK(m.faces.size() == 2 * T.size() - 4);  // Euler: a closed triangulated sphere
}

TEST_CASE("viridis runs dark purple to yellow, and unknown names are refused") {
  const Colormap v = Colormap::by_name("viridis");
  CHECK(v(0.0) == std::array<std::uint8_t, 3>{68, 1, 84});
  CHECK(v(1.0) == std::array<std::uint8_t, 3>{253, 231, 37});
  CHECK(v(2.0) == v(1.0));  // clamped
  int last = -1;            // lightness rises monotonically (perceptually ordered)
  for (int i = 0; i <= 20; ++i) {
    const auto c = v(i / 20.0);
    const int luma = 299 * c[0] + 587 * c[1] + 114 * c[2];
    CHECK(luma > last);
    last = luma;
  }
  CHECK_THROWS(Colormap::by_name("jet"));
}

TEST_CASE("The hull triangulation of a fine latlong grid keeps every direction, closed and outward") {
  // The points go to the hull in general position (radii 1 + 1e-12 frac(0.618 i)), so that the grid's four-point
  // faces split one way in every run; on a 1° grid, next to the poles, no direction may fall inside the hull.
  const DirectionSet set = make_direction_set("latlong:1");
  const std::vector<std::array<int, 3>> faces = unit_sphere_triangulation(set.directions);
  REQUIRE(faces.size() == 2 * set.directions.size() - 4);  // a closed triangulation of the sphere (Euler)
  for (const auto& f : faces) {
    const Eigen::Vector3d a = set.directions[f[0]], b = set.directions[f[1]], c = set.directions[f[2]];
    CHECK((b - a).cross(c - a).dot(a + b + c) > 0.0);  // counter-clockwise seen from outside
  }
}
