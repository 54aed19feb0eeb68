#include "atlas/common/outputs.h"

namespace cmgatlas::atlas {

nlohmann::json opt(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

nlohmann::json without_times(const nlohmann::json& j) {
  if (j.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& v : j) out.push_back(without_times(v));
    return out;
  }
  if (!j.is_object()) return j;
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [k, v] : j.items())
    if (k.find("wall_time") == std::string::npos) out[k] = without_times(v);
  return out;
}

}  // namespace cmgatlas::atlas
