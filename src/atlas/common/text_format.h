#pragma once

#include <ctime>
#include <string>

namespace cmgatlas::atlas {

/// The shortest decimal text that reads back to exactly v (std::to_chars), for CSV and records.
std::string shortest(double v);

/// "YYYY-MM-DD HH:MM" (with ":SS" when `seconds`) of a time [s since 1970] in UTC, for text a person reads.
std::string utc_date_text(std::time_t t, bool seconds = false);

/// `v` with `decimals` digits after the point, for text a person reads.
std::string fixed_text(double v, int decimals);

/// A maneuver time [s] as text a person reads: to 1 ms ("20.800"), the precision the solves' tolerances support
/// (their T agree far below 1 ms; a reader compares T to the paper's two or three digits). JSON keeps every digit.
std::string time_text(double T_s);

/// A ratio such as T_opt / T_approx as text a person reads: 4 significant digits ("0.9258", "1.000").
std::string ratio_text(double ratio);

/// "1 thread", "2 threads": `n` and the noun in its number (`plural` for an irregular one: "entry", "entries").
std::string count_text(long long n, const std::string& singular, const std::string& plural = "");

}  // namespace cmgatlas::atlas
