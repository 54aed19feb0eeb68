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

/// The document: {"preset": PRESET, "metrics": {NAME: {"value", "tolerance", "relative"}}}.
nlohmann::json report_metrics_json(const std::string& preset, const std::map<std::string, Metric>& metrics);

/// The metrics of a report.json document. Throws InputError naming the source and the field
/// ("SOURCE: metrics.NAME.value: ...") for anything else: not JSON, no metrics object, a value that is not a finite
/// number, a negative tolerance, a relative flag that is not a bool.
std::map<std::string, Metric> parse_report_metrics(std::string_view text, const std::string& source);

/// The metrics of DIR/report.json; `field` (e.g. "--baseline") names the flag in messages.
std::map<std::string, Metric> read_report_metrics(const std::string& dir, const std::string& field);

}  // namespace cmgatlas::atlas
