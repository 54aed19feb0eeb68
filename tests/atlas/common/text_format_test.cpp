// Number and date text (atlas/common/text_format.h): the shortest text that reads back exactly, UTC dates, fixed
// decimals, maneuver times to 1 ms, ratios to 4 significant digits and counts with their noun in its number.
#include <cfloat>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "atlas/common/text_format.h"

using namespace cmgatlas::atlas;

namespace {

// The digits of a decimal text from its first non-zero one ("-1.25e-07" -> 3, "0.0001" -> 1, "1.000" -> 4), without
// its trailing zeros when `trailing_zeros` is false ("100" -> 1: the shortest digits of 1e2).
int significant_digits(const std::string& s, bool trailing_zeros = true) {
  std::string digits;
  for (char c : s.substr(0, s.find_first_of("eE")))
    if (c >= '0' && c <= '9') digits += c;
  const size_t first = digits.find_first_not_of('0');
  if (first == std::string::npos) return 1;
  const size_t last = trailing_zeros ? digits.size() - 1 : digits.find_last_not_of('0');
  return static_cast<int>(last + 1 - first);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// Seconds since 1970 of a UTC calendar time, by the civil calendar (not by the code under test).
std::time_t utc(int y, unsigned m, unsigned d, int hh, int mm, int ss) {
  using namespace std::chrono;
  const sys_days date{year{y} / month{m} / day{d}};
  return static_cast<std::time_t>(date.time_since_epoch().count()) * 86400 + hh * 3600 + mm * 60 + ss;
}

std::string printf_fixed(double v, int decimals) {
  char b[512];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

}  // namespace

TEST_CASE("shortest reads back to exactly the same double, and no text with fewer digits does") {
  const std::vector<double> awkward = {0.1,
                                       0.1 + 0.2,
                                       1.0 / 3.0,
                                       2.0 / 3.0,
                                       std::nextafter(1.0, 2.0),
                                       std::nextafter(1.0, 0.0),
                                       1e23,
                                       9007199254740993.0,  // 2^53 + 1 rounds to 2^53
                                       123456789.123456789,
                                       -7.2e-5,
                                       DBL_MIN,
                                       std::numeric_limits<double>::denorm_min(),
                                       DBL_MAX,
                                       -DBL_MAX,
                                       -0.0,
                                       0.0,
                                       100.0,
                                       0.2 * 3.0};
  for (double v : awkward) {
    const std::string s = shortest(v);
    CAPTURE(s);
    char* end = nullptr;
    const double back = std::strtod(s.c_str(), &end);
    CHECK(*end == '\0');
    CHECK(same_bits(back, v));  // -0.0 keeps its sign
    // One significant digit fewer, correctly rounded by printf, reads back to another double.
    const int n = significant_digits(s, false);
    if (n > 1) {
      char b[64];
      std::snprintf(b, sizeof b, "%.*g", n - 1, v);
      CHECK(std::strtod(b, nullptr) != v);
    }
  }
  // The well-known cases, by the definition.
  CHECK(shortest(0.1) == "0.1");
  CHECK(shortest(0.1 + 0.2) == "0.30000000000000004");
  CHECK(shortest(-0.0) == "-0");
  CHECK(shortest(5.0) == "5");
}

TEST_CASE("utc_date_text is the UTC calendar time to the minute, or to the second, whatever the time zone") {
  CHECK(utc_date_text(0) == "1970-01-01 00:00");
  CHECK(utc_date_text(0, true) == "1970-01-01 00:00:00");
  const std::time_t leap = utc(2024, 2, 29, 13, 5, 59);
  CHECK(utc_date_text(leap, true) == "2024-02-29 13:05:59");
  CHECK(utc_date_text(leap) == "2024-02-29 13:05");  // the seconds cut off, not rounded up
  CHECK(utc_date_text(utc(1999, 12, 31, 23, 59, 59), true) == "1999-12-31 23:59:59");
  CHECK(utc_date_text(utc(1999, 12, 31, 23, 59, 59) + 1, true) == "2000-01-01 00:00:00");
  // The local zone of the machine does not enter.
  const char* old = std::getenv("TZ");
  const std::optional<std::string> saved = old ? std::optional<std::string>(old) : std::nullopt;
  setenv("TZ", "KIT-14", 1);  // POSIX for UTC+14 (no tz database needed): another date than UTC for half the day
  tzset();
  const std::string in_kiritimati = utc_date_text(leap, true);
  if (saved)
    setenv("TZ", saved->c_str(), 1);
  else
    unsetenv("TZ");
  tzset();
  CHECK(in_kiritimati == "2024-02-29 13:05:59");
}

TEST_CASE("fixed_text has the given decimals, never an exponent, rounded as printf's %.Nf") {
  CHECK(fixed_text(1234.5678, 2) == "1234.57");
  CHECK(fixed_text(3.0, 4) == "3.0000");
  CHECK(fixed_text(0.0, 3) == "0.000");
  CHECK(fixed_text(1e20, 1) == "100000000000000000000.0");
  CHECK(fixed_text(2.5e-7, 6) == "0.000000");
  CHECK(fixed_text(-42.5, 0) == "-42");  // a tie, to even as printf
  for (double v : {0.1, 1.0 / 3.0, -2.675, 1e-9, 98765.4321, 1e15 + 0.3, 0.0625})
    for (int decimals : {0, 1, 2, 3, 6, 12}) {
      CAPTURE(v);
      CAPTURE(decimals);
      CHECK(fixed_text(v, decimals) == printf_fixed(v, decimals));
    }
}

TEST_CASE("time_text is a maneuver time to 1 ms, trailing zeros kept") {
  CHECK(time_text(20.8) == "20.800");
  CHECK(time_text(11.7) == "11.700");
  CHECK(time_text(3.0004) == "3.000");
  CHECK(time_text(3.0006) == "3.001");
  CHECK(time_text(0.0) == "0.000");
  CHECK(time_text(1234.56789) == "1234.568");
}

TEST_CASE("ratio_text has 4 significant digits and keeps trailing zeros") {
  CHECK(ratio_text(1.0) == "1.000");
  CHECK(ratio_text(0.9) == "0.9000");
  CHECK(ratio_text(0.92579) == "0.9258");
  CHECK(ratio_text(1.23456) == "1.235");
  CHECK(ratio_text(12.5) == "12.50");
  CHECK(ratio_text(100.0) == "100.0");
  CHECK(ratio_text(0.000123456) == "0.0001235");
  CHECK(ratio_text(0.97) == "0.9700");
  for (double r : {0.5, 0.8765, 1.05, 1.1, 2.0, 0.0123}) {
    CAPTURE(r);
    CHECK(significant_digits(ratio_text(r)) == 4);
  }
}

TEST_CASE("count_text puts the noun in its number: singular for 1 only, +s or the irregular plural otherwise") {
  CHECK(count_text(1, "thread") == "1 thread");
  CHECK(count_text(2, "thread") == "2 threads");
  CHECK(count_text(0, "thread") == "0 threads");
  CHECK(count_text(1, "entry", "entries") == "1 entry");
  CHECK(count_text(3, "entry", "entries") == "3 entries");
  CHECK(count_text(0, "entry", "entries") == "0 entries");
  CHECK(count_text(11, "direction") == "11 directions");
  CHECK(count_text(10000000000LL, "cell") == "10000000000 cells");  // beyond int
}
