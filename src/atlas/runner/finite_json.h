#pragma once

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

namespace cmgatlas::atlas {

/// The JSON pointer ("/T_s", "/starts_tried/2/wall_time_s") of the first number in `j` that is not finite, or "" when
/// every number is: nlohmann::json writes NaN and infinity as null, so an output is checked before it is written.
inline std::string first_non_finite(const nlohmann::json& j, const std::string& at = "") {
  if (j.is_number_float()) return std::isfinite(j.get<double>()) ? "" : (at.empty() ? "/" : at);
  if (j.is_array()) {
    for (size_t i = 0; i < j.size(); ++i)
      if (std::string p = first_non_finite(j[i], at + "/" + std::to_string(i)); !p.empty()) return p;
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (std::string p = first_non_finite(it.value(), at + "/" + it.key()); !p.empty()) return p;
  }
  return "";
}

}  // namespace cmgatlas::atlas
