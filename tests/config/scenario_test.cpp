#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "config/scenario.h"
#include "errors/input_error.h"
#include "maneuver/approximate.h"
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
      {"[spacecraft]\nhw_Nms = 0.0\n", "spacecraft.hw_Nms = 0.0: must be in [1e-6, 1e4]"},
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
  CHECK(pyramid.array.kind == ArrayKind::kPyramid);
  CHECK(pyramid.array.skew_deg.deg == std::vector<double>{70.0});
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
      {"[array]\nkind = \"pyramid\"\nskew_deg = 0\n", "array.skew_deg = 0.0: must be in [1, 90]"},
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

namespace {

// The shortest text that reads back to v, as a TOML float or integer.
std::string toml_number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

double below(double v) { return std::nextafter(v, -INFINITY); }
double above(double v) { return std::nextafter(v, INFINITY); }

// A spacecraft section: J = diag(j, j, j), the other keys given; every ratio inside its range unless a case moves it.
std::string spacecraft_toml(double j, double hw, double rate, double accel) {
  const std::string J = toml_number(j);
  return "[spacecraft]\nJ_kgm2 = [[" + J + ", 0, 0], [0, " + J + ", 0], [0, 0, " + J +
         "]]\nhw_Nms = " + toml_number(hw) + "\ngimbal_rate_max_rad_s = " + toml_number(rate) +
         "\ngimbal_accel_max_rad_s2 = " + toml_number(accel) + "\n";
}

struct Edge {
  std::string key;                          // what the refusal must name
  std::function<std::string(double)> toml;  // a scenario with the key at a value
  double min, max;
};

std::vector<Edge> numeric_edges() {
  auto section = [](const std::string& table, const std::string& key) {
    return [=](double v) { return "[" + table + "]\n" + key + " = " + toml_number(v) + "\n"; };
  };
  auto list = [](const std::string& table, const std::string& key) {
    return [=](double v) { return "[" + table + "]\n" + key + " = [" + toml_number(v) + "]\n"; };
  };
  return {
      // hw with J = hw (body rate 1 rad/s per hw), each gimbal limit with the other equal to it (ramp 1 s).
      {"spacecraft.hw_Nms", [](double v) { return spacecraft_toml(std::clamp(v, 1e-6, 1e4), v, 1, 1); }, 1e-6, 1e4},
      {"spacecraft.J_kgm2", [](double v) { return spacecraft_toml(v, std::clamp(v, 1e-6, 1e4), 1, 1); }, 1e-6, 1e9},
      {"spacecraft.gimbal_rate_max_rad_s",
       [](double v) { return spacecraft_toml(1, 0.05, v, std::clamp(v, 1e-3, 1e4)); }, 1e-3, 1e2},
      {"spacecraft.gimbal_accel_max_rad_s2",
       [](double v) { return spacecraft_toml(1, 0.05, std::clamp(v, 1e-3, 1e2), v); }, 1e-3, 1e4},
      {"spacecraft.theta0_deg",
       [](double v) {
         const std::string a = toml_number(v), b = toml_number(-v);
         return "[spacecraft]\ntheta0_deg = [" + a + ", " + b + ", " + a + ", " + b + "]\n";
       },
       -1e6, 1e6},
      {"maneuver.angle_deg", section("maneuver", "angle_deg"), 0, 180},
      {"map.angles_deg", list("map", "angles_deg"), 1e-9, 180},
      {"array.skew_deg", [](double v) { return "[array]\nkind = \"pyramid\"\nskew_deg = " + toml_number(v) + "\n"; }, 1,
       90},
      {"control.kp_Nm", section("control", "kp_Nm"), 0, 1e10},
      {"control.kd_Nms_rad", section("control", "kd_Nms_rad"), 0, 1e10},
      {"control.epsilon", section("control", "epsilon"), 1e-9, 1e2},
      {"control.singular_threshold", section("control", "singular_threshold"), 1e-9, 1e2},
      {"control.settle_time_s", section("control", "settle_time_s"), 0, 3600},
      {"maneuver.axis", [](double v) { return "[maneuver]\naxis = [" + toml_number(v) + ", 0, 0]\n"; }, 1e-100, 1e100},
  };
}

}  // namespace

TEST_CASE("Every numeric key: its range's edges are accepted and the values just outside refused, naming the key") {
  for (const Edge& e : numeric_edges()) {
    CAPTURE(e.key);
    for (double v : {e.min, e.max}) {
      CAPTURE(e.toml(v));
      CHECK(error_of(e.toml(v)) == "");
    }
    for (double v : {below(e.min), above(e.max)}) {
      CAPTURE(e.toml(v));
      const std::string err = error_of(e.toml(v));
      CHECK(err.find(e.key) != std::string::npos);
      CHECK(err.find("must be") != std::string::npos);
    }
  }
  // Values people type by mistake, and the issue's.
  for (const char* bad :
       {"[spacecraft]\nhw_Nms = 1e-200\n", "[spacecraft]\nhw_Nms = 1e308\n",
        "[spacecraft]\ngimbal_accel_max_rad_s2 = 1e20\n", "[control]\nsettle_time_s = 1e5\n",
        "[control]\nsettle_time_s = 1e308\n", "[spacecraft]\nhw_Nms = nan\n", "[spacecraft]\nhw_Nms = inf\n"}) {
    CAPTURE(bad);
    CHECK(error_of(bad).find("must be in [") != std::string::npos);
  }
  CHECK(error_of("[spacecraft]\nJ_kgm2 = [[5e-324, 0, 0], [0, 1.2, 0], [0, 0, 1.5]]\n").find("spacecraft.J_kgm2") !=
        std::string::npos);
}

TEST_CASE("Ratios of scales: the gimbal ramp and the body rate per hw have ranges of their own") {
  const std::string ramp = "spacecraft.gimbal_rate_max_rad_s / gimbal_accel_max_rad_s2";
  // θ̇max / θ̈max in [1e-4, 1e2] s: 1 / 1e4 and 1e2 / 1 are its edges (both representable exactly as written).
  CHECK(error_of(spacecraft_toml(1, 0.05, 1, 1e4)) == "");
  CHECK(error_of(spacecraft_toml(1, 0.05, 1e2, 1)) == "");
  CHECK(error_of(spacecraft_toml(1, 0.05, below(1), 1e4)).find(ramp) != std::string::npos);
  CHECK(error_of(spacecraft_toml(1, 0.05, 1e2, below(1))).find(ramp) != std::string::npos);
  CHECK(error_of(spacecraft_toml(1, 0.05, 1e-3, 1e2)).find(ramp) != std::string::npos);  // 1e-5 s
  // hw / λ(J) in [1e-6, 1e2] rad/s.
  const std::string body = "spacecraft.hw_Nms / J_kgm2";
  CHECK(error_of(spacecraft_toml(1, 1e-6, 1, 1)) == "");
  CHECK(error_of(spacecraft_toml(1, 1e2, 1, 1)) == "");
  CHECK(error_of(spacecraft_toml(above(1), 1e-6, 1, 1)).find(body) != std::string::npos);
  CHECK(error_of(spacecraft_toml(1, above(1e2), 1, 1)).find(body) != std::string::npos);
  // The largest principal moment at most 1e3 times the smallest.
  auto anisotropic = [](double big) {
    return "[spacecraft]\nhw_Nms = 0.05\nJ_kgm2 = [[1, 0, 0], [0, 1, 0], [0, 0, " + toml_number(big) + "]]\n";
  };
  CHECK(error_of(anisotropic(1e3)) == "");
  CHECK(error_of(anisotropic(above(1e3))).find("largest / smallest") != std::string::npos);
}

TEST_CASE("A simulation's actual inertia stays within a factor of 10 of the nominal one") {
  // J = 10 I with offset -9 I gives J_r = I: exactly 0.1 J; J = I with offset 9 I gives 10 J.
  auto scenario = [](double j, double offset) {
    Scenario s = builtin_scenario("table5");
    s.spacecraft.J_kgm2 = j * Eigen::Matrix3d::Identity();
    s.spacecraft.hw_Nms = 0.05 * j;
    s.control.J_actual_offset_kgm2 = offset * Eigen::Matrix3d::Identity();
    return s;
  };
  CHECK_NOTHROW(validate_actual_inertia(scenario(10, -9)));
  CHECK_NOTHROW(validate_actual_inertia(scenario(1, 9)));
  for (const Scenario& s : {scenario(10, -above(9)), scenario(1, above(9))}) {
    const std::string err = test::input_error_of([&] { validate_actual_inertia(s); });
    CHECK(err.find("control.J_actual_offset_kgm2") != std::string::npos);
    CHECK(err.find("must be in [0.1, 10]") != std::string::npos);
  }
  // The preset's absolute offset (Eq. 58) on a cubesat is refused for a simulation, not for the maneuvers.
  Scenario cubesat = scenario(1e-3, 0);
  cubesat.control.J_actual_offset_kgm2 = builtin_scenario("table5").control.J_actual_offset_kgm2;
  CHECK_NOTHROW(validate(cubesat));
  CHECK_THROWS_AS(validate_actual_inertia(cubesat), InputError);
}

TEST_CASE("theta0 is reduced modulo 360 deg before any trigonometry") {
  // 720030 = 2·360·1000 + 30 exactly: the same maneuver as θ0 = [30, -30, 30, -30], to the last bit. Turned into
  // radians first, 720030° carries 12566 rad and loses 13 bits of each small change of θ.
  Scenario near = builtin_scenario("table2"), far = near;
  far.spacecraft.theta0_deg = {720030, -720030, 720030, -720030};
  CHECK_NOTHROW(validate(far));
  const Spacecraft a = to_spacecraft(near), b = to_spacecraft(far);
  CHECK(a.theta0_rad == b.theta0_rad);
  const ManeuverEstimate ea = approximate_minimum_time(a, Eigen::Vector3d(1, 2, 3), 0.5),
                         eb = approximate_minimum_time(b, Eigen::Vector3d(1, 2, 3), 0.5);
  CHECK(ea.T_s == eb.T_s);
  CHECK(ea.theta_c_rad == eb.theta_c_rad);
  // The reduction itself: -180 <= r <= 180 (ties to even: 180 stays, 540 -> -180), exact for every double.
  CHECK(gimbal_angle_rad(180) == doctest::Approx(std::numbers::pi));
  CHECK(gimbal_angle_rad(540) == doctest::Approx(-std::numbers::pi));
  CHECK(gimbal_angle_rad(-1e6) * 180.0 / std::numbers::pi == doctest::Approx(80.0).epsilon(1e-12));
  const Scenario custom = scenario_from_toml(
      "[array]\nkind = \"custom\"\n"
      "gimbal_axes = [[1, 0, 0], [1, 0, 0], [0, 1, 0], [0, 1, 0], [0, 0, 2], [0, 0, 1]]\n"
      "reference_dirs = [[0, 1, 0], [0, 1, 0], [0, 0, 1], [0, 0, 1], [1, 0, 0], [1, 0, 0]]\n"
      "theta0_deg = [360000, 180, 0, 180, 90, -90]\n",
      "c.toml");
  CHECK(array_theta0_rad(custom)[0] == 0.0);
}

TEST_CASE("Map angles: the first bad or repeated index is named, in O(n log n) for a million angles") {
  CHECK(test::input_error_of([] { validate_map_angles_deg({5, 10, 5, 10}, "a"); }) == "a[2] = 5.0: given twice");
  CHECK(test::input_error_of([] {
          validate_map_angles_deg({5, 200, 5}, "a");
        }).rfind("a[1] = 200.0: must be in", 0) == 0);
  CHECK(test::input_error_of([] { validate_map_angles_deg({5, 5, 200}, "a"); }) == "a[1] = 5.0: given twice");
  std::vector<double> many(1'000'000);
  for (size_t i = 0; i < many.size(); ++i) many[i] = 180.0 * static_cast<double>(i + 1) / (many.size() + 1.0);
  const auto t0 = std::chrono::steady_clock::now();
  CHECK_NOTHROW(validate_map_angles_deg(many, "a"));
  many.back() = many[17];
  CHECK(test::input_error_of([&] { validate_map_angles_deg(many, "a"); }).rfind("a[999999] = ", 0) == 0);
  // The quadratic check took 21 s on 300 000 angles; this takes about 0.2 s on a million.
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 10.0);
}

TEST_CASE("[array]: an n-CMG pyramid, mixed skews and failed CMGs read, build the array the spec describes") {
  const double d = std::numbers::pi / 180.0;
  // A 5-CMG pyramid at 60°: CMG i at ψ = 72° (i - 1), g_i = sin β (cos ψ, sin ψ, 0) + cos β z, a_i = z × (cos ψ,
  // sin ψ, 0); θ0 = 0 has zero momentum (Σ a_i = 0).
  const Scenario five = scenario_from_toml(
      "[spacecraft]\ntheta0_deg = [0, 0, 0, 0, 0]\n[array]\nkind = \"pyramid\"\ncount = 5\nskew_deg = 60\n", "5.toml");
  const CmgArray a5 = to_cmg_array(five.array);
  REQUIRE(a5.size() == 5);
  for (int i = 0; i < 5; ++i) {
    const double psi = 72.0 * i * d;
    CHECK((a5.gimbal_axis(i) -
           Eigen::Vector3d(std::sin(60 * d) * std::cos(psi), std::sin(60 * d) * std::sin(psi), std::cos(60 * d)))
              .norm() < 1e-15);
    CHECK((a5.reference_dir(i) - Eigen::Vector3d(-std::sin(psi), std::cos(psi), 0)).norm() < 1e-15);
  }
  CHECK(array_label(five.array) == "5-CMG pyramid 60.0°");
  // count = 4 with one skew is today's pyramid, bit for bit.
  const CmgArray p4 = CmgArray::pyramid(4, {54.74 * d}), p = CmgArray::pyramid(54.74 * d);
  for (int i = 0; i < 4; ++i) {
    CHECK(p4.gimbal_axis(i) == p.gimbal_axis(i));
    CHECK(p4.reference_dir(i) == p.reference_dir(i));
  }
  // Mixed skews: one per CMG; the label lists them, and the printed file reads back to the same list.
  const Scenario mixed = scenario_from_toml(
      "[spacecraft]\ntheta0_deg = [0, 0, 0, 0]\n[array]\nkind = \"pyramid\"\nskew_deg = [50, 55, 60, 65]\n", "m.toml");
  CHECK(to_cmg_array(mixed.array).gimbal_axis(2).z() == doctest::Approx(std::cos(60 * d)).epsilon(1e-15));
  CHECK(array_label(mixed.array) == "pyramid 50.0/55.0/60.0/65.0°");
  CHECK(scenario_from_toml(scenario_to_toml(mixed), "printed").array.skew_deg == mixed.array.skew_deg);
  // CMG 1 of the standard pyramid failed: the array is CMGs 2 to 4, which keep their numbers; θ0's first angle is
  // ignored, the others must have zero momentum: θ3 = 0 and θ4 = -θ2 = asin(1 / (2 cos β)) cancel CMG 3's a_3 = -y
  // with CMGs 2 and 4's -2 cos β sin θ2 y.
  const double t = std::asin(1.0 / (2.0 * std::cos(54.74 * d))) / d;
  char theta0[160];
  std::snprintf(theta0, sizeof theta0, "[spacecraft]\ntheta0_deg = [999, %.17g, 0, %.17g]\n", -t, t);
  const Scenario failed =
      scenario_from_toml("[array]\nkind = \"pyramid\"\nfailed = [1]\n" + std::string(theta0), "f.toml");
  const CmgArray a3 = to_cmg_array(failed.array);
  REQUIRE(a3.size() == 3);
  CHECK(a3.number(0) == 2);
  CHECK(a3.number(2) == 4);
  CHECK(array_theta0_rad(failed).size() == 3);
  CHECK(a3.momentum(array_theta0_rad(failed), 1.0).norm() < 1e-6);
  CHECK(array_label(failed.array) == "pyramid 54.74° without CMG 1");
  CHECK(scenario_from_toml(scenario_to_toml(failed), "printed").array.failed == std::vector<int>{1});
}

TEST_CASE("[array]: count, skew lists, failed CMGs and θ0 are refused with the field and the rule") {
  const struct {
    std::string toml, must_mention;
  } cases[] = {
      {"[array]\nkind = \"pyramid\"\ncount = 9\n", "array.count = 9: must be in [3, 8]"},
      {"[array]\nkind = \"pyramid\"\ncount = 2.5\n", "array.count: expected a whole number"},
      {"[array]\ncount = 6\n", "array.count: applies to kind = \"pyramid\" only"},
      {"[array]\nkind = \"pyramid\"\nskew_deg = [50, 60]\n", "array.skew_deg: 2 angles for 4 CMGs"},
      {"[array]\nkind = \"pyramid\"\nskew_deg = [50, 60, 0.5, 70]\n", "array.skew_deg[2] = 0.5: must be in [1, 90]"},
      {"[array]\nkind = \"pyramid\"\ncount = 6\n", "spacecraft.theta0_deg: 4 angles for 6 CMGs"},
      {"[array]\nfailed = [5]\n", "array.failed[0] = 5: not a CMG of the array"},
      {"[array]\nfailed = [2, 2]\n", "array.failed[1] = 2: given twice"},
      {"[array]\nfailed = [1, 2]\n", "array.failed: 2 of 4 CMGs failed; an array needs at least 3 working CMGs"},
      {"[array]\nkind = \"pyramid\"\nfailed = [1]\n",
       "spacecraft.theta0_deg = [30.0, -30.0, 30.0, -30.0]: with CMG 1 failed, the CMG momentum h_cmg(θ0) must be "
       "zero"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.toml);
    const std::string err = error_of(c.toml);
    CAPTURE(err);
    CHECK(err.find(c.must_mention) != std::string::npos);
  }
}

TEST_CASE("Array specs of the command line: options after the kind, read back from array_spec") {
  const ArrayConfig six = parse_array_spec("pyramid:count=6", "--array");
  CHECK(six.count == 6);
  CHECK(six.skew_deg.deg == std::vector<double>{54.74});
  const ArrayConfig f = parse_array_spec("pyramid:60:count=6:failed=1+3", "--array");
  CHECK(f.failed == std::vector<int>{1, 3});
  for (const std::string spec : {"roof", "pyramid:54.74", "pyramid:60:count=5", "pyramid:54.74:failed=2",
                                 "roof:failed=4", "pyramid:60:count=6:failed=1+3"})
    CHECK(array_spec(parse_array_spec(spec, "--array")) == spec);
  CHECK(test::input_error_of([] {
          parse_array_spec("pyramid:count=x", "--array");
        }).find("the count \"x\" is not a whole number") != std::string::npos);
  CHECK(test::input_error_of([] {
          parse_array_spec("roof:count=6", "--array");
        }).find("the roof takes failed=K only") != std::string::npos);
  CHECK(test::input_error_of([] {
          parse_array_spec("pyramid:failed=1+2", "--array");
        }).find("at least 3 working CMGs") != std::string::npos);
}

TEST_CASE("array_change tells a failed CMG and another count from other differences") {
  const ArrayConfig p = parse_array_spec("pyramid:60", "a"), f = parse_array_spec("pyramid:60:failed=2", "a");
  CHECK(array_change(p, f) == ArrayChange::kFailed);
  CHECK(array_change(f, p) == ArrayChange::kOther);  // fewer failed: not a failure
  CHECK(array_change(p, parse_array_spec("pyramid:60:count=6", "a")) == ArrayChange::kCount);
  CHECK(array_change(p, parse_array_spec("pyramid:55:count=6", "a")) == ArrayChange::kOther);  // the skew too
  CHECK(array_change(p, parse_array_spec("pyramid:55:failed=2", "a")) == ArrayChange::kOther);
  CHECK(array_change(parse_array_spec("roof", "a"), parse_array_spec("roof:failed=3", "a")) == ArrayChange::kFailed);
  // The scenario's θ0 kept where it is a rest state, else the nearest rest state with the failed CMG's angle kept.
  Scenario s;
  s.array = f;
  const std::vector<double> t = rest_theta0_deg(s);
  CHECK(t[1] == s.spacecraft.theta0_deg[1]);
  s.spacecraft.theta0_deg = t;
  CHECK_NOTHROW(validate(s));
  s.array = p;
  s.spacecraft.theta0_deg = Scenario{}.spacecraft.theta0_deg;  // [30, -30, 30, -30]: a rest state of every pyramid
  CHECK(rest_theta0_deg(s) == s.spacecraft.theta0_deg);
}
