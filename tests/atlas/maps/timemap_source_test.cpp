// The time-map slices (atlas/maps/timemap_source.h): a map folder read back as the map in memory gives them, what a
// reader refuses, and the slices' series, colour ranges and latitude × longitude grids.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "atlas/maps/map_compute.h"
#include "atlas/maps/map_table.h"
#include "atlas/maps/timemap_source.h"
#include "io/csv.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::atlas;
using cmgatlas::test::input_error_of;

namespace {

// A small map of a spacecraft that is not the paper's: latlong:60 (14 directions) at two angles, no attitude.
MapRun small_map() {
  MapRequest q;
  q.spacecraft.hw_Nms = 0.08;
  q.spacecraft.J_kgm2 << 1.4, 0.1, 0.0, 0.1, 1.1, 0.0, 0.0, 0.0, 0.9;
  q.grid = "latlong:60";
  q.angles_deg = {20.0, 50.0};
  q.with_attitude = false;
  q.threads = 1;
  return compute_map(q);
}

// DIR/map.csv replaced by `csv`, with summary.json's record of it made to match (the reader's own checks then apply).
void rewrite_map(const std::string& dir, const std::string& csv) {
  test::write_file(dir + "/map.csv", csv);
  nlohmann::json j = nlohmann::json::parse(test::read_text(dir + "/summary.json"));
  j["tables"]["map.csv"] = table_record(io::parse_csv(csv, "map.csv").rows.size(), csv);
  test::write_file(dir + "/summary.json", j.dump(2));
}

size_t column(const io::CsvTable& t, const std::string& name) {
  const size_t c = static_cast<size_t>(std::find(t.header.begin(), t.header.end(), name) - t.header.begin());
  REQUIRE(c < t.header.size());
  return c;
}

std::string csv_of(const io::CsvTable& t) {
  std::string out = io::csv_line(t.header);
  for (const auto& row : t.rows) out += io::csv_line(row);
  return out;
}

TimemapSlice slice_of(double angle_deg, const std::vector<double>& approx, const std::vector<double>& optimal = {}) {
  TimemapSlice s;
  s.angle_deg = angle_deg;
  for (size_t i = 0; i < approx.size(); ++i) {
    const Eigen::Vector3d u = Eigen::Vector3d(std::cos(i * 1.0), std::sin(i * 1.0), 0.3).normalized();
    const bool solved = i < optimal.size();
    add_to_slice(s, u, std::nullopt, std::nullopt, approx[i], solved ? std::optional(optimal[i]) : std::nullopt,
                 solved ? std::optional(optimal[i] / approx[i]) : std::nullopt);
  }
  return s;
}

}  // namespace

TEST_CASE("A map folder reads back as the map's own slices: each direction that solved, its T, latitude, longitude") {
  const MapRun run = small_map();
  const std::string dir = test::fresh_dir("timemap_source_unit/map");
  write_map_folder(run, dir, Times::kWithout);
  const std::vector<TimemapSlice> read = read_timemap_slices(dir);
  const DirectionSet& set = run.map.directions;
  REQUIRE(set.directions.size() == 14);  // latlong:60: (180/60 - 1) (360/60) + 2
  REQUIRE(read.size() == 2);
  const std::vector<TimemapSlice> in_memory = timemap_slices(run);
  REQUIRE(in_memory.size() == 2);
  for (size_t a = 0; a < 2; ++a) {
    const TimemapSlice& s = read[a];
    CAPTURE(s.angle_deg);
    CHECK(s.angle_deg == run.map.angles_deg[a]);
    size_t k = 0;
    int failed = 0;
    for (size_t d = 0; d < set.directions.size(); ++d) {
      const ManeuverEstimate& e = run.map.at(a, d).estimate;
      if (e.status != EstimateStatus::kOk) {
        ++failed;
        continue;
      }
      REQUIRE(k < s.approx.values.size());
      CHECK(s.approx.directions[k] == set.directions[d]);  // every digit written and read back
      CHECK(s.approx.values[k] == e.T_s);
      CHECK(s.approx.latitude_deg[k] == set.latitude_deg[d]);
      CHECK(s.approx.longitude_deg[k] == set.longitude_deg[d]);
      ++k;
    }
    CHECK(k == s.approx.values.size());
    CHECK(s.failed == failed);
    CHECK(s.optimal.values.empty());  // an approximate map has no optimal series
    CHECK(s.ratio.values.empty());
    // The map in memory gives the same slices.
    const TimemapSlice& mem = in_memory[a];
    CHECK(mem.approx.directions == s.approx.directions);
    CHECK(mem.approx.values == s.approx.values);
    CHECK(mem.approx.latitude_deg == s.approx.latitude_deg);
  }
}

TEST_CASE("A map.csv with a direction twice at an angle, or a T beyond a time map's radius, is refused by line") {
  const MapRun run = small_map();
  const std::string dir = test::fresh_dir("timemap_source_unit/bad");
  write_map_folder(run, dir, Times::kWithout);
  const std::string path = dir + "/map.csv";
  const io::CsvTable table = io::parse_csv(test::read_text(path), "map.csv");
  REQUIRE(table.rows.size() == 28);
  const std::string angle = table.rows[0][column(table, "angle_deg")];

  // Row 0 (line 2) again at the end (line 30): the same direction index at the same angle.
  io::CsvTable twice = table;
  twice.rows.push_back(table.rows[0]);
  rewrite_map(dir, csv_of(twice));
  const std::string by_index = input_error_of([&] { read_timemap_slices(dir); });
  CHECK(by_index.rfind(path + ":2 and line 30: direction 0 (", 0) == 0);
  CHECK(by_index.find(") twice at " + angle + " deg (a map holds each direction once per angle)") != std::string::npos);

  // The same axis under another index is the same direction too.
  twice.rows.back()[column(table, "direction_index")] = "13";
  io::CsvTable renamed = table;
  renamed.rows.erase(renamed.rows.begin() + 13);  // index 13 at the first angle: now only row 0's copy has it
  renamed.rows.push_back(twice.rows.back());
  rewrite_map(dir, csv_of(renamed));
  const std::string by_axis = input_error_of([&] { read_timemap_slices(dir); });
  CHECK(by_axis.find("twice at " + angle + " deg") != std::string::npos);

  // A T that no time map can draw: row 3 (line 5).
  io::CsvTable huge = table;
  huge.rows[3][column(table, "T_s")] = "1e101";
  rewrite_map(dir, csv_of(huge));
  CHECK(input_error_of([&] { read_timemap_slices(dir); }) ==
        path + ":5 (T_s) = 1e+101: a time map's radius must be in (0, 1e+100]");
  rewrite_map(dir, csv_of(table));
  CHECK(input_error_of([&] { read_timemap_slices(dir); }).empty());
}

TEST_CASE("add_to_slice: the optimal and ratio series only with both values, latitude and longitude only when given") {
  TimemapSlice s;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  add_to_slice(s, x, 0.0, 90.0, 4.0, 3.5, 0.875);
  add_to_slice(s, y, 0.0, 180.0, 5.0, std::nullopt, std::nullopt);
  add_to_slice(s, z, 90.0, 0.0, 6.0, 5.0, std::nullopt);  // a T without its ratio is not a verified solve
  CHECK(s.approx.values == std::vector<double>{4.0, 5.0, 6.0});
  CHECK(s.approx.latitude_deg == std::vector<double>{0.0, 0.0, 90.0});
  CHECK(s.approx.longitude_deg == std::vector<double>{90.0, 180.0, 0.0});
  REQUIRE(s.optimal.values.size() == 1);
  CHECK(s.optimal.values[0] == 3.5);
  CHECK(s.optimal.directions[0] == x);
  CHECK(s.ratio.values == std::vector<double>{0.875});
  CHECK(&timemap_series(s, TimemapKind::kApprox) == &s.approx);
  CHECK(&timemap_series(s, TimemapKind::kOptimal) == &s.optimal);
  CHECK(&timemap_series(s, TimemapKind::kRatio) == &s.ratio);
  TimemapSlice fib;
  add_to_slice(fib, x, std::nullopt, std::nullopt, 4.0, std::nullopt, std::nullopt);
  CHECK(fib.approx.values.size() == 1);
  CHECK(fib.approx.latitude_deg.empty());  // not a latlong map
}

TEST_CASE("select_slice: the first without an angle, the one at the angle, or an error naming the angles there are") {
  const std::vector<TimemapSlice> slices = {slice_of(5.0, {1.0}), slice_of(30.0, {2.0}), slice_of(62.5, {3.0})};
  CHECK(select_slice(slices, std::nullopt).angle_deg == 5.0);
  CHECK(select_slice(slices, 30.0).approx.values[0] == 2.0);
  CHECK(select_slice(slices, std::nextafter(62.5, 100.0)).angle_deg == 62.5);  // a rounding off
  CHECK(input_error_of([&] { select_slice(slices, 45.0); }) ==
        "angle_deg = 45: the map has no such angle; it has 5, 30, 62.5");
  CHECK(input_error_of([&] { select_slice(slices, 30.001); }).rfind("angle_deg = 30.001: ", 0) == 0);
}

TEST_CASE("timemap_range: approximate and optimal share one range over both, the ratio has its own") {
  const TimemapSlice s = slice_of(30.0, {2.0, 3.0, 2.5, 4.0}, {1.5, 2.5, 2.5});
  const ColorRange approx = timemap_range(s, TimemapKind::kApprox), optimal = timemap_range(s, TimemapKind::kOptimal);
  CHECK(approx.lo == 1.5);  // the optimal minimum
  CHECK(approx.hi == 4.0);  // the approximate maximum
  CHECK(optimal.lo == approx.lo);
  CHECK(optimal.hi == approx.hi);
  const ColorRange ratio = timemap_range(s, TimemapKind::kRatio);
  CHECK(ratio.lo == 0.75);  // 1.5 / 2
  CHECK(ratio.hi == 1.0);   // 2.5 / 2.5
  // A constant map: a span around its value, 0.1% of it either way; no values at all: [0, 1].
  const ColorRange flat = timemap_range(slice_of(10.0, {7.0, 7.0, 7.0}), TimemapKind::kApprox);
  CHECK(flat.lo == doctest::Approx(7.0 * (1.0 - 1e-3)).epsilon(1e-12));
  CHECK(flat.hi == doctest::Approx(7.0 * (1.0 + 1e-3)).epsilon(1e-12));
  const ColorRange none = timemap_range(slice_of(10.0, {7.0}), TimemapKind::kRatio);
  CHECK(none.lo == 0.0);
  CHECK(none.hi == 1.0);
}

TEST_CASE("with_finest_approximate takes another approximate series only at the same angle and only a finer one") {
  const std::vector<TimemapSlice> coarse = {slice_of(10.0, {1.0, 2.0}, {0.9}), slice_of(20.0, {3.0, 4.0})};
  const std::vector<TimemapSlice> finer = {slice_of(10.0, {5.0, 6.0, 7.0}), slice_of(20.0, {8.0, 9.0}),
                                           slice_of(30.0, {1.0, 1.0, 1.0, 1.0})};
  const std::vector<TimemapSlice> out = with_finest_approximate(coarse, finer);
  REQUIRE(out.size() == 2);
  CHECK(out[0].approx.values == std::vector<double>{5.0, 6.0, 7.0});
  CHECK(out[0].optimal.values == std::vector<double>{0.9});      // the optimal series stays the slice's
  CHECK(out[1].approx.values == std::vector<double>{3.0, 4.0});  // as many directions: kept
}

TEST_CASE("latlong_grid_csv: a row per latitude, a column per longitude, each pole's value across its row") {
  TimemapSeries s;
  auto put = [&](double lat, double lon, double v) {
    s.directions.push_back(Eigen::Vector3d::UnitX());  // not read by the grid
    s.values.push_back(v), s.latitude_deg.push_back(lat), s.longitude_deg.push_back(lon);
  };
  put(30.0, 240.0, 3.25);
  put(-90.0, 0.0, 1.5);
  put(30.0, 0.0, 3.0);
  put(0.0, 120.0, 2.5);
  put(90.0, 0.0, 9.0);
  put(0.0, 0.0, 2.0);
  put(30.0, 120.0, 0.1 + 0.2);  // 0 deg, 240 deg is missing
  const io::CsvTable t = io::parse_csv(latlong_grid_csv(s), "grid.csv");
  CHECK(t.header == std::vector<std::string>{"latitude_deg\\longitude_deg", "0", "120", "240"});
  REQUIRE(t.rows.size() == 4);
  CHECK(t.rows[0] == std::vector<std::string>{"-90", "1.5", "1.5", "1.5"});
  CHECK(t.rows[1] == std::vector<std::string>{"0", "2", "2.5", ""});
  CHECK(t.rows[2] == std::vector<std::string>{"30", "3", "0.30000000000000004", "3.25"});
  CHECK(t.rows[3] == std::vector<std::string>{"90", "9", "9", "9"});
}
