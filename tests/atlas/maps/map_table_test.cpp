#include <numbers>

#include <doctest/doctest.h>

#include "atlas/maps/map_table.h"
#include "errors/input_error.h"
#include "maneuver/maneuver_map.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::atlas;

namespace {

ManeuverMap small_map() {
  MapOptions o;
  o.threads = 1;
  return maneuver_time_map(test::table2_spacecraft(), make_direction_set("latlong:45", "grid"), {10.0, 60.0}, o);
}

std::string rejection(const std::string& text) {
  return test::input_error_of([&] { parse_map_table(text, "map.csv"); });
}

}  // namespace

TEST_CASE("A map table reads back to the values written, digit for digit") {
  const ManeuverMap map = small_map();
  OptimalRun run;
  run.options.final_gimbals = FinalGimbals::kInitial;
  run.cells.resize(map.entries.size());
  run.cells[1] =
      OptimalCell{OptimalStatus::kOk,
                  "converged",
                  3.25,
                  3.5,
                  0.93,
                  12,
                  30,
                  3,
                  1,
                  0.4,
                  1e-6,
                  2e-9,
                  3e-9,
                  4e-9,
                  64,
                  1,
                  "approximate x1 (32): final attitude error 0.02 deg > 0.01; refined from 32 (64): verified",
                  {}};
  run.cells[2] = OptimalCell{OptimalStatus::kFailed,
                             "no start converged, twice",
                             0,
                             0,
                             0,
                             0,
                             0,
                             0,
                             -1,
                             0,
                             0,
                             0,
                             0,
                             0,
                             0,
                             0,
                             "approximate x1 (20): not converged",
                             {}};
  run.cells[3] = OptimalCell{};  // a cell that its worker left: failed, with the lost worker
  run.cells[3]->lost_worker = LostWorker{LostWorker::End::kSignal, 9};
  run.cells[3]->solver_status = lost_worker_status(*run.cells[3]->lost_worker);
  const std::string text = map_csv(map, &run);
  const MapTable t = parse_map_table(text, "map.csv");
  REQUIRE(t.rows.size() == map.entries.size());
  CHECK(t.has_optimal_columns);
  CHECK(t.final_gimbals == FinalGimbals::kInitial);
  for (size_t i = 0; i < t.rows.size(); ++i) {
    const MapEntry& e = map.entries[i];
    CHECK(t.rows[i].entry.estimate.T_s == e.estimate.T_s);
    CHECK(t.rows[i].entry.estimate.theta_c_rad == e.estimate.theta_c_rad);
    CHECK(t.rows[i].axis == map.directions.directions[t.rows[i].direction_index]);
  }
  REQUIRE(t.rows[1].optimal.has_value());
  CHECK(t.rows[1].optimal->T_s == 3.25);
  CHECK(t.rows[1].optimal->max_defect == 3e-9);
  CHECK(t.rows[1].optimal->segments == 64);
  CHECK(t.rows[1].optimal->refinements == 1);
  CHECK(t.rows[1].optimal->start_outcomes == run.cells[1]->start_outcomes);  // quoted: commas and semicolons
  REQUIRE(t.rows[2].optimal.has_value());
  CHECK(t.rows[2].optimal->status == OptimalStatus::kFailed);
  CHECK(t.rows[2].optimal->solver_status == "no start converged, twice");  // quoted: it has a comma
  CHECK_FALSE(t.rows[2].optimal->lost_worker.has_value());
  REQUIRE(t.rows[3].optimal.has_value());
  CHECK(t.rows[3].optimal->lost_worker == LostWorker{LostWorker::End::kSignal, 9});
  CHECK_FALSE(t.rows[0].optimal.has_value());
  // A map rebuilt from what was read (as merge does) writes the same text.
  ManeuverMap again = map;
  OptimalRun run_again = run;
  for (size_t i = 0; i < t.rows.size(); ++i) {
    again.entries[i] = t.rows[i].entry;
    run_again.cells[i] = t.rows[i].optimal;
  }
  CHECK(map_csv(again, &run_again) == text);
}

TEST_CASE("A map table that is not one, or breaks a rule, is named by line and column") {
  const std::string text = map_csv(small_map());
  CHECK(rejection("a,b\n1,2\n").find("map.csv:1:1: column \"a\", expected \"direction_index\"") == 0);
  CHECK(rejection(text.substr(0, text.find('\n') + 1)) == "map.csv:2: the map has no rows");
  std::string bad = text;
  bad.replace(bad.find("\n0,") + 1, 1, "-1");
  CHECK(rejection(bad) == "map.csv:2:1 (direction_index) = -1: must be in [0, 100000000]");
  bad = text;
  bad.replace(bad.find(",paper,ok,"), 10, ",paper,maybe,");
  CHECK(rejection(bad) == "map.csv:2:11 (status) = \"maybe\": must be one of ok, infeasible");
  bad = text;
  const size_t axis = bad.find('\n') + 3;  // row 2's axis_x (direction 0 is a pole: 0)
  bad.replace(axis, 1, "2");
  CHECK(rejection(bad) == "map.csv:2:2 (axis_x): the axis is not a unit vector");
}

TEST_CASE("A map row marked ok with no time (T_s = 0) is refused: it would mesh to a point") {
  std::string text = map_csv(small_map());
  const size_t row2 = text.find('\n') + 1;
  size_t pos = row2;
  for (int i = 0; i < 11; ++i) pos = text.find(',', pos) + 1;  // T_s, column 12
  text.replace(pos, text.find(',', pos) - pos, "0");
  CHECK(rejection(text) == "map.csv:2:12 (T_s) = 0: an ok row needs T_s > 0");
}
