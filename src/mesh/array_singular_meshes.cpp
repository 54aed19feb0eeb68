#include "mesh/array_singular_meshes.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <string>

#include "cmg/roof_array.h"
#include "maneuver/direction_set.h"
#include "mesh/mesh_cgal.h"
#include "mesh/surface_meshes.h"

namespace cmgatlas {
namespace {

constexpr std::array<std::uint8_t, 4> kEllipticColor = kSingularOrange;
constexpr std::array<std::uint8_t, 4> kHyperbolicColor = kSingularBlue;
constexpr std::array<std::uint8_t, 4> kDegenerateColor = {150, 150, 150, 255};
// The angle between neighbouring vertices of an icosahedron, atan 2 [rad]: an icosphere of level L has edges of
// about this over 2^L.
constexpr double kIcosahedronEdgeRad = 1.1071487177940904;
// Two seam directions closer than this are one (the roof's g_1 = -g_3) [rad].
constexpr double kSameSeamRad = 1e-9;

// A polar cap around a seam direction p (±g_i): rings of `ring_size` directions at t = δ k / K from p, k = 1..K.
struct Cap {
  Eigen::Vector3d p, e1, e2;  // e1 × e2 = p: φ counter-clockwise seen from outside
  int first_inner = 0;        // index of the innermost ring's first direction; φ_m = 2π m / ring_size
};

// The u-sphere shared by every sign set: directions, their triangles (counter-clockwise seen from outside) with a
// hole inside each cap's innermost ring, and the caps.
struct SeamSphere {
  std::vector<Eigen::Vector3d> u;
  std::vector<std::array<int, 3>> faces;
  std::vector<Cap> caps;
  int ring_size = 0;
};

double angle_between(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

SeamSphere seam_sphere(const CmgArray& arr, int level) {
  std::vector<Eigen::Vector3d> seams;
  for (int i = 0; i < arr.size(); ++i)
    for (double s : {1.0, -1.0}) {
      const Eigen::Vector3d p = s * arr.gimbal_axis(i);
      bool known = false;
      for (const Eigen::Vector3d& q : seams) known = known || angle_between(p, q) < kSameSeamRad;
      if (!known) seams.push_back(p);
    }
  double separation = std::numbers::pi;
  for (size_t i = 0; i < seams.size(); ++i)
    for (size_t j = i + 1; j < seams.size(); ++j) separation = std::min(separation, angle_between(seams[i], seams[j]));
  const double edge = kIcosahedronEdgeRad / (1 << level);
  SeamSphere sp;
  // The limit circle has radius hw (more where CMGs share the seam); ring_size puts its points about as far apart as
  // the icosphere's images elsewhere. Even, so that φ + π is a ring direction: the surface with ε_i flipped meets
  // the same circle at the same points.
  sp.ring_size = 2 * std::max(6, static_cast<int>(std::ceil(0.5 * std::numbers::pi / edge)));
  const double delta = std::min(0.35, 0.45 * separation);  // cap radius [rad], clear of the other caps
  const int rings = std::max(2, static_cast<int>(std::ceil(delta / edge)));
  const DirectionSet ico = make_direction_set("icosphere:" + std::to_string(level));
  for (const Eigen::Vector3d& u : ico.directions) {
    bool clear = true;
    for (const Eigen::Vector3d& p : seams) clear = clear && angle_between(u, p) > delta + 0.5 * edge;
    if (clear) sp.u.push_back(u);
  }
  for (const Eigen::Vector3d& p : seams) {
    Cap c{p, p.unitOrthogonal(), Eigen::Vector3d::Zero(), static_cast<int>(sp.u.size())};
    c.e2 = p.cross(c.e1);
    for (int k = 1; k <= rings; ++k) {
      const double t = delta * k / rings;
      for (int m = 0; m < sp.ring_size; ++m) {
        const double phi = 2.0 * std::numbers::pi * m / sp.ring_size;
        sp.u.push_back(std::cos(t) * p + std::sin(t) * (std::cos(phi) * c.e1 + std::sin(phi) * c.e2));
      }
    }
    sp.caps.push_back(c);
  }
  // The hull of the directions is their spherical Delaunay triangulation; its faces inside an innermost ring cover
  // the seam, where the surface is not a function of u, and are left out: the strip to the limit circle closes it.
  for (const auto& f : unit_sphere_triangulation(sp.u)) {
    bool inside = false;
    for (const Cap& c : sp.caps) {
      auto inner = [&](int v) { return v >= c.first_inner && v < c.first_inner + sp.ring_size; };
      inside = inside || (inner(f[0]) && inner(f[1]) && inner(f[2]));
    }
    if (!inside) sp.faces.push_back(f);
  }
  return sp;
}

std::string sign_name(const std::vector<int>& signs) {
  std::string s;
  for (int e : signs) s += e > 0 ? 'p' : 'm';
  return s;
}

// CMGs whose gimbal axes are parallel or opposite share P_i, so S_ε(u) = hw Σ_G w_G P_G u / |P_G u| over the groups
// G of such CMGs, with weights w_G = Σ_{i in G} ε_i: equal weights (or opposite, S_-ε(u) = S_ε(-u)) are one
// surface, and fewer than two non-zero weights make a circle or a point. Group of CMG i: the first CMG parallel to it.
std::vector<int> axis_groups(const CmgArray& arr) {
  std::vector<int> group(arr.size());
  for (int i = 0; i < arr.size(); ++i) {
    group[i] = i;
    for (int j = 0; j < i && group[i] == i; ++j)
      if (arr.gimbal_axis(i).cross(arr.gimbal_axis(j)).norm() < kSameSeamRad) group[i] = group[j];
  }
  return group;
}

// The weights w_G of a sign set, signed so that the first non-zero one is positive (ε and -ε alike).
std::vector<int> group_weights(const std::vector<int>& group, const std::vector<int>& signs) {
  std::vector<int> w(group.size(), 0);
  for (size_t i = 0; i < group.size(); ++i) w[group[i]] += signs[i];
  for (int x : w)
    if (x != 0) {
      if (x < 0)
        for (int& y : w) y = -y;
      break;
    }
  return w;
}

MeshData surface_mesh(const CmgArray& arr, const SeamSphere& sp, const std::vector<int>& signs, double hw) {
  const int n = arr.size();
  MeshData m;
  m.name = "singular_" + sign_name(signs);
  m.kind = "singular";
  bool all_plus = true;
  for (int e : signs) all_plus = all_plus && e > 0;
  m.is_external = all_plus;
  m.is_closed_surface = false;
  std::vector<Eigen::VectorXd> thetas;
  std::vector<Eigen::Vector3d> dirs;  // the singular direction of each vertex
  for (const Eigen::Vector3d& u : sp.u) thetas.push_back(arr.singular_angles(u, signs)), dirs.push_back(u);
  m.faces = sp.faces;
  for (const Cap& c : sp.caps) {
    // The limit circle: u = p, approached along e(φ_m). Where CMGs of opposite signs share the seam their circles
    // cancel and the limit is one point: a fan to it.
    const int base = static_cast<int>(thetas.size());
    std::vector<Eigen::VectorXd> limit;
    for (int k = 0; k < sp.ring_size; ++k) {
      const double phi = 2.0 * std::numbers::pi * k / sp.ring_size;
      limit.push_back(arr.singular_angles(c.p, signs, std::cos(phi) * c.e1 + std::sin(phi) * c.e2));
    }
    double spread = 0.0;
    for (const Eigen::VectorXd& th : limit)
      spread = std::max(spread, (arr.momentum(th, hw) - arr.momentum(limit[0], hw)).norm());
    const bool point = spread < 1e-12 * hw;
    for (size_t k = 0; k < (point ? 1 : limit.size()); ++k) thetas.push_back(limit[k]), dirs.push_back(c.p);
    for (int k = 0; k < sp.ring_size; ++k) {
      const int k1 = (k + 1) % sp.ring_size;
      const int a0 = c.first_inner + k, a1 = c.first_inner + k1;  // the innermost ring at φ_k, φ_k+1
      const int l0 = point ? base : base + k, l1 = point ? base : base + k1;
      // Outwards along φ_k, round to φ_k+1, back in: counter-clockwise seen from outside, as the hull's faces.
      m.faces.push_back({l0, a0, a1});
      if (!point) m.faces.push_back({l0, a1, l1});
    }
  }
  std::vector<PointArray> arrays;
  for (int i = 0; i < n; ++i) arrays.push_back({"theta" + std::to_string(i + 1) + "_deg", {}});
  arrays.push_back({"det_AAT", {}});
  arrays.push_back({"singular_class", {}});
  for (size_t v = 0; v < thetas.size(); ++v) {
    const Eigen::VectorXd& th = thetas[v];
    m.positions.push_back(arr.momentum(th, hw));
    for (int i = 0; i < n; ++i) arrays[i].values.push_back(wrap_angle(th[i]) * 180.0 / std::numbers::pi);
    const Eigen::Matrix3Xd A = arr.jacobian(th);
    arrays[n].values.push_back((A * A.transpose()).determinant());
    const CmgArray::SingularClass cls = arr.singular_class(th, dirs[v]);
    const bool elliptic = cls == CmgArray::SingularClass::kElliptic;
    const bool hyperbolic = cls == CmgArray::SingularClass::kHyperbolic;
    arrays[n + 1].values.push_back(elliptic ? 1.0 : hyperbolic ? -1.0 : 0.0);
    m.colors.push_back(elliptic ? kEllipticColor : hyperbolic ? kHyperbolicColor : kDegenerateColor);
  }
  m.arrays = std::move(arrays);
  // The surface's normal at S_ε(u) is ±u (u · dS_ε = 0): exact where the faces' normals cancel across a fold. The
  // sign follows the faces' (u · n ≥ 0 where they agree).
  compute_vertex_normals(m);
  for (size_t v = 0; v < m.normals.size(); ++v) m.normals[v] = (m.normals[v].dot(dirs[v]) < 0.0 ? -1.0 : 1.0) * dirs[v];
  if (m.is_external) m.opacity = kEnvelopeOpacity;  // translucent over the surfaces inside
  return m;
}

}  // namespace

std::vector<MeshData> array_singular_meshes(const CmgArray& arr, double hw, int level, int* collapsed) {
  assert(level >= 1 && level <= 7 && "array_singular_meshes: level out of range");
  const int n = arr.size();
  const SeamSphere sp = seam_sphere(arr, level);
  const std::vector<int> group = axis_groups(arr);
  std::vector<MeshData> out;
  std::vector<std::vector<int>> seen;
  int dropped = 0;
  for (int bits = 0; bits < (1 << (n - 1)); ++bits) {
    std::vector<int> signs(n, 1);
    for (int i = 1; i < n; ++i) signs[i] = (bits >> (i - 1)) & 1 ? -1 : 1;
    const std::vector<int> w = group_weights(group, signs);
    if (std::find(seen.begin(), seen.end(), w) != seen.end()) continue;
    seen.push_back(w);
    if (std::count_if(w.begin(), w.end(), [](int x) { return x != 0; }) < 2) {
      ++dropped;
      continue;
    }
    out.push_back(surface_mesh(arr, sp, signs, hw));
  }
  if (collapsed) *collapsed = dropped;
  return out;
}

}  // namespace cmgatlas
