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

/// Pairs as rows of 4 doubles each (x, y, z, w), with the input line of each (for messages).
struct SlewPairs {
  std::vector<double> from, to;
  std::vector<size_t> lines;
  size_t size() const { return from.size() / 4; }
};

/// Throws InputError "SOURCE:1: the header must be ..." unless `line` (without its "\n"; a "\r" is dropped) is
/// kSlewPairsHeader.
void check_slew_pairs_header(std::string_view line, const std::string& source);
/// Appends the pairs of `text` (whole lines without the header; empty lines skipped) to `pairs`, numbering its lines
/// from `first_line`; returns the number the next line would have.
size_t parse_slew_lines(std::string_view text, const std::string& source, size_t first_line, SlewPairs& pairs);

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
/// A bad pair throws InputError naming its line ("SOURCE:4: ...").
std::string slew_times_csv(const AgilityModel& model, const SlewPairs& pairs, const std::string& source,
                           const DirectSlewFn& direct = {});
/// The output's lines of `pairs` (no header), appended to `out`.
void append_slew_times(std::string& out, const AgilityModel& model, const SlewPairs& pairs, const std::string& source,
                       const DirectSlewFn& direct = {});

/// The batch as a stream: reads the input CSV in blocks of 1 MiB through `read` (which fills at most `size` bytes and
/// returns how many, 0 at the end), and gives the output CSV to `write` a block at a time, so that memory stays
/// bounded for any number of pairs. Returns the pairs answered. Throws as parse_slew_pairs and slew_times_csv.
using ReadFn = std::function<size_t(char* buffer, size_t size)>;
using WriteFn = std::function<void(std::string_view text)>;
size_t stream_slew_times(const AgilityModel& model, const ReadFn& read, const WriteFn& write, const std::string& source,
                         const DirectSlewFn& direct = {});

}  // namespace cmgatlas
