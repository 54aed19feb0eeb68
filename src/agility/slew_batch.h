#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "agility/agility_model.h"

namespace cmgatlas {

/// The batch of `cmgatlas slew-time --batch`: a CSV of attitude pairs in, a CSV of slews out.

/// The input's header: the two quaternions (scalar last), eight columns.
inline constexpr std::string_view kSlewPairsHeader = "q_from_x,q_from_y,q_from_z,q_from_w,q_to_x,q_to_y,q_to_z,q_to_w";
/// The output's header, and with the direct computation beside it (--check).
inline constexpr std::string_view kSlewTimesHeader = "T_s,axis_x,axis_y,axis_z,angle_deg";
inline constexpr std::string_view kSlewTimesCheckedHeader =
    "T_s,axis_x,axis_y,axis_z,angle_deg,T_direct_s,direct_status";

/// Pairs as rows of 4 doubles each (x, y, z, w).
struct SlewPairs {
  std::vector<double> from, to;
  size_t size() const { return from.size() / 4; }
};

/// Parses the input CSV (header kSlewPairsHeader, then one pair a line; "\r\n" and empty lines accepted). Throws
/// InputError "SOURCE:LINE:COLUMN: ..." for another header, a field that is not a finite number, or a line without
/// eight fields. Numbers are read with std::from_chars: no locale, no allocation per field.
SlewPairs parse_slew_pairs(std::string_view text, const std::string& source);

/// The input CSV of `pairs` (shortest round-trip numbers).
std::string slew_pairs_csv(const SlewPairs& pairs);

/// The direct computation of one slew (axis, angle [deg]) for --check: T [s] or none, and a status.
using DirectSlewFn = std::function<std::pair<std::optional<double>, std::string>(const Eigen::Vector3d&, double)>;

/// The output CSV: per pair the model's slew (AgilityModel::slew), and with `direct` its T and status beside it.
/// Numbers have 9 decimals (trailing zeros dropped): 1e-9 s and 1e-9 deg.
/// A bad pair throws InputError naming it ("SOURCE: pair 3 (line 4): ...").
std::string slew_times_csv(const AgilityModel& model, const SlewPairs& pairs, const std::string& source,
                           const DirectSlewFn& direct = {});

}  // namespace cmgatlas
