// The output conventions (atlas/common/outputs.h): a report's outputs without wall times, at any depth, and absent
// numbers as JSON null.
#include <optional>
#include <string>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "atlas/common/outputs.h"

using namespace cmgatlas::atlas;
using nlohmann::json;

namespace {

// Whether any object key of `j`, at any depth, holds "wall_time".
bool has_wall_time_key(const json& j) {
  if (j.is_object())
    for (const auto& [k, v] : j.items())
      if (k.find("wall_time") != std::string::npos || has_wall_time_key(v)) return true;
  if (j.is_array())
    for (const auto& v : j)
      if (has_wall_time_key(v)) return true;
  return false;
}

}  // namespace

TEST_CASE("without_times drops every wall-time key at any depth, arrays included, and keeps everything else") {
  const json with = json::parse(R"({
    "wall_time_s": 12.5,
    "total_wall_time_s": 99,
    "grid": "latlong:60",
    "threads": 2,
    "angles": [
      {"angle_deg": 5, "mean_T_s": 3.01, "wall_time_s": 0.25,
       "optimal": {"solved": 4, "mean_wall_time_per_direction_s": 4.8,
                   "approx_mean_wall_time_per_direction_s": 0.002, "paper": null}},
      {"angle_deg": 10, "mean_T_s": null, "wall_time_s": 0.5}
    ],
    "stages": [[{"stage": "map", "wall_time_s": 1}, {"stage": "wall_time_s", "time_s": 2}], [], 7, "wall_time_s"],
    "empty": {},
    "nested": {"deeper": {"deepest": {"wall_time_s": 1, "kept": true}}}
  })");
  const json expected = json::parse(R"({
    "grid": "latlong:60",
    "threads": 2,
    "angles": [
      {"angle_deg": 5, "mean_T_s": 3.01, "optimal": {"solved": 4, "paper": null}},
      {"angle_deg": 10, "mean_T_s": null}
    ],
    "stages": [[{"stage": "map"}, {"stage": "wall_time_s", "time_s": 2}], [], 7, "wall_time_s"],
    "empty": {},
    "nested": {"deeper": {"deepest": {"kept": true}}}
  })");
  REQUIRE(has_wall_time_key(with));
  const json without = without_times(with);
  CHECK_FALSE(has_wall_time_key(without));
  CHECK(without == expected);  // values that read "wall_time_s" are data, not keys: kept
  CHECK(without_times(without) == without);
  // A document without wall times, or not an object at all, comes back as it was.
  CHECK(without_times(expected) == expected);
  CHECK(without_times(json(3.5)) == json(3.5));
  CHECK(without_times(json("wall_time_s")) == json("wall_time_s"));
  CHECK(without_times(json(nullptr)).is_null());
  CHECK(without_times(json::array({json::object({{"wall_time_s", 1}})})) == json::array({json::object()}));
}

TEST_CASE("opt is JSON null for an absent number and the number itself otherwise, zero included") {
  CHECK(opt(std::nullopt).is_null());
  CHECK(opt(0.0).is_number());
  CHECK(opt(0.0).get<double>() == 0.0);
  CHECK(opt(-2.5).get<double>() == -2.5);
  const double awkward = 0.1 + 0.2;
  CHECK(opt(awkward).get<double>() == awkward);  // every digit kept
  CHECK(json::parse(opt(awkward).dump()).get<double>() == awkward);
}
