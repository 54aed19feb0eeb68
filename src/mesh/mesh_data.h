#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace cmgatlas {

/// A named per-vertex array beyond the main scalar, e.g. the gimbal angles of a singular state.
struct PointArray {
  std::string name;            ///< with its unit, e.g. "theta1_deg", "det_AAT"
  std::vector<double> values;  ///< one per vertex
};

/// A triangle mesh as plain data: what crosses the boundary to the CGAL and assimp translation units.
struct MeshData {
  std::string name;                                 ///< part name, e.g. "envelope", "sheet_4H_internal_zplus"
  std::string kind;                                 ///< "envelope", "singular" or "timemap"
  bool is_external = true;                          ///< singular parts: on the envelope (true) or inside it
  bool is_closed_surface = true;                    ///< expected to be closed (envelope, time maps) or open (sheets)
  std::vector<Eigen::Vector3d> positions;           ///< [N*m*s] momentum, or [s] for time maps (T α̂)
  std::vector<Eigen::Vector3d> normals;             ///< [-] unit vertex normals
  std::vector<std::array<std::uint8_t, 4>> colors;  ///< sRGB + alpha per vertex
  std::vector<double> scalar;                       ///< per-vertex field (T [s], ratio [-]); empty if none
  std::string scalar_name;                          ///< e.g. "T_s"
  std::vector<PointArray> arrays;                   ///< further per-vertex data, written where a format holds it
  float opacity = 1.0f;                             ///< [-] below 1: drawn blended over what it encloses (glTF BLEND)
  std::vector<std::array<int, 3>> faces;            ///< counter-clockwise seen from outside
};

/// What the CGAL checks found for one mesh.
struct MeshChecks {
  bool is_closed = false;
  bool is_manifold = false;
  std::optional<bool> is_outward;       ///< closed meshes only
  std::optional<bool> self_intersects;  ///< when asked for
  double area = 0.0;                    ///< [unit²]
  std::optional<double> volume;         ///< [unit³] closed meshes only
};

/// Area-weighted vertex normals from the faces.
void compute_vertex_normals(MeshData& mesh);

}  // namespace cmgatlas
