#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cmg/spacecraft.h"
#include "maneuver/approximate.h"
#include "maneuver/direction_set.h"

namespace cmgatlas {

struct MapOptions {
  ApproximateOptions approximate;
  int threads = 0;                  ///< worker threads; 0 = all hardware threads
  bool with_attitude_error = true;  ///< integrate each approximate trajectory (Eq. 5) for its final error
  /// Called from worker threads as directions finish: (done, total) over the whole map.
  std::function<void(size_t, size_t)> progress;
  /// Shard K of N: only the directions of continuation chains c with c % N == K are computed (a deterministic slice
  /// for clusters, of whole chains: map_continuation_chains()).
  int shard_index = 0, shard_count = 1;
};

/// One direction at one angle.
struct MapEntry {
  ManeuverEstimate estimate;
  std::optional<double> final_attitude_error_rad;  ///< [rad] when computed and status is kOk
  double wall_time_s = 0.0;                        ///< [s] of the minimum-time estimate alone
};

/// Statistics of one angle over the direction set, over the directions whose status is kOk.
struct AngleStatistics {
  double angle_deg = 0.0;
  int directions = 0;                            ///< distinct directions computed
  int cells = 0;                                 ///< grid cells they stand for (latlong: poles count 360/STEP times)
  int failed = 0;                                ///< directions whose status is not kOk
  std::optional<double> mean_T_s;                ///< [s] grid mean over cells (plain mean for non-latlong sets)
  std::optional<double> area_weighted_mean_T_s;  ///< [s] mean over the sphere's area
  std::optional<double> min_T_s, max_T_s;        ///< [s]
  /// Exact mode: mean of T_exact / T_paper - 1 over the directions, the change that exact mode makes.
  std::optional<double> mean_change_vs_paper_mode;
  double wall_time_s = 0.0;  ///< [s] elapsed for this angle over all threads
};

/// The approximate minimum time for every direction of a set, at each angle (Figs. 6–7, Table 3).
struct ManeuverMap {
  DirectionSet directions;
  std::vector<double> angles_deg;
  Mode mode = Mode::kPaper;
  bool has_paper_values = true;  ///< the paper's array, whose Tables 3 and 4 the map is compared with
  int threads = 1;
  std::vector<MapEntry> entries;  ///< angle-major: entries[a * directions.size() + d]
  std::vector<AngleStatistics> statistics;
  int shard_index = 0, shard_count = 1;
  std::vector<int> chain_of;  ///< sharded maps: each direction's continuation chain (map_chain_of_directions())

  /// Shard K of N holds whole continuation chains: those with c % N == K. Needs chain_of when N > 1.
  bool in_shard(size_t direction_index) const {
    return shard_count == 1 || chain_of.at(direction_index) % shard_count == shard_index;
  }

  const MapEntry& at(size_t angle_index, size_t direction_index) const {
    return entries[angle_index * directions.directions.size() + direction_index];
  }
};

/// Computes the map, parallel over directions (TBB). Results do not depend on the thread count.
ManeuverMap maneuver_time_map(const Spacecraft& spacecraft, const DirectionSet& directions,
                              const std::vector<double>& angles_deg, const MapOptions& options);

/// Statistics of angle `angle_index` of a computed map.
AngleStatistics angle_statistics(const ManeuverMap& map, size_t angle_index);

}  // namespace cmgatlas
