// report.json's metrics (atlas/report/report_metrics.h): a number against its baseline within an absolute or relative
// tolerance, in either direction; the document written and read back; what a reader refuses, naming the field; the
// metrics of a report folder with its timings.js.
#include <cmath>
#include <limits>
#include <map>
#include <string>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "atlas/report/report_metrics.h"
#include "test_support.h"

using namespace cmgatlas::atlas;
using cmgatlas::test::input_error_of;

TEST_CASE("An absolute tolerance: a move of at most the tolerance either way holds, one beyond it is flagged") {
  // Values in binary fractions, so that |value - reference| is exact.
  const double ref = 8.0;
  const double tol = 0.25;
  CHECK_FALSE(beyond_tolerance({ref, tol, false}, ref));
  CHECK_FALSE(beyond_tolerance({ref + tol, tol, false}, ref));  // at the edge: within
  CHECK_FALSE(beyond_tolerance({ref - tol, tol, false}, ref));
  CHECK(beyond_tolerance({ref + 0.5, tol, false}, ref));  // slower than the baseline
  CHECK(beyond_tolerance({ref - 0.5, tol, false}, ref));  // faster counts too: the number moved
  CHECK(beyond_tolerance({std::nextafter(ref + tol, 1e9), tol, false}, ref));
  // No tolerance: any change at all.
  CHECK_FALSE(beyond_tolerance({3.0, 0.0, false}, 3.0));
  CHECK(beyond_tolerance({std::nextafter(3.0, 4.0), 0.0, false}, 3.0));
  // The absolute tolerance does not scale with the numbers.
  CHECK(beyond_tolerance({1000.5, 0.25, false}, 1000.0));
}

TEST_CASE("A relative tolerance is a fraction of the baseline's value, not of the new one, whatever its sign") {
  // A quarter of the baseline 8 is 2: 10 and 6 hold. 10.5 is beyond, though it would hold against a quarter of
  // itself (2.625).
  CHECK_FALSE(beyond_tolerance({10.0, 0.25, true}, 8.0));
  CHECK_FALSE(beyond_tolerance({6.0, 0.25, true}, 8.0));
  CHECK(beyond_tolerance({10.5, 0.25, true}, 8.0));
  CHECK(beyond_tolerance({5.5, 0.25, true}, 8.0));
  // A negative baseline: the band is a quarter of |reference|, 2, on both sides.
  CHECK_FALSE(beyond_tolerance({-8.5, 0.25, true}, -8.0));
  CHECK_FALSE(beyond_tolerance({-6.0, 0.25, true}, -8.0));
  CHECK(beyond_tolerance({-10.5, 0.25, true}, -8.0));
  CHECK(beyond_tolerance({-5.5, 0.25, true}, -8.0));
  // A zero baseline leaves a relative tolerance no room: any change is flagged.
  CHECK_FALSE(beyond_tolerance({0.0, 0.5, true}, 0.0));
  CHECK(beyond_tolerance({1e-12, 0.5, true}, 0.0));
  // The same numbers with an absolute tolerance of 0.25 are far beyond.
  CHECK(beyond_tolerance({10.0, 0.25, false}, 8.0));
}

TEST_CASE("report.json's metrics read back as they were written, every digit and flag") {
  const std::map<std::string, Metric> metrics = {{"table3.approx.mean_T_s.5deg", {0.1 + 0.2, 1e-9, false}},
                                                 {"table3.optimal.ratio_mean.30deg", {0.9257812345678901, 0.02, true}},
                                                 {"simulation.settling_time_s", {-0.0, 0.0, false}},
                                                 {"large", {1.7976931348623157e308, 1e300, true}}};
  const nlohmann::json doc = report_metrics_json("quick", metrics);
  CHECK(doc["preset"] == "quick");
  CHECK(doc["metrics"].size() == metrics.size());
  const std::map<std::string, Metric> back = parse_report_metrics(doc.dump(2), "report.json");
  REQUIRE(back.size() == metrics.size());
  for (const auto& [key, m] : metrics) {
    const std::string name = key;  // clang 14 cannot capture a structured binding (CAPTURE is a lambda)
    CAPTURE(name);
    REQUIRE(back.count(name) == 1);
    CHECK(back.at(name).value == m.value);
    CHECK(std::signbit(back.at(name).value) == std::signbit(m.value));
    CHECK(back.at(name).tolerance == m.tolerance);
    CHECK(back.at(name).relative == m.relative);
  }
  CHECK(parse_report_metrics(R"({"metrics": {}})", "r").empty());
}

TEST_CASE("A report.json that is not one is refused, naming the source and the field") {
  auto error = [](const std::string& text) { return input_error_of([&] { parse_report_metrics(text, "B/r.json"); }); };
  auto metric = [](const std::string& body) { return R"({"metrics": {"m.x": )" + body + "}}"; };
  CHECK(error("{\"metrics\": ") == "B/r.json: not valid JSON");
  CHECK(error("[1, 2]") == "B/r.json: metrics: missing (not a cmgatlas report.json)");
  CHECK(error(R"({"preset": "quick"})") == "B/r.json: metrics: missing (not a cmgatlas report.json)");
  CHECK(error(R"({"metrics": [1]})") == "B/r.json: metrics: missing (not a cmgatlas report.json)");
  CHECK(error(metric("3")) == "B/r.json: metrics.m.x: an object with value, tolerance and relative expected");
  const std::string bad_value = "B/r.json: metrics.m.x.value: must be a finite number";
  CHECK(error(metric(R"({"tolerance": 0.1, "relative": true})")) == bad_value);
  CHECK(error(metric(R"({"value": "fast", "tolerance": 0.1, "relative": true})")) == bad_value);
  CHECK(error(metric(R"({"value": null, "tolerance": 0.1, "relative": true})")) == bad_value);
  const std::string bad_tolerance = "B/r.json: metrics.m.x.tolerance: must be a finite number >= 0";
  CHECK(error(metric(R"({"value": 1, "tolerance": -0.001, "relative": true})")) == bad_tolerance);
  CHECK(error(metric(R"({"value": 1, "tolerance": "1%", "relative": true})")) == bad_tolerance);
  CHECK(error(metric(R"({"value": 1, "relative": true})")) == bad_tolerance);
  const std::string bad_relative = "B/r.json: metrics.m.x.relative: must be true or false";
  CHECK(error(metric(R"({"value": 1, "tolerance": 0})")) == bad_relative);
  CHECK(error(metric(R"({"value": 1, "tolerance": 0, "relative": 1})")) == bad_relative);
  CHECK(error(metric(R"({"value": 1, "tolerance": 0, "relative": "yes"})")) == bad_relative);
  CHECK(error(metric(R"({"value": 1, "tolerance": 0, "relative": false})")).empty());
}

TEST_CASE("timings.js carries JSON behind its prefix, and anything else is refused naming the file") {
  const nlohmann::json timings = {{"total_wall_time_s", 12.5},
                                  {"metrics", {{"t", {{"value", 2}, {"tolerance", 1}, {"relative", false}}}}}};
  const std::string js = timings_js(timings);
  CHECK(js.rfind(kTimingsPrefix, 0) == 0);
  CHECK(nlohmann::json::parse(timings_json_text(js, "t.js")) == timings);
  const std::string refused =
      "t.js: not a cmgatlas timings.js (\"" + std::string(kTimingsPrefix) + "{...};\" expected)";
  CHECK(input_error_of([] { timings_json_text("var timings = {};", "t.js"); }) == refused);
  CHECK(input_error_of([] { timings_json_text(std::string(kTimingsPrefix) + "{}", "t.js"); }) == refused);
  CHECK(input_error_of([] { timings_json_text("", "t.js"); }) == refused);
}

TEST_CASE("A report folder's metrics are report.json's with timings.js's beside them, the latter winning") {
  const std::string dir = cmgatlas::test::fresh_dir("report_metrics_unit/with_timings");
  const std::map<std::string, Metric> report = {{"a", {1.5, 0.1, false}}, {"shared", {2.0, 0.0, false}}};
  const std::map<std::string, Metric> timed = {{"t.wall_s", {30.0, 0.5, true}}, {"shared", {9.0, 1.0, true}}};
  cmgatlas::test::write_file(dir + "/report.json", report_metrics_json("quick", report).dump());
  cmgatlas::test::write_file(dir + "/timings.js", timings_js({{"metrics", report_metrics_json("", timed)["metrics"]}}));
  const std::map<std::string, Metric> m = read_report_metrics(dir, "--baseline");
  REQUIRE(m.size() == 3);
  CHECK(m.at("a").value == 1.5);
  CHECK(m.at("t.wall_s").value == 30.0);
  CHECK(m.at("t.wall_s").relative);
  CHECK(m.at("shared").value == 9.0);
  // Without timings.js: report.json's alone.
  const std::string plain = cmgatlas::test::fresh_dir("report_metrics_unit/plain");
  cmgatlas::test::write_file(plain + "/report.json", report_metrics_json("quick", report).dump());
  CHECK(read_report_metrics(plain, "--baseline").size() == 2);
  // A folder without report.json, and a timings.js that is not one, are refused naming the flag or the file.
  const std::string empty = cmgatlas::test::fresh_dir("report_metrics_unit/empty");
  CHECK(input_error_of([&] { read_report_metrics(empty, "--baseline"); }) ==
        "--baseline = " + empty + ": no report.json there (an earlier `cmgatlas report --out` folder)");
  cmgatlas::test::write_file(plain + "/timings.js", "{}");
  CHECK(input_error_of([&] { read_report_metrics(plain, "--baseline"); }).rfind(plain + "/timings.js: not a", 0) == 0);
}
