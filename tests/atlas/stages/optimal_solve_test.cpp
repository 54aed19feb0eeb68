// The optimal stage's entry point: its request checked by the library's names before any folder is claimed, the
// folder written whole with the JSON it returns.

#include <algorithm>
#include <filesystem>
#include <string>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "atlas/stages/optimal_solve.h"
#include "config/scenario.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace cmgatlas;
using namespace cmgatlas::atlas;

namespace {

fs::path fresh(const std::string& name) {
  const fs::path p = fs::path(CMGATLAS_TEST_TMP) / "optimal_solve_unit" / name;
  fs::remove_all(p);
  fs::create_directories(p.parent_path());
  return p;
}

OptimalRequest table2_request(double angle_deg) {
  OptimalRequest q;
  q.scenario = builtin_scenario("table2");
  q.scenario.maneuver.angle_deg = angle_deg;
  q.options.starts = 1;
  q.options.segments = 16;
  return q;
}

}  // namespace

TEST_CASE("run_optimal_solve refuses a request by the library's names, before its folder is claimed") {
  const fs::path out = fresh("refused");
  struct Case {
    void (*change)(OptimalRequest&);
    std::string message;
  };
  const Case cases[] = {
      {[](OptimalRequest& q) { q.scenario.maneuver.axis.setZero(); },
       "maneuver.axis = [0.0, 0.0, 0.0]: must be a finite non-zero vector"},
      {[](OptimalRequest& q) { q.scenario.maneuver.angle_deg = 181.0; },
       "maneuver.angle_deg = 181.0: must be in [0, 180]"},
      {[](OptimalRequest& q) { q.options.starts = 0; }, "optimal.starts = 0: must be a whole number in [1, 50]"},
      {[](OptimalRequest& q) { q.options.segments = 512; },
       "optimal.segments = 512: must be auto or a whole number in [4, 400]"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.message);
    OptimalRequest q = table2_request(30.0);
    q.out = out;
    c.change(q);
    CHECK(test::input_error_of([&] { run_optimal_solve(q); }) == c.message);
    CHECK_FALSE(fs::exists(out));
    CHECK_FALSE(fs::exists(out.string() + ".lock"));
  }
}

TEST_CASE("run_optimal_solve writes optimal.json as it returns it, and the trajectory of a solved maneuver") {
  OptimalRequest q = table2_request(30.0);
  q.out = fresh("solved");
  const OptimalSolve s = run_optimal_solve(q);
  REQUIRE(s.result.status == OptimalStatus::kOk);
  CHECK(s.failure == "");
  REQUIRE(s.written);
  CHECK(*s.written == *q.out);
  CHECK(nlohmann::json::parse(test::read_text((*q.out / "optimal.json").string())) == s.json);
  CHECK(s.json["T_s"].get<double>() == s.result.T_s);
  CHECK(s.json["starts_tried"].size() == s.result.outcomes.size());
  // trajectory.csv: a header and one row per node (N + 1 of the kept solution's N segments).
  const std::string csv = test::read_text((*q.out / "trajectory.csv").string());
  CHECK(std::count(csv.begin(), csv.end(), '\n') == s.result.segments + 2);
}

TEST_CASE("run_optimal_solve without out writes nothing, and a failed solve says why and has nulls for its values") {
  OptimalRequest q = table2_request(30.0);
  q.options.max_wall_time_s = 0.0;  // every start skipped: no solution
  const OptimalSolve s = run_optimal_solve(q);
  CHECK_FALSE(s.written);
  CHECK(s.result.status == OptimalStatus::kFailed);
  CHECK(s.failure == "no solution: " + s.result.solver_status);
  CHECK(s.json["T_s"].is_null());
  CHECK(s.json["final_attitude_error_deg"].is_null());
}
