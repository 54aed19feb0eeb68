#include <numbers>

#include <doctest/doctest.h>

#include "maneuver/maneuver_map.h"
#include "test_support.h"

using namespace cmgatlas;

TEST_CASE("A map does not depend on the thread count") {
  const DirectionSet set = make_direction_set("latlong:30");
  MapOptions one, many;
  one.threads = 1;
  many.threads = 3;
  const ManeuverMap a = maneuver_time_map(test::table2_spacecraft(), set, {10.0, 60.0}, one);
  const ManeuverMap b = maneuver_time_map(test::table2_spacecraft(), set, {10.0, 60.0}, many);
  REQUIRE(a.entries.size() == b.entries.size());
  for (size_t i = 0; i < a.entries.size(); ++i) {
    REQUIRE(a.entries[i].estimate.T_s == b.entries[i].estimate.T_s);
    REQUIRE(a.entries[i].final_attitude_error_rad == b.entries[i].final_attitude_error_rad);
  }
  CHECK(a.statistics[1].mean_T_s == b.statistics[1].mean_T_s);
}

TEST_CASE("Statistics: grid mean counts cells, area mean counts area, failures are counted and left out") {
  ManeuverMap map;
  map.directions = make_direction_set("latlong:90");  // 3 rows × 4 columns: two poles and 4 equator directions
  REQUIRE(map.directions.directions.size() == 6);
  map.angles_deg = {10.0};
  map.entries.resize(6);
  const double T[6] = {1.0, 2.0, 2.0, 2.0, 2.0, 3.0};  // south pole, equator ×4, north pole
  for (int d = 0; d < 6; ++d) {
    map.entries[d].estimate.status = EstimateStatus::kOk;
    map.entries[d].estimate.T_s = T[d];
  }
  AngleStatistics s = angle_statistics(map, 0);
  CHECK(s.cells == 12);
  CHECK(*s.mean_T_s == doctest::Approx((4 * 1.0 + 4 * 2.0 + 4 * 3.0) / 12));
  // Bands: poles are caps above ±45° (each 1 - sin 45° of 2 hemispheres' area), the equator band the rest.
  const double cap = (1 - std::sqrt(0.5)) / 2;
  CHECK(*s.area_weighted_mean_T_s == doctest::Approx(cap * 1.0 + (1 - 2 * cap) * 2.0 + cap * 3.0));
  CHECK(*s.min_T_s == 1.0);
  CHECK(*s.max_T_s == 3.0);
  map.entries[5].estimate.status = EstimateStatus::kInfeasible;
  s = angle_statistics(map, 0);
  CHECK(s.failed == 1);
  CHECK(*s.max_T_s == 2.0);
  CHECK(*s.mean_T_s == doctest::Approx((4 * 1.0 + 4 * 2.0) / 8));
  for (auto& e : map.entries) e.estimate.status = EstimateStatus::kInfeasible;
  s = angle_statistics(map, 0);
  CHECK(s.failed == 6);
  CHECK_FALSE(s.mean_T_s.has_value());  // no value rather than NaN
}
