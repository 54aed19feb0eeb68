// The paper's published values (atlas/common/paper_values.h) against assets/paper/published_values.json, read here
// from the source tree independently of the copy embedded at build time.
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <string>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "atlas/common/paper_values.h"

using namespace cmgatlas::atlas;

namespace {

nlohmann::json asset() {
  std::ifstream in(std::string(CMGATLAS_SOURCE_DIR) + "/assets/paper/published_values.json");
  REQUIRE(in.good());
  return nlohmann::json::parse(in);
}

}  // namespace

TEST_CASE("The embedded published values are the asset's, whole") { CHECK(published_values() == asset()); }

TEST_CASE("paper_approx_mean_s is Table 3's approximate mean at each angle the paper lists") {
  const nlohmann::json rows = asset()["table3_maneuver_time"];
  REQUIRE(rows.size() >= 4);
  for (const auto& row : rows) {
    const double angle = row["angle_deg"].get<double>();
    CAPTURE(angle);
    const std::optional<double> mean = paper_approx_mean_s(angle);
    REQUIRE(mean.has_value());
    CHECK(*mean == row["approx_mean_s"].get<double>());
    CHECK(*mean != row["optimal_mean_s"].get<double>());  // the approximate column, not the optimal one
    // An angle one rounding off (as computed from radians) still finds its row.
    CHECK(paper_approx_mean_s(std::nextafter(angle, 1e3)) == mean);
    CHECK(paper_approx_time_s(std::nextafter(angle, -1e3)).has_value());
  }
}

TEST_CASE("paper_approx_time_s is Table 4's approximate time per direction at each angle the paper lists") {
  const nlohmann::json rows = asset()["table4_computation_time_per_direction_s"]["rows"];
  REQUIRE(rows.size() >= 4);
  for (const auto& row : rows) {
    const double angle = row["angle_deg"].get<double>();
    CAPTURE(angle);
    const std::optional<double> t = paper_approx_time_s(angle);
    REQUIRE(t.has_value());
    CHECK(*t == row["approx_s"].get<double>());
    CHECK(*t != row["optimal_s"].get<double>());
  }
}

TEST_CASE("An angle the paper does not list has no paper value") {
  const nlohmann::json paper = asset();
  std::set<double> listed;
  for (const auto& row : paper["table3_maneuver_time"]) listed.insert(row["angle_deg"].get<double>());
  for (const auto& row : paper["table4_computation_time_per_direction_s"]["rows"])
    listed.insert(row["angle_deg"].get<double>());
  for (double angle : {0.0, 1.0, 20.0, 45.0, 90.0, 120.0, 180.0, -30.0}) {
    CAPTURE(angle);
    REQUIRE(listed.count(angle) == 0);
    CHECK_FALSE(paper_approx_mean_s(angle).has_value());
    CHECK_FALSE(paper_approx_time_s(angle).has_value());
  }
  // Near a listed angle but not at it: 30.001 deg is another maneuver.
  for (double angle : listed) {
    CAPTURE(angle);
    CHECK_FALSE(paper_approx_mean_s(angle + 1e-3).has_value());
    CHECK_FALSE(paper_approx_time_s(angle - 1e-3).has_value());
  }
}
