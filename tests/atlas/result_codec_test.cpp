// The stage cache's encoding of the typed results: what is decoded is what was computed, to the bit.

#include <cmath>
#include <cstring>
#include <limits>

#include <doctest/doctest.h>

#include "atlas/maps.h"
#include "atlas/modification.h"
#include "atlas/result_codec.h"
#include "atlas/simulation.h"
#include "config/scenario.h"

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
