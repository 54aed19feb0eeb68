#include <cstring>
#include <fstream>
#include <stdexcept>

#include "mesh/mesh_export.h"

namespace cmgatlas {
namespace {

template <typename T>
void put(std::ofstream& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // x86-64 and aarch64 are little-endian, as the header declares
  out.write(b, sizeof(T));
}

}  // namespace

void write_ply(const std::vector<MeshData>& parts, const std::string& path) {
  size_t nv = 0, nf = 0;
  for (const MeshData& m : parts) {
    nv += m.positions.size();
    nf += m.faces.size();
  }
  const std::vector<std::string> arrays = point_array_names(parts);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << "ply\nformat binary_little_endian 1.0\ncomment written by cmgatlas\n";
  for (size_t i = 0; i < parts.size(); ++i) out << "comment part " << i << " " << parts[i].name << "\n";
  // The part index comes first, so the first data byte is 0, never 0x0A: assimp 5.2.5's PLY reader skips a line feed
  // right after end_header and then reads every value one byte off (the low byte of the float 0.04 is 0x0A, so a
  // first vertex at x = -2hw with hw = 0.01 * 2^k was enough).
  out << "element vertex " << nv << "\n"
      << "property uchar part\n"
      << "property float x\nproperty float y\nproperty float z\n"
      << "property float nx\nproperty float ny\nproperty float nz\n"
      << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n";
  for (const std::string& a : arrays) out << "property float " << a << "\n";
  out << "element face " << nf << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (size_t p = 0; p < parts.size(); ++p) {
    const MeshData& m = parts[p];
    std::vector<const std::vector<double>*> values;
    for (const std::string& a : arrays) values.push_back(point_array(m, a));
    for (size_t i = 0; i < m.positions.size(); ++i) {
      put(out, static_cast<std::uint8_t>(p));
      for (int k = 0; k < 3; ++k) put(out, static_cast<float>(m.positions[i][k]));
      for (int k = 0; k < 3; ++k) put(out, static_cast<float>(i < m.normals.size() ? m.normals[i][k] : 0.0));
      const std::array<std::uint8_t, 4> c =
          i < m.colors.size() ? m.colors[i] : std::array<std::uint8_t, 4>{255, 255, 255, 255};
      for (int k = 0; k < 4; ++k) put(out, c[k]);
      for (const std::vector<double>* v : values) put(out, static_cast<float>((*v)[i]));
    }
  }
  int offset = 0;
  for (const MeshData& m : parts) {
    for (const auto& f : m.faces) {
      put(out, static_cast<std::uint8_t>(3));
      for (int k = 0; k < 3; ++k) put(out, static_cast<std::int32_t>(f[k] + offset));
    }
    offset += static_cast<int>(m.positions.size());
  }
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace cmgatlas
