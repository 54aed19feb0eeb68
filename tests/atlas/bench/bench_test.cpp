#include <algorithm>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "atlas/bench.h"
#include "atlas/bench/bench_support.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::atlas;

namespace {

template <class Request, class Change>
std::string message_of(Change change) {
  Request q;
  change(q);
  return test::input_error_of([&] { validate(q); });
}

}  // namespace

TEST_CASE("validate(ApproxBenchRequest) names the grid, the angles, the least time and the threads") {
  CHECK(message_of<ApproxBenchRequest>([](auto&) {}) == "");
  CHECK(message_of<ApproxBenchRequest>([](auto& q) { q.grid = "latlong:7"; }) ==
        "approx_bench.grid = \"latlong:7\": STEP_DEG must be a positive divisor of 180");
  CHECK(message_of<ApproxBenchRequest>([](auto& q) { q.angles_deg = {}; }) ==
        "approx_bench.angles_deg: must list at least one angle");
  CHECK(message_of<ApproxBenchRequest>([](auto& q) {
          q.angles_deg = {30.0, 200.0};
        }) == "approx_bench.angles_deg = 200.0: must be in [0, 180]");
  CHECK(message_of<ApproxBenchRequest>([](auto& q) { q.angles_deg = {0.0, 180.0}; }) == "");
  for (double t : {0.0, -1.0, 600.0})
    CHECK(message_of<ApproxBenchRequest>([&](auto& q) { q.min_time_s = t; }) ==
          "approx_bench.min_time_s: must be in (0, 600)");
  CHECK(message_of<ApproxBenchRequest>([](auto& q) { q.min_time_s = 599.0; }) == "");
  CHECK(message_of<ApproxBenchRequest>([](auto& q) { q.threads = -1; }) == "approx_bench.threads = -1: must be >= 0");
  CHECK(message_of<ApproxBenchRequest>([](auto& q) { q.threads = 2; }) == "");
}

TEST_CASE("validate(OptimalBenchRequest) names the directions and the angles, and checks the optimal options") {
  CHECK(message_of<OptimalBenchRequest>([](auto&) {}) == "");
  CHECK(message_of<OptimalBenchRequest>([](auto& q) { q.directions = "nope"; }) ==
        "optimal_bench.directions = \"nope\": expected latlong:STEP_DEG, fibonacci:N or icosphere:LEVEL");
  CHECK(message_of<OptimalBenchRequest>([](auto& q) { q.angles_deg = {-5.0}; }) ==
        "optimal_bench.angles_deg = -5.0: must be in [0, 180]");
  CHECK(message_of<OptimalBenchRequest>([](auto& q) { q.options.starts = 0; }) ==
        "optimal.starts = 0: must be a whole number in [1, 50]");
}

TEST_CASE("validate(RobustBenchRequest): count in [1, 100000], the one case below it, the optimal options") {
  CHECK(message_of<RobustBenchRequest>([](auto&) {}) == "");
  CHECK(message_of<RobustBenchRequest>([](auto& q) { q.count = 0; }) ==
        "robust_bench.count = 0: must be in [1, 100000]");
  CHECK(message_of<RobustBenchRequest>([](auto& q) { q.count = 100001; }) ==
        "robust_bench.count = 100001: must be in [1, 100000]");
  CHECK(message_of<RobustBenchRequest>([](auto& q) { q.count = 100000; }) == "");
  CHECK(message_of<RobustBenchRequest>([](auto& q) { q.count = 3, q.only_case = 3; }) ==
        "robust_bench.only_case = 3: must be below robust_bench.count = 3");
  CHECK(message_of<RobustBenchRequest>([](auto& q) { q.count = 3, q.only_case = 2; }) == "");
  CHECK(message_of<RobustBenchRequest>([](auto& q) { q.only_case = -2; }) == "");  // negative: every case
  CHECK(message_of<RobustBenchRequest>([](auto& q) { q.options.max_segments = 2; }) ==
        "optimal.max_segments = 2: must be a whole number in [4, 1024]");
}

TEST_CASE("validate(RenderBenchRequest): repeat in [1, 100], the size through render::parse_size with its range") {
  CHECK(message_of<RenderBenchRequest>([](auto&) {}) == "");
  for (int n : {0, 101})
    CHECK(message_of<RenderBenchRequest>([&](auto& q) { q.repeat = n; }) == "render_bench.repeat: must be in [1, 100]");
  CHECK(message_of<RenderBenchRequest>([](auto& q) { q.repeat = 100; }) == "");
  CHECK(message_of<RenderBenchRequest>([](auto& q) { q.size = "10x10"; }) ==
        "render_bench.size = 10x10: each side must be in [16, 8192]");
  CHECK(message_of<RenderBenchRequest>([](auto& q) { q.size = "1600"; }) ==
        "render_bench.size = 1600: expected WIDTHxHEIGHT, e.g. 1600x1200");
  CHECK(message_of<RenderBenchRequest>([](auto& q) { q.size = "16x8192"; }) == "");
}

TEST_CASE("validate(TimemapFigureBenchRequest) names the level, the threads, the checks and the angles") {
  CHECK(message_of<TimemapFigureBenchRequest>([](auto&) {}) == "");
  for (int level : {0, 8})
    CHECK(message_of<TimemapFigureBenchRequest>([&](auto& q) { q.level = level; }) ==
          "timemap_figure_bench.level = " + std::to_string(level) + ": must be in [1, 7]");
  CHECK(message_of<TimemapFigureBenchRequest>([](auto& q) { q.level = 1; }) == "");
  CHECK(message_of<TimemapFigureBenchRequest>([](auto& q) { q.threads = -1; }) ==
        "timemap_figure_bench.threads = -1: must be >= 0");
  CHECK(message_of<TimemapFigureBenchRequest>([](auto& q) { q.checks = -1; }) ==
        "timemap_figure_bench.checks = -1: must be >= 0");
  CHECK(message_of<TimemapFigureBenchRequest>([](auto& q) { q.checks = 0; }) == "");
  CHECK(message_of<TimemapFigureBenchRequest>([](auto& q) { q.angles_deg = {181.0}; }) ==
        "timemap_figure_bench.angles_deg = 181.0: must be in [0, 180]");
}

TEST_CASE("The benchmarks' median and p90 are the nearest ranks of the sorted sample") {
  const bench::MedianP90 five = bench::median_p90({5.0, 1.0, 4.0, 2.0, 3.0});
  CHECK(five.median == 3.0);  // rank 0.5 * 4 = 2 of 1..5
  CHECK(five.p90 == 5.0);     // rank 0.9 * 4 + 0.5 = 4.1 -> 4
  const bench::MedianP90 one = bench::median_p90({7.0});
  CHECK(one.median == 7.0);
  CHECK(one.p90 == 7.0);
  CHECK(bench::angle_key(5.0) == "5");
  CHECK(bench::angle_key(22.5) == "22.5");
}

TEST_CASE("bench approx on 4 directions: Table 4 where it lists the angle, null where not, the baseline agreeing") {
  ApproxBenchRequest q;
  q.grid = "fibonacci:4";
  q.angles_deg = {10.0, 45.0};
  q.min_time_s = 1e-3;
  q.threads = 1;
  const ApproxBenchResult r = run_approx_bench(q);
  CHECK(r.directions == 4);
  CHECK(r.threads == 1);
  REQUIRE(r.angles.size() == 2);
  REQUIRE(r.angles[0].paper_ms.has_value());
  CHECK(*r.angles[0].paper_ms == doctest::Approx(2.42));  // Table 4: 0.00242 s per direction at 10°
  CHECK_FALSE(r.angles[1].paper_ms.has_value());          // no 45° in Table 4
  for (const ApproxBenchAngle& a : r.angles) {
    CHECK(a.ms_per_direction > 0.0);
    CHECK(a.max_rel_diff <= 1e-9);  // the planner against the straightforward implementation
    CHECK(a.pyramid_ms_per_direction > 0.0);
  }
  const nlohmann::json j = bench_json(r);
  CHECK(j["speedup_vs_paper"]["45"].is_null());
  CHECK(j["speedup_vs_paper"]["10"].get<double>() ==
        doctest::Approx(2.42 / j["single_thread_ms_per_direction"]["10"].get<double>()));
  // The standard pyramid beside the roof: its cost per direction and the ratio, per angle.
  CHECK(j["pyramid_skew_deg"].get<double>() == 54.74);
  for (const char* k : {"10", "45"}) {
    CHECK(j["pyramid_ms_per_direction"][k].get<double>() > 0.0);
    CHECK(j["pyramid_vs_roof"][k].get<double>() == doctest::Approx(j["pyramid_cpu_ms_per_direction"][k].get<double>() /
                                                                   j["cpu_ms_per_direction"][k].get<double>()));
  }
  const std::string text = bench_text(r);
  CHECK(text.find("grid fibonacci:4 (4 directions)") != std::string::npos);
  CHECK(text.find("pyramid [ms]") != std::string::npos);
  CHECK(text.find("standard pyramid (skew 54.74°, same spacecraft) against the roof: at most ") != std::string::npos);
  // title, header, 2 angles, the pyramid's line, throughput, note
  CHECK(std::count(text.begin(), text.end(), '\n') == 7);
}

TEST_CASE("bench robust of one case of a set: that case only, reported once, with every start") {
  RobustBenchRequest q;
  q.count = 3;
  q.seed = 7;
  q.only_case = 1;
  std::vector<size_t> reported;
  q.on_case = [&](const RobustBenchCase& c, size_t total, int) {
    reported.push_back(c.index);
    CHECK(total == 3);
  };
  const RobustBenchResult r = run_robust_bench(q);
  CHECK(reported == std::vector<size_t>{1});
  REQUIRE(r.cases.size() == 1);
  const RobustBenchCase& c = r.cases.front();
  CHECK(c.index == 1);
  CHECK(r.verified == (c.status == OptimalStatus::kOk ? 1 : 0));
  CHECK(r.median_wall_s == c.wall_time_s);
  const nlohmann::json j = bench_json(r);
  CHECK(j["solved"] == 1);
  CHECK(j["cases"][0]["starts_tried"].size() == c.outcomes.size());
  const std::string text = bench_text(r);
  CHECK(text.find("  case 1 ") != std::string::npos);
  for (const StartOutcome& s : c.outcomes) CHECK(text.find("    " + s.start + ", N ") != std::string::npos);
}
