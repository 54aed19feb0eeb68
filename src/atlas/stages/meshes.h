#pragma once

#include <optional>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "atlas/common.h"
#include "atlas/maps/map_compute.h"
#include "atlas/maps/timemap_source.h"
#include "cmg/cmg_array.h"
#include "config/scenario.h"
#include "mesh/colormap.h"

namespace cmgatlas::atlas {

/// The mesh stage: the envelope, the singular surfaces and time maps, meshed (CGAL), checked and exported (assimp).
struct MeshSetRequest {
  double hw_Nms = 0.05;
  /// The CMG array of the envelope and singular surfaces (the roof's by Table 1 and Eqs. 14–16).
  CmgArray array = CmgArray::roof();
  int level = 5;  ///< icosphere level of the envelope and of an array's singular surfaces; 2^level cells per roof part
  std::vector<std::string> formats = {"glb", "obj", "stl", "ply", "vtp"};
  std::string colormap = "viridis";
  bool envelope = true, singular = true;
  std::vector<TimemapSlice> timemaps;  ///< one set of meshes per slice (approx, optimal, ratio)
  /// The time maps are drawn on the icosphere of `level`, as the figures' smooth surfaces (timemap_fields): the
  /// approximate T computed there for this request, or without it a spline through each slice's approximate values.
  std::optional<MapRequest> approximate;
  /// Approximate maps on finer grids than `timemaps` (a report's approximate map): where the approximate T is
  /// interpolated, it is from the finest map of each angle (with_finest_approximate). The colour ranges stay the
  /// slices' own, as the figures'.
  std::vector<TimemapSlice> finer_approximate;
};

/// What was written, and whether every file read back as written.
struct MeshSet {
  nlohmann::json meshes = nlohmann::json::array();  ///< per mesh: checks and files (paths relative to the folder)
  bool all_read_back = true;
  std::string first_bad;  ///< the first file that did not read back, and why
  /// An array's sign sets whose surface collapses to a circle or a point (array_singular_meshes), left out.
  std::optional<int> collapsed_sign_sets;
  double wall_time_s = 0.0;
};

/// Throws InputError naming "level", "formats" or "colormap", or "timemaps" for a slice with fewer than 4 approximate
/// values, before anything is written.
void validate(const MeshSetRequest& request);

/// Writes the meshes into `dir` (validating the request first).
MeshSet write_mesh_set(const MeshSetRequest& request, const std::filesystem::path& dir);

/// meshes.json of a mesh set.
nlohmann::json mesh_set_json(const MeshSet& set, int level, Times times = Times::kWith);

/// A folder of meshes of a scenario, as `cmgatlas mesh` writes it: which meshes, from which map, in which formats.
struct MeshFolderRequest {
  /// The array and hw of the envelope and singular surfaces (the roof's by Table 1 and Eqs. 14–16); the time maps'
  /// spacecraft, and their map when there is no map_dir.
  Scenario scenario;
  bool envelope = true, singular = true, timemaps = false;
  std::optional<std::filesystem::path> map_dir;  ///< the time maps' `cmgatlas map` folder; none: compute the map
  int level = 5;                                 ///< as MeshSetRequest::level
  std::vector<std::string> formats = {"glb", "obj", "stl", "ply", "vtp"};
  std::string colormap = "viridis";
  std::filesystem::path dir = "out/mesh";  ///< the folder written: missing, empty or an earlier mesh output
  ProgressFn progress;                     ///< the scenario's map, when computed
};

/// What write_mesh_folder wrote: the meshes and their meshes.json.
struct MeshFolder {
  MeshSet set;
  nlohmann::json json;
};

/// The mesh set of a folder request: its array and hw, and its time maps read from map_dir or computed now, drawn on
/// the icosphere of `level` with the approximate T computed there for the scenario (fine_approximate_request).
MeshSetRequest mesh_set_request(const MeshFolderRequest& request);

/// Writes the meshes of `request` and their meshes.json into request.dir, whole or not at all (OutputFolder of kind
/// "mesh"), after validate(mesh_set_request(request)). Throws InputError naming level, formats, colormap, timemaps,
/// map or out.
MeshFolder write_mesh_folder(const MeshFolderRequest& request);

}  // namespace cmgatlas::atlas
