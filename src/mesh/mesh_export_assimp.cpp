// The only translation unit that includes assimp headers.
#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <set>
#include <stdexcept>

#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <nlohmann/json.hpp>

#include "mesh/mesh_export.h"

namespace cmgatlas {
namespace {

// glTF is +Y up (and right-handed): spacecraft (x, y, z) goes to glTF (x, z, -y), a rotation of -90 deg about x, so
// that the spacecraft's z is up in Blender, model-viewer and three.js as it is in ParaView and MeshLab with the other
// formats, which keep the spacecraft's axes.
Eigen::Vector3d to_gltf_axes(const Eigen::Vector3d& v) { return {v[0], v[2], -v[1]}; }
Eigen::Vector3d axes_of(const std::string& format, const Eigen::Vector3d& v) {
  return format == "glb" ? to_gltf_axes(v) : v;
}

// A colour channel [0, 255] as the format stores it: glTF's COLOR_0 is linear (glTF 2.0 3.7.2.1), so sRGB values
// stored as they are come out pale after a viewer's sRGB output encoding; OBJ, PLY and STL readers take sRGB.
float channel_of(const std::string& format, std::uint8_t c) {
  const float v = c / 255.0f;
  if (format != "glb") return v;
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);  // the sRGB transfer function, inverted
}

// A part's material, named after it: white, so that the vertex colours show, and the part's opacity.
aiMaterial* part_material(const MeshData& part) {
  auto* mat = new aiMaterial();
  const aiString mat_name(part.name);
  mat->AddProperty(&mat_name, AI_MATKEY_NAME);
  const aiColor4D white(1.0f, 1.0f, 1.0f, 1.0f);
  mat->AddProperty(&white, 1, AI_MATKEY_COLOR_DIFFUSE);
  mat->AddProperty(&white, 1, AI_MATKEY_BASE_COLOR);
  const float opacity = part.opacity;
  mat->AddProperty(&opacity, 1, AI_MATKEY_OPACITY);
  return mat;
}

// Part `p`'s triangle mesh in the format's axes and colours; the scalar as the U coordinate when `with_scalar_uv`
// and the part has one per vertex.
aiMesh* part_mesh(const MeshData& m, unsigned p, const std::string& format, bool with_scalar_uv) {
  auto* mesh = new aiMesh();
  mesh->mName = aiString(m.name);
  mesh->mMaterialIndex = p;
  mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
  const unsigned nv = static_cast<unsigned>(m.positions.size());
  mesh->mNumVertices = nv;
  mesh->mVertices = new aiVector3D[nv];
  mesh->mNormals = new aiVector3D[nv];
  mesh->mColors[0] = new aiColor4D[nv];
  const bool uv = with_scalar_uv && m.scalar.size() == nv;
  if (uv) {
    mesh->mTextureCoords[0] = new aiVector3D[nv];
    mesh->mNumUVComponents[0] = 2;
  }
  for (unsigned i = 0; i < nv; ++i) {
    const Eigen::Vector3d x = axes_of(format, m.positions[i]);
    mesh->mVertices[i] = aiVector3D(static_cast<float>(x[0]), static_cast<float>(x[1]), static_cast<float>(x[2]));
    const Eigen::Vector3d n = axes_of(format, i < m.normals.size() ? m.normals[i] : Eigen::Vector3d::UnitZ());
    mesh->mNormals[i] = aiVector3D(static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2]));
    const auto c = i < m.colors.size() ? m.colors[i] : std::array<std::uint8_t, 4>{255, 255, 255, 255};
    mesh->mColors[0][i] =
        aiColor4D(channel_of(format, c[0]), channel_of(format, c[1]), channel_of(format, c[2]), c[3] / 255.0f);
    if (uv) mesh->mTextureCoords[0][i] = aiVector3D(static_cast<float>(m.scalar[i]), 0.0f, 0.0f);
  }
  mesh->mNumFaces = static_cast<unsigned>(m.faces.size());
  mesh->mFaces = new aiFace[m.faces.size()];
  for (size_t f = 0; f < m.faces.size(); ++f) {
    aiFace& face = mesh->mFaces[f];
    face.mNumIndices = 3;
    face.mIndices = new unsigned[3];
    for (int k = 0; k < 3; ++k) face.mIndices[k] = static_cast<unsigned>(m.faces[f][k]);
  }
  return mesh;
}

// The scene of the parts: per part a material, a mesh and a node under the root "cmgatlas".
std::unique_ptr<aiScene> make_scene(const std::vector<MeshData>& parts, const std::string& format) {
  const bool with_scalar_uv = format != "stl";
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode("cmgatlas");
  scene->mNumMaterials = static_cast<unsigned>(parts.size());
  scene->mMaterials = new aiMaterial*[parts.size()];
  for (size_t p = 0; p < parts.size(); ++p) scene->mMaterials[p] = part_material(parts[p]);
  scene->mNumMeshes = static_cast<unsigned>(parts.size());
  scene->mMeshes = new aiMesh*[parts.size()];
  scene->mRootNode->mNumChildren = static_cast<unsigned>(parts.size());
  scene->mRootNode->mChildren = new aiNode*[parts.size()];
  for (size_t p = 0; p < parts.size(); ++p) {
    scene->mMeshes[p] = part_mesh(parts[p], static_cast<unsigned>(p), format, with_scalar_uv);
    auto* node = new aiNode(parts[p].name);
    node->mParent = scene->mRootNode;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{static_cast<unsigned>(p)};
    scene->mRootNode->mChildren[p] = node;
  }
  return scene;
}

// A mesh of the axes' lines (glTF LINES primitives), not one of the written parts.
bool is_line_mesh(const aiMesh& m) { return m.mPrimitiveTypes == aiPrimitiveType_LINE; }

// The triangles' corner positions in file order and the format's axes, as float (what every format stores).
std::vector<std::array<float, 9>> written_triangles(const std::vector<MeshData>& parts, const std::string& format) {
  std::vector<std::array<float, 9>> out;
  for (const MeshData& m : parts)
    for (const auto& f : m.faces) {
      std::array<float, 9> t{};
      for (int k = 0; k < 3; ++k)
        for (int c = 0; c < 3; ++c) t[3 * k + c] = static_cast<float>(axes_of(format, m.positions[f[k]])[c]);
      out.push_back(t);
    }
  return out;
}

// The first triangle that differs by more than `tolerance` from what was written, or "" when all agree.
std::string compare_triangles(const aiScene& s, const std::vector<std::array<float, 9>>& expected, float tolerance) {
  size_t t = 0;
  for (unsigned i = 0; i < s.mNumMeshes; ++i) {
    const aiMesh& m = *s.mMeshes[i];
    if (is_line_mesh(m)) continue;
    for (unsigned f = 0; f < m.mNumFaces; ++f, ++t) {
      const aiFace& face = m.mFaces[f];
      if (t >= expected.size()) return "more faces than written";
      if (face.mNumIndices != 3)
        return "face " + std::to_string(t) + " has " + std::to_string(face.mNumIndices) + " corners";
      for (int k = 0; k < 3; ++k) {
        if (face.mIndices[k] >= m.mNumVertices)
          return "face " + std::to_string(t) + " refers to vertex " + std::to_string(face.mIndices[k]) + " of " +
                 std::to_string(m.mNumVertices);
        const aiVector3D& v = m.mVertices[face.mIndices[k]];
        const float got[3] = {v.x, v.y, v.z};
        for (int c = 0; c < 3; ++c)
          if (!(std::abs(got[c] - expected[t][3 * k + c]) <= tolerance))
            return "face " + std::to_string(t) + " corner " + std::to_string(k) + " is at " + std::to_string(got[c]) +
                   ", written " + std::to_string(expected[t][3 * k + c]);
      }
    }
  }
  return t == expected.size() ? "" : "fewer faces than written";
}

// Vertices with distinct (position, normal) in each part, as a reader that joins identical vertices would count them.
int distinct_vertices(const aiScene& s) {
  int count = 0;
  for (unsigned i = 0; i < s.mNumMeshes; ++i) {  // per part: two parts may share a vertex, as written (seams)
    std::set<std::array<float, 6>> seen;
    const aiMesh& m = *s.mMeshes[i];
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      const aiVector3D n = m.mNormals ? m.mNormals[v] : aiVector3D();
      seen.insert({m.mVertices[v].x, m.mVertices[v].y, m.mVertices[v].z, n.x, n.y, n.z});
    }
    count += static_cast<int>(seen.size());
  }
  return count;
}

// A GLB file: its JSON chunk and its BIN chunk's bytes.
struct Glb {
  nlohmann::json json;
  std::string bin;
};

Glb read_glb(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string glb((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto u32 = [&](size_t at) {
    std::uint32_t v = 0;
    if (at + 4 > glb.size()) throw std::runtime_error(path + ": truncated GLB");
    std::memcpy(&v, glb.data() + at, 4);
    return v;
  };
  if (glb.size() < 20 || u32(0) != 0x46546C67u || u32(16) != 0x4E4F534Au)
    throw std::runtime_error(path + ": assimp wrote no GLB with a JSON chunk");
  const std::uint32_t json_len = u32(12);
  Glb g{nlohmann::json::parse(glb.substr(20, json_len)), ""};
  if (glb.size() >= 28 + size_t{json_len} && u32(24 + json_len) == 0x004E4942u)
    g.bin = glb.substr(28 + json_len, u32(20 + json_len));
  return g;
}

// GLB = 12-byte header, JSON chunk (padded with spaces), BIN chunk (padded with zeros), each 4-byte aligned.
void write_glb(Glb g, const std::string& path) {
  g.bin.append((4 - g.bin.size() % 4) % 4, '\0');
  if (g.json.contains("buffers") && !g.json["buffers"].empty()) g.json["buffers"][0]["byteLength"] = g.bin.size();
  std::string text = g.json.dump();
  text.append((4 - text.size() % 4) % 4, ' ');
  auto u32 = [](std::uint32_t v) { return std::string(reinterpret_cast<const char*>(&v), 4); };
  std::string out =
      u32(0x46546C67u) + u32(2u) + u32(0u) + u32(static_cast<std::uint32_t>(text.size())) + u32(0x4E4F534Au) + text;
  if (!g.bin.empty()) out += u32(static_cast<std::uint32_t>(g.bin.size())) + u32(0x004E4942u) + g.bin;
  const std::uint32_t total = static_cast<std::uint32_t>(out.size());
  std::memcpy(out.data() + 8, &total, 4);
  std::ofstream o(path, std::ios::binary | std::ios::trunc);
  o.write(out.data(), static_cast<std::streamsize>(out.size()));
  if (!o) throw std::runtime_error("cannot write " + path);
}

// Appends float data to the BIN chunk as a bufferView and an accessor of `type` ("SCALAR", "VEC3"); returns the
// accessor's index.
int add_float_accessor(Glb& g, const std::vector<float>& data, const char* type, int components, bool with_bounds) {
  g.bin.append((4 - g.bin.size() % 4) % 4, '\0');
  const size_t offset = g.bin.size();
  g.bin.append(reinterpret_cast<const char*>(data.data()), data.size() * sizeof(float));
  nlohmann::json& views = g.json["bufferViews"];
  views.push_back(
      {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", data.size() * sizeof(float)}, {"target", 34962}});
  nlohmann::json acc = {{"bufferView", views.size() - 1},
                        {"componentType", 5126},
                        {"count", data.size() / static_cast<size_t>(components)},
                        {"type", type}};
  if (with_bounds) {
    std::vector<float> lo(components, INFINITY), hi(components, -INFINITY);
    for (size_t i = 0; i < data.size(); ++i) {
      const size_t c = i % static_cast<size_t>(components);
      lo[c] = std::min(lo[c], data[i]), hi[c] = std::max(hi[c], data[i]);
    }
    acc["min"] = lo, acc["max"] = hi;
  }
  g.json["accessors"].push_back(acc);
  return static_cast<int>(g.json["accessors"].size()) - 1;
}

// A glTF custom attribute's name for a per-vertex array: an underscore, then the name in capitals ("T_s" -> "_T_S").
std::string attribute_name(const std::string& name) {
  std::string a = "_";
  for (char c : name) a += std::isalnum(static_cast<unsigned char>(c)) ? static_cast<char>(std::toupper(c)) : '_';
  return a;
}

// Every part's main scalar and arrays as custom vertex attributes of its primitive (glTF 2.0 3.7.2.1), so that a
// glTF reader finds the data that the PLY and VTP files carry.
void add_point_arrays(const std::vector<MeshData>& parts, Glb& g) {
  for (size_t p = 0; p < parts.size(); ++p) {
    nlohmann::json& attributes = g.json["meshes"][p]["primitives"][0]["attributes"];
    const MeshData& m = parts[p];
    std::vector<std::string> names;
    if (m.scalar.size() == m.positions.size()) names.push_back(m.scalar_name.empty() ? "scalar" : m.scalar_name);
    for (const PointArray& a : m.arrays)
      if (a.values.size() == m.positions.size() && std::find(names.begin(), names.end(), a.name) == names.end())
        names.push_back(a.name);
    for (const std::string& name : names) {
      const std::vector<double>& v = *point_array(m, name);
      attributes[attribute_name(name)] =
          add_float_accessor(g, std::vector<float>(v.begin(), v.end()), "SCALAR", 1, false);
    }
  }
}

// Three axis lines from the origin, 1.3 times the largest coordinate long, spacecraft x red, y green, z blue, each
// with its letter drawn in strokes past its end (in glTF's XY plane, facing a viewer's default camera on +Z): a
// mesh "axes" of LINES primitives and its node.
void add_axes(const std::vector<MeshData>& parts, Glb& g) {
  double extent = 0.0;
  for (const MeshData& m : parts)
    for (const auto& p : m.positions) extent = std::max(extent, p.cwiseAbs().maxCoeff());
  const double L = 1.3 * (extent > 0.0 ? extent : 1.0), s = 0.06 * L;
  using Stroke = std::array<double, 4>;  // (x0, y0, x1, y1) in a unit letter box
  const std::vector<Stroke> letters[3] = {{{-.5, -.5, .5, .5}, {-.5, .5, .5, -.5}},
                                          {{-.5, .5, 0, 0}, {.5, .5, 0, 0}, {0, 0, 0, -.5}},
                                          {{-.5, .5, .5, .5}, {.5, .5, -.5, -.5}, {-.5, -.5, .5, -.5}}};
  const double colors[3][3] = {{0.85, 0.1, 0.1}, {0.1, 0.6, 0.1}, {0.1, 0.2, 0.9}};
  const char* names[3] = {"axis_x", "axis_y", "axis_z"};
  nlohmann::json mesh = {{"name", "axes"}, {"primitives", nlohmann::json::array()}};
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d tip = to_gltf_axes(L * Eigen::Vector3d::Unit(k));
    const Eigen::Vector3d label = tip * 1.08 + Eigen::Vector3d(s, s, 0.0);
    std::vector<float> xyz = {0.0f, 0.0f, 0.0f};
    for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>(tip[c]));
    for (const Stroke& st : letters[k])
      for (int e = 0; e < 2; ++e)
        for (int c = 0; c < 3; ++c) xyz.push_back(static_cast<float>(label[c] + (c < 2 ? s * st[2 * e + c] : 0.0)));
    g.json["materials"].push_back(
        {{"name", names[k]},
         {"pbrMetallicRoughness",
          {{"baseColorFactor", {colors[k][0], colors[k][1], colors[k][2], 1.0}}, {"metallicFactor", 0.0}}}});
    mesh["primitives"].push_back({{"attributes", {{"POSITION", add_float_accessor(g, xyz, "VEC3", 3, true)}}},
                                  {"mode", 1},
                                  {"material", g.json["materials"].size() - 1}});
  }
  g.json["meshes"].push_back(mesh);
  g.json["nodes"].push_back({{"name", "axes"}, {"mesh", g.json["meshes"].size() - 1}});
  g.json["scenes"][g.json.value("scene", 0)]["nodes"].push_back(g.json["nodes"].size() - 1);
}

// glTF's materials as viewers need them, set in the GLB's JSON chunk after assimp wrote it: per part a white base
// colour with the part's opacity (alphaMode BLEND below 1, so that the envelope shows what it encloses), no metal,
// and double-sided for open sheets and disks. assimp 5.2 also declares KHR_materials_volume and FB_ngon_encoding,
// which nothing here uses (the meshes are triangles, the materials have no volume) and which other loaders warn
// about: both go. Then the per-vertex arrays, the axes, and the axis mapping in the asset's extras.
void finish_glb(const std::vector<MeshData>& parts, const std::string& path) {
  Glb g = read_glb(path);
  nlohmann::json& j = g.json;
  for (const char* list : {"extensionsUsed", "extensionsRequired"}) {
    if (!j.contains(list)) continue;
    nlohmann::json kept = nlohmann::json::array();
    for (const auto& e : j[list])
      if (e != "KHR_materials_volume" && e != "FB_ngon_encoding") kept.push_back(e);
    if (kept.empty())
      j.erase(list);
    else
      j[list] = kept;
  }
  if (!j.contains("materials") || j["materials"].size() != parts.size() || !j.contains("meshes") ||
      j["meshes"].size() != parts.size())
    throw std::runtime_error(path + ": assimp wrote other materials or meshes than the " +
                             std::to_string(parts.size()) + " parts");
  for (size_t p = 0; p < parts.size(); ++p) {
    nlohmann::json& m = j["materials"][p];
    m.erase("extensions");
    m["pbrMetallicRoughness"] = {{"baseColorFactor", {1.0, 1.0, 1.0, std::round(1000.0 * parts[p].opacity) / 1000.0}},
                                 {"metallicFactor", 0.0},
                                 {"roughnessFactor", 0.7}};
    if (parts[p].opacity < 1.0f)
      m["alphaMode"] = "BLEND";
    else
      m.erase("alphaMode");
    if (!parts[p].is_closed_surface) m["doubleSided"] = true;
  }
  add_point_arrays(parts, g);
  add_axes(parts, g);
  j["asset"]["extras"] = {{"cmgatlas_axes", kGltfAxesMapping}};
  write_glb(std::move(g), path);
}

}  // namespace

void reread_exported(const std::vector<MeshData>& parts, ExportedFile& f) {
  // No post-processing: assimp's JoinIdenticalVertices indexes out of bounds on a scene that a reader got wrong
  // (assimp 5.2.5's PLY reader, for one, once skipped a data byte 0x0A after end_header), and the comparison below
  // needs the file's own faces and vertices.
  Assimp::Importer importer;
  const aiScene* s = importer.ReadFile(f.path, 0u);
  f.read_vertices = f.read_faces = f.read_parts = 0;
  f.round_trip_ok = false;
  if (!s) {
    f.message = std::string("assimp could not read it back: ") + importer.GetErrorString();
    return;
  }
  for (unsigned i = 0; i < s->mNumMeshes; ++i)
    if (!is_line_mesh(*s->mMeshes[i])) f.read_faces += static_cast<int>(s->mMeshes[i]->mNumFaces), ++f.read_parts;
  // OBJ stores a vertex per face corner; STL has face normals only, so neither keeps the vertex count as such.
  f.read_vertices = f.format == "obj" ? distinct_vertices(*s) : 0;
  if (f.format != "obj")
    for (unsigned i = 0; i < s->mNumMeshes; ++i)
      if (!is_line_mesh(*s->mMeshes[i])) f.read_vertices += static_cast<int>(s->mMeshes[i]->mNumVertices);
  float extent = 0.0f;
  for (const MeshData& m : parts)
    for (const auto& p : m.positions) extent = std::max(extent, static_cast<float>(p.cwiseAbs().maxCoeff()));
  const std::string differs = compare_triangles(*s, written_triangles(parts, f.format), 1e-6f * extent);
  const bool exact_vertices = f.format != "stl";
  const bool with_parts = f.format == "glb" || f.format == "obj";
  f.round_trip_ok = differs.empty() && f.read_faces == f.faces && (!exact_vertices || f.read_vertices == f.vertices) &&
                    (!with_parts || f.read_parts == f.parts);
  f.message = !differs.empty() ? "read back differs: " + differs
              : f.round_trip_ok
                  ? ""
                  : "read back " + std::to_string(f.read_vertices) + " vertices, " + std::to_string(f.read_faces) +
                        " faces, " + std::to_string(f.read_parts) + " parts";
}

std::vector<std::string> mesh_formats() { return {"glb", "obj", "stl", "ply", "vtp"}; }

std::vector<ExportedFile> export_meshes(const std::vector<MeshData>& parts, const std::string& base,
                                        const std::vector<std::string>& formats) {
  std::vector<ExportedFile> out;
  int nv = 0, nf = 0;
  for (const MeshData& m : parts) nv += static_cast<int>(m.positions.size()), nf += static_cast<int>(m.faces.size());
  for (const std::string& fmt : formats) {
    ExportedFile f;
    f.format = fmt;
    f.path = base + "." + fmt;
    f.vertices = nv;
    f.faces = nf;
    f.parts = static_cast<int>(parts.size());
    if (fmt == "ply") {
      write_ply(parts, f.path);
    } else if (fmt == "vtp") {
      write_vtp(parts, f.path);
      reread_vtp(parts, f);
      out.push_back(f);
      continue;
    } else {
      const char* id = fmt == "glb" ? "glb2" : fmt == "obj" ? "obj" : fmt == "stl" ? "stlb" : nullptr;
      if (!id) throw std::invalid_argument("export_meshes: unknown format " + fmt);
      const std::unique_ptr<aiScene> scene = make_scene(parts, fmt);
      Assimp::Exporter exporter;
      if (exporter.Export(scene.get(), id, f.path) != AI_SUCCESS)
        throw std::runtime_error("assimp could not write " + f.path + ": " + exporter.GetErrorString());
      if (fmt == "glb") finish_glb(parts, f.path);
    }
    reread_exported(parts, f);
    out.push_back(f);
  }
  return out;
}

}  // namespace cmgatlas
