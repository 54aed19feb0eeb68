#pragma once

#include <ctime>
#include <functional>
#include <numbers>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace cmgatlas::atlas {

/// Degrees per radian: the one conversion of every angle the atlas writes in degrees.
inline constexpr double kRadToDeg = 180.0 / std::numbers::pi;

/// The paper's published values (assets/paper/published_values.json, embedded at build time).
const nlohmann::json& published_values();

/// Table 3's approximate mean [s] for an angle, if the paper lists it.
std::optional<double> paper_approx_mean_s(double angle_deg);

/// Table 4's approximate time per direction [s] for an angle, if the paper lists it.
std::optional<double> paper_approx_time_s(double angle_deg);

/// The CPU model name from /proc/cpuinfo, or "unknown".
std::string cpu_model();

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

/// A number for JSON: null when absent.
nlohmann::json opt(const std::optional<double>& v);

/// Writes `content` to `path` through a temporary file and a rename, so a reader never sees half a file.
void write_file_atomically(const std::string& path, const std::string& content);

/// Progress of long work, (label, done, total): the CLI draws it, the library only reports it.
using ProgressFn = std::function<void(const std::string& label, size_t done, size_t total)>;

/// Whether an output carries wall times. A report's outputs leave them out (empty fields, absent keys), so that two
/// runs give the same bytes; its timings file holds them.
enum class Times { kWith, kWithout };

/// `j` without its wall times: every key that names one ("wall_time_s", "mean_wall_time_per_direction_s", ...), at any
/// depth. The one rule by which a report's outputs leave timings to its timings file.
nlohmann::json without_times(const nlohmann::json& j);

}  // namespace cmgatlas::atlas
