// The mesh stage's requests (issue 32): validation names the library's quantities before anything is written, and a
// mesh folder is written whole, with its meshes.json.
#include <filesystem>
#include <string>

#include <doctest/doctest.h>

#include "atlas/stages/meshes.h"
#include "errors/input_error.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::atlas;

namespace {

// A slice of `n` approximate values at 30 deg, on the axes' directions.
TimemapSlice slice_of(size_t n) {
  const Eigen::Vector3d axes[] = {Eigen::Vector3d::UnitX(),  Eigen::Vector3d::UnitY(),  Eigen::Vector3d::UnitZ(),
                                  -Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ()};
  TimemapSlice sl;
  sl.angle_deg = 30;
  for (size_t i = 0; i < n; ++i) sl.approx.directions.push_back(axes[i]), sl.approx.values.push_back(1.0 + 0.1 * i);
  return sl;
}

}  // namespace

TEST_CASE("mesh: a request's level, formats, colormap and time maps are checked by name") {
  MeshSetRequest q;
  CHECK(test::validation_message(q) == "valid");
  for (int level : {1, 7}) {
    q.level = level;
    CHECK(test::validation_message(q) == "valid");
  }
  q.level = 0;
  CHECK(test::validation_message(q) == "level = 0: must be in [1, 7]");
  q.level = 8;
  CHECK(test::validation_message(q) == "level = 8: must be in [1, 7]");

  q = MeshSetRequest{};
  q.formats = {"stl", "xyz"};
  CHECK(test::validation_message(q) == "formats: \"xyz\" is not one of glb, obj, stl, ply, vtp");
  q.formats = {""};  // "--format glb," leaves an empty last part
  CHECK(test::validation_message(q) == "formats: \"\" is not one of glb, obj, stl, ply, vtp");

  q = MeshSetRequest{};
  q.colormap = "jet";
  CHECK(test::validation_message(q) == "colormap = \"jet\": unknown colour map; expected viridis or gray");

  q = MeshSetRequest{};
  q.timemaps = {slice_of(4)};
  CHECK(test::validation_message(q) == "valid");
  q.timemaps.push_back(slice_of(3));
  CHECK(test::validation_message(q) ==
        "timemaps: the approximate map at 30 deg has fewer than 4 successful directions");
}

TEST_CASE("mesh: a folder request is refused before anything is written, and written whole with meshes.json") {
  MeshFolderRequest q;
  q.scenario = builtin_scenario("table2");
  q.singular = false;
  q.formats = {"obj", "stl"};
  q.dir = test::fresh_path("mesh_folder_request");
  q.level = 0;
  CHECK_THROWS_WITH_AS(write_mesh_folder(q), "level = 0: must be in [1, 7]", InputError);
  CHECK_FALSE(std::filesystem::exists(q.dir));

  q.level = 1;  // the envelope on icosphere 1: 42 vertices, 80 faces
  const MeshFolder f = write_mesh_folder(q);
  CHECK(f.set.all_read_back);
  REQUIRE(f.json["meshes"].size() == 1);
  CHECK(f.json["meshes"][0]["name"] == "envelope");
  CHECK(f.json["meshes"][0]["faces"] == 80);
  CHECK(f.json["resolution"] == 1);
  for (const char* file : {"envelope.obj", "envelope.stl", "meshes.json"}) CHECK(std::filesystem::exists(q.dir / file));
  CHECK_FALSE(std::filesystem::exists(q.dir / "envelope.glb"));
}
