#include "mesh/mesh_data.h"

namespace cmgatlas {

void compute_vertex_normals(MeshData& mesh) {
  mesh.normals.assign(mesh.positions.size(), Eigen::Vector3d::Zero());
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d n =
        (mesh.positions[f[1]] - mesh.positions[f[0]]).cross(mesh.positions[f[2]] - mesh.positions[f[0]]);
    for (int k : f) mesh.normals[k] += n;  // |n| is twice the area: area weighting
  }
  for (auto& n : mesh.normals) {
    const double len = n.norm();
    n = len > 0.0 ? Eigen::Vector3d(n / len) : Eigen::Vector3d::UnitZ();
  }
}

}  // namespace cmgatlas
