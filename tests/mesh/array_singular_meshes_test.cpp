#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>

#include <doctest/doctest.h>

#include "cmg/cmg_array.h"
#include "mesh/array_singular_meshes.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

const PointArray& array_named(const MeshData& m, const std::string& name) {
  for (const PointArray& a : m.arrays)
    if (a.name == name) return a;
  FAIL("no array " << name << " in " << m.name);
  throw;
}

Eigen::VectorXd vertex_angles(const MeshData& m, int n, size_t v) {
  Eigen::VectorXd th(n);
  for (int i = 0; i < n; ++i) th[i] = array_named(m, "theta" + std::to_string(i + 1) + "_deg").values[v] * kDeg;
  return th;
}

// The vertices on edges that only one face uses: where a surface ends.
std::vector<int> boundary_vertices(const MeshData& m) {
  std::map<std::pair<int, int>, int> uses;
  for (const auto& f : m.faces)
    for (int k = 0; k < 3; ++k) ++uses[{std::min(f[k], f[(k + 1) % 3]), std::max(f[k], f[(k + 1) % 3])}];
  std::vector<char> on(m.positions.size(), 0);
  for (const auto& [e, count] : uses)
    if (count == 1) on[e.first] = on[e.second] = 1;
  std::vector<int> out;
  for (size_t v = 0; v < on.size(); ++v)
    if (on[v]) out.push_back(static_cast<int>(v));
  return out;
}

}  // namespace

TEST_CASE("Every singular-mesh vertex, mapped back to its gimbal angles, has det(AAᵀ) ≤ 1e-9 hw⁶") {
  // The pyramid at 54.74° and 70° and a random 5-CMG array. The angles are the ones the mesh carries (in degrees):
  // they must give the vertex's momentum and a rank-deficient A, and the class the mesh carries.
  const double hw = 0.3;
  struct Case {
    CmgArray array;
    size_t surfaces;  // 2^(n-1): no two sign sets of these arrays give the same surface
  };
  const std::vector<CmgArray> flown = test::flown_arrays();  // 6 CMGs, 3 (CMG 1 failed), mixed skews
  const Case cases[] = {{CmgArray::pyramid(54.74 * kDeg), 8},
                        {CmgArray::pyramid(70 * kDeg), 8},
                        {test::random_cmg_array(5), 16},
                        {flown[0], 32},
                        {flown[1], 4},
                        {flown[2], 8}};
  for (const Case& c : cases) {
    const int n = c.array.size();
    int collapsed = -1;
    const std::vector<MeshData> meshes = array_singular_meshes(c.array, hw, 3, &collapsed);
    CHECK(meshes.size() == c.surfaces);
    CHECK(collapsed == 0);
    int external = 0;
    double worst_det = 0.0, worst_pos = 0.0;
    size_t vertices = 0;
    for (const MeshData& m : meshes) {
      external += m.is_external;
      const PointArray& cls = array_named(m, "singular_class");
      for (size_t v = 0; v < m.positions.size(); ++v, ++vertices) {
        const Eigen::VectorXd th = vertex_angles(m, n, v);
        worst_pos = std::max(worst_pos, (c.array.momentum(th, hw) - m.positions[v]).norm());
        const Eigen::Matrix3Xd A = hw * c.array.jacobian(th);
        worst_det = std::max(worst_det, (A * A.transpose()).determinant());
        CHECK(std::abs(cls.values[v]) <= 1.0);
      }
    }
    MESSAGE(n << " CMGs: " << meshes.size() << " surfaces, " << vertices << " vertices, largest det(AAᵀ) / hw⁶ "
              << worst_det / std::pow(hw, 6) << ", largest |h(θ) - vertex| / hw " << worst_pos / hw);
    CHECK(external == 1);
    CHECK(worst_det <= 1e-9 * std::pow(hw, 6));
    CHECK(worst_pos < 1e-9 * hw);
  }
}

TEST_CASE("The surfaces end on the seam circles, where the surface with that sign flipped begins") {
  // Near u = ±g_i the momentum of CMG i turns through its whole gimbal plane. A face that spanned a seam would keep
  // an edge of order hw at every level; here the longest edge halves with each level, every surface ends on the limit
  // circle, and every point of that end is on another surface's end (the sign set with ε_i flipped).
  const double hw = 1.0;
  for (const CmgArray& arr : {CmgArray::pyramid(54.74 * kDeg), test::random_cmg_array(4)}) {
    std::vector<MeshData> meshes;
    double last = 0.0;
    for (int level : {3, 4}) {
      meshes = array_singular_meshes(arr, hw, level);
      double longest = 0.0;
      for (const MeshData& m : meshes)
        for (const auto& f : m.faces)
          for (int k = 0; k < 3; ++k)
            longest = std::max(longest, (m.positions[f[k]] - m.positions[f[(k + 1) % 3]]).norm());
      MESSAGE("level " << level << ": longest edge " << longest << " hw");
      if (level > 3) CHECK(longest < 0.75 * last);
      last = longest;
    }
    // Every end vertex, sorted along x: a match is within 1e-9 hw in x first.
    struct End {
      double x;
      size_t surface;
      Eigen::Vector3d p;
    };
    std::vector<End> all;
    for (size_t s = 0; s < meshes.size(); ++s)
      for (int v : boundary_vertices(meshes[s])) all.push_back({meshes[s].positions[v].x(), s, meshes[s].positions[v]});
    std::sort(all.begin(), all.end(), [](const End& a, const End& b) { return a.x < b.x; });
    int unmatched = 0;
    const int ends = static_cast<int>(all.size());
    for (size_t k = 0; k < all.size(); ++k) {
      bool found = false;
      for (size_t o = k; o-- > 0 && all[k].x - all[o].x < 1e-9 * hw && !found;)
        found = all[o].surface != all[k].surface && (all[o].p - all[k].p).norm() < 1e-9 * hw;
      for (size_t o = k + 1; o < all.size() && all[o].x - all[k].x < 1e-9 * hw && !found; ++o)
        found = all[o].surface != all[k].surface && (all[o].p - all[k].p).norm() < 1e-9 * hw;
      unmatched += !found;
    }
    MESSAGE(ends << " end vertices, " << unmatched << " unmatched");
    CHECK(ends > 0);
    CHECK(unmatched == 0);
  }
}

TEST_CASE(
    "At β = 90° the general surfaces lie on the roof's singular sheets (Eq. 14), and collapsed sign sets are left "
    "out") {
  // The roof's opposite gimbal axes (g_3 = -g_1, g_4 = -g_2) make S_ε a circle or a point unless ε_1 = ε_3 and
  // ε_2 = ε_4 (two circles and a point, collapsed): the two left are the envelope and
  // S = 2 hw (P_1 u/|P_1 u| - P_2 u/|P_2 u|). Both must lie on Eq. 14's sheets x = 2hw cos a, y = 2hw cos b,
  // z = ±2hw (sin b ± sin a), computed here from the paper, not the array.
  const double hw = 0.05;
  int collapsed = -1;
  const std::vector<MeshData> meshes = array_singular_meshes(CmgArray::pyramid(90 * kDeg), hw, 3, &collapsed);
  CHECK(meshes.size() == 2);
  CHECK(collapsed == 3);
  double worst = 0.0;
  for (const MeshData& m : meshes) {
    for (const Eigen::Vector3d& h : m.positions) {
      const double X = h.x() / (2 * hw), Y = h.y() / (2 * hw), Z = std::abs(h.z()) / (2 * hw);
      REQUIRE(std::abs(X) <= 1 + 1e-12);
      REQUIRE(std::abs(Y) <= 1 + 1e-12);
      const double sa = std::sqrt(std::max(0.0, 1 - X * X)), sb = std::sqrt(std::max(0.0, 1 - Y * Y));
      worst = std::max(worst, std::min(std::abs(Z - (sa + sb)), std::abs(Z - std::abs(sa - sb))));
    }
  }
  MESSAGE("largest distance from Eq. 14 in z: " << worst << " (2 hw)");
  CHECK(worst < 1e-9);
}

TEST_CASE("The standard pyramid's meshes carry its internal elliptic states, and its envelope is elliptic") {
  const std::vector<MeshData> meshes = array_singular_meshes(CmgArray::pyramid(54.74 * kDeg), 1.0, 3);
  int inner_elliptic = 0, inner_hyperbolic = 0, outer_not_elliptic = 0;
  for (const MeshData& m : meshes) {
    for (double c : array_named(m, "singular_class").values) {
      if (m.is_external) {
        outer_not_elliptic += c != 1.0;
      } else {
        inner_elliptic += c == 1.0;
        inner_hyperbolic += c == -1.0;
      }
    }
  }
  MESSAGE("inner: " << inner_elliptic << " elliptic, " << inner_hyperbolic << " hyperbolic vertices");
  CHECK(outer_not_elliptic == 0);
  CHECK(inner_elliptic > 100);
  CHECK(inner_hyperbolic > 100);
}
