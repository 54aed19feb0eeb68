// The stage cache's encoding of the typed results: what is decoded is what was computed, to the bit.

#include <cmath>
#include <cstring>
#include <limits>

#include <doctest/doctest.h>

#include "atlas/maps/map_compute.h"
#include "atlas/maps/map_table.h"
#include "atlas/runner/result_codec.h"
#include "atlas/stages/modification.h"
#include "atlas/stages/simulation.h"
#include "config/scenario.h"
#include "errors/input_error.h"
#include "maneuver/direction_set.h"

using namespace cmgatlas;
using namespace cmgatlas::atlas;

namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

}  // namespace

TEST_CASE("A map run decodes to the same map, every double to the bit, NaN and absent values kept") {
  Scenario s = builtin_scenario("table2");
  s.spacecraft.hw_Nms = 0.07;
  s.spacecraft.J_kgm2(0, 1) = s.spacecraft.J_kgm2(1, 0) = 0.05;
  MapRequest q = map_request(s);
  q.grid = "fibonacci:12";
  q.angles_deg = {10.0, 170.0};
  q.with_attitude = true;
  MapRun run = compute_map(q);
  REQUIRE(run.map.entries.size() == 24);
  // An optimal part by hand, with the values a failed or odd solve leaves.
  run.optimal = OptimalRun{};
  run.optimal->options.final_gimbals = FinalGimbals::kInitial;
  run.optimal->cells.resize(run.map.entries.size());
  run.optimal->cells[3] = OptimalCell{};
  run.optimal->cells[3]->T_s = std::numeric_limits<double>::quiet_NaN();
  run.optimal->cells[3]->solver_status = "worker_lost_signal_11";
  run.optimal->cells[3]->lost_worker = LostWorker{LostWorker::End::kSignal, 11};
  run.optimal->cells[5] = OptimalCell{};
  run.optimal->cells[5]->ratio = 0.1 + 0.2;  // not a short decimal
  const std::string bytes = encode_result(run);
  const MapRun back = decode_map_run(bytes);
  CHECK(encode_result(back) == bytes);
  CHECK(back.map.directions.spec == "fibonacci:12");
  CHECK(back.map.directions.directions == run.map.directions.directions);
  for (size_t e = 0; e < run.map.entries.size(); ++e) {
    CHECK(same_bits(back.map.entries[e].estimate.T_s, run.map.entries[e].estimate.T_s));
    CHECK(back.map.entries[e].final_attitude_error_rad.has_value() ==
          run.map.entries[e].final_attitude_error_rad.has_value());
  }
  CHECK(std::isnan(back.optimal->cells[3]->T_s));
  CHECK(back.optimal->cells[3]->solver_status == "worker_lost_signal_11");
  CHECK(back.optimal->cells[3]->lost_worker == LostWorker{LostWorker::End::kSignal, 11});
  CHECK_FALSE(back.optimal->cells[5]->lost_worker.has_value());
  CHECK(same_bits(back.optimal->cells[5]->ratio, 0.1 + 0.2));
  CHECK_FALSE(back.optimal->cells[0].has_value());
  CHECK(back.optimal->options.final_gimbals == FinalGimbals::kInitial);
  CHECK(back.spacecraft.J_kgm2 == run.spacecraft.J_kgm2);
  CHECK(map_summary(back, Times::kWith) == map_summary(run, Times::kWith));
}

TEST_CASE("The modification and the simulation decode to the same results, their scenario given back") {
  Scenario s = builtin_scenario("table5");
  s.maneuver.axis = Eigen::Vector3d(0.0, 1.0, 1.0);
  s.maneuver.angle_deg = 25.0;
  s.control.kp_Nm = 3.0;
  const ModificationRun m = run_modification(s, 24);
  const std::string mb = encode_result(m);
  const ModificationRun m2 = decode_modification_run(mb, s);
  CHECK(encode_result(m2) == mb);
  CHECK(modification_json(m2) == modification_json(m));
  CHECK(trajectory_csv(m2.modified) == trajectory_csv(m.modified));
  CHECK(m2.result.trajectory.theta_rad == m.result.trajectory.theta_rad);
  const SimulationRun sim = run_simulation(s, &m);
  const std::string sb = encode_result(sim);
  const SimulationRun sim2 = decode_simulation_run(sb, s);
  CHECK(encode_result(sim2) == sb);
  CHECK(simulation_json(sim2) == simulation_json(sim));
  CHECK(simulation_csv(sim2.result.samples) == simulation_csv(sim.result.samples));
  CHECK(sim2.scenario.control.kp_Nm == 3.0);
  // Bytes that are not a result are an error that says so, never a result.
  CHECK_THROWS_WITH_AS(decode_simulation_run(sb.substr(0, sb.size() / 2), s), doctest::Contains("not a cached result"),
                       std::runtime_error);
  CHECK_THROWS_AS(decode_map_run(mb), std::runtime_error);  // a modification is not a map
}

TEST_CASE("A worker's record of an eigen-axis cell gives back its free-path cell, outcomes with spaces included") {
  OptimalCell c;
  c.status = OptimalStatus::kOk;
  c.solver_status = "converged";
  c.T_s = 10.932353492337313;
  c.ratio = 0.1 + 0.2;
  c.start_outcomes = "free path approximate x1 (28): verified at T = 11.07 s; eigenaxis continuation (28): verified";
  OptimalCell f;
  f.status = OptimalStatus::kOk;
  f.T_s = 10.9 + 1e-12;
  f.segments = 56;
  f.start_outcomes = "approximate x1 (28): verified; from the eigen-axis solution (28): verified at T = 10.9 s";
  c.free_path.push_back(f);
  const OptimalCell back = deserialize_cell(serialize_cell(c));
  CHECK(back.start_outcomes == c.start_outcomes);
  CHECK(same_bits(back.ratio, c.ratio));
  REQUIRE(back.free_path.size() == 1);
  CHECK(same_bits(back.free_path[0].T_s, f.T_s));
  CHECK(back.free_path[0].segments == 56);
  CHECK(back.free_path[0].start_outcomes == f.start_outcomes);
  c.free_path.clear();
  c.start_outcomes.clear();  // nothing after the fields
  const OptimalCell plain = deserialize_cell(serialize_cell(c));
  CHECK(plain.free_path.empty());
  CHECK(plain.start_outcomes.empty());
  CHECK_THROWS(deserialize_cell("0 - 1 2"));
  // A nested cell whose outcomes' length runs past the line, or is negative.
  c.free_path.push_back(f);
  const std::string record = serialize_cell(c);
  const std::string length = " " + std::to_string(f.start_outcomes.size()) + " ";
  const size_t at = record.rfind(length);
  REQUIRE(at != std::string::npos);
  for (const char* bad : {" 100000 ", " -3 "}) {
    std::string broken = record;
    broken.replace(at, length.size(), bad);
    CHECK_THROWS(deserialize_cell(broken));
  }
}

TEST_CASE("A free-path map adopts the eigen-axis map's free-path solve only where it verified a shorter T") {
  Scenario s = builtin_scenario("table2");
  s.spacecraft.hw_Nms = 0.05;
  MapRequest q = map_request(s);
  q.grid = "latlong:30";
  q.angles_deg = {10.0, 40.0};
  q.with_attitude = false;
  MapRun free_map = compute_map(q);
  q.grid = "latlong:90";  // the eigen-axis grid: part of the free path's, with its own direction indices
  q.angles_deg = {40.0, 25.0};
  MapRun eigen_map = compute_map(q);
  const auto& fd = free_map.map.directions.directions;
  const auto& ed = eigen_map.map.directions.directions;
  auto free_index = [&](size_t de) {
    for (size_t d = 0; d < fd.size(); ++d)
      if (same_direction(fd[d], ed[de])) return d;
    FAIL("not on the free grid");
    return size_t{0};
  };
  free_map.optimal = OptimalRun{};
  free_map.optimal->cells.assign(free_map.map.entries.size(), std::nullopt);
  for (auto& c : free_map.optimal->cells) {
    c = OptimalCell{};
    c->status = OptimalStatus::kOk;
    c->T_s = 5.0;
    c->start_outcomes = "approximate x1 (28): verified; seed (28): verified";
  }
  eigen_map.optimal = OptimalRun{};
  eigen_map.optimal->cells.assign(eigen_map.map.entries.size(), std::nullopt);
  REQUIRE(ed.size() >= 4);
  auto with_free_path = [](double T, OptimalStatus status) {
    OptimalCell e;
    e.status = OptimalStatus::kOk;
    e.T_s = 5.5;
    OptimalCell f;
    f.status = status;
    f.T_s = T;
    f.best_start = 1;
    f.start_outcomes = "approximate x1 (28): verified; from the eigen-axis solution (28): verified";
    e.free_path.push_back(f);
    return e;
  };
  // At 40° (the eigen map's angle 0, the free map's angle 1): shorter and verified, equal, longer, shorter but
  // unverified. At 25°, not an angle of the free map: never adopted.
  eigen_map.optimal->cells[0 * ed.size() + 0] = with_free_path(4.5, OptimalStatus::kOk);
  eigen_map.optimal->cells[0 * ed.size() + 1] = with_free_path(5.0, OptimalStatus::kOk);
  eigen_map.optimal->cells[0 * ed.size() + 2] = with_free_path(5.2, OptimalStatus::kOk);
  eigen_map.optimal->cells[0 * ed.size() + 3] = with_free_path(4.0, OptimalStatus::kUnverified);
  eigen_map.optimal->cells[1 * ed.size() + 0] = with_free_path(1.0, OptimalStatus::kOk);
  // A free cell that did not verify takes a verified free path even when it is longer.
  free_map.optimal->cells[1 * fd.size() + free_index(2)]->status = OptimalStatus::kUnverified;
  CHECK(adopt_free_paths(free_map, eigen_map) == 2);
  const auto& cells = free_map.optimal->cells;
  CHECK(cells[1 * fd.size() + free_index(0)]->T_s == 4.5);
  CHECK(cells[1 * fd.size() + free_index(0)]->best_start == 3);  // past the free map's own two outcomes
  CHECK(cells[1 * fd.size() + free_index(0)]->start_outcomes.find("eigen-axis map") != std::string::npos);
  CHECK(cells[1 * fd.size() + free_index(1)]->T_s == 5.0);
  CHECK(cells[1 * fd.size() + free_index(2)]->T_s == 5.2);
  CHECK(cells[1 * fd.size() + free_index(2)]->status == OptimalStatus::kOk);
  CHECK(cells[1 * fd.size() + free_index(3)]->T_s == 5.0);
  for (size_t d = 0; d < fd.size(); ++d) CHECK(cells[0 * fd.size() + d]->T_s == 5.0);  // 10°: the eigen map has none
  CHECK(adopted_free_path(*cells[1 * fd.size() + free_index(0)]));
  CHECK(adopted_free_path(*cells[1 * fd.size() + free_index(2)]));
  CHECK_FALSE(adopted_free_path(*cells[1 * fd.size() + free_index(1)]));
  // Read back from map.csv and from the cache's bytes, the adopted cells are told apart as before.
  const MapTable t = parse_map_table(map_csv(free_map.map, &*free_map.optimal, Times::kWithout), "map.csv");
  const MapRun decoded = decode_map_run(encode_result(free_map));
  REQUIRE(t.rows.size() == cells.size());
  int adopted = 0;
  for (size_t e = 0; e < cells.size(); ++e) {
    CAPTURE(e);
    CHECK(t.rows[e].optimal->source == cells[e]->source);
    CHECK(decoded.optimal->cells[e]->source == cells[e]->source);
    adopted += adopted_free_path(*t.rows[e].optimal);
  }
  CHECK(adopted == 2);
}

TEST_CASE("A lost worker's solver status names how it ended, and reads back to it") {
  using End = LostWorker::End;
  CHECK(lost_worker_status({End::kSignal, 11}) == "worker_lost_signal_11");
  CHECK(lost_worker_status({End::kExit, 3}) == "worker_lost_exit_3");
  CHECK(lost_worker_status({}) == "worker_lost");
  for (const LostWorker& w : {LostWorker{End::kSignal, 11}, LostWorker{End::kExit, 3}, LostWorker{}})
    CHECK(parse_lost_worker(lost_worker_status(w)) == w);
  CHECK(describe_lost_worker({End::kSignal, 11}).rfind("killed by signal 11 (", 0) == 0);
  CHECK(describe_lost_worker({End::kExit, 3}) == "exited with status 3");
  CHECK(describe_lost_worker({}) == "ended before its solves");
  // Any other solver status is no lost worker, nor is a tag without its code.
  for (const char* other : {"converged", "no start converged", "worker_lost_signal_", "worker_lost_exit_x",
                            "worker_lost_signal_11 ", "worker_lostx", ""})
    CHECK_FALSE(parse_lost_worker(other).has_value());
}

TEST_CASE("map.csv carries an eigen-axis cell's free-path solve exactly, and a table from before it still reads") {
  Scenario s = builtin_scenario("table2");
  s.spacecraft.hw_Nms = 0.05;
  MapRequest q = map_request(s);
  q.grid = "fibonacci:6";
  q.angles_deg = {20.0};
  q.with_attitude = false;
  MapRun run = compute_map(q);
  run.optimal = OptimalRun{};
  run.optimal->options.path = PathConstraint::kEigenaxis;
  run.optimal->cells.assign(run.map.entries.size(), std::nullopt);
  OptimalCell e;
  e.status = OptimalStatus::kOk;
  e.T_s = 7.25;
  e.start_outcomes = "free path approximate x1 (28): verified at T = 7.5 s; eigenaxis continuation (28): verified";
  OptimalCell f;
  f.status = OptimalStatus::kOk;
  f.T_s = 7.0 + 1e-13;  // not a short decimal
  f.final_attitude_error_rad = 1.1e-5;
  f.wall_time_s = 3.5;
  f.start_outcomes = "approximate x1 (28): verified at T = 7.5 s; from the eigen-axis solution (28): verified";
  e.free_path.push_back(f);
  run.optimal->cells[1] = e;
  run.optimal->cells[2] = e;
  run.optimal->cells[2]->free_path.clear();  // a cell whose solve kept no free path
  const std::string csv = map_csv(run.map, &*run.optimal, Times::kWithout);
  const MapTable t = parse_map_table(csv, "map.csv");
  REQUIRE(t.rows.size() == 6);
  REQUIRE(t.rows[1].optimal);
  REQUIRE(t.rows[1].optimal->free_path.size() == 1);
  const OptimalCell& back = t.rows[1].optimal->free_path.front();
  CHECK(same_bits(back.T_s, f.T_s));
  CHECK(same_bits(back.final_attitude_error_rad, f.final_attitude_error_rad));
  CHECK(back.start_outcomes == f.start_outcomes);
  CHECK(back.wall_time_s == 0.0);  // without times, as the table's own wall-time fields: the same bytes every run
  CHECK(parse_map_table(map_csv(run.map, &*run.optimal, Times::kWith), "map.csv")
            .rows[1]
            .optimal->free_path.front()
            .wall_time_s == 3.5);
  CHECK(t.rows[2].optimal->free_path.empty());
  CHECK(!t.rows[0].optimal);  // not computed
  // Without the three free-path columns (a table written before them): the same rows, no free-path cells.
  std::string legacy;
  for (size_t at = 0; at < csv.size();) {
    const size_t nl = csv.find('\n', at);
    std::string line = csv.substr(at, nl - at);
    for (int c = 0; c < 3; ++c) line.erase(line.rfind(','));
    legacy += line + "\n";
    at = nl + 1;
  }
  const MapTable old = parse_map_table(legacy, "old/map.csv");
  REQUIRE(old.rows.size() == 6);
  CHECK(old.rows[1].optimal->free_path.empty());
  CHECK(old.rows[1].optimal->T_s == 7.25);
  // A record that does not parse is named by its place.
  std::string bad = csv;
  OptimalCell f_without_time = f;
  f_without_time.wall_time_s = 0.0;
  const size_t at = bad.find(serialize_cell(f_without_time));
  REQUIRE(at != std::string::npos);
  bad.replace(at, 6, "broken");
  CHECK_THROWS_WITH_AS(parse_map_table(bad, "map.csv"), doctest::Contains("optimal_free_path_record"), InputError);
}
