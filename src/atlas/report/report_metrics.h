#pragma once

#include <map>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace cmgatlas::atlas {

/// report.json, the numbers a nightly run compares: its one schema, written by `report` and read by `--baseline`.

/// One number a nightly run compares, with its tolerance.
struct Metric {
  double value = 0.0;
  double tolerance = 0.0;  ///< absolute, or relative to the baseline's value when `relative`
  bool relative = false;
};

/// Whether `m` moved beyond its tolerance from `reference` (relative: the tolerance times |reference|).
bool beyond_tolerance(const Metric& m, double reference);

/// The document: {"preset": PRESET, "metrics": {NAME: {"value", "tolerance", "relative"}}}.
nlohmann::json report_metrics_json(const std::string& preset, const std::map<std::string, Metric>& metrics);

/// The metrics of a report.json document. Throws InputError naming the source and the field
/// ("SOURCE: metrics.NAME.value: ...") for anything else: not JSON, no metrics object, a value that is not a finite
/// number, a negative tolerance, a relative flag that is not a bool.
std::map<std::string, Metric> parse_report_metrics(std::string_view text, const std::string& source);

/// The metrics of DIR/report.json, and of DIR/timings.js when there is one; `field` (e.g. "--baseline") names the
/// flag in messages.
std::map<std::string, Metric> read_report_metrics(const std::string& dir, const std::string& field);

/// timings.js, the one file of a report that differs between identical runs: "window.cmgatlasTimings = JSON;" with
/// {"total_wall_time_s", "stages": [{"stage", "status", "wall_time_s"}], "table4": {"title", "note", "header",
/// "rows"}, "metrics": {NAME: {"value", "tolerance", "relative"}}}. index.html draws it; --baseline reads its metrics.
inline constexpr const char* kTimingsPrefix = "window.cmgatlasTimings = ";
std::string timings_js(const nlohmann::json& timings);
/// The JSON text inside a timings.js; throws InputError naming `source` for anything else.
std::string timings_json_text(std::string_view js, const std::string& source);

}  // namespace cmgatlas::atlas
