#pragma once

#include <span>
#include <string>
#include <tuple>
#include <variant>
#include <vector>

#include <Eigen/Dense>

#include "config/scenario.h"

namespace cmgatlas {

/// Where a key's value lives in its section's struct. The member's type says how TOML writes it: a number, a string
/// (a Mode or an ArrayKind by its name), a whole number, a list of numbers (Vector3d: 3 of them, std::vector<double>:
/// any count), a number or a list of them (SkewAngles), a list of whole numbers, a list of rows of 3 numbers, or a 3x3
/// array of numbers.
template <typename Section>
using FieldMember =
    std::variant<double Section::*, std::string Section::*, Mode Section::*, ArrayKind Section::*, int Section::*,
                 Eigen::Vector3d Section::*, std::vector<double> Section::*, SkewAngles Section::*,
                 std::vector<int> Section::*, std::vector<Eigen::Vector3d> Section::*, Eigen::Matrix3d Section::*>;

/// One key of a scenario section. The reader (scenario_from_toml), the writer (scenario_to_toml) and the unknown-key
/// message are made from these tables: a key is spelled once.
template <typename Section>
struct Field {
  const char* key;  ///< as the file spells it
  FieldMember<Section> member;
  const char* unit;  ///< from the [unit] vocabulary: "N*m*s", "deg", "-" (a ratio or a direction), "" (a name)
  /// The range of each number the key holds, as validate() checks it (docs/ranges.md), or nullptr when its rule is
  /// another: a name from a list, a positive definite matrix (spacecraft.J_kgm2: its principal moments in
  /// ranges::kInertiaKgm2), a direction (validate_axis).
  const ValueRange* range = nullptr;
  /// [array] only: the kind the key applies to; the reader refuses it for another kind, the writer leaves it out.
  const char* only_kind = nullptr;
  const char* if_empty = nullptr;  ///< a list the reader refuses when empty: the rule an empty one breaks
  /// The writer leaves the key out while it has its default value (so that files and history hashes written before
  /// the key existed stay the same).
  bool omit_default = false;
};

/// A section of the file: its name, the member of Scenario that holds it, and its keys.
template <typename Section>
struct SectionFields {
  const char* name;
  Section Scenario::*member;
  std::span<const Field<Section>> fields;
};

inline constexpr Field<SpacecraftConfig> kSpacecraftFields[] = {
    {"J_kgm2", &SpacecraftConfig::J_kgm2, "kg*m^2"},
    {"hw_Nms", &SpacecraftConfig::hw_Nms, "N*m*s", &ranges::kHwNms},
    {"gimbal_rate_max_rad_s", &SpacecraftConfig::gimbal_rate_max_rad_s, "rad/s", &ranges::kGimbalRateRadS},
    {"gimbal_accel_max_rad_s2", &SpacecraftConfig::gimbal_accel_max_rad_s2, "rad/s^2", &ranges::kGimbalAccelRadS2},
    {"theta0_deg", &SpacecraftConfig::theta0_deg, "deg", &ranges::kGimbalAngleDeg},
};

inline constexpr Field<ArrayConfig> kArrayFields[] = {
    {"kind", &ArrayConfig::kind, ""},
    {"count", &ArrayConfig::count, "-", &ranges::kCmgCount, "pyramid", nullptr, true},
    {"skew_deg", &ArrayConfig::skew_deg, "deg", &ranges::kSkewDeg, "pyramid"},
    {"gimbal_axes", &ArrayConfig::gimbal_axes, "-", nullptr, "custom"},
    {"reference_dirs", &ArrayConfig::reference_dirs, "-", nullptr, "custom"},
    {"theta0_deg", &ArrayConfig::theta0_deg, "deg", &ranges::kGimbalAngleDeg, "custom"},
    {"failed", &ArrayConfig::failed, "-", nullptr, nullptr, nullptr, true},
};

inline constexpr Field<ManeuverConfig> kManeuverFields[] = {
    {"axis", &ManeuverConfig::axis, "-"},
    {"angle_deg", &ManeuverConfig::angle_deg, "deg", &ranges::kManeuverAngleDeg},
    {"mode", &ManeuverConfig::mode, ""},
};

inline constexpr Field<MapConfig> kMapFields[] = {
    {"grid", &MapConfig::grid, ""},
    {"angles_deg", &MapConfig::angles_deg, "deg", &ranges::kRotationAngleDeg, nullptr, "must list at least one angle"},
};

inline constexpr Field<ControlConfig> kControlFields[] = {
    {"kp_Nm", &ControlConfig::kp_Nm, "N*m", &ranges::kGainKp},
    {"kd_Nms_rad", &ControlConfig::kd_Nms_rad, "N*m*s/rad", &ranges::kGainKd},
    {"J_actual_offset_kgm2", &ControlConfig::J_actual_offset_kgm2, "kg*m^2"},
    {"epsilon", &ControlConfig::epsilon, "-", &ranges::kDetFloor},
    {"reference", &ControlConfig::reference, ""},
    {"settle_time_s", &ControlConfig::settle_time_s, "s", &ranges::kSettleTimeS},
    {"singular_threshold", &ControlConfig::singular_threshold, "-", &ranges::kDetFloor},
};

/// The sections of a scenario file; beside them the file has one key of its own, `preset`.
inline constexpr std::tuple kScenarioSections{
    SectionFields<SpacecraftConfig>{"spacecraft", &Scenario::spacecraft, kSpacecraftFields},
    SectionFields<ArrayConfig>{"array", &Scenario::array, kArrayFields},
    SectionFields<ManeuverConfig>{"maneuver", &Scenario::maneuver, kManeuverFields},
    SectionFields<MapConfig>{"map", &Scenario::map, kMapFields},
    SectionFields<ControlConfig>{"control", &Scenario::control, kControlFields},
};

/// Calls f(section) with each SectionFields of kScenarioSections, in order.
template <typename F>
void for_each_section(F&& f) {
  std::apply([&](const auto&... section) { (f(section), ...); }, kScenarioSections);
}

/// Whether `field` is a key of `section`'s kind: every field but the [array] keys of another kind.
template <typename Section>
bool field_applies(const Field<Section>& field, const Section& section) {
  if constexpr (requires { section.kind; })
    return !field.only_kind || to_string(section.kind) == field.only_kind;
  else
    return true;
}

}  // namespace cmgatlas
