#pragma once

#include <string>
#include <vector>

#include "mesh/mesh_data.h"

namespace cmgatlas {

/// One written file and what reading it back found.
struct ExportedFile {
  std::string path;
  std::string format;                                     ///< "glb", "obj", "stl", "ply" or "vtp"
  int vertices = 0, faces = 0, parts = 0;                 ///< written
  int read_vertices = 0, read_faces = 0, read_parts = 0;  ///< re-imported through assimp
  bool round_trip_ok = false;
  std::string message;  ///< what differed, if anything
};

/// How the glTF/GLB files' axes relate to the spacecraft's (written in each file's asset.extras.cmgatlas_axes): glTF
/// is +Y up, so glTF (X, Y, Z) = spacecraft (x, z, -y), a rotation of -90 deg about x. The other formats keep the
/// spacecraft's axes (z up in ParaView and MeshLab).
inline constexpr const char* kGltfAxesMapping = "glTF +X = spacecraft +x, +Y = spacecraft +z, +Z = spacecraft -y";

/// The formats export_meshes() writes.
std::vector<std::string> mesh_formats();

/// Writes `parts` to `base_path` + ".glb" / ".obj" (+ ".mtl") / ".stl" / ".ply" for each of `formats`, with normals,
/// vertex colours, the scalar field where the format holds it (glTF and OBJ: texture coordinate u), part names and a
/// white material that the vertex colours tint. The GLB is in glTF's axes (kGltfAxesMapping), carries every part's
/// scalar and arrays as custom attributes ("T_s" -> "_T_S") and a mesh "axes" of three labelled lines (x red, y
/// green, z blue) that the re-read skips. glb, obj and stl go through assimp; PLY is written by cmgatlas
/// (binary little-endian) because assimp 5.2.5 writes float colours under a uchar header. Every file is re-imported
/// with assimp and its vertex, face and part counts compared.
std::vector<ExportedFile> export_meshes(const std::vector<MeshData>& parts, const std::string& base_path,
                                        const std::vector<std::string>& formats);

/// Reads f.path back with assimp (no post-processing) and compares it with `parts`: every face's corners at the
/// written positions (to 1e-6 of the largest coordinate), the face count, the vertex count (distinct position and
/// normal for OBJ; not for STL, which has face normals only) and the part count (glb, obj). Fills f.read_* and
/// f.round_trip_ok, and f.message with the first difference.
void reread_exported(const std::vector<MeshData>& parts, ExportedFile& f);

/// The per-vertex array `name` of a mesh (its main scalar or one of its arrays), or nullptr when it has none.
const std::vector<double>* point_array(const MeshData& mesh, const std::string& name);

/// The per-vertex arrays that every part has (the main scalar first): what PLY and VTP files carry.
std::vector<std::string> point_array_names(const std::vector<MeshData>& parts);

/// Writes VTK XML PolyData (ASCII): points (double), the point arrays of point_array_names(), normals, RGBA colours,
/// and a cell array "part" with each triangle's part index (part names in a comment).
void write_vtp(const std::vector<MeshData>& parts, const std::string& path);

/// Reads a file of write_vtp back (counts, every point coordinate exactly) into f.read_*, f.round_trip_ok, f.message.
void reread_vtp(const std::vector<MeshData>& parts, ExportedFile& f);

/// Writes a binary little-endian PLY of all parts: part (uchar), x y z nx ny nz (float), red green blue alpha (uchar)
/// and every array of point_array_names() (float) per vertex; faces as uchar-counted int lists. Part names in
/// comments.
void write_ply(const std::vector<MeshData>& parts, const std::string& path);

}  // namespace cmgatlas
