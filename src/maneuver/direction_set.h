#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace cmgatlas {

/// A set of unit rotation axes covering the sphere, each with its share of the sphere's area.
struct DirectionSet {
  enum class Kind { kLatLong, kFibonacci, kIcosphere };
  Kind kind = Kind::kLatLong;
  std::string spec;                         ///< e.g. "latlong:10"
  std::vector<Eigen::Vector3d> directions;  ///< [-] unit vectors, each computed once
  std::vector<double> area_weights;         ///< [-] fraction of the sphere's area; sums to 1
  std::vector<int> cells;                   ///< grid cells a direction stands for (latlong poles: 360/STEP); else 1
  std::vector<double> latitude_deg;         ///< latlong only (else empty)
  std::vector<double> longitude_deg;        ///< latlong only (else empty)
  int lat_rows = 0, lon_cols = 0;           ///< latlong only: the cell grid
  /// icosphere only: its triangles, counter-clockwise seen from outside (other sets: triangulate by convex hull)
  std::vector<std::array<int, 3>> triangles;

  int total_cells() const;
};

/// Parses and builds `latlong:STEP_DEG` (STEP divides 180; latitude -90..90 inclusive, longitude 0..360-STEP,
/// (180/STEP + 1) × (360/STEP) cells, each pole row one direction), `fibonacci:N` (N ≥ 1, equal areas) or
/// `icosphere:LEVEL` (0 ≤ LEVEL ≤ 7, subdivided icosahedron, area = a third of each adjacent spherical triangle).
/// Throws InputError naming `field` for an unknown or malformed spec.
DirectionSet make_direction_set(const std::string& spec, const std::string& field = "grid");

/// True when two unit directions of grids are the same one (within 1e-9, far above the rounding of their
/// construction and far below the spacing of any grid).
bool same_direction(const Eigen::Vector3d& a, const Eigen::Vector3d& b);

/// Throws the InputError that make_direction_set would, without building the set (a validator's check).
void validate_direction_set_spec(const std::string& spec, const std::string& field = "grid");

/// The number of directions make_direction_set(spec) builds, without
/// building them (latlong:S: (180/S − 1)(360/S) + 2;
/// fibonacci:N: N; icosphere:L: 10·4^L + 2). Throws as validate_direction_set_spec.
size_t direction_count(const std::string& spec, const std::string& field = "grid");

/// [bytes] What a map of `directions` × `angles` holds while it is computed and written, measured (peak resident
/// size of `cmgatlas map` on fibonacci grids of 2e4 to 2e5 directions and 1 to 8 angles: 520 bytes a cell, 100 a
/// direction, 18 MB besides): kMapBytesPerCell a cell (and kOptimalBytesPerCell more with the optimal solves),
/// kMapBytesPerDirection a direction, kMapBaseBytes besides, each rounded up.
inline constexpr double kMapBytesPerCell = 600, kOptimalBytesPerCell = 2000, kMapBytesPerDirection = 200,
                        kMapBaseBytes = 64e6;
double map_memory_bytes(size_t directions, size_t angles, bool optimal);

/// Throws InputError naming `field` when the map of `spec` × `angles` would need more than `available_bytes`
/// (map_memory_bytes), with the estimate and `limit_name` (which limit that is: "MemAvailable", "RLIMIT_AS").
void validate_map_memory(const std::string& spec, size_t angles, bool optimal, double available_bytes,
                         const std::string& limit_name, const std::string& field = "grid");

/// A continuation chain of directions: each solve of a map starts from the solution of its parent, an earlier
/// direction of the same chain (-1: none).
struct ContinuationChain {
  std::vector<size_t> directions;  ///< direction indices, in solve order
  std::vector<int> parent;         ///< per direction: the position of its parent in `directions`, or -1
};

/// Prim's order over `subset` (each next direction the nearest to one already placed, its parent that one), cut into
/// `chains` contiguous pieces; a parent outside its piece becomes the nearest earlier direction inside it.
std::vector<ContinuationChain> continuation_chains(const std::vector<Eigen::Vector3d>& directions,
                                                   const std::vector<size_t>& subset, int chains);

/// The chains of a map over all its directions. They depend on the directions only: never on the workers, and a
/// shard holds whole chains, so a map's results do not depend on --jobs or --shard (up to this many shards).
constexpr int kMapChains = 16;
std::vector<ContinuationChain> map_continuation_chains(const std::vector<Eigen::Vector3d>& directions);

/// The chain of each direction in map_continuation_chains().
std::vector<int> map_chain_of_directions(const std::vector<Eigen::Vector3d>& directions);

}  // namespace cmgatlas
