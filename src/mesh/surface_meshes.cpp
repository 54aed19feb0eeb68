#include "mesh/surface_meshes.h"

#include <cassert>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "cmg/envelope.h"
#include "cmg/roof_array.h"
#include "cmg/singular_surfaces.h"
#include "errors/input_error.h"

namespace cmgatlas {
namespace {

constexpr std::array<std::uint8_t, 4> kEnvelopeColor = {200, 200, 205, 255};
// The external parts are the envelope: blue and translucent over the internal ones, orange.
constexpr std::array<std::uint8_t, 4> kExternalColor = kSingularBlue;
constexpr std::array<std::uint8_t, 4> kInternalColor = kSingularOrange;

// A (n+1) × (n+1) vertex grid in (i, j), two triangles per cell, oriented so that (di × dj) points along
// +normal_sign.
void grid_faces(MeshData& m, int n, int base, bool flip) {
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const int a = base + i * (n + 1) + j, b = a + 1, c = a + (n + 1), d = c + 1;
      if (!flip) {
        m.faces.push_back({a, c, d});
        m.faces.push_back({a, d, b});
      } else {
        m.faces.push_back({a, d, c});
        m.faces.push_back({a, b, d});
      }
    }
  }
}

MeshData sheet_mesh(const SingularPart& p, double hw, int n) {
  MeshData m;
  m.name = p.name;
  m.kind = "singular";
  m.is_external = p.is_external;
  m.is_closed_surface = false;
  const double r = 2.0 * hw;
  for (int i = 0; i <= n; ++i) {
    const double u = std::numbers::pi * i / n;
    for (int j = 0; j <= n; ++j) {
      const double v = std::numbers::pi * j / n;
      const double x = r * std::cos(u), y = r * std::cos(v);
      m.positions.emplace_back(x, y, p.z_sign * r * (std::sin(v) + p.xy_sign * std::sin(u)));  // Eq. 14
    }
  }
  // d/du = (-r sin u, 0, ...), d/dv = (0, -r sin v, ...): (du × dv)_z = r² sin u sin v ≥ 0. Face the sheet's normal
  // away from the origin for z_sign > 0 sheets (upwards) and downwards otherwise.
  grid_faces(m, n, 0, p.z_sign < 0);
  m.colors.assign(m.positions.size(), p.is_external ? kExternalColor : kInternalColor);
  return m;
}

MeshData disk_mesh(const SingularPart& p, int n) {
  MeshData m;
  m.name = p.name;
  m.kind = "singular";
  m.is_external = p.is_external;
  m.is_closed_surface = false;
  const Eigen::Vector3d e1 = p.normal.unitOrthogonal(), e2 = p.normal.cross(e1);
  const int rings = std::max(1, n / 2), segments = std::max(8, 2 * n);
  m.positions.push_back(p.centre_Nms);
  for (int k = 1; k <= rings; ++k) {
    const double rho = p.radius_Nms * k / rings;
    for (int s = 0; s < segments; ++s) {
      const double a = 2.0 * std::numbers::pi * s / segments;
      m.positions.push_back(p.centre_Nms + rho * (std::cos(a) * e1 + std::sin(a) * e2));
    }
  }
  auto idx = [&](int ring, int s) { return 1 + (ring - 1) * segments + (s % segments); };
  // (e1 × e2) = normal: counter-clockwise in (e1, e2) faces along +normal; flip the disks on the negative side.
  const bool flip = p.centre_Nms.dot(p.normal) < 0.0;
  auto add = [&](int a, int b, int c) {
    m.faces.push_back(flip ? std::array<int, 3>{a, c, b} : std::array<int, 3>{a, b, c});
  };
  for (int s = 0; s < segments; ++s) add(0, idx(1, s), idx(1, s + 1));
  for (int k = 1; k < rings; ++k) {
    for (int s = 0; s < segments; ++s) {
      add(idx(k, s), idx(k + 1, s), idx(k + 1, s + 1));
      add(idx(k, s), idx(k + 1, s + 1), idx(k, s + 1));
    }
  }
  m.colors.assign(m.positions.size(), p.is_external ? kExternalColor : kInternalColor);
  return m;
}

// Per vertex: the gimbal angles of a singular state with that momentum [deg, in (-180, 180]] and det(AAᵀ) there
// (Eq. 10), which is zero up to rounding: a reader can check the surface and colour it by any gimbal.
void add_singular_state_arrays(const SingularPart& p, double hw, MeshData& m) {
  std::array<PointArray, 5> a = {
      {{"theta1_deg", {}}, {"theta2_deg", {}}, {"theta3_deg", {}}, {"theta4_deg", {}}, {"det_AAT", {}}}};
  for (const Eigen::Vector3d& h : m.positions) {
    const Vector4d th = singular_part_gimbals(p, h, hw);
    for (int k = 0; k < 4; ++k) a[k].values.push_back(wrap_angle(th[k]) * 180.0 / std::numbers::pi);
    a[4].values.push_back(singularity_measure(th));
  }
  m.arrays.assign(a.begin(), a.end());
}

}  // namespace

MeshData envelope_mesh(double hw, int resolution) {
  return envelope_mesh([hw](const Eigen::Vector3d& u) { return envelope_radius(u, hw).h_env_Nms; }, resolution);
}

MeshData envelope_mesh(const EnvelopeRadiusFn& radius, int resolution) {
  assert(resolution >= 1 && resolution <= 7 && "envelope_mesh: resolution out of range");
  const DirectionSet ico = make_direction_set("icosphere:" + std::to_string(resolution));
  MeshData m;
  m.name = "envelope";
  m.kind = "envelope";
  for (const Eigen::Vector3d& u : ico.directions) m.positions.push_back(u * radius(u));
  m.faces = ico.triangles;
  compute_vertex_normals(m);
  m.colors.assign(m.positions.size(), kEnvelopeColor);
  return m;
}

std::vector<MeshData> singular_meshes(double hw, int resolution) {
  assert(resolution >= 2 && "singular_meshes: resolution too small");
  std::vector<MeshData> out;
  for (const SingularPart& p : singular_parts(hw)) {
    MeshData m = p.kind == SingularPart::Kind::kSheet ? sheet_mesh(p, hw, resolution) : disk_mesh(p, resolution);
    compute_vertex_normals(m);
    add_singular_state_arrays(p, hw, m);
    if (p.is_external) m.opacity = kEnvelopeOpacity;
    out.push_back(std::move(m));
  }
  return out;
}

MeshData timemap_mesh(const std::string& name, const std::vector<Eigen::Vector3d>& directions,
                      const std::vector<double>& values, const std::vector<std::array<int, 3>>& triangles,
                      const Colormap& colormap, const ColorRange& range, const std::string& scalar_name) {
  assert(directions.size() == values.size() && "timemap_mesh: one value per direction");
  for (size_t i = 0; i < values.size(); ++i)
    if (!(values[i] > 0.0 && values[i] <= kMaxTimemapRadius)) {
      char text[96];
      std::snprintf(text, sizeof text, " = %.17g: a time map's radius must be in (0, %g]", values[i],
                    kMaxTimemapRadius);
      throw InputError(name + ": value " + std::to_string(i) + text);
    }
  MeshData m;
  m.name = name;
  m.kind = "timemap";
  m.scalar_name = scalar_name;
  for (size_t i = 0; i < directions.size(); ++i) {
    m.positions.push_back(directions[i].normalized() * values[i]);
    m.scalar.push_back(values[i]);
    const auto rgb = colormap(range.normalise(values[i]));
    m.colors.push_back({rgb[0], rgb[1], rgb[2], 255});
  }
  m.faces = triangles;
  compute_vertex_normals(m);
  return m;
}

double envelope_max_radial_rel_error(const MeshData& mesh, double hw) {
  return envelope_max_radial_rel_error(mesh,
                                       [hw](const Eigen::Vector3d& u) { return envelope_radius(u, hw).h_env_Nms; });
}

double envelope_max_radial_rel_error(const MeshData& mesh, const EnvelopeRadiusFn& radius) {
  // Vertices lie on the envelope by construction; the faces cut inside it. Sample each face at its centroid and
  // edge midpoints and compare the radius there with the envelope's along the same direction.
  double worst = 0.0;
  auto check = [&](const Eigen::Vector3d& p) {
    worst = std::max(worst, std::abs(p.norm() / radius(p.normalized()) - 1.0));
  };
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d &a = mesh.positions[f[0]], &b = mesh.positions[f[1]], &c = mesh.positions[f[2]];
    check((a + b + c) / 3.0);
    check(0.5 * (a + b));
    check(0.5 * (b + c));
    check(0.5 * (c + a));
  }
  return worst;
}

}  // namespace cmgatlas
