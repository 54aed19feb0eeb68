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

TEST_CASE("The trajectory tables have one θ, rate and acceleration column per CMG and read back for 3 to 8 CMGs") {
  for (int n : {3, 4, 6, 8}) {
    CAPTURE(n);
    TrajectoryTable t;
    for (int k = 0; k < 3; ++k) {
      GimbalVector th(n), rt(n), ac(n);
      for (int i = 0; i < n; ++i) th[i] = 0.1 * i + k, rt[i] = -0.01 * i, ac[i] = 0.5 * i - k;
      t.t_s.push_back(0.5 * k);
      t.theta_rad.push_back(th), t.rate_rad_s.push_back(rt), t.accel_rad_s2.push_back(ac);
      t.q.push_back(Eigen::Vector4d(0.1 * k, 0.2, 0.3, 0.9).normalized());
      t.omega_rad_s.push_back(Eigen::Vector3d(1e-3 * k, 2e-3, -3e-3));
    }
    const std::string csv = trajectory_csv(t);
    const std::string header = csv.substr(0, csv.find('\n'));
    if (n == 4)  // the header the table has always had
      CHECK(header ==
            "t_s,theta1_rad,theta2_rad,theta3_rad,theta4_rad,rate1_rad_s,rate2_rad_s,rate3_rad_s,rate4_rad_s,"
            "accel1_rad_s2,accel2_rad_s2,accel3_rad_s2,accel4_rad_s2,q1,q2,q3,q4,omega1_rad_s,omega2_rad_s,"
            "omega3_rad_s");
    CHECK(header.find("accel" + std::to_string(n) + "_rad_s2,q1") != std::string::npos);
    const TrajectoryTable back =
        read_trajectory_csv(test::write_file(test::fresh_path("modification_unit/t.csv"), csv));
    CHECK(back.t_s == t.t_s);
    CHECK(back.theta_rad == t.theta_rad);
    CHECK(back.rate_rad_s == t.rate_rad_s);
    CHECK(back.accel_rad_s2 == t.accel_rad_s2);
    CHECK(back.q == t.q);
    CHECK(back.omega_rad_s == t.omega_rad_s);
  }
  // Nine θ columns: more CMGs than an array has.
  TrajectoryTable t;
  t.t_s = {0.0};
  t.theta_rad = t.rate_rad_s = t.accel_rad_s2 = {GimbalVector::Zero(8)};
  t.q = {Eigen::Vector4d(0, 0, 0, 1)};
  t.omega_rad_s = {Eigen::Vector3d::Zero()};
  std::string csv = trajectory_csv(t);
  csv.replace(csv.find("omega1_rad_s"), 12, "theta9_rad");
  const std::string path = test::write_file(test::fresh_path("modification_unit/nine.csv"), csv);
  CHECK(test::input_error_of([&] { read_trajectory_csv(path); }) ==
        path + ":1: column \"theta9_rad\": an array has at most 8 CMGs");
}
