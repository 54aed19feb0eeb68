#include "maneuver/maneuver_map.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <numbers>
#include <thread>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "maneuver/trajectory.h"

namespace cmgatlas {
namespace {

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

ManeuverMap maneuver_time_map(const Spacecraft& sc, const DirectionSet& set, const std::vector<double>& angles_deg,
                              const MapOptions& options) {
  ManeuverMap map;
  map.directions = set;
  map.angles_deg = angles_deg;
  map.mode = options.approximate.mode;
  map.has_paper_values = sc.array.has_paper_values();
  const unsigned hw_threads = std::max(1u, std::thread::hardware_concurrency());
  map.threads = options.threads > 0 ? options.threads : static_cast<int>(hw_threads);
  const size_t n_dir = set.directions.size();
  map.entries.resize(angles_deg.size() * n_dir);
  map.shard_index = options.shard_index;
  map.shard_count = options.shard_count;
  if (map.shard_count > 1) map.chain_of = map_chain_of_directions(set.directions);
  std::vector<size_t> todo;
  for (size_t d = 0; d < n_dir; ++d)
    if (map.in_shard(d)) todo.push_back(d);
  const ManeuverPlanner planner(sc, options.approximate);
  const size_t total = todo.size() * angles_deg.size();
  std::atomic<size_t> done{0};
  // TBB's work-stealing pool, held to the requested thread count; each entry is independent, so the result does not
  // depend on it.
  tbb::task_arena arena(map.threads);

  for (size_t a = 0; a < angles_deg.size(); ++a) {
    const double angle = angles_deg[a] * std::numbers::pi / 180.0;
    const auto t_angle = std::chrono::steady_clock::now();
    arena.execute([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, todo.size()), [&](const tbb::blocked_range<size_t>& range) {
        for (size_t i = range.begin(); i != range.end(); ++i) {
          const size_t d = todo[i];
          MapEntry& entry = map.entries[a * n_dir + d];
          const auto t0 = std::chrono::steady_clock::now();
          entry.estimate = planner.estimate(set.directions[d], angle);
          entry.wall_time_s = seconds_since(t0);
          if (options.with_attitude_error && entry.estimate.status == EstimateStatus::kOk)
            entry.final_attitude_error_rad = approximate_final_attitude_error(sc, entry.estimate);
          const size_t k = done.fetch_add(1) + 1;
          if (options.progress) options.progress(k, total);
        }
      });
    });
    map.statistics.push_back(angle_statistics(map, a));
    map.statistics.back().wall_time_s = seconds_since(t_angle);
  }
  return map;
}

AngleStatistics angle_statistics(const ManeuverMap& map, size_t a) {
  AngleStatistics s;
  s.angle_deg = map.angles_deg[a];
  const DirectionSet& set = map.directions;
  double sum_cells = 0.0, sum_cell_T = 0.0, sum_w = 0.0, sum_wT = 0.0, sum_change = 0.0;
  int n_change = 0;
  s.directions = 0;
  for (size_t d = 0; d < set.directions.size(); ++d) {
    if (!map.in_shard(d)) continue;
    ++s.directions;
    const ManeuverEstimate& e = map.at(a, d).estimate;
    s.cells += set.cells[d];
    if (e.status != EstimateStatus::kOk) {
      ++s.failed;
      continue;
    }
    sum_cells += set.cells[d];
    sum_cell_T += set.cells[d] * e.T_s;
    sum_w += set.area_weights[d];
    sum_wT += set.area_weights[d] * e.T_s;
    if (e.T_paper_mode_s && *e.T_paper_mode_s > 0.0) sum_change += e.T_s / *e.T_paper_mode_s - 1.0, ++n_change;
    s.min_T_s = s.min_T_s ? std::min(*s.min_T_s, e.T_s) : e.T_s;
    s.max_T_s = s.max_T_s ? std::max(*s.max_T_s, e.T_s) : e.T_s;
  }
  if (sum_cells > 0.0) s.mean_T_s = sum_cell_T / sum_cells;
  if (sum_w > 0.0) s.area_weighted_mean_T_s = sum_wT / sum_w;
  if (n_change > 0) s.mean_change_vs_paper_mode = sum_change / n_change;
  return s;
}

}  // namespace cmgatlas
