// The envelope and the maneuver in one direction: their requests checked by the library's names, their results
// against Table 1 and Eq. 30.

#include <cmath>
#include <limits>
#include <string>

#include <doctest/doctest.h>

#include "atlas/stages/point_queries.h"
#include "config/scenario.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::atlas;

namespace {

EnvelopeRequest envelope_request(const Eigen::Vector3d& dir, const std::string& preset = "table2") {
  EnvelopeRequest q;
  q.scenario = builtin_scenario(preset);
  q.dir = dir;
  return q;
}

ManeuverRequest maneuver_request(const Eigen::Vector3d& axis, double angle_deg) {
  ManeuverRequest q;
  q.scenario = builtin_scenario("table2");
  q.scenario.maneuver.axis = axis;
  q.scenario.maneuver.angle_deg = angle_deg;
  return q;
}

}  // namespace

TEST_CASE("validate(EnvelopeRequest) names envelope.dir, and passes a direction of any non-zero length") {
  CHECK(test::input_error_of([] { validate(envelope_request(Eigen::Vector3d::Zero())); }) ==
        "envelope.dir = [0.0, 0.0, 0.0]: must be a finite non-zero vector");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CHECK(test::input_error_of([&] {
          validate(envelope_request(Eigen::Vector3d(1, nan, 0)));
        }).rfind("envelope.dir = ", 0) == 0);
  CHECK(test::input_error_of([] {
          envelope_point(envelope_request(Eigen::Vector3d::Zero()));
        }).rfind("envelope.dir", 0) == 0);
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(1e-90, 0, 0), Eigen::Vector3d(3, -4, 12)})
    CHECK(test::input_error_of([&] { validate(envelope_request(d)); }) == "");
}

TEST_CASE("envelope_point: the roof by Table 1 (2 hw along x, 4 hw along z), another array without a type") {
  const EnvelopePoint x = envelope_point(envelope_request(Eigen::Vector3d(5, 0, 0)));
  const double hw = builtin_scenario("table2").spacecraft.hw_Nms;
  CHECK(x.h_env_Nms == doctest::Approx(2 * hw).epsilon(1e-12));  // 2H-x: 2hw/|ĥ1| (Eq. 21)
  REQUIRE(x.type);
  CHECK(*x.type == EnvelopeType::k2Hx);
  CHECK(x.json["type"] == "2H-x");
  CHECK(x.json["dir"][0].get<double>() == 1.0);
  CHECK(x.json["h_env_over_hw"].get<double>() == doctest::Approx(2.0).epsilon(1e-12));
  const EnvelopePoint z = envelope_point(envelope_request(Eigen::Vector3d(0, 0, 0.5)));
  CHECK(z.h_env_Nms == doctest::Approx(4 * hw).epsilon(1e-12));  // 4H: 4hw|ĥ3|/√(1 - 4ĥ1²ĥ2²) (Eq. 29)
  CHECK(z.json["type"] == "4H");
  CHECK_FALSE(z.json.contains("skew_deg"));
  EnvelopeRequest q = envelope_request(Eigen::Vector3d(0, 0, 1));
  q.scenario.array.kind = ArrayKind::kPyramid;
  q.scenario.array.skew_deg.deg = {54.74};
  const EnvelopePoint p = envelope_point(q);
  CHECK_FALSE(p.type);
  CHECK(p.json["type"].is_null());
  CHECK(p.json["array"] == "pyramid");
  CHECK(p.json["skew_deg"].get<double>() == 54.74);
  CHECK(p.h_env_Nms > 0.0);
  CHECK(p.h_env_Nms < 4 * hw);  // four CMGs of hw each, none of them along z alone
}

TEST_CASE("validate(ManeuverRequest) names maneuver.axis and maneuver.angle_deg") {
  CHECK(test::input_error_of([] { validate(maneuver_request(Eigen::Vector3d::Zero(), 30)); }) ==
        "maneuver.axis = [0.0, 0.0, 0.0]: must be a finite non-zero vector");
  CHECK(test::input_error_of([] { validate(maneuver_request(Eigen::Vector3d::UnitX(), 270)); }) ==
        "maneuver.angle_deg = 270.0: must be in [0, 180]");
  CHECK(test::input_error_of([] { validate(maneuver_request(Eigen::Vector3d::UnitX(), -5)); }) ==
        "maneuver.angle_deg = -5.0: must be in [0, 180]");
  CHECK(test::input_error_of([] { maneuver_point(maneuver_request(Eigen::Vector3d::UnitX(), 181)); }) ==
        "maneuver.angle_deg = 181.0: must be in [0, 180]");
  for (double angle : {0.0, 0.01, 30.0, 180.0})
    CHECK(test::input_error_of([&] { validate(maneuver_request(Eigen::Vector3d(1, 2, 3), angle)); }) == "");
}

TEST_CASE("maneuver_point: T = 2 T_gimbal + T_c (Eq. 30), the JSON its estimate's, the error integrated") {
  const ManeuverPoint p = maneuver_point(maneuver_request(Eigen::Vector3d(1, 0.5, 0.2), 40));
  REQUIRE(p.estimate.status == EstimateStatus::kOk);
  CHECK(p.failure == "");
  CHECK(p.estimate.T_s == doctest::Approx(2 * p.estimate.T_gimbal_s + p.estimate.T_c_s).epsilon(1e-12));
  CHECK(p.json["T_s"].get<double>() == p.estimate.T_s);
  CHECK(p.json["status"] == "ok");
  CHECK(p.json["envelope_type"] == std::string(to_string(p.estimate.envelope_type)));
  REQUIRE(p.final_attitude_error_deg);
  CHECK(p.json["final_attitude_error_deg"].get<double>() == *p.final_attitude_error_deg);
  CHECK(*p.final_attitude_error_deg >= 0.0);
  CHECK(*p.final_attitude_error_deg < 5.0);  // the approximate trajectory ends near the target (Section 4.4)
  CHECK(p.estimate.envelope_type != EnvelopeType::kNotRoof);  // the roof: a Table 1 region
}
