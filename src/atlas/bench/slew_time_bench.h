#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace cmgatlas::atlas {

/// `cmgatlas bench slew-time`: the agility model's batch on one core, against the target of 1e6 pairs/s and
/// the direct approximate estimate of the same slews timed in the same run. The model is the given file's, or the
/// paper scenario's approximate model computed first (latlong:5 at the default angles). Seeded uniform random pairs
/// (normalised Gaussian quaternions).
struct SlewTimeBenchRequest {
  std::string model;     ///< an agility file; "" computes the paper scenario's
  long pairs = 1000000;  ///< pairs of the batch, in [1, 1e8]
  std::uint64_t seed = 1;
  int direct_pairs = 200;  ///< pairs of the baseline, in [1, 1e5]
};

struct SlewTimeBenchResult {
  SlewTimeBenchRequest request;
  std::string grid;
  size_t directions = 0, angles = 0;
  double model_s = 0.0;             ///< [s] computing the model (none given) or loading it (one given)
  double memory_s = 0.0;            ///< [s] AgilityModel::slew_times over the pairs in memory
  double csv_s = 0.0;               ///< [s] the CLI's batch: parse the pairs' CSV, the slews, write the CSV
  double parse_s = 0.0;             ///< [s] the parse alone, part of csv_s
  double direct_s = 0.0;            ///< [s] the direct approximate estimate of the baseline's pairs
  double max_rel_difference = 0.0;  ///< between the two batches' T (same code: 0)
  std::string cpu;

  double memory_pairs_per_s() const { return request.pairs / memory_s; }
  double csv_pairs_per_s() const { return request.pairs / csv_s; }
  double direct_pairs_per_s() const { return request.direct_pairs / direct_s; }
};

/// Throws InputError naming slew_time_bench.pairs or slew_time_bench.direct_pairs out of range.
void validate(const SlewTimeBenchRequest& request);
SlewTimeBenchResult run_slew_time_bench(const SlewTimeBenchRequest& request);
/// [pairs/s] The target for the CLI's batch on one core.
inline constexpr double kSlewTimeTargetPairsPerS = 1e6;
nlohmann::json bench_json(const SlewTimeBenchResult& result);
std::string bench_text(const SlewTimeBenchResult& result);

}  // namespace cmgatlas::atlas
