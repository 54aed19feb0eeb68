#pragma once

#include <cstddef>
#include <functional>
#include <numbers>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace cmgatlas::atlas {

/// Degrees per radian: the one conversion of every angle the atlas writes in degrees.
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// Progress of long work, (label, done, total): the CLI draws it, the library only reports it.
using ProgressFn = std::function<void(const std::string& label, size_t done, size_t total)>;

/// Whether an output carries wall times. A report's outputs leave them out (empty fields, absent keys), so that two
/// runs give the same bytes; its timings file holds them.
enum class Times { kWith, kWithout };

/// A number for JSON: null when absent.
nlohmann::json opt(const std::optional<double>& v);

/// `j` without its wall times: every key that names one ("wall_time_s", "mean_wall_time_per_direction_s", ...), at any
/// depth. The one rule by which a report's outputs leave timings to its timings file.
nlohmann::json without_times(const nlohmann::json& j);

}  // namespace cmgatlas::atlas
