#include "atlas/report/report_metrics.h"

#include <cmath>
#include <filesystem>

#include "errors/input_error.h"
#include "io/text_file.h"

namespace cmgatlas::atlas {

bool beyond_tolerance(const Metric& m, double reference) {
  return std::abs(m.value - reference) > (m.relative ? m.tolerance * std::abs(reference) : m.tolerance);
}

nlohmann::json report_metrics_json(const std::string& preset, const std::map<std::string, Metric>& metrics) {
  nlohmann::json j = {{"preset", preset}, {"metrics", nlohmann::json::object()}};
  for (const auto& [name, m] : metrics)
    j["metrics"][name] = {{"value", m.value}, {"tolerance", m.tolerance}, {"relative", m.relative}};
  return j;
}

std::map<std::string, Metric> parse_report_metrics(std::string_view text, const std::string& source) {
  const nlohmann::json j = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded()) throw InputError(source + ": not valid JSON");
  if (!j.is_object() || !j.contains("metrics") || !j["metrics"].is_object())
    throw InputError(source + ": metrics: missing (not a cmgatlas report.json)");
  std::map<std::string, Metric> out;
  for (const auto& [name, m] : j["metrics"].items()) {
    const std::string field = source + ": metrics." + name;
    if (!m.is_object()) throw InputError(field + ": an object with value, tolerance and relative expected");
    const auto value = m.find("value"), tolerance = m.find("tolerance"), relative = m.find("relative");
    if (value == m.end() || !value->is_number() || !std::isfinite(value->get<double>()))
      throw InputError(field + ".value: must be a finite number");
    if (tolerance == m.end() || !tolerance->is_number() || !(tolerance->get<double>() >= 0.0) ||
        !std::isfinite(tolerance->get<double>()))
      throw InputError(field + ".tolerance: must be a finite number >= 0");
    if (relative == m.end() || !relative->is_boolean()) throw InputError(field + ".relative: must be true or false");
    out[name] = {value->get<double>(), tolerance->get<double>(), relative->get<bool>()};
  }
  return out;
}

std::map<std::string, Metric> read_report_metrics(const std::string& dir, const std::string& field) {
  const std::string path = (std::filesystem::path(dir) / "report.json").string();
  const std::optional<std::string> text = io::read_text_file(path);
  if (!text)
    throw InputError(field + " = " + dir + ": no report.json there (an earlier `cmgatlas report --out` folder)");
  std::map<std::string, Metric> metrics = parse_report_metrics(*text, path);
  const std::string timings = (std::filesystem::path(dir) / "timings.js").string();
  if (const std::optional<std::string> t = io::read_text_file(timings))
    for (auto& [k, m] : parse_report_metrics(timings_json_text(*t, timings), timings)) metrics[k] = m;
  return metrics;
}

std::string timings_js(const nlohmann::json& timings) { return std::string(kTimingsPrefix) + timings.dump(1) + ";\n"; }

std::string timings_json_text(std::string_view js, const std::string& source) {
  const std::string_view prefix = kTimingsPrefix;
  const size_t end = js.rfind(';');
  if (js.substr(0, prefix.size()) != prefix || end == std::string_view::npos || end < prefix.size())
    throw InputError(source + ": not a cmgatlas timings.js (\"" + std::string(prefix) + "{...};\" expected)");
  return std::string(js.substr(prefix.size(), end - prefix.size()));
}

}  // namespace cmgatlas::atlas
