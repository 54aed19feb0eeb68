#include "app/baseline.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "cmg/input_error.h"

namespace cmgatlas::app {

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
  const std::filesystem::path p = std::filesystem::path(dir) / "report.json";
  std::ifstream in(p, std::ios::binary);
  if (!in) throw InputError(field + " = " + dir + ": no report.json there (an earlier `cmgatlas report --out` folder)");
  std::ostringstream os;
  os << in.rdbuf();
  return parse_report_metrics(os.str(), p.string());
}

}  // namespace cmgatlas::app
