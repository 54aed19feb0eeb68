// The only translation unit that includes assimp headers.
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <assimp/material.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "mesh/mesh_export.h"

namespace cmgatlas {
namespace {

std::unique_ptr<aiScene> make_scene(const std::vector<MeshData>& parts, bool with_scalar_uv) {
  auto scene = std::make_unique<aiScene>();
  scene->mRootNode = new aiNode("cmgatlas");
  scene->mNumMaterials = 1;
  scene->mMaterials = new aiMaterial*[1];
  auto* mat = new aiMaterial();
  const aiString mat_name("vertex_colors");
  mat->AddProperty(&mat_name, AI_MATKEY_NAME);
  const aiColor4D white(1.0f, 1.0f, 1.0f, 1.0f);
  mat->AddProperty(&white, 1, AI_MATKEY_COLOR_DIFFUSE);
  mat->AddProperty(&white, 1, AI_MATKEY_BASE_COLOR);
  scene->mMaterials[0] = mat;
  scene->mNumMeshes = static_cast<unsigned>(parts.size());
  scene->mMeshes = new aiMesh*[parts.size()];
  scene->mRootNode->mNumChildren = static_cast<unsigned>(parts.size());
  scene->mRootNode->mChildren = new aiNode*[parts.size()];
  for (size_t p = 0; p < parts.size(); ++p) {
    const MeshData& m = parts[p];
    auto* mesh = new aiMesh();
    mesh->mName = aiString(m.name);
    mesh->mMaterialIndex = 0;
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
      mesh->mVertices[i] = aiVector3D(static_cast<float>(m.positions[i][0]), static_cast<float>(m.positions[i][1]),
                                      static_cast<float>(m.positions[i][2]));
      const Eigen::Vector3d n = i < m.normals.size() ? m.normals[i] : Eigen::Vector3d::UnitZ();
      mesh->mNormals[i] = aiVector3D(static_cast<float>(n[0]), static_cast<float>(n[1]), static_cast<float>(n[2]));
      const auto c = i < m.colors.size() ? m.colors[i] : std::array<std::uint8_t, 4>{255, 255, 255, 255};
      mesh->mColors[0][i] = aiColor4D(c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f, c[3] / 255.0f);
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
    scene->mMeshes[p] = mesh;
    auto* node = new aiNode(m.name);
    node->mParent = scene->mRootNode;
    node->mNumMeshes = 1;
    node->mMeshes = new unsigned[1]{static_cast<unsigned>(p)};
    scene->mRootNode->mChildren[p] = node;
  }
  return scene;
}

void reimport(ExportedFile& f) {
  Assimp::Importer importer;
  // OBJ and STL store a vertex per face corner: join identical ones to compare with what was written.
  const unsigned flags = f.format == "glb" ? 0u : static_cast<unsigned>(aiProcess_JoinIdenticalVertices);
  const aiScene* s = importer.ReadFile(f.path, flags);
  if (!s) {
    f.message = std::string("assimp could not read it back: ") + importer.GetErrorString();
    return;
  }
  for (unsigned i = 0; i < s->mNumMeshes; ++i) {
    f.read_vertices += static_cast<int>(s->mMeshes[i]->mNumVertices);
    f.read_faces += static_cast<int>(s->mMeshes[i]->mNumFaces);
  }
  f.read_parts = static_cast<int>(s->mNumMeshes);
  // STL has face normals only, so a vertex shared by faces of different normals comes back once per normal, and it
  // has no parts; PLY has no parts either (cmgatlas writes a per-vertex part index).
  const bool exact_vertices = f.format == "glb" || f.format == "ply" || f.format == "obj";
  const bool with_parts = f.format == "glb" || f.format == "obj";
  f.round_trip_ok = f.read_faces == f.faces && (!exact_vertices || f.read_vertices == f.vertices) &&
                    (!with_parts || f.read_parts == f.parts);
  if (!f.round_trip_ok)
    f.message = "read back " + std::to_string(f.read_vertices) + " vertices, " + std::to_string(f.read_faces) +
                " faces, " + std::to_string(f.read_parts) + " parts";
}

}  // namespace

std::vector<std::string> mesh_formats() { return {"glb", "obj", "stl", "ply"}; }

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
    } else {
      const char* id = fmt == "glb" ? "glb2" : fmt == "obj" ? "obj" : fmt == "stl" ? "stlb" : nullptr;
      if (!id) throw std::invalid_argument("export_meshes: unknown format " + fmt);
      const std::unique_ptr<aiScene> scene = make_scene(parts, fmt != "stl");
      Assimp::Exporter exporter;
      if (exporter.Export(scene.get(), id, f.path) != AI_SUCCESS)
        throw std::runtime_error("assimp could not write " + f.path + ": " + exporter.GetErrorString());
    }
    reimport(f);
    out.push_back(f);
  }
  return out;
}

}  // namespace cmgatlas
