#pragma once

#include <optional>

#include <nlohmann/json.hpp>

namespace cmgatlas::atlas {

/// The paper's published values (assets/paper/published_values.json, embedded at build time).
const nlohmann::json& published_values();

/// Table 3's approximate mean [s] for an angle, if the paper lists it.
std::optional<double> paper_approx_mean_s(double angle_deg);

/// Table 4's approximate time per direction [s] for an angle, if the paper lists it.
std::optional<double> paper_approx_time_s(double angle_deg);

}  // namespace cmgatlas::atlas
