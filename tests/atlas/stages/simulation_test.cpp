#include <algorithm>
#include <filesystem>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "atlas/stages/simulation.h"
#include "config/scenario.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::atlas;

TEST_CASE("control.reference reads into its enum, any other word is refused with the config's message") {
  for (ControlReference r : {ControlReference::kModified, ControlReference::kApproximate})
    CHECK(parse_control_reference(to_string(r), "control.reference") == r);
  CHECK(to_string(ControlReference::kModified) == "modified");
  CHECK(to_string(ControlReference::kApproximate) == "approximate");
  CHECK(test::input_error_of([] { parse_control_reference("optimal", "control.reference"); }) ==
        "control.reference = \"optimal\": must be \"modified\" or \"approximate\"");
}

TEST_CASE("The simulation tracks the reference that control.reference names") {
  Scenario s = builtin_scenario("table5");
  s.maneuver.angle_deg = 10.0;
  s.control.settle_time_s = 1.0;
  s.control.reference = "approximate";
  const SimulationRun approximate = run_simulation(s);
  CHECK(approximate.reference_note == "approximate");
  s.control.reference = "modified";
  const SimulationRun modified = run_simulation(s);
  CHECK(modified.reference_note.rfind("modified (", 0) == 0);
  // Two references of different lengths: the modified one keeps T_approx or raises it, never shortens it.
  CHECK(modified.reference_duration_s >= approximate.reference_duration_s * (1.0 - 1e-9));
  CHECK(simulation_json(modified)["reference"] == "modified");
}

TEST_CASE("validate(SimulationRequest) names sample_s, 0 included: in a request it is no default") {
  SimulationRequest q;
  q.scenario = builtin_scenario("table5");
  CHECK(test::input_error_of([&] { validate(q); }) == "");  // none: the default interval
  for (double ok : {1e-3, 0.01, 1.0, 1e4}) {
    q.sample_s = ok;
    CHECK(test::input_error_of([&] { validate(q); }) == "");
  }
  q.sample_s = 0.0;
  CHECK(test::input_error_of([&] { validate(q); }) == "sample_s = 0.0: must be in [1e-3, 1e4]");
  q.sample_s = 5e-4;
  CHECK(test::input_error_of([&] { validate(q); }) == "sample_s = 5e-04: must be in [1e-3, 1e4]");
  q.sample_s = 2e4;
  CHECK(test::input_error_of([&] { validate(q); }) == "sample_s = 20000.0: must be in [1e-3, 1e4]");
}

TEST_CASE("run_simulation(request) refuses a bad sample_s before its folder, and writes the JSON it returns") {
  const std::filesystem::path out = std::filesystem::path(CMGATLAS_TEST_TMP) / "simulation_unit" / "request";
  std::filesystem::remove_all(out);
  SimulationRequest q;
  q.scenario = builtin_scenario("table5");
  q.scenario.maneuver.angle_deg = 10.0;
  q.scenario.control.settle_time_s = 1.0;
  q.scenario.control.reference = "approximate";
  q.out = out;
  q.sample_s = 0.0;
  CHECK(test::input_error_of([&] { run_simulation(q); }).rfind("sample_s = 0.0", 0) == 0);
  CHECK_FALSE(std::filesystem::exists(out));
  q.sample_s = 0.05;
  const SimulationOutput o = run_simulation(q);
  CHECK(o.failure == simulation_failure(o.run));
  CHECK(o.json["sample_interval_s"].get<double>() == doctest::Approx(0.05).epsilon(1e-12));
  CHECK(nlohmann::json::parse(test::read_text((out / "simulation.json").string())) == o.json);
  // simulation.csv: a header and one row per sample.
  const std::string csv = test::read_text((out / "simulation.csv").string());
  CHECK(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')) == o.run.result.samples.size() + 1);
}
