#include "app/arguments.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "app/flag_messages.h"
#include "atlas/runner.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

double parse_double(const std::string& part, const std::string& text, const std::string& field) {
  size_t pos = 0;
  double v = 0.0;
  try {
    v = std::stod(part, &pos);
  } catch (const std::exception&) {
    pos = 0;
  }
  while (pos < part.size() && part[pos] == ' ') ++pos;
  if (part.empty() || pos != part.size() || !std::isfinite(v))
    throw InputError(field + " = " + text + ": \"" + part + "\" is not a finite number");
  return v;
}

}  // namespace

std::vector<std::string> split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string cur;
  std::istringstream is(text);
  while (std::getline(is, cur, sep)) out.push_back(cur);
  if (!text.empty() && text.back() == sep) out.emplace_back();
  return out;
}

Eigen::Vector3d parse_vector3(const std::string& text, const std::string& field) {
  const std::vector<std::string> parts = split(text, ',');
  if (parts.size() != 3) throw InputError(field + " = " + text + ": expected three numbers X,Y,Z");
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = parse_double(parts[i], text, field);
  return v;
}

std::vector<double> parse_number_list(const std::string& text, const std::string& field) {
  std::vector<double> out;
  for (const std::string& p : split(text, ',')) out.push_back(parse_double(p, text, field));
  if (out.empty()) throw InputError(field + " = \"" + text + "\": expected a comma-separated list of numbers");
  return out;
}

std::vector<double> parse_number_ranges(const std::string& text, const std::string& field) {
  constexpr double kMaxNumbers = 10000;
  std::vector<double> out;
  for (const std::string& item : split(text, ',')) {
    const std::vector<std::string> parts = split(item, ':');
    if (parts.size() == 1) {
      out.push_back(parse_double(parts[0], text, field));
    } else if (parts.size() == 3) {
      const double a = parse_double(parts[0], text, field), b = parse_double(parts[1], text, field),
                   s = parse_double(parts[2], text, field);
      if (!(s > 0.0) || b < a)
        throw InputError(field + " = " + item + ": a range START:STOP:STEP needs STOP >= START and STEP > 0");
      if ((b - a) / s > kMaxNumbers) throw InputError(field + " = " + item + ": more than 10000 numbers");
      const long n = std::lround(std::floor((b - a) / s + 1e-9));
      for (long k = 0; k <= n; ++k) out.push_back(std::min(b, a + static_cast<double>(k) * s));
    } else {
      throw InputError(field + " = " + item + ": expected a number or START:STOP:STEP");
    }
    if (out.size() > kMaxNumbers) throw InputError(field + ": more than 10000 numbers");
  }
  return out;
}

Scenario load_scenario(const std::optional<std::string>& config_path, const std::string& preset) {
  if (!config_path) {
    Scenario s = builtin_scenario(preset);
    validate(s);
    return s;
  }
  return with_flag("--config", [&] { return scenario_from_file(*config_path); });
}

void add_print_options(cxxopts::Options& options, const std::string& defaults) {
  options.add_options("print size (" + defaults + ")")(
      "column", "single (85 x 64 mm, one journal column) | double (170 x 110 mm)", cxxopts::value<std::string>())(
      "width-mm", "printed width [mm]", cxxopts::value<double>())("height-mm", "printed height [mm]",
                                                                  cxxopts::value<double>())(
      "font-pt", "text size [pt] at the printed width", cxxopts::value<double>())("dpi", "raster resolution [px/inch]",
                                                                                  cxxopts::value<double>());
}

render::PrintSize print_size_from(const cxxopts::ParseResult& r, render::PrintSize size) {
  if (r.count("column")) {
    const render::PrintSize column = render::print_preset(r["column"].as<std::string>(), "--column");
    size.width_mm = column.width_mm, size.height_mm = column.height_mm;
  }
  if (r.count("width-mm")) size.width_mm = r["width-mm"].as<double>();
  if (r.count("height-mm")) size.height_mm = r["height-mm"].as<double>();
  if (r.count("font-pt")) size.font_pt = r["font-pt"].as<double>();
  if (r.count("dpi")) size.dpi = r["dpi"].as<double>();
  with_flags({{"width_mm", "--width-mm"}, {"height_mm", "--height-mm"}, {"dpi", "--dpi"}, {"font_pt", "--font-pt"}},
             [&] { render::validate(size); });
  return size;
}

std::filesystem::path cache_dir_flag(const cxxopts::ParseResult& r) {
  return r.count("cache") ? std::filesystem::path(r["cache"].as<std::string>()) : atlas::StageCache::default_dir();
}

}  // namespace cmgatlas::app
