#pragma once

// The property tests' checks and references: JSON without non-finite numbers, closed-form values the CLI's numbers are
// compared with (momentum, envelope radius, drive time), and readers of the files the commands write (PNG size, CSV).

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "process_runner.h"

namespace cmgatlas::property {

namespace fs = std::filesystem;
using nlohmann::json;
using test::read_file;

// ---- JSON -----------------------------------------------------------------------------------------------------------

/// Paths (a.b[2].c) of every number in `j` that is not finite.
inline void non_finite_numbers(const json& j, const std::string& path, std::vector<std::string>& bad) {
  if (j.is_number_float() && !std::isfinite(j.get<double>())) bad.push_back(path);
  if (j.is_object())
    for (const auto& [k, v] : j.items()) non_finite_numbers(v, path.empty() ? k : path + "." + k, bad);
  if (j.is_array())
    for (size_t i = 0; i < j.size(); ++i) non_finite_numbers(j[i], path + "[" + std::to_string(i) + "]", bad);
}

/// An unquoted NaN / Infinity token in JSON text (which nlohmann would reject anyway, with a less clear message).
inline bool has_non_finite_token(const std::string& text) {
  bool in_string = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '"' && (i == 0 || text[i - 1] != '\\')) in_string = !in_string;
    if (in_string) continue;
    for (const char* t : {"NaN", "nan", "Infinity", "inf"})
      if (text.compare(i, std::strlen(t), t) == 0) return true;
  }
  return false;
}

/// A "nan" or "inf" word in printed text (case-insensitive, as a whole word: "infeasible" is not one).
inline bool has_nan_word(const std::string& text) {
  auto word_char = [](char ch) { return std::isalnum(static_cast<unsigned char>(ch)) || ch == '_'; };
  for (size_t i = 0; i < text.size(); ++i) {
    if (i > 0 && word_char(text[i - 1])) continue;
    for (const char* w : {"nan", "inf", "infinity"}) {
      const size_t n = std::strlen(w);
      if (i + n > text.size() || (i + n < text.size() && word_char(text[i + n]))) continue;
      if (std::equal(w, w + n, text.begin() + static_cast<long>(i),
                     [](char a, char b) { return a == std::tolower(static_cast<unsigned char>(b)); }))
        return true;
    }
  }
  return false;
}

// ---- Closed-form references -----------------------------------------------------------------------------------------

/// h_cmg(θ) of Eq. 7 [N*m*s], written out here independently of the library.
inline Eigen::Vector3d h_cmg(const std::array<double, 4>& th, double hw) {
  return hw * Eigen::Vector3d(-std::cos(th[1]) + std::cos(th[3]), std::cos(th[0]) - std::cos(th[2]),
                              std::sin(th[0]) + std::sin(th[1]) + std::sin(th[2]) + std::sin(th[3]));
}

/// v / |v|, also for lengths whose square over- or underflows (1e160, 1e-160).
inline Eigen::Vector3d unit(const Eigen::Vector3d& v) { return (v / v.cwiseAbs().maxCoeff()).normalized(); }

/// The envelope radius along d [N*m*s]: the momentum set is the Minkowski sum of the disk of radius 2hw in the x–z
/// plane (CMGs 2, 4) and that in the y–z plane (CMGs 1, 3), so r d is reachable iff |r dx|, |r dy| ≤ 2hw and
/// |r dz| ≤ √(4hw² − r²dx²) + √(4hw² − r²dy²). Bisection on r, independent of Table 1.
inline double envelope_radius_reference(const Eigen::Vector3d& dir, double hw) {
  const Eigen::Vector3d d = unit(dir);
  const double R = 2.0 * hw;
  auto reachable = [&](double r) {
    const double x = r * std::abs(d.x()), y = r * std::abs(d.y()), z = r * std::abs(d.z());
    return x <= R && y <= R && z <= std::sqrt(R * R - x * x) + std::sqrt(R * R - y * y);
  };
  double lo = 0.0, hi = 2.0 * R * (1.0 + 1e-12);
  for (int i = 0; i < 200; ++i) (reachable(0.5 * (lo + hi)) ? lo : hi) = 0.5 * (lo + hi);
  return lo;
}

/// Rest-to-rest time of a gimbal through `travel` [rad] under rate and acceleration limits (Eq. 35): bang-bang
/// 2√(d/θ̈max) while the peak rate stays under θ̇max, else d/θ̇max + θ̇max/θ̈max.
inline double drive_time_reference(double travel, double rate_max, double accel_max) {
  if (travel <= rate_max * rate_max / accel_max) return 2.0 * std::sqrt(travel / accel_max);
  return travel / rate_max + rate_max / accel_max;
}

/// An angle wrapped into (−π, π].
inline double wrap(double a) {
  double w = std::remainder(a, 2.0 * std::numbers::pi);
  if (w <= -std::numbers::pi) w += 2.0 * std::numbers::pi;
  return w;
}

inline constexpr double kDeg = std::numbers::pi / 180.0;

/// Width and height from a PNG's IHDR chunk, if the file is a PNG.
inline std::optional<std::pair<int, int>> png_size(const fs::path& p) {
  const std::string b = read_file(p);
  if (b.size() < 24 || b.compare(0, 8, "\x89PNG\r\n\x1a\n") != 0) return std::nullopt;
  auto be32 = [&](size_t i) {
    return (static_cast<unsigned char>(b[i]) << 24) | (static_cast<unsigned char>(b[i + 1]) << 16) |
           (static_cast<unsigned char>(b[i + 2]) << 8) | static_cast<unsigned char>(b[i + 3]);
  };
  return std::pair<int, int>(static_cast<int>(be32(16)), static_cast<int>(be32(20)));
}

/// Rows of a CSV with a header, as maps from column name to field.
inline std::vector<std::map<std::string, std::string>> read_csv(const fs::path& p) {
  std::istringstream in(read_file(p));
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::string cur;
    for (char c : line) (c == ',') ? (f.push_back(cur), cur.clear()) : cur.push_back(c);
    f.push_back(cur);
    return f;
  };
  std::string line;
  std::vector<std::map<std::string, std::string>> rows;
  if (!std::getline(in, line)) return rows;
  const auto header = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size(); ++i) row[header[i]] = i < f.size() ? f[i] : "<missing>";
    if (f.size() != header.size()) row["<field count>"] = std::to_string(f.size());
    rows.push_back(std::move(row));
  }
  return rows;
}

}  // namespace cmgatlas::property
