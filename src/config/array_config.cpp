#include "config/array_config.h"

#include <charconv>
#include <cstdlib>
#include <numbers>

#include "config/number_text.h"
#include "config/scenario.h"
#include "errors/input_error.h"

namespace cmgatlas {

CmgArray to_cmg_array(const ArrayConfig& a) {
  if (a.is_roof()) return CmgArray::roof();
  if (a.kind == "pyramid") {
    validate_in_range(a.skew_deg, ranges::kSkewDeg, "array.skew_deg",
                      "the angle of each gimbal axis from the pyramid's axis z; below 1 deg the pyramid is degenerate");
    return CmgArray::pyramid(a.skew_deg * (std::numbers::pi / 180.0));
  }
  if (a.kind == "custom") return CmgArray::custom(a.gimbal_axes, a.reference_dirs, "array");
  throw InputError("array.kind = \"" + a.kind + "\": must be \"roof\", \"pyramid\" or \"custom\"");
}

std::string array_label(const ArrayConfig& a) {
  if (a.kind == "pyramid") return "pyramid " + config_internal::number_text(a.skew_deg) + "°";
  if (a.kind == "custom") return "custom (" + std::to_string(a.gimbal_axes.size()) + " CMGs)";
  return a.kind;
}

ArrayConfig parse_array_spec(const std::string& text, const std::string& field) {
  ArrayConfig a;
  const size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  if (kind == "roof" && colon == std::string::npos) return a;
  if (kind != "pyramid")
    throw InputError(field + " = \"" + text + "\": must be roof, pyramid (skew 54.74 deg) or pyramid:SKEW_DEG");
  a.kind = "pyramid";
  if (colon != std::string::npos) {
    const std::string v = text.substr(colon + 1);
    char* end = nullptr;
    a.skew_deg = std::strtod(v.c_str(), &end);
    if (v.empty() || *end)
      throw InputError(field + " = \"" + text + "\": the skew angle \"" + v + "\" is not a number of degrees");
  }
  try {
    to_cmg_array(a);
  } catch (const InputError& e) {
    throw InputError(field + " = \"" + text + "\": " + e.what());
  }
  return a;
}

std::string array_spec(const ArrayConfig& a) {
  if (a.is_roof()) return "roof";
  if (a.kind == "pyramid") {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof(buf), a.skew_deg);
    return "pyramid:" + std::string(buf, r.ptr);
  }
  return "";
}

bool same_array(const ArrayConfig& a, const ArrayConfig& b) {
  if (a.kind != b.kind) return false;
  if (a.kind == "pyramid") return a.skew_deg == b.skew_deg;
  if (a.kind == "custom")
    return a.gimbal_axes == b.gimbal_axes && a.reference_dirs == b.reference_dirs && a.theta0_deg == b.theta0_deg;
  return true;
}

}  // namespace cmgatlas
