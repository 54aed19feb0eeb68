#include <doctest/doctest.h>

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
