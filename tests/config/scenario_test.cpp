#include <cmath>
#include <numbers>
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

TEST_CASE("[array]: a pyramid and a custom array read, validate and print back, and a roof prints no [array]") {
  const Scenario pyramid = scenario_from_toml("[array]\nkind = \"pyramid\"\nskew_deg = 70\n", "p.toml");
  CHECK(pyramid.array.kind == "pyramid");
  CHECK(pyramid.array.skew_deg == 70.0);
  CHECK(to_cmg_array(pyramid.array).envelope_radius(Eigen::Vector3d::UnitZ(), 1.0) ==
        doctest::Approx(4.0 * std::sin(70.0 * std::numbers::pi / 180.0)).epsilon(1e-9));
  // A custom array of 6 CMGs in opposed pairs about x, y and z (one axis not of unit length), with its own θ0 of
  // zero momentum.
  const std::string custom =
      "[array]\nkind = \"custom\"\n"
      "gimbal_axes = [[1, 0, 0], [1, 0, 0], [0, 1, 0], [0, 1, 0], [0, 0, 2], [0, 0, 1]]\n"
      "reference_dirs = [[0, 1, 0], [0, 1, 0], [0, 0, 1], [0, 0, 1], [1, 0, 0], [1, 0, 0]]\n"
      "theta0_deg = [0, 180, 0, 180, 90, -90]\n";
  const Scenario c = scenario_from_toml(custom, "c.toml");
  CHECK(c.array.gimbal_axes.size() == 6);
  CHECK(array_theta0_rad(c).size() == 6);
  CHECK(to_cmg_array(c.array).momentum(array_theta0_rad(c), 1.0).norm() < 1e-12);
  for (const Scenario& s : {pyramid, c}) {
    const Scenario r = scenario_from_toml(scenario_to_toml(s), "printed");
    CHECK(r.array.kind == s.array.kind);
    CHECK(r.array.skew_deg == s.array.skew_deg);
    CHECK(r.array.gimbal_axes == s.array.gimbal_axes);
    CHECK(r.array.reference_dirs == s.array.reference_dirs);
    CHECK(r.array.theta0_deg == s.array.theta0_deg);
  }
  // The roof is the default and prints no [array] section: a roof scenario's text (and so its history hash) is what
  // it was before arrays existed.
  CHECK(scenario_to_toml(builtin_scenario("table2")).find("[array]") == std::string::npos);
  CHECK(scenario_to_toml(pyramid).find("[array]") != std::string::npos);
}

TEST_CASE("[array]: bad arrays are rejected with the field and the rule") {
  const std::string custom_axes = "gimbal_axes = [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n";
  const struct {
    std::string toml, must_mention;
  } cases[] = {
      {"[array]\nkind = \"hexagon\"\n", "array.kind = \"hexagon\": must be \"roof\", \"pyramid\" or \"custom\""},
      {"[array]\nkind = \"pyramid\"\nskew_deg = 0\n", "array.skew_deg = 0.0: must be in (0, 90]"},
      {"[array]\nkind = \"pyramid\"\nskew_deg = 120\n", "array.skew_deg"},
      {"[array]\nskew_deg = 54.74\n", "array.skew_deg: applies to kind = \"pyramid\" only"},
      {"[array]\nkind = \"pyramid\"\n" + custom_axes, "array.gimbal_axes: applies to kind = \"custom\" only"},
      {"[array]\nkind = \"custom\"\n" + custom_axes + "reference_dirs = [[0, 1, 0], [0, 0, 1]]\n",
       "array.reference_dirs: 2 rows for 3 gimbal axes"},
      {"[array]\nkind = \"custom\"\n" + custom_axes + "reference_dirs = [[0, 1, 0], [0, 0, 1], [0, 1, 1]]\n",
       "array.reference_dirs[2]: not perpendicular"},
      {"[array]\nkind = \"custom\"\n" + custom_axes +
           "reference_dirs = [[0, 1, 0], [0, 0, 1], [1, 0, 0]]\ntheta0_deg = [0, 0]\n",
       "array.theta0_deg: 2 angles for 3 CMGs"},
      {"[array]\nkind = \"custom\"\n" + custom_axes +
           "reference_dirs = [[0, 1, 0], [0, 0, 1], [1, 0, 0]]\ntheta0_deg = [0, 0, 0]\n",
       "array.theta0_deg = [0.0, 0.0, 0.0]: the CMG momentum h_cmg(θ0) must be zero"},
      {"[array]\nkind = \"custom\"\ngimbal_axes = [[1, 0, 0], [1, 0, 0], [-1, 0, 0]]\n"
       "reference_dirs = [[0, 1, 0], [0, 0, 1], [0, 1, 0]]\ntheta0_deg = [0, 0, 180]\n",
       "array.gimbal_axes: all parallel"},
      {"[array]\nkind = \"custom\"\ngimbal_axes = [[1, 0]]\n", "array.gimbal_axes[0]: expected 3 numbers"},
      {"[array]\nkind = \"pyramid\"\n[spacecraft]\ntheta0_deg = [90.0, 0.0, 0.0, 0.0]\n",
       "spacecraft.theta0_deg = [90.0, 0.0, 0.0, 0.0]: the CMG momentum h_cmg(θ0) must be zero"},
      {"[array]\nshape = \"roof\"\n", "array.shape: unknown key"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.toml);
    const std::string err = error_of(c.toml);
    CAPTURE(err);
    CHECK(err.find(c.must_mention) != std::string::npos);
    CHECK(err.rfind("test.toml", 0) == 0);
  }
}

TEST_CASE("A preset of the wrong type is named once, with its source") {
  const std::string e = error_of("preset = 5\n");
  CHECK(e.rfind("test.toml: ", 0) == 0);
  CHECK(e.find("test.toml: test.toml") == std::string::npos);
}
