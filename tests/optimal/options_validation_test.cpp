#include <cmath>
#include <limits>
#include <string>

#include <doctest/doctest.h>

#include "optimal/time_optimal.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

// validate()'s message for the default options with one member changed by `change` ("" when it passes).
template <class F>
std::string refusal(F change) {
  OptimalOptions o;
  change(o);
  return test::input_error_of([&] { validate(o); });
}

}  // namespace

TEST_CASE("validate(OptimalOptions) passes the defaults and every count at the ends of its range") {
  CHECK(refusal([](OptimalOptions&) {}) == "");
  for (int starts : {kOptimalStarts.lo, kOptimalStarts.hi})
    CHECK(refusal([&](OptimalOptions& o) { o.starts = starts; }) == "");
  for (int n : {0, kOptimalSegments.lo, 256}) CHECK(refusal([&](OptimalOptions& o) { o.segments = n; }) == "");
  CHECK(refusal([](OptimalOptions& o) { o.segments = 400, o.max_segments = 1024; }) == "");
  CHECK(refusal([](OptimalOptions& o) { o.segments = 16, o.max_segments = 16; }) == "");
  CHECK(refusal([](OptimalOptions& o) { o.max_segments = kOptimalMaxSegments.lo; }) == "");
  // A budget of 0 s is a solve that skips every start (and says so), not an error.
  CHECK(refusal([](OptimalOptions& o) { o.max_wall_time_s = 0.0; }) == "");
  CHECK(refusal([](OptimalOptions& o) { o.max_T_widenings = 0; }) == "");
}

TEST_CASE("validate(OptimalOptions) names the option, its value and the rule") {
  CHECK(refusal([](OptimalOptions& o) { o.starts = 0; }) == "optimal.starts = 0: must be a whole number in [1, 50]");
  CHECK(refusal([](OptimalOptions& o) { o.starts = 51; }) == "optimal.starts = 51: must be a whole number in [1, 50]");
  CHECK(refusal([](OptimalOptions& o) { o.segments = 3; }) ==
        "optimal.segments = 3: must be auto or a whole number in [4, 400]");
  CHECK(refusal([](OptimalOptions& o) { o.segments = -4; }) ==
        "optimal.segments = -4: must be auto or a whole number in [4, 400]");
  CHECK(refusal([](OptimalOptions& o) { o.segments = 401, o.max_segments = 1024; }) ==
        "optimal.segments = 401: must be auto or a whole number in [4, 400]");
  CHECK(refusal([](OptimalOptions& o) { o.max_segments = 0; }) ==
        "optimal.max_segments = 0: must be a whole number in [4, 1024]");
  CHECK(refusal([](OptimalOptions& o) { o.max_segments = 1025; }) ==
        "optimal.max_segments = 1025: must be a whole number in [4, 1024]");
  CHECK(refusal([](OptimalOptions& o) { o.segments = 300; }) ==
        "optimal.segments = 300: must not exceed optimal.max_segments = 256");
  CHECK(refusal([](OptimalOptions& o) { o.attitude_tolerance_rad = 0.0; }) ==
        "optimal.attitude_tolerance_rad = 0: must be finite and > 0");
  CHECK(refusal([](OptimalOptions& o) { o.bound_tolerance = -1e-6; }) ==
        "optimal.bound_tolerance = -1e-06: must be finite and > 0");
  CHECK(refusal([](OptimalOptions& o) { o.final_rate_tolerance_rad_s = std::nan(""); }) ==
        "optimal.final_rate_tolerance_rad_s = nan: must be finite and > 0");
  CHECK(refusal([](OptimalOptions& o) { o.final_momentum_tolerance = std::numeric_limits<double>::infinity(); }) ==
        "optimal.final_momentum_tolerance = inf: must be finite and > 0");
  CHECK(refusal([](OptimalOptions& o) { o.final_gimbal_tolerance_rad = 0.0; }) ==
        "optimal.final_gimbal_tolerance_rad = 0: must be finite and > 0");
  CHECK(refusal([](OptimalOptions& o) { o.max_iterations = 0; }) == "optimal.max_iterations = 0: must be >= 1");
  CHECK(refusal([](OptimalOptions& o) { o.max_wall_time_s = -1.0; }) ==
        "optimal.max_wall_time_s = -1: must be finite and >= 0");
  CHECK(refusal([](OptimalOptions& o) { o.max_solve_wall_time_s = std::numeric_limits<double>::infinity(); }) ==
        "optimal.max_solve_wall_time_s = inf: must be finite and >= 0");
  CHECK(refusal([](OptimalOptions& o) { o.T_widening = 1.0; }) == "optimal.T_widening = 1: must be finite and > 1");
  CHECK(refusal([](OptimalOptions& o) { o.max_T_widenings = -1; }) == "optimal.max_T_widenings = -1: must be >= 0");
}

TEST_CASE("validate(OptimalOptions) reports the first rule broken, in the order of the members") {
  CHECK(refusal([](OptimalOptions& o) {
          o.starts = 0, o.segments = 3, o.max_iterations = 0;
        }).rfind("optimal.starts = 0", 0) == 0);
  CHECK(refusal([](OptimalOptions& o) { o.segments = 3, o.max_segments = 2; }).rfind("optimal.segments = 3", 0) == 0);
}

TEST_CASE("solve_time_optimal checks its options before any solve") {
  OptimalOptions o;
  o.starts = 0;
  CHECK(test::input_error_of([&] {
          solve_time_optimal(test::table2_spacecraft(), Eigen::Vector3d(0, 0, 1), 0.5, o);
        }) == "optimal.starts = 0: must be a whole number in [1, 50]");
}
