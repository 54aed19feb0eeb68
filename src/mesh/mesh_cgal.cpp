// The only translation unit that includes CGAL headers.
#include "mesh/mesh_cgal.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/measure.h>
#include <CGAL/Polygon_mesh_processing/orientation.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/convex_hull_3.h>

namespace cmgatlas {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using SurfaceMesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;

}  // namespace

MeshChecks check_mesh(const MeshData& data, bool check_self_intersection) {
  SurfaceMesh sm;
  std::vector<SurfaceMesh::Vertex_index> v;
  v.reserve(data.positions.size());
  for (const auto& p : data.positions) v.push_back(sm.add_vertex(Point(p[0], p[1], p[2])));
  MeshChecks c;
  c.is_manifold = true;
  for (const auto& f : data.faces) {
    // Surface_mesh refuses a face that would make an edge or vertex non-manifold, or that is oriented inconsistently.
    if (sm.add_face(v[f[0]], v[f[1]], v[f[2]]) == SurfaceMesh::null_face()) c.is_manifold = false;
  }
  c.is_manifold = c.is_manifold && CGAL::is_valid_polygon_mesh(sm);
  c.is_closed = c.is_manifold && CGAL::is_closed(sm);
  c.area = PMP::area(sm);
  if (c.is_closed) {
    c.is_outward = PMP::is_outward_oriented(sm);
    c.volume = PMP::volume(sm);
  }
  if (check_self_intersection && c.is_manifold) c.self_intersects = PMP::does_self_intersect(sm);
  return c;
}

std::vector<std::array<int, 3>> unit_sphere_triangulation(const std::vector<Eigen::Vector3d>& directions) {
  std::vector<Point> pts;
  std::map<std::array<double, 3>, int> index;
  // Regular grids put four directions on one plane (two latitude rings, two meridians), and the hull splits such a
  // face either way, by the order its memory happens to have: a different triangulation from run to run. Radii
  // 1 + 1e-12·frac(0.618·i) put the points in general position, so that the hull, and with it the split, is unique;
  // 1e-12 is far below the height of any grid point above its neighbours' facets (about 2e-9 next to the poles of a
  // 0.1° grid), so every direction stays a hull vertex (checked below).
  for (size_t i = 0; i < directions.size(); ++i) {
    const double golden = 0.6180339887498949 * static_cast<double>(i);
    const Eigen::Vector3d u = directions[i].normalized() * (1.0 + 1e-12 * (golden - std::floor(golden)));
    pts.emplace_back(u[0], u[1], u[2]);
    index[{u[0], u[1], u[2]}] = static_cast<int>(i);
  }
  SurfaceMesh hull;
  CGAL::convex_hull_3(pts.begin(), pts.end(), hull);
  if (hull.number_of_vertices() != directions.size())
    throw std::runtime_error(
        "unit_sphere_triangulation: " + std::to_string(directions.size() - hull.number_of_vertices()) +
        " directions are not hull vertices (duplicates?)");
  std::vector<std::array<int, 3>> faces;
  for (auto f : hull.faces()) {
    std::array<int, 3> tri{};
    int k = 0;
    for (auto vtx : CGAL::vertices_around_face(hull.halfedge(f), hull)) {
      const Point& p = hull.point(vtx);
      tri[k++] = index.at({p.x(), p.y(), p.z()});
    }
    // Each triangle from its smallest index, orientation kept.
    std::rotate(tri.begin(), std::min_element(tri.begin(), tri.end()), tri.end());
    faces.push_back(tri);
  }
  // The hull's face order follows its memory layout, which differs run to run; the vertex normals are sums over the
  // faces in this order, so an order of their own makes the meshes the same bytes in every run.
  std::sort(faces.begin(), faces.end());
  return faces;
}

}  // namespace cmgatlas
