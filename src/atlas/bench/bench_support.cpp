#include "atlas/bench/bench_support.h"

#include <algorithm>
#include <chrono>
#include <cstdio>

#include "config/scenario.h"
#include "errors/input_error.h"

namespace cmgatlas::atlas::bench {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

MedianP90 median_p90(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto q = [&](double f) { return v[std::min(v.size() - 1, static_cast<size_t>(f * (v.size() - 1) + 0.5))]; };
  return {q(0.5), q(0.9)};
}

std::string angle_key(double angle_deg) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", angle_deg);
  return b;
}

nlohmann::json json_or_null(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

void validate_angles_deg(const std::vector<double>& angles_deg, const std::string& field) {
  if (angles_deg.empty()) throw InputError(field + ": must list at least one angle");
  for (double a : angles_deg) validate_angle_deg(a, field);
}

}  // namespace cmgatlas::atlas::bench
