#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "cmg/cmg_array.h"

namespace cmgatlas {

/// The kinds of [array]: the paper's roof (Eq. 7, the default), the pyramid family, or an array given by its axes.
enum class ArrayKind { kRoof, kPyramid, kCustom };

/// "roof", "pyramid" or "custom".
std::string_view to_string(ArrayKind kind);
/// The kind named `text`; throws InputError naming `field` for another word.
ArrayKind parse_array_kind(std::string_view text, const std::string& field);

/// array.skew_deg: one skew angle for every CMG, or a list of one per CMG (TOML: a number or a list of numbers).
struct SkewAngles {
  std::vector<double> deg = {54.74};  ///< [deg] one, or one per CMG, each in [1, 90]
  friend bool operator==(const SkewAngles&, const SkewAngles&) = default;
};

/// [array]: the CMG array.
/// - "roof": the paper's (Eq. 7), the default.
/// - "pyramid": `count` CMGs (3 to 8), CMG i (from 1) at azimuth ψ_i = 360°·(i − 1)/count from +x, counter-clockwise
///   about z, each skew_deg from the pyramid's axis z (90° is the roof, with the same θ and signs at count = 4).
/// - "custom": 3 to 8 CMGs given by their gimbal axes and reference directions, with their own θ0.
/// `failed` lists CMGs (1-based) that are spun down: the array is then the others.
struct ArrayConfig {
  ArrayKind kind = ArrayKind::kRoof;
  int count = 4;                                ///< pyramid only: n in [3, 8]
  SkewAngles skew_deg;                          ///< pyramid only
  std::vector<Eigen::Vector3d> gimbal_axes;     ///< [-] custom only: g_i, normalised when used
  std::vector<Eigen::Vector3d> reference_dirs;  ///< [-] custom only: a_i ⊥ g_i, normalised when used
  std::vector<double> theta0_deg;  ///< [deg] custom only: θ0, one per CMG (spacecraft.theta0_deg for the others)
  std::vector<int> failed;         ///< CMGs spun down, 1-based, in the array as built
};

/// The number of CMGs of the array as built, failed ones included (roof 4, a pyramid's count, a custom array's rows).
int built_count(const ArrayConfig& config);
/// The scenario's array as a value, without its failed CMGs (validated as validate() does; throws InputError naming
/// the field).
CmgArray to_cmg_array(const ArrayConfig& config);
/// A short name for figures and tables: "roof", "pyramid 54.74°", "6-CMG pyramid 54.74°", "pyramid 50/55/60/65°",
/// "custom (5 CMGs)", with " without CMG 1" (or "CMGs 1, 3") when some failed.
std::string array_label(const ArrayConfig& config);
/// An array named on the command line: "roof" or "pyramid" (β = 54.74°, 4 CMGs), then options separated by ':':
/// a skew angle SKEW_DEG (pyramid), count=N (pyramid), failed=K[+K...] (any). E.g. "pyramid:54.74",
/// "pyramid:count=6", "pyramid:failed=1". Throws InputError naming `field` for another text or a value out of range.
ArrayConfig parse_array_spec(const std::string& text, const std::string& field);
/// The text parse_array_spec reads back to `config`: "roof", "pyramid:BETA", with ":count=N" and ":failed=K+K" when
/// they are set; "" for a custom array or mixed skews (a config file names it).
std::string array_spec(const ArrayConfig& config);
/// How `other` differs from `base`: kFailed when it is `base` with more CMGs failed (and nothing else changed),
/// kCount when it is `base` with another count of CMGs (pyramids with one skew, none failed), kOther otherwise.
enum class ArrayChange { kOther, kFailed, kCount };
ArrayChange array_change(const ArrayConfig& base, const ArrayConfig& other);

/// Whether this is the default array, the paper's roof with every CMG working: a scenario file, a cache key and a
/// provenance leave it out, as they did before other arrays existed.
bool is_default_array(const ArrayConfig& config);
/// Whether two arrays are the same array (every field of their kind compared exactly).
bool same_array(const ArrayConfig& a, const ArrayConfig& b);

}  // namespace cmgatlas
