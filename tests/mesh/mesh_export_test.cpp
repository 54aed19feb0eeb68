#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "mesh/mesh_cgal.h"
#include "mesh/mesh_export.h"
#include "mesh/ply_reader.h"
#include "mesh/surface_meshes.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

std::string tmp_dir(const std::string& name) {
  const std::string d = std::string(CMGATLAS_TEST_TMP) + "/" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

// A GLB's JSON chunk.
nlohmann::json glb_json(const std::string& path) {
  const std::string glb = test::read_text(path);
  std::uint32_t json_len = 0;
  REQUIRE(glb.size() > 20);
  std::memcpy(&json_len, glb.data() + 12, 4);
  return nlohmann::json::parse(glb.substr(20, json_len));
}

// The POSITION accessor of the mesh named `name` (its first primitive).
nlohmann::json position_accessor(const nlohmann::json& j, const std::string& name) {
  for (const auto& m : j["meshes"])
    if (m["name"] == name) return j["accessors"][m["primitives"][0]["attributes"]["POSITION"].get<size_t>()];
  FAIL("no mesh " << name);
  return {};
}

std::vector<MeshData> sample_parts() {
  std::vector<MeshData> parts = singular_meshes(0.05, 8);
  const DirectionSet set = make_direction_set("icosphere:2");
  std::vector<double> T;
  for (const auto& d : set.directions) T.push_back(3.0 + d[1]);
  parts.push_back(timemap_mesh("timemap", set.directions, T, set.triangles, Colormap::by_name("viridis"),
                               ColorRange{2.0, 4.0}, "T_s"));
  return parts;
}

}  // namespace

TEST_CASE("Every format round-trips its vertex, face and part counts through assimp") {
  const std::string dir = tmp_dir("roundtrip");
  const std::vector<MeshData> parts = sample_parts();
  const auto files = export_meshes(parts, dir + "/parts", mesh_formats());
  REQUIRE(files.size() == 5);
  for (const ExportedFile& f : files) {
    CAPTURE(f.path);
    CAPTURE(f.message);
    CHECK(std::filesystem::exists(f.path));
    CHECK(f.round_trip_ok);
    CHECK(f.read_faces == f.faces);
    if (f.format == "glb" || f.format == "obj") CHECK(f.read_parts == static_cast<int>(parts.size()));
  }
  CHECK(std::filesystem::exists(dir + "/parts.mtl"));
}

TEST_CASE("The re-read check finds a file that does not hold what was written") {
  const std::string dir = tmp_dir("corrupt");
  const std::vector<MeshData> parts = {envelope_mesh(0.05, 2)};
  for (const std::string fmt : {"obj", "ply"}) {
    CAPTURE(fmt);
    ExportedFile f = export_meshes(parts, dir + "/e", {fmt})[0];
    REQUIRE(f.round_trip_ok);
    std::string bytes = test::read_text(f.path);
    if (fmt == "obj") {
      const size_t v = bytes.find("\nv ") + 3;  // the first vertex's x
      bytes.replace(v, bytes.find(' ', v) - v, "0.5");
    } else {
      const size_t v = bytes.find("end_header\n") + 11 + 1;   // the first vertex's x, after its part byte
      bytes[v + 3] = static_cast<char>(bytes[v + 3] ^ 0x40);  // its float's sign and exponent
    }
    std::ofstream(f.path, std::ios::binary | std::ios::trunc) << bytes;
    reread_exported(parts, f);
    CHECK_FALSE(f.round_trip_ok);
    CHECK(f.message.find("read back differs: face") == 0);
  }
}

TEST_CASE("Singular meshes of hw = 0.01 * 2^k (2hw's float starts with the byte 0x0A) read back in every format") {
  const std::string dir = tmp_dir("hw_pow2");
  for (double hw : {0.0025, 0.01, 0.02, 0.04, 0.32, 1.28}) {
    CAPTURE(hw);
    const std::vector<MeshData> parts = singular_meshes(hw, 6);
    // The first vertex written is at x = ±2hw: its float begins with the byte that assimp 5.2.5 skipped.
    REQUIRE(std::abs(static_cast<float>(parts[0].positions[0][0])) == static_cast<float>(2.0 * hw));
    for (const ExportedFile& f : export_meshes(parts, dir + "/s", mesh_formats())) {
      CAPTURE(f.format);
      CHECK_MESSAGE(f.round_trip_ok, f.message);
    }
    // The PLY's first data byte is the part index, never a line feed.
    const std::string ply = test::read_text(dir + "/s.ply");
    CHECK(ply[ply.find("end_header\n") + 11] == '\0');
  }
}

TEST_CASE("The PLY reads back right through an independent reader: positions, normals, colours, scalar, parts") {
  const std::string dir = tmp_dir("ply");
  MeshData m = envelope_mesh(0.05, 2);
  // Colours that a float-for-uchar mix-up (assimp 5.2.5's binary PLY bug) would scramble.
  for (size_t i = 0; i < m.colors.size(); ++i)
    m.colors[i] = {static_cast<std::uint8_t>(i % 256), static_cast<std::uint8_t>((7 * i) % 256), 200, 255};
  m.scalar.assign(m.positions.size(), 0.0);
  for (size_t i = 0; i < m.scalar.size(); ++i) m.scalar[i] = m.positions[i].norm();
  m.scalar_name = "radius";
  write_ply({m}, dir + "/e.ply");
  const test::PlyData d = test::read_binary_ply(dir + "/e.ply");
  REQUIRE(d.vertices.size() == m.positions.size());
  REQUIRE(d.faces.size() == m.faces.size());
  for (size_t i = 0; i < m.positions.size(); ++i) {
    const auto& v = d.vertices[i];
    REQUIRE(v.at("x") == doctest::Approx(m.positions[i][0]).epsilon(1e-6));
    REQUIRE(v.at("y") == doctest::Approx(m.positions[i][1]).epsilon(1e-6));
    REQUIRE(v.at("z") == doctest::Approx(m.positions[i][2]).epsilon(1e-6));
    REQUIRE(v.at("nz") == doctest::Approx(m.normals[i][2]).epsilon(1e-6));
    REQUIRE(v.at("red") == m.colors[i][0]);
    REQUIRE(v.at("green") == m.colors[i][1]);
    REQUIRE(v.at("blue") == 200);
    REQUIRE(v.at("alpha") == 255);
    REQUIRE(v.at("radius") == doctest::Approx(m.scalar[i]).epsilon(1e-6));
    REQUIRE(v.at("part") == 0);
  }
  for (size_t f = 0; f < m.faces.size(); ++f)
    REQUIRE(d.faces[f] == std::vector<int>(m.faces[f].begin(), m.faces[f].end()));
}

TEST_CASE("The Khronos glTF-Validator reports 0 errors for every .glb") {
  const std::string dir = tmp_dir("gltf");
  const auto env = export_meshes({envelope_mesh(0.05, 3)}, dir + "/envelope", {"glb"});
  const auto parts = export_meshes(sample_parts(), dir + "/parts", {"glb"});
  const std::string validator = std::string(CMGATLAS_SOURCE_DIR) + "/tools/js/validate_gltf.cjs";
  const std::string out = dir + "/report.jsonl";
  const std::string cmd = "node " + validator + " " + env[0].path + " " + parts[0].path + " > " + out + " 2>&1";
  const int status = std::system(cmd.c_str());
  const std::string report = test::read_text(out);
  INFO(report);
  REQUIRE_MESSAGE(report.find("\"file\"") != std::string::npos,
                  "the validator did not run; scripts/setup.sh installs it into tools/js/node_modules");
  CHECK(status == 0);
  std::istringstream lines(report);
  int n = 0;
  for (std::string line; std::getline(lines, line);) {
    const auto j = nlohmann::json::parse(line);
    CHECK(j["errors"] == 0);
    ++n;
  }
  CHECK(n == 2);
}

TEST_CASE("A GLB has a named material per part, the envelope's parts blended over the internal ones, no extensions") {
  const std::string dir = tmp_dir("gltf_materials");
  const std::vector<MeshData> parts = sample_parts();
  const auto files = export_meshes(parts, dir + "/parts", {"glb"});
  const std::string glb = test::read_text(files[0].path);
  std::uint32_t json_len = 0;
  std::memcpy(&json_len, glb.data() + 12, 4);
  const auto j = nlohmann::json::parse(glb.substr(20, json_len));
  CHECK_FALSE(j.contains("extensionsUsed"));
  CHECK_FALSE(j.contains("extensionsRequired"));
  REQUIRE(j["materials"].size() == parts.size() + 3);  // and the three axes'
  REQUIRE(j["meshes"].size() == parts.size() + 1);
  int blended = 0;
  for (size_t p = 0; p < parts.size(); ++p) {
    const auto& mat = j["materials"][j["meshes"][p]["primitives"][0]["material"].get<size_t>()];
    CAPTURE(parts[p].name);
    CHECK(mat["name"] == parts[p].name);
    const bool external_singular = parts[p].kind == "singular" && parts[p].is_external;
    CHECK(mat.value("alphaMode", "OPAQUE") == (external_singular ? "BLEND" : "OPAQUE"));
    const double alpha = mat["pbrMetallicRoughness"]["baseColorFactor"][3].get<double>();
    CHECK((external_singular ? alpha < 0.5 : alpha == 1.0));
    CHECK(mat.value("doubleSided", false) == !parts[p].is_closed_surface);
    blended += external_singular;
  }
  CHECK(blended == 6);  // two 4H sheets and four 2H disks bound the envelope
}

TEST_CASE("A GLB is +Y up: the roof envelope's z extent (4hw, Table 1) is on glTF Y, its y extent on glTF -Z") {
  const std::string dir = tmp_dir("gltf_axes");
  const double hw = 0.05;
  const MeshData env = envelope_mesh(hw, 3);
  const auto files = export_meshes({env}, dir + "/envelope", {"glb", "ply"});
  REQUIRE(files[0].round_trip_ok);
  const nlohmann::json j = glb_json(files[0].path);
  const nlohmann::json acc = position_accessor(j, "envelope");
  const std::vector<double> lo = acc["min"], hi = acc["max"];
  // Table 1: the envelope reaches 4hw along ±z and 2hw along ±x and ±y.
  CHECK(hi[1] == doctest::Approx(4 * hw).epsilon(1e-6));
  CHECK(lo[1] == doctest::Approx(-4 * hw).epsilon(1e-6));
  CHECK(hi[0] == doctest::Approx(2 * hw).epsilon(1e-6));
  CHECK(hi[2] == doctest::Approx(2 * hw).epsilon(1e-6));
  // The mapping's sign: the vertex with the largest spacecraft y lies at the smallest glTF Z.
  double y_max = -1.0;
  for (const auto& p : env.positions) y_max = std::max(y_max, p[1]);
  CHECK(-lo[2] == doctest::Approx(y_max).epsilon(1e-6));
  CHECK(j["asset"]["extras"]["cmgatlas_axes"] == kGltfAxesMapping);
  // The PLY of the same surface stays in the spacecraft's axes: its z extent is 4hw.
  double ply_z = 0.0, ply_y = 0.0;
  for (const auto& v : test::read_binary_ply(files[1].path).vertices)
    ply_z = std::max(ply_z, v.at("z")), ply_y = std::max(ply_y, v.at("y"));
  CHECK(ply_z == doctest::Approx(4 * hw).epsilon(1e-6));
  CHECK(ply_y == doctest::Approx(2 * hw).epsilon(1e-6));
}

TEST_CASE("A GLB carries each part's arrays as custom attributes, and three labelled axis lines") {
  const std::string dir = tmp_dir("gltf_attributes");
  const std::vector<MeshData> parts = sample_parts();
  const nlohmann::json j = glb_json(export_meshes(parts, dir + "/parts", {"glb"})[0].path);
  for (size_t p = 0; p < parts.size(); ++p) {
    CAPTURE(parts[p].name);
    const auto& attrs = j["meshes"][p]["primitives"][0]["attributes"];
    for (const PointArray& a : parts[p].arrays) {
      std::string name = "_";
      for (char c : a.name) name += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      REQUIRE(attrs.contains(name));
      CHECK(j["accessors"][attrs[name].get<size_t>()]["count"] == parts[p].positions.size());
    }
  }
  CHECK(j["meshes"][parts.size() - 1]["primitives"][0]["attributes"].contains("_T_S"));
  const auto& axes = j["meshes"].back();
  REQUIRE(axes["name"] == "axes");
  REQUIRE(axes["primitives"].size() == 3);
  double extent = 0.0;
  for (const MeshData& m : parts)
    for (const auto& p : m.positions) extent = std::max(extent, p.cwiseAbs().maxCoeff());
  // Spacecraft x, y, z: along glTF +X, -Z, +Y, past the parts, each line in its own colour.
  const int along[3] = {0, 2, 1};
  const double sign[3] = {1.0, -1.0, 1.0};
  for (int k = 0; k < 3; ++k) {
    const auto& prim = axes["primitives"][k];
    CHECK(prim["mode"] == 1);
    const auto acc = j["accessors"][prim["attributes"]["POSITION"].get<size_t>()];
    const double reach = sign[k] > 0 ? acc["max"][along[k]].get<double>() : -acc["min"][along[k]].get<double>();
    CHECK(reach > extent);
    CHECK(j["materials"][prim["material"].get<size_t>()]["pbrMetallicRoughness"]["baseColorFactor"][k] > 0.5);
  }
}
