#include "atlas/support.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace cmgatlas::embedded {
std::string_view published_values_json();
}

namespace cmgatlas::atlas {

const nlohmann::json& published_values() {
  static const nlohmann::json j = nlohmann::json::parse(embedded::published_values_json());
  return j;
}

std::optional<double> paper_approx_mean_s(double angle_deg) {
  for (const auto& row : published_values()["table3_maneuver_time"])
    if (std::abs(row["angle_deg"].get<double>() - angle_deg) < 1e-9) return row["approx_mean_s"].get<double>();
  return std::nullopt;
}

std::optional<double> paper_approx_time_s(double angle_deg) {
  for (const auto& row : published_values()["table4_computation_time_per_direction_s"]["rows"])
    if (std::abs(row["angle_deg"].get<double>() - angle_deg) < 1e-9) return row["approx_s"].get<double>();
  return std::nullopt;
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  }
  return "unknown";
}

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

nlohmann::json opt(const std::optional<double>& v) { return v ? nlohmann::json(*v) : nlohmann::json(nullptr); }

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp";
  std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
  if (out) out << content;
  // Closed and checked before the rename: a full disk shows at the flush, and then no short file takes the name.
  if (out) out.close();
  if (!out) {
    const std::string why = std::strerror(errno);
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error("cannot write " + path + " (" + why + ")");
  }
  std::filesystem::rename(tmp, path);
}

std::string fixed_text(double v, int decimals) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(decimals) << v;
  return o.str();
}

std::string time_text(double T_s) { return fixed_text(T_s, 3); }

std::string ratio_text(double ratio) {
  char b[64];
  std::snprintf(b, sizeof b, "%#.4g", ratio);  // '#': trailing zeros kept, 1 reads "1.000"
  return b;
}

std::string count_text(long long n, const std::string& singular, const std::string& plural) {
  return std::to_string(n) + " " + (n == 1 ? singular : plural.empty() ? singular + "s" : plural);
}

nlohmann::json without_times(const nlohmann::json& j) {
  if (j.is_array()) {
    nlohmann::json out = nlohmann::json::array();
    for (const auto& v : j) out.push_back(without_times(v));
    return out;
  }
  if (!j.is_object()) return j;
  nlohmann::json out = nlohmann::json::object();
  for (const auto& [k, v] : j.items())
    if (k.find("wall_time") == std::string::npos) out[k] = without_times(v);
  return out;
}

std::string utc_date_text(std::time_t t, bool seconds) {
  char s[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(s, sizeof s, seconds ? "%Y-%m-%d %H:%M:%S" : "%Y-%m-%d %H:%M", &tm);
  return s;
}

}  // namespace cmgatlas::atlas
