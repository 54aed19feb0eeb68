#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "config/scenario.h"
#include "mesh/colormap.h"
#include "mesh/surface_meshes.h"

namespace cmgatlas::atlas {

/// Values over the successful directions of one angle.
struct TimemapSeries {
  std::vector<Eigen::Vector3d> directions;
  std::vector<double> values;
  std::vector<double> latitude_deg, longitude_deg;  ///< latlong maps only
};

/// One angle of a map, as the time-map meshes and figures need it.
struct TimemapSlice {
  double angle_deg = 0.0;
  TimemapSeries approx;          ///< T [s] of the approximate method
  TimemapSeries optimal, ratio;  ///< T [s] and T/T_approx where the map has verified optimal solutions
  int failed = 0;
};

/// Which values of a slice a time map shows: the approximate T, the optimal T, or the ratio T_opt / T_approx.
enum class TimemapKind { kApprox, kOptimal, kRatio };
/// Every kind, in the order the figures set them side by side.
inline constexpr TimemapKind kTimemapKinds[] = {TimemapKind::kApprox, TimemapKind::kOptimal, TimemapKind::kRatio};
/// "approx", "optimal" or "ratio": the word of the CLI's --kind and of the figures' and meshes' file names.
std::string_view to_string(TimemapKind kind);
/// The kind `text` names; throws InputError naming `field` otherwise ("kind = x: must be approx, optimal or ratio").
TimemapKind parse_timemap_kind(std::string_view text, std::string_view field);
/// The slice's series of one kind.
const TimemapSeries& timemap_series(const TimemapSlice& slice, TimemapKind kind);

/// Reads DIR/map.csv as `cmgatlas map --out DIR` writes it (read_map_table: checked against DIR/summary.json); throws
/// InputError naming the file and row, also for a direction given twice at one angle and for a T_s, optimal_T_s or
/// optimal_ratio outside (0, kMaxTimemapRadius] (timemap_mesh's rule, named by file, line and column).
std::vector<TimemapSlice> read_timemap_slices(const std::filesystem::path& dir);

/// Adds one successful direction to a slice: its approximate T [s], and its verified optimal T [s] and ratio when
/// both are given. The one rule for a map in memory and a map read back.
void add_to_slice(TimemapSlice& slice, const Eigen::Vector3d& axis, std::optional<double> latitude_deg,
                  std::optional<double> longitude_deg, double T_approx_s, std::optional<double> T_optimal_s,
                  std::optional<double> ratio);

/// `slices` with each approximate series replaced by the one of `finer` at the same angle where that has more
/// directions (a report's approximate map on a finer grid than its optimal map): what the time-map meshes interpolate
/// when the approximate T is not computed on their icosphere.
std::vector<TimemapSlice> with_finest_approximate(std::vector<TimemapSlice> slices,
                                                  const std::vector<TimemapSlice>& finer);

/// The slice of `angle_deg`, or the first when none is asked for; throws InputError (naming angle_deg) when absent.
const TimemapSlice& select_slice(const std::vector<TimemapSlice>& slices, std::optional<double> angle_deg);

/// The colour range of a figure: for kApprox and kOptimal the range of both (shared by the pair), for kRatio its own;
/// a range at rounding level widened around its value (render::drawable_range), none at all [0, 1].
ColorRange timemap_range(const TimemapSlice& slice, TimemapKind kind);

/// The latitude × longitude grid of values for 2-D heat maps (a row per latitude; the poles fill their row).
std::string latlong_grid_csv(const TimemapSeries& series);

}  // namespace cmgatlas::atlas
