#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "optimal/time_optimal.h"

namespace cmgatlas::atlas {

/// One solved case of `bench robust`: a random scenario and maneuver (random_maneuvers) and its solve's outcome.
struct RobustBenchCase {
  size_t index = 0;      ///< in the seed's set
  std::string scenario;  ///< RandomManeuver::description: every value
  OptimalStatus status = OptimalStatus::kFailed;
  std::string reason;  ///< why it is not kOk: the verification message, else the solver's status; "" for kOk
  double T_s = 0.0, T_approx_s = 0.0;  ///< [s]
  size_t segments = 0;                 ///< N of the returned trajectory
  double wall_time_s = 0.0;            ///< [s]
  std::vector<StartOutcome> outcomes;  ///< every start's
};

/// `cmgatlas bench robust`: time-optimal solves over seeded random valid scenarios and maneuvers (random_maneuvers:
/// J with off-diagonal terms, hw, bounds, θ0, axes anywhere, angles in (0, 180] deg), and the share that verifies.
struct RobustBenchRequest {
  int count = 200;              ///< scenarios in the set, in [1, 100000]
  unsigned long long seed = 1;  ///< the set's seed
  int only_case = -1;           ///< solve only this case of the set (below count); negative: every case
  OptimalOptions options;       ///< checked by validate(OptimalOptions)
  /// Called after each solve with the case, the set's size and the verified solves so far.
  std::function<void(const RobustBenchCase& solved, size_t total, int verified)> on_case;
};

struct RobustBenchResult {
  int count = 0;
  unsigned long long seed = 0;
  int only_case = -1;
  OptimalOptions options;
  std::vector<RobustBenchCase> cases;  ///< the solved ones, in the set's order
  int verified = 0;                    ///< cases of status kOk
  double median_wall_s = 0.0;          ///< [s] per solve (the upper median)
  std::map<int, int> segments_used;    ///< N of the returned trajectories -> cases
};

/// Throws InputError naming robust_bench.count, robust_bench.only_case or the optimal.* option that
/// validate(OptimalOptions) refuses.
void validate(const RobustBenchRequest& request);

/// Validates the request, then solves the cases.
RobustBenchResult run_robust_bench(const RobustBenchRequest& request);

/// The result as `bench robust --json` prints it: the counts, the verified share and every case with each start's
/// outcome (starts_json).
nlohmann::json bench_json(const RobustBenchResult& result);
/// The verified share, the segments used and each failed case (every case, with each start, for only_case).
std::string bench_text(const RobustBenchResult& result);

}  // namespace cmgatlas::atlas
