#include "atlas/common/paper_values.h"

#include <cmath>
#include <string_view>

namespace cmgatlas::embedded {
std::string_view published_values_json();
}

namespace cmgatlas::atlas {

const nlohmann::json& published_values() {
  static const nlohmann::json j = nlohmann::json::parse(embedded::published_values_json());
  return j;
}

std::optional<double> paper_approx_mean_s(double angle_deg) {
  for (const auto& row : published_values()["table3_maneuver_time"])
    if (std::abs(row["angle_deg"].get<double>() - angle_deg) < 1e-9) return row["approx_mean_s"].get<double>();
  return std::nullopt;
}

std::optional<double> paper_approx_time_s(double angle_deg) {
  for (const auto& row : published_values()["table4_computation_time_per_direction_s"]["rows"])
    if (std::abs(row["angle_deg"].get<double>() - angle_deg) < 1e-9) return row["approx_s"].get<double>();
  return std::nullopt;
}

}  // namespace cmgatlas::atlas
