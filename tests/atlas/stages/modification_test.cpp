// The modification stage's request: checked by the library's names, and its folder written with the JSON it returns.

#include <filesystem>
#include <string>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "atlas/stages/modification.h"
#include "config/scenario.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::atlas;

namespace {

ModificationRequest table5_request() {
  ModificationRequest q;
  q.scenario = builtin_scenario("table5");
  return q;
}

}  // namespace

TEST_CASE("validate(ModificationRequest) names maneuver.axis, maneuver.angle_deg and nodes") {
  CHECK(test::input_error_of([] { validate(table5_request()); }) == "");
  for (int nodes : {4, 400}) {
    ModificationRequest q = table5_request();
    q.nodes = nodes;
    CHECK(test::input_error_of([&] { validate(q); }) == "");
  }
  ModificationRequest q = table5_request();
  q.nodes = 3;
  CHECK(test::input_error_of([&] { validate(q); }) == "nodes = 3: must be in [4, 400]");
  q.nodes = 401;
  CHECK(test::input_error_of([&] { validate(q); }) == "nodes = 401: must be in [4, 400]");
  q = table5_request();
  q.scenario.maneuver.axis.setZero();
  CHECK(test::input_error_of([&] { validate(q); }) ==
        "maneuver.axis = [0.0, 0.0, 0.0]: must be a finite non-zero vector");
  q = table5_request();
  q.scenario.maneuver.angle_deg = 0.0;  // a maneuver to modify turns the spacecraft
  CHECK(test::input_error_of([&] { validate(q); }) ==
        "maneuver.angle_deg = 0.0: must be in [1e-9, 180] (a rotation to plan)");
}

TEST_CASE("run_modification(request) refuses before its folder, and writes modify.json as it returns it") {
  const std::filesystem::path out = std::filesystem::path(CMGATLAS_TEST_TMP) / "modification_unit" / "request";
  std::filesystem::remove_all(out);
  ModificationRequest q = table5_request();
  q.out = out;
  q.nodes = 2;
  CHECK(test::input_error_of([&] { run_modification(q); }) == "nodes = 2: must be in [4, 400]");
  CHECK_FALSE(std::filesystem::exists(out));
  q.nodes = 24;
  const ModificationOutput m = run_modification(q);
  CHECK(m.failure == modification_failure(m.run));
  CHECK(m.json["nodes"] == 24);
  CHECK(nlohmann::json::parse(test::read_text((out / "modify.json").string())) == m.json);
  CHECK(std::filesystem::exists(out / "modified.csv") == !m.run.modified.t_s.empty());
}
