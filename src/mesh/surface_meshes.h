#pragma once

#include <functional>
#include <vector>

#include "maneuver/direction_set.h"
#include "mesh/colormap.h"
#include "mesh/mesh_data.h"

namespace cmgatlas {

/// The singular surfaces' palette, shared by the roof's parts and any array's: orange for the roof's internal parts
/// and an array's elliptic states, blue for the roof's external parts and hyperbolic states; the envelope's opacity in
/// viewers that blend (glTF), over the surfaces inside it.
inline constexpr std::array<std::uint8_t, 4> kSingularOrange = {220, 110, 50, 255};
inline constexpr std::array<std::uint8_t, 4> kSingularBlue = {70, 130, 180, 255};
inline constexpr float kEnvelopeOpacity = 0.3f;

/// The envelope radius [N*m*s] along a unit direction.
using EnvelopeRadiusFn = std::function<double(const Eigen::Vector3d&)>;

/// A momentum envelope as a closed, outward triangle mesh: an icosphere of level `resolution` (≥ 1) with each vertex
/// u moved to radius(u) u [N*m*s]. Coloured by a flat light grey. The envelope of a convex momentum set (every
/// single-gimbal array's) is star-shaped about 0, so the mesh does not fold.
MeshData envelope_mesh(const EnvelopeRadiusFn& radius, int resolution);
/// The roof's (Table 1).
MeshData envelope_mesh(double hw_Nms, int resolution);

/// The ten singular parts of Fig. 2 (Eqs. 14–16) [N*m*s], `resolution` (≥ 2) cells across each part. Sheets are
/// sampled in the angles (x = 2hw cos u, y = 2hw cos v), which resolves their vertical edges; disks on polar grids.
std::vector<MeshData> singular_meshes(double hw_Nms, int resolution);

/// The largest value a time map takes as a radius [s or -]: its cube, in the mesh's volume, is then finite with room
/// to spare, and no maneuver time or time ratio comes near it.
inline constexpr double kMaxTimemapRadius = 1e100;

/// The star-shaped time map r(α̂) = value(α̂) α̂ (Figs. 6–7) over the unit `directions`, triangulated by
/// `triangles` (their convex hull), coloured by the value through `colormap` over `range`. Throws InputError naming
/// `name` and the value for a value outside (0, kMaxTimemapRadius], whose mesh would have an area or volume of inf or
/// NaN.
MeshData timemap_mesh(const std::string& name, const std::vector<Eigen::Vector3d>& directions,
                      const std::vector<double>& values, const std::vector<std::array<int, 3>>& triangles,
                      const Colormap& colormap, const ColorRange& range, const std::string& scalar_name);

/// Largest |‖p‖ / radius(p) - 1| over points p of the faces (centroids and edge midpoints) of an envelope mesh.
double envelope_max_radial_rel_error(const MeshData& mesh, const EnvelopeRadiusFn& radius);
/// The same against the roof's Table 1.
double envelope_max_radial_rel_error(const MeshData& mesh, double hw_Nms);

}  // namespace cmgatlas
