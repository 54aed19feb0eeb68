#include "config/array_config.h"

#include <algorithm>
#include <charconv>
#include <cstdlib>
#include <numbers>

#include "config/number_text.h"
#include "config/scenario.h"
#include "errors/input_error.h"

namespace cmgatlas {

std::string_view to_string(ArrayKind kind) {
  switch (kind) {
    case ArrayKind::kRoof:
      return "roof";
    case ArrayKind::kPyramid:
      return "pyramid";
    case ArrayKind::kCustom:
      return "custom";
  }
  return "?";
}

ArrayKind parse_array_kind(std::string_view text, const std::string& field) {
  for (ArrayKind k : {ArrayKind::kRoof, ArrayKind::kPyramid, ArrayKind::kCustom})
    if (text == to_string(k)) return k;
  throw InputError(field + " = \"" + std::string(text) + "\": must be \"roof\", \"pyramid\" or \"custom\"");
}

int built_count(const ArrayConfig& a) {
  switch (a.kind) {
    case ArrayKind::kPyramid:
      return a.count;
    case ArrayKind::kCustom:
      return static_cast<int>(a.gimbal_axes.size());
    default:
      return 4;
  }
}

namespace {

// The pyramid of `a`: its count in range and one skew angle or one per CMG, each in range.
CmgArray pyramid_of(const ArrayConfig& a) {
  if (!ranges::kCmgCount.contains(a.count))
    throw InputError("array.count = " + std::to_string(a.count) + ": must be in " + ranges::kCmgCount.text);
  const std::vector<double>& deg = a.skew_deg.deg;
  if (deg.size() != 1 && deg.size() != static_cast<size_t>(a.count))
    throw InputError("array.skew_deg: " + std::to_string(deg.size()) + " angles for " + std::to_string(a.count) +
                     " CMGs; give one for all or one per CMG");
  std::vector<double> rad;
  for (size_t i = 0; i < deg.size(); ++i) {
    validate_in_range(deg[i], ranges::kSkewDeg,
                      deg.size() == 1 ? "array.skew_deg" : "array.skew_deg[" + std::to_string(i) + "]",
                      "the angle of each gimbal axis from the pyramid's axis z; below 1 deg the pyramid is degenerate");
    rad.push_back(deg[i] * (std::numbers::pi / 180.0));
  }
  return CmgArray::pyramid(a.count, rad);
}

CmgArray built_array(const ArrayConfig& a) {
  switch (a.kind) {
    case ArrayKind::kPyramid:
      return pyramid_of(a);
    case ArrayKind::kCustom:
      return CmgArray::custom(a.gimbal_axes, a.reference_dirs, "array");
    default:
      return CmgArray::roof();
  }
}

std::string failed_text(const std::vector<int>& failed, const char* separator) {
  std::string s;
  for (int k : failed) s += (s.empty() ? "" : separator) + std::to_string(k);
  return s;
}

}  // namespace

CmgArray to_cmg_array(const ArrayConfig& a) {
  const CmgArray built = built_array(a);
  return a.failed.empty() ? built : built.without(a.failed, "array.failed");
}

std::string array_label(const ArrayConfig& a) {
  std::string label(to_string(a.kind));
  if (a.kind == ArrayKind::kPyramid) {
    std::string skews;
    for (double d : a.skew_deg.deg) skews += (skews.empty() ? "" : "/") + config_internal::number_text(d);
    label = (a.count == 4 ? "" : std::to_string(a.count) + "-CMG ") + "pyramid " + skews + "°";
  }
  if (a.kind == ArrayKind::kCustom) label = "custom (" + std::to_string(a.gimbal_axes.size()) + " CMGs)";
  if (!a.failed.empty())
    label += (a.failed.size() == 1 ? " without CMG " : " without CMGs ") + failed_text(a.failed, ", ");
  return label;
}

namespace {

// One whole number of an option "name=N" of `text` (the field's value), or an error naming both.
int spec_integer(const std::string& v, const std::string& text, const std::string& field, const char* what) {
  int out = 0;
  const auto r = std::from_chars(v.data(), v.data() + v.size(), out);
  if (v.empty() || r.ec != std::errc() || r.ptr != v.data() + v.size())
    throw InputError(field + " = \"" + text + "\": " + what + " \"" + v + "\" is not a whole number");
  return out;
}

// One option of an array spec: a skew angle, count=N or failed=K+K.
void read_spec_option(const std::string& opt, const std::string& text, const std::string& field, ArrayConfig& a) {
  if (opt.rfind("failed=", 0) == 0) {
    for (size_t at = 7; at <= opt.size();) {
      const size_t plus = std::min(opt.find('+', at), opt.size());
      a.failed.push_back(spec_integer(opt.substr(at, plus - at), text, field, "the failed CMG"));
      at = plus + 1;
    }
    return;
  }
  if (a.kind != ArrayKind::kPyramid)
    throw InputError(field + " = \"" + text + "\": the roof takes failed=K only; \"" + opt + "\" is a pyramid's");
  if (opt.rfind("count=", 0) == 0) {
    a.count = spec_integer(opt.substr(6), text, field, "the count");
    return;
  }
  char* end = nullptr;
  const double skew = std::strtod(opt.c_str(), &end);
  if (opt.empty() || *end)
    throw InputError(field + " = \"" + text + "\": \"" + opt +
                     "\" is neither a skew angle in degrees, count=N nor failed=K[+K...]");
  a.skew_deg.deg = {skew};
}

}  // namespace

ArrayConfig parse_array_spec(const std::string& text, const std::string& field) {
  ArrayConfig a;
  const size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  if (kind != "roof" && kind != "pyramid")
    throw InputError(field + " = \"" + text +
                     "\": must be roof or pyramid (skew 54.74 deg), then options :SKEW_DEG, :count=N, :failed=K[+K]");
  a.kind = parse_array_kind(kind, field);
  for (size_t at = colon; at != std::string::npos && at < text.size();) {
    const size_t next = text.find(':', at + 1);
    read_spec_option(text.substr(at + 1, next == std::string::npos ? std::string::npos : next - at - 1), text, field,
                     a);
    at = next;
  }
  try {
    to_cmg_array(a);
  } catch (const InputError& e) {
    throw InputError(field + " = \"" + text + "\": " + e.what());
  }
  return a;
}

std::string array_spec(const ArrayConfig& a) {
  if (a.kind == ArrayKind::kCustom || a.skew_deg.deg.size() > 1) return "";
  std::string spec(to_string(a.kind));
  if (a.kind == ArrayKind::kPyramid) {
    char buf[64];
    const auto r = std::to_chars(buf, buf + sizeof(buf), a.skew_deg.deg[0]);
    spec += ":" + std::string(buf, r.ptr);
    if (a.count != 4) spec += ":count=" + std::to_string(a.count);
  }
  if (!a.failed.empty()) spec += ":failed=" + failed_text(a.failed, "+");
  return spec;
}

ArrayChange array_change(const ArrayConfig& base, const ArrayConfig& other) {
  ArrayConfig same = other;
  same.failed = base.failed;
  const bool more_failed =
      other.failed.size() > base.failed.size() && std::all_of(base.failed.begin(), base.failed.end(), [&](int k) {
        return std::find(other.failed.begin(), other.failed.end(), k) != other.failed.end();
      });
  if (more_failed && same_array(base, same)) return ArrayChange::kFailed;
  same = other;
  same.count = base.count;
  const bool counted = base.kind == ArrayKind::kPyramid && base.skew_deg.deg.size() == 1 && base.failed.empty();
  if (counted && other.count != base.count && same_array(base, same)) return ArrayChange::kCount;
  return ArrayChange::kOther;
}

bool is_default_array(const ArrayConfig& a) { return a.kind == ArrayKind::kRoof && a.failed.empty(); }

bool same_array(const ArrayConfig& a, const ArrayConfig& b) {
  if (a.kind != b.kind || a.failed != b.failed) return false;
  if (a.kind == ArrayKind::kPyramid) return a.skew_deg == b.skew_deg && a.count == b.count;
  if (a.kind == ArrayKind::kCustom)
    return a.gimbal_axes == b.gimbal_axes && a.reference_dirs == b.reference_dirs && a.theta0_deg == b.theta0_deg;
  return true;
}

}  // namespace cmgatlas
