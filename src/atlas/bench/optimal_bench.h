#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optimal/time_optimal.h"

namespace cmgatlas::atlas {

/// `cmgatlas bench optimal`: the wall time per time-optimal solve (Section 4.6) on the paper's spacecraft (Table 2),
/// in this one process, against the paper's Table 4 and, in the same run, the solves with a limited-memory Hessian.
struct OptimalBenchRequest {
  std::string directions = "fibonacci:8";                    ///< the fixed direction set (make_direction_set)
  std::vector<double> angles_deg = {5.0, 10.0, 30.0, 60.0};  ///< [deg] each in [0, 180]
  OptimalOptions options;                                    ///< checked by validate(OptimalOptions)
  bool with_baseline = true;  ///< also every solve with OptimalOptions::limited_memory_hessian
};

/// The limited-memory-Hessian solves of an angle.
struct OptimalBenchBaseline {
  double median_wall_s = 0.0;  ///< [s]
  int failed = 0;              ///< solves without a verified solution
};

/// One angle's solves over the directions.
struct OptimalBenchAngle {
  double angle_deg = 0.0;
  size_t solves = 0;
  int failed = 0;                                ///< solves without a verified solution
  double median_wall_s = 0.0, p90_wall_s = 0.0;  ///< [s]
  std::optional<double> ratio_median;            ///< [-] T_opt / T_approx over the verified solves, if any
  std::optional<double> paper_s;                 ///< [s] Table 4's optimal time per direction, where it lists it
  std::optional<OptimalBenchBaseline> baseline;  ///< with OptimalBenchRequest::with_baseline
};

struct OptimalBenchResult {
  std::string directions;
  OptimalOptions options;
  std::vector<OptimalBenchAngle> angles;  ///< in the request's order
  std::string cpu;                        ///< cpu_model()
};

/// Throws InputError naming optimal_bench.directions or optimal_bench.angles_deg, or the optimal.* option that
/// validate(OptimalOptions) refuses.
void validate(const OptimalBenchRequest& request);

/// Validates the request, then solves every direction at every angle (twice with the baseline).
OptimalBenchResult run_optimal_bench(const OptimalBenchRequest& request);

/// The result as `bench optimal --json` prints it: a row per angle with its speedups against the paper and the
/// baseline where there are those.
nlohmann::json bench_json(const OptimalBenchResult& result);
/// The result as a table, a line per angle.
std::string bench_text(const OptimalBenchResult& result);

}  // namespace cmgatlas::atlas
