#pragma once

// Internal to atlas/bench/: the benchmarks' timer, sample statistics, angle keys and request checks. Outside the
// part, include "atlas/bench.h".

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cmgatlas::atlas::bench {

/// [s] A steady clock's reading: only differences between two readings mean anything.
double now_s();

/// The median and the 90th percentile of a sample (the nearest rank; the sample must not be empty).
struct MedianP90 {
  double median = 0.0, p90 = 0.0;
};
MedianP90 median_p90(std::vector<double> sample);

/// An angle as a JSON key and a table's label: the shortest of printf's "%g" ("5", "22.5").
std::string angle_key(double angle_deg);

/// `value` as JSON, null when there is none.
nlohmann::json json_or_null(const std::optional<double>& value);

/// Throws InputError naming `field` unless there is at least one angle and each is in [0, 180] deg.
void validate_angles_deg(const std::vector<double>& angles_deg, const std::string& field);

}  // namespace cmgatlas::atlas::bench
