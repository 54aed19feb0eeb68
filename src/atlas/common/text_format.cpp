#include "atlas/common/text_format.h"

#include <charconv>
#include <cstdio>
#include <iomanip>
#include <sstream>

namespace cmgatlas::atlas {

std::string shortest(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

std::string utc_date_text(std::time_t t, bool seconds) {
  char s[32];
  std::tm tm{};
  gmtime_r(&t, &tm);
  std::strftime(s, sizeof s, seconds ? "%Y-%m-%d %H:%M:%S" : "%Y-%m-%d %H:%M", &tm);
  return s;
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

}  // namespace cmgatlas::atlas
