#include <string>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "config/scenario.h"
#include "errors/input_error.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

// The first line of the error, or "" when the text is accepted.
std::string error_of(const std::string& toml) {
  return test::input_error_of([&] { scenario_from_toml(toml, "test.toml"); });
}

Eigen::Matrix3d matrix(const nlohmann::json& j) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) m(r, c) = j[r][c];
  return m;
}

}  // namespace

TEST_CASE("The built-in presets are the paper's Tables 2 and 5") {
  const nlohmann::json pv =
      nlohmann::json::parse(test::read_text(CMGATLAS_SOURCE_DIR "/assets/paper/published_values.json"));
  const Scenario t2 = builtin_scenario("table2");
  const auto& p2 = pv["table2_parameters"];
  CHECK(t2.spacecraft.J_kgm2 == matrix(p2["J_kgm2"]));
  CHECK(t2.spacecraft.hw_Nms == p2["hw_Nms"].get<double>());
  CHECK(t2.spacecraft.gimbal_rate_max_rad_s == p2["gimbal_rate_max_rad_s"].get<double>());
  CHECK(t2.spacecraft.gimbal_accel_max_rad_s2 == p2["gimbal_accel_max_rad_s2"].get<double>());
  for (int i = 0; i < 4; ++i) CHECK(t2.spacecraft.theta0_deg[i] == p2["theta0_deg"][i].get<double>());
  const Scenario t5 = builtin_scenario("table5");
  const auto& p5 = pv["table5_simulation"];
  CHECK(t5.spacecraft.J_kgm2 == matrix(p5["J_kgm2"]));
  CHECK(t5.spacecraft.hw_Nms == p5["hw_Nms"].get<double>());
  CHECK(t5.spacecraft.gimbal_rate_max_rad_s == p5["gimbal_rate_max_rad_s"].get<double>());
  CHECK(t5.spacecraft.gimbal_accel_max_rad_s2 == p5["gimbal_accel_max_rad_s2"].get<double>());
  CHECK(t5.control.kp_Nm == p5["kp_Nm"].get<double>());
  CHECK(t5.control.kd_Nms_rad == p5["kd_Nms_rad"].get<double>());
  CHECK(t5.control.J_actual_offset_kgm2 == matrix(p5["J_actual_offset_kgm2_eq58"]));
  CHECK(t5.maneuver.angle_deg == p5["angle_deg"].get<double>());
  CHECK(t5.maneuver.axis == Eigen::Vector3d(0, 0, 1));
  CHECK_NOTHROW(validate(t2));
  CHECK_NOTHROW(validate(t5));
}

TEST_CASE("Printed TOML reads back to the same scenario, and partial files keep the preset's values") {
  for (const char* preset : {"table2", "table5"}) {
    const Scenario s = builtin_scenario(preset);
    const Scenario r = scenario_from_toml(scenario_to_toml(s), "printed");
    CHECK(r.preset == s.preset);
    CHECK(r.spacecraft.J_kgm2 == s.spacecraft.J_kgm2);
    CHECK(r.spacecraft.hw_Nms == s.spacecraft.hw_Nms);
    CHECK(r.spacecraft.theta0_deg == s.spacecraft.theta0_deg);
    CHECK(r.map.angles_deg == s.map.angles_deg);
    CHECK(r.map.grid == s.map.grid);
    CHECK(r.control.J_actual_offset_kgm2 == s.control.J_actual_offset_kgm2);
  }
  const Scenario p = scenario_from_toml("preset = \"table5\"\n[map]\ngrid = \"fibonacci:50\"\n", "partial");
  CHECK(p.spacecraft.hw_Nms == 0.0576);
  CHECK(p.map.grid == "fibonacci:50");
  CHECK(scenario_from_toml("[spacecraft]\nhw_Nms = 1\n", "int").spacecraft.hw_Nms == 1.0);  // integers are numbers
}

TEST_CASE("Bad values are rejected with the field, the value and the rule") {
  struct Case {
    std::string toml;
    std::string must_mention;
  };
  const Case cases[] = {
      {"[spacecraft]\nJ_kgm2 = [[1.0, 0.1, 0.0], [0.0, 1.2, 0.0], [0.0, 0.0, 1.5]]\n",
       "spacecraft.J_kgm2"},  // asymmetric
      {"[spacecraft]\nJ_kgm2 = [[1.0, 0.0, 0.0], [0.0, -1.2, 0.0], [0.0, 0.0, 1.5]]\n", "spacecraft.J_kgm2"},  // not PD
      {"[spacecraft]\nJ_kgm2 = [[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.5]]\n", "symmetric positive definite"},
      {"[spacecraft]\nhw_Nms = 0.0\n", "spacecraft.hw_Nms = 0.0: must be > 0"},
      {"[spacecraft]\nhw_Nms = -0.05\n", "spacecraft.hw_Nms"},
      {"[spacecraft]\ngimbal_rate_max_rad_s = 0\n", "spacecraft.gimbal_rate_max_rad_s"},
      {"[spacecraft]\ngimbal_accel_max_rad_s2 = -2\n", "spacecraft.gimbal_accel_max_rad_s2"},
      {"[spacecraft]\ntheta0_deg = [10.0, 20.0, 30.0, 40.0]\n", "spacecraft.theta0_deg"},  // h_cmg ≠ 0
      {"[spacecraft]\ntheta0_deg = [30.0, -30.0, 30.0]\n", "spacecraft.theta0_deg"},
      {"[maneuver]\naxis = [0.0, 0.0, 0.0]\n", "maneuver.axis"},
      {"[maneuver]\nangle_deg = 270\n", "maneuver.angle_deg = 270.0: must be in [0, 180]"},
      {"[maneuver]\nangle_deg = -1\n", "maneuver.angle_deg"},
      {"[maneuver]\nmode = \"fast\"\n", "maneuver.mode"},
      {"[map]\ngrid = \"hex:4\"\n", "map.grid"},
      {"[map]\nangles_deg = [5.0, 200.0]\n", "map.angles_deg[1]"},
      {"[spacecraft]\nhw = 0.05\n", "spacecraft.hw: unknown key"},
      {"[spacecrafts]\nhw_Nms = 0.05\n", "spacecrafts: unknown key"},
      {"[spacecraft]\nhw_Nms = \"big\"\n", "spacecraft.hw_Nms: expected a number"},
      {"[spacecraft\nhw_Nms = 0.05\n", "malformed TOML at line 1"},
      {"preset = \"table9\"\n", "preset"},
      {"[control]\nkp_Nm = -5\n", "control.kp_Nm"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.toml);
    const std::string err = error_of(c.toml);
    CAPTURE(err);
    CHECK(err.find(c.must_mention) != std::string::npos);
    CHECK(err.rfind("test.toml", 0) == 0);  // the source is named first
  }
}

TEST_CASE("A preset of the wrong type is named once, with its source") {
  const std::string e = error_of("preset = 5\n");
  CHECK(e.rfind("test.toml: ", 0) == 0);
  CHECK(e.find("test.toml: test.toml") == std::string::npos);
}
