#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cmgatlas::atlas {

/// `cmgatlas bench approx`: the approximate method in paper mode (Section 4.5) on the paper's spacecraft (Table 2),
/// single-threaded on every direction of a set, against the paper's Table 4 and the straightforward implementation
/// timed in the same run; beside it the same spacecraft with the standard pyramid (CmgArray::pyramid(54.74°)),
/// timed alike in the same run; then the map's throughput over all the angles.
struct ApproxBenchRequest {
  std::string grid = "latlong:10";                           ///< the direction set (make_direction_set)
  std::vector<double> angles_deg = {5.0, 10.0, 30.0, 60.0};  ///< [deg] each in [0, 180]
  int threads = 0;                                           ///< the map throughput's threads; 0: all cores
  double min_time_s = 0.5;  ///< [s] least time spent timing each angle, in (0, 600): repeats until then
};

/// One angle's timings.
struct ApproxBenchAngle {
  double angle_deg = 0.0;
  double ms_per_direction = 0.0;           ///< [ms] the planner, one thread, the mean over the repeats
  double baseline_ms_per_direction = 0.0;  ///< [ms] the straightforward implementation, once over the directions
  double max_rel_diff = 0.0;               ///< [-] the largest |T - T_baseline| / T_baseline over the directions
  double pyramid_ms_per_direction = 0.0;   ///< [ms] the standard pyramid's planner, one thread, as ms_per_direction
  /// [ms] the process's CPU time per direction of the roof's and the pyramid's planner, in the same repeats: their
  /// ratio is the pyramid's cost against the roof's, which a loaded machine's wall times blur
  double cpu_ms_per_direction = 0.0, pyramid_cpu_ms_per_direction = 0.0;
  std::optional<double> paper_ms;  ///< [ms] Table 4's time per direction, where it lists the angle
};

struct ApproxBenchResult {
  std::string grid;
  size_t directions = 0;
  std::vector<ApproxBenchAngle> angles;  ///< in the request's order
  int threads = 0;                       ///< the map's worker threads
  double map_directions_per_s = 0.0;     ///< [1/s] map entries (direction and angle) computed per second
  std::string cpu;                       ///< cpu_model()
};

/// Throws InputError naming approx_bench.grid, approx_bench.angles_deg, approx_bench.min_time_s or
/// approx_bench.threads (>= 0).
void validate(const ApproxBenchRequest& request);

/// Validates the request, then times it.
ApproxBenchResult run_approx_bench(const ApproxBenchRequest& request);

/// The standard pyramid's cost per direction over the roof's, at one angle [-]: their CPU times'.
double pyramid_vs_roof(const ApproxBenchAngle& angle);

/// The result as `bench approx --json` prints it: per-angle objects keyed by angle_key ("5", "30"), the speedups
/// against the paper (null where it lists no time) and against the baseline, the pyramid's cost per direction and
/// its ratio to the roof's.
nlohmann::json bench_json(const ApproxBenchResult& result);
/// The result as a table, a line per angle, then the map throughput.
std::string bench_text(const ApproxBenchResult& result);

}  // namespace cmgatlas::atlas
