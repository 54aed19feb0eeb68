// VTK XML PolyData (.vtp), the format ParaView reads with its point and cell arrays. Written here rather than through
// VTK's own writer: libvtk9-dev would bring several hundred MB of headers and libraries into a build that needs
// one ASCII file layout, which the VTK file-format document specifies in full. The tests read these files back with
// VTK itself (python3-vtk9), an independent reader.
#include <algorithm>
#include <charconv>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>

#include "mesh/mesh_export.h"

namespace cmgatlas {
namespace {

// The shortest decimal that reads back as the same double.
std::string num(double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);
  return std::string(b, r.ptr);
}

}  // namespace

std::vector<std::string> point_array_names(const std::vector<MeshData>& parts) {
  std::vector<std::string> names;
  if (parts.empty()) return names;
  const bool scalar = std::all_of(parts.begin(), parts.end(), [&](const MeshData& m) {
    return m.scalar.size() == m.positions.size() && m.scalar_name == parts[0].scalar_name;
  });
  if (scalar) names.push_back(parts[0].scalar_name.empty() ? "scalar" : parts[0].scalar_name);
  for (const PointArray& a : parts[0].arrays)
    if (std::all_of(parts.begin(), parts.end(), [&](const MeshData& m) { return point_array(m, a.name) != nullptr; }))
      names.push_back(a.name);
  return names;
}

const std::vector<double>* point_array(const MeshData& m, const std::string& name) {
  if (!m.scalar.empty() && m.scalar.size() == m.positions.size() &&
      (m.scalar_name == name || (m.scalar_name.empty() && name == "scalar")))
    return &m.scalar;
  for (const PointArray& a : m.arrays)
    if (a.name == name && a.values.size() == m.positions.size()) return &a.values;
  return nullptr;
}

void write_vtp(const std::vector<MeshData>& parts, const std::string& path) {
  size_t nv = 0, nf = 0;
  for (const MeshData& m : parts) nv += m.positions.size(), nf += m.faces.size();
  const std::vector<std::string> arrays = point_array_names(parts);
  std::ostringstream o;
  o << "<?xml version=\"1.0\"?>\n<!-- written by cmgatlas; cell array \"part\" indexes the parts:";
  for (size_t p = 0; p < parts.size(); ++p) o << " " << p << " " << parts[p].name;
  o << " -->\n<VTKFile type=\"PolyData\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n"
    << "<PolyData>\n<Piece NumberOfPoints=\"" << nv << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" "
    << "NumberOfStrips=\"0\" NumberOfPolys=\"" << nf << "\">\n<PointData Normals=\"Normals\"";
  if (!arrays.empty()) o << " Scalars=\"" << arrays[0] << "\"";
  o << ">\n";
  for (const std::string& name : arrays) {
    o << "<DataArray type=\"Float64\" Name=\"" << name << "\" format=\"ascii\">\n";
    for (const MeshData& m : parts)
      for (double v : *point_array(m, name)) o << num(v) << "\n";
    o << "</DataArray>\n";
  }
  o << "<DataArray type=\"Float32\" Name=\"Normals\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const MeshData& m : parts)
    for (size_t i = 0; i < m.positions.size(); ++i) {
      const Eigen::Vector3d n = i < m.normals.size() ? m.normals[i] : Eigen::Vector3d::Zero();
      o << num(static_cast<float>(n[0])) << " " << num(static_cast<float>(n[1])) << " " << num(static_cast<float>(n[2]))
        << "\n";
    }
  o << "</DataArray>\n<DataArray type=\"UInt8\" Name=\"RGBA\" NumberOfComponents=\"4\" format=\"ascii\">\n";
  for (const MeshData& m : parts)
    for (size_t i = 0; i < m.positions.size(); ++i) {
      const auto c = i < m.colors.size() ? m.colors[i] : std::array<std::uint8_t, 4>{255, 255, 255, 255};
      o << int(c[0]) << " " << int(c[1]) << " " << int(c[2]) << " " << int(c[3]) << "\n";
    }
  o << "</DataArray>\n</PointData>\n<CellData Scalars=\"part\">\n"
    << "<DataArray type=\"Int32\" Name=\"part\" format=\"ascii\">\n";
  for (size_t p = 0; p < parts.size(); ++p)
    for (size_t f = 0; f < parts[p].faces.size(); ++f) o << p << "\n";
  o << "</DataArray>\n</CellData>\n<Points>\n"
    << "<DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n";
  for (const MeshData& m : parts)
    for (const Eigen::Vector3d& x : m.positions) o << num(x[0]) << " " << num(x[1]) << " " << num(x[2]) << "\n";
  o << "</DataArray>\n</Points>\n<Polys>\n<DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n";
  size_t base = 0;
  for (const MeshData& m : parts) {
    for (const auto& f : m.faces) o << base + f[0] << " " << base + f[1] << " " << base + f[2] << "\n";
    base += m.positions.size();
  }
  o << "</DataArray>\n<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n";
  for (size_t f = 1; f <= nf; ++f) o << 3 * f << "\n";
  o << "</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << o.str();
  if (!out) throw std::runtime_error("cannot write " + path);
}

void reread_vtp(const std::vector<MeshData>& parts, ExportedFile& f) {
  // A structural read-back of what write_vtp wrote (counts and point coordinates); the tests read the file with VTK.
  std::ifstream in(f.path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto attr = [&](const std::string& key) -> long {
    const size_t at = text.find(key + "=\"");
    return at == std::string::npos ? -1 : std::stol(text.substr(at + key.size() + 2));
  };
  f.read_vertices = static_cast<int>(attr("NumberOfPoints"));
  f.read_faces = static_cast<int>(attr("NumberOfPolys"));
  f.read_parts = 0;
  f.round_trip_ok = false;
  if (const size_t part_at = text.find("Name=\"part\""); part_at != std::string::npos) {
    std::istringstream ids(text.substr(text.find('>', part_at) + 1, f.faces * 12));
    for (long id = 0; ids >> id;) f.read_parts = std::max(f.read_parts, static_cast<int>(id) + 1);
  }
  const size_t at = text.find("Name=\"Points\"");
  if (at == std::string::npos) {
    f.message = "read back: no Points array";
    return;
  }
  std::istringstream pts(text.substr(text.find('>', at) + 1));
  for (const MeshData& m : parts)
    for (const Eigen::Vector3d& x : m.positions)
      for (int k = 0; k < 3; ++k) {
        double v = 0.0;
        if (!(pts >> v) || v != x[k]) {
          f.message = "read back differs at a point coordinate";
          return;
        }
      }
  f.round_trip_ok = f.read_vertices == f.vertices && f.read_faces == f.faces && f.read_parts == f.parts;
  f.message = f.round_trip_ok ? ""
                              : "read back " + std::to_string(f.read_vertices) + " points, " +
                                    std::to_string(f.read_faces) + " polygons";
}

}  // namespace cmgatlas
