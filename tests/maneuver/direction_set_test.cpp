#include <cmath>
#include <numbers>
#include <numeric>

#include <doctest/doctest.h>

#include "errors/input_error.h"
#include "maneuver/direction_set.h"

using namespace cmgatlas;

namespace {

// Σ w f(d) should approach the sphere mean of f: 1/3 for z², 1/5 for z⁴.
double weighted_mean(const DirectionSet& s, int power) {
  double m = 0.0;
  for (size_t i = 0; i < s.directions.size(); ++i) m += s.area_weights[i] * std::pow(s.directions[i][2], power);
  return m;
}

}  // namespace

TEST_CASE("latlong:10 has 19 × 36 cells, 614 distinct directions, one per pole") {
  const DirectionSet s = make_direction_set("latlong:10");
  CHECK(s.lat_rows == 19);
  CHECK(s.lon_cols == 36);
  CHECK(s.directions.size() == 17 * 36 + 2);
  CHECK(s.total_cells() == 19 * 36);
  CHECK(s.cells.front() == 36);
  CHECK(s.cells.back() == 36);
  CHECK(s.directions.front()[2] == -1.0);
  CHECK(s.latitude_deg[1] == -80.0);
  CHECK(s.longitude_deg[2] == 10.0);
}

TEST_CASE("Every set has unit directions and area weights that sum to 1 and integrate z², z⁴ on the sphere") {
  for (const char* spec : {"latlong:10", "latlong:5", "fibonacci:2000", "icosphere:4"}) {
    const DirectionSet s = make_direction_set(spec);
    CAPTURE(spec);
    CHECK(std::accumulate(s.area_weights.begin(), s.area_weights.end(), 0.0) == doctest::Approx(1.0).epsilon(1e-12));
    for (const auto& d : s.directions) REQUIRE(d.norm() == doctest::Approx(1.0).epsilon(1e-14));
    CHECK(weighted_mean(s, 2) == doctest::Approx(1.0 / 3.0).epsilon(5e-3));
    CHECK(weighted_mean(s, 4) == doctest::Approx(1.0 / 5.0).epsilon(1e-2));
  }
  CHECK(make_direction_set("icosphere:3").directions.size() == 10 * 64 + 2);
  CHECK(make_direction_set("fibonacci:77").directions.size() == 77);
}

TEST_CASE("Bad grid specs are rejected with the field and the rule") {
  for (const char* spec :
       {"latlong:7", "latlong:0", "latlong:abc", "latlong", "fibonacci:0", "icosphere:9", "hex:3", ""}) {
    CAPTURE(spec);
    try {
      make_direction_set(spec, "--grid");
      FAIL("accepted");
    } catch (const InputError& e) {
      CHECK(std::string(e.what()).find("--grid") == 0);
    }
  }
}

TEST_CASE("Direction counts and map memory without building the set") {
  for (const char* spec : {"latlong:1", "latlong:10", "latlong:45", "latlong:90", "latlong:180", "fibonacci:1",
                           "fibonacci:1234", "icosphere:0", "icosphere:1", "icosphere:5"}) {
    CAPTURE(spec);
    CHECK(direction_count(spec) == make_direction_set(spec).directions.size());
  }
  CHECK(direction_count("fibonacci:10000000") == 10'000'000);
  CHECK(direction_count("icosphere:7") == 163'842);
  CHECK_THROWS_AS(direction_count("latlong:7", "--grid"), InputError);
  // The fibonacci:10000000 with 4 angles: 40 million cells, about 26 GB; refused naming the limit it exceeds.
  const double need = map_memory_bytes(10'000'000, 4, false);
  CHECK(need > 24e9);
  CHECK(map_memory_bytes(1000, 4, true) > map_memory_bytes(1000, 4, false));
  try {
    validate_map_memory("fibonacci:10000000", 4, false, 3e9, "RLIMIT_AS of 3 GB", "--grid");
    FAIL("accepted");
  } catch (const InputError& e) {
    const std::string m = e.what();
    CHECK(m.rfind("--grid = \"fibonacci:10000000\": ", 0) == 0);
    CHECK(m.find("3 GB this machine has (RLIMIT_AS of 3 GB)") != std::string::npos);
  }
  CHECK_NOTHROW(validate_map_memory("fibonacci:10000000", 4, false, need, "MemAvailable", "--grid"));
  CHECK_NOTHROW(validate_map_memory("latlong:10", 4, true, 1e9, "MemAvailable", "--grid"));
}
