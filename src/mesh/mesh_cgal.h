#pragma once

#include <array>
#include <vector>

#include <Eigen/Dense>

#include "mesh/mesh_data.h"

namespace cmgatlas {

/// Closedness, manifoldness, orientation, area and volume of a mesh, computed on a CGAL::Surface_mesh
/// (CGAL Polygon Mesh Processing). Self-intersection only when `check_self_intersection` (it is the slow one).
MeshChecks check_mesh(const MeshData& mesh, bool check_self_intersection);

/// Triangles of the convex hull of unit vectors (their spherical Delaunay triangulation), indexing `directions`,
/// counter-clockwise seen from outside, the same for the same directions in every run: a four-point face of a regular
/// grid split by a fixed rule, the triangles each from its smallest index, sorted.
/// Every direction must be a hull vertex (true for distinct unit vectors).
std::vector<std::array<int, 3>> unit_sphere_triangulation(const std::vector<Eigen::Vector3d>& directions);

}  // namespace cmgatlas
