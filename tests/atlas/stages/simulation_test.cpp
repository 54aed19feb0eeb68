#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "atlas/stages/simulation.h"
#include "config/scenario.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::atlas;

TEST_CASE("control.reference reads into its enum, any other word is refused with the config's message") {
  for (ControlReference r : {ControlReference::kModified, ControlReference::kApproximate})
    CHECK(parse_control_reference(to_string(r), "control.reference") == r);
  CHECK(to_string(ControlReference::kModified) == "modified");
  CHECK(to_string(ControlReference::kApproximate) == "approximate");
  CHECK(test::input_error_of([] { parse_control_reference("optimal", "control.reference"); }) ==
        "control.reference = \"optimal\": must be \"modified\" or \"approximate\"");
}

TEST_CASE("The simulation tracks the reference that control.reference names") {
  Scenario s = builtin_scenario("table5");
  s.maneuver.angle_deg = 10.0;
  s.control.settle_time_s = 1.0;
  s.control.reference = "approximate";
  const SimulationRun approximate = run_simulation(s);
  CHECK(approximate.reference_note == "approximate");
  s.control.reference = "modified";
  const SimulationRun modified = run_simulation(s);
  CHECK(modified.reference_note.rfind("modified (", 0) == 0);
  // Two references of different lengths: the modified one keeps T_approx or raises it, never shortens it.
  CHECK(modified.reference_duration_s >= approximate.reference_duration_s * (1.0 - 1e-9));
  CHECK(simulation_json(modified)["reference"] == "modified");
}

TEST_CASE("validate(SimulationRequest) names sample_s, 0 included: in a request it is no default") {
  SimulationRequest q;
  q.scenario = builtin_scenario("table5");
  CHECK(test::input_error_of([&] { validate(q); }) == "");  // none: the default interval
  for (double ok : {1e-3, 0.01, 1.0, 1e4}) {
    q.sample_s = ok;
    CHECK(test::input_error_of([&] { validate(q); }) == "");
  }
  q.sample_s = 0.0;
  CHECK(test::input_error_of([&] { validate(q); }) == "sample_s = 0.0: must be in [1e-3, 1e4]");
  q.sample_s = 5e-4;
  CHECK(test::input_error_of([&] { validate(q); }) == "sample_s = 5e-04: must be in [1e-3, 1e4]");
  q.sample_s = 2e4;
  CHECK(test::input_error_of([&] { validate(q); }) == "sample_s = 20000.0: must be in [1e-3, 1e4]");
}

TEST_CASE("run_simulation(request) refuses a bad sample_s before its folder, and writes the JSON it returns") {
  const std::filesystem::path out = std::filesystem::path(CMGATLAS_TEST_TMP) / "simulation_unit" / "request";
  std::filesystem::remove_all(out);
  SimulationRequest q;
  q.scenario = builtin_scenario("table5");
  q.scenario.maneuver.angle_deg = 10.0;
  q.scenario.control.settle_time_s = 1.0;
  q.scenario.control.reference = "approximate";
  q.out = out;
  q.sample_s = 0.0;
  CHECK(test::input_error_of([&] { run_simulation(q); }).rfind("sample_s = 0.0", 0) == 0);
  CHECK_FALSE(std::filesystem::exists(out));
  q.sample_s = 0.05;
  const SimulationOutput o = run_simulation(q);
  CHECK(o.failure == simulation_failure(o.run));
  CHECK(o.json["sample_interval_s"].get<double>() == doctest::Approx(0.05).epsilon(1e-12));
  CHECK(nlohmann::json::parse(test::read_text((out / "simulation.json").string())) == o.json);
  // simulation.csv: a header and one row per sample.
  const std::string csv = test::read_text((out / "simulation.csv").string());
  CHECK(static_cast<size_t>(std::count(csv.begin(), csv.end(), '\n')) == o.run.result.samples.size() + 1);
}

namespace {

// A sample of n CMGs with values that tell the columns apart: θ_i = i + 0.25, rate_cmd_i = -i, rate_i = i / 8.
ControlSample numbered_sample(int n, double t) {
  ControlSample c;
  c.t_s = t;
  c.theta_rad.resize(n), c.rate_cmd_rad_s.resize(n), c.rate_rad_s.resize(n);
  for (int i = 0; i < n; ++i) c.theta_rad[i] = i + 0.25, c.rate_cmd_rad_s[i] = -i, c.rate_rad_s[i] = i / 8.0;
  c.q = Quaternion(0.1, 0.2, 0.3, 0.9).normalized();
  c.q_ref = Quaternion(0, 0, 0, 1);
  c.error_deg = 0.5;
  c.omega_rad_s = Eigen::Vector3d(1e-3, -2e-3, 3e-3);
  c.omega_ref_rad_s = Eigen::Vector3d::Zero();
  c.det_AAT = 0.125;
  return c;
}

}  // namespace

TEST_CASE("simulation.csv has one θ, commanded and applied rate column per CMG, and reads back for 3 to 8 CMGs") {
  // For 4 CMGs the header is the one the table has always had.
  const std::string csv4 = simulation_csv({numbered_sample(4, 0.0)});
  CHECK(csv4.substr(0, csv4.find('\n')) ==
        "t_s,theta1_rad,theta2_rad,theta3_rad,theta4_rad,rate_cmd1_rad_s,rate_cmd2_rad_s,rate_cmd3_rad_s,"
        "rate_cmd4_rad_s,rate1_rad_s,rate2_rad_s,rate3_rad_s,rate4_rad_s,q1,q2,q3,q4,q_ref1,q_ref2,q_ref3,q_ref4,"
        "error_deg,omega1_rad_s,omega2_rad_s,omega3_rad_s,omega_ref1_rad_s,omega_ref2_rad_s,omega_ref3_rad_s,det_AAT");
  for (int n : {3, 4, 6, 8}) {
    CAPTURE(n);
    const std::vector<ControlSample> samples = {numbered_sample(n, 0.0), numbered_sample(n, 0.01)};
    const std::string csv = simulation_csv(samples);
    CHECK(csv.find("theta" + std::to_string(n) + "_rad,rate_cmd1_rad_s") != std::string::npos);
    CHECK(csv.find("theta" + std::to_string(n + 1) + "_rad") == std::string::npos);
    const std::vector<ControlSample> back =
        read_simulation_csv(test::write_file(test::fresh_path("simulation_unit/n.csv"), csv));
    REQUIRE(back.size() == 2);
    CHECK(back[1].t_s == 0.01);
    CHECK(back[1].theta_rad == samples[1].theta_rad);
    CHECK(back[1].rate_cmd_rad_s == samples[1].rate_cmd_rad_s);
    CHECK(back[1].rate_rad_s == samples[1].rate_rad_s);
    CHECK(back[1].q == samples[1].q);
    CHECK(back[1].omega_rad_s == samples[1].omega_rad_s);
    CHECK(back[1].det_AAT == 0.125);
  }
  // Fewer than 3 gimbals, or a missing column of one of them, is refused naming the column.
  std::string two = simulation_csv({numbered_sample(3, 0.0)});
  two.replace(two.find("theta3_rad"), 10, "theta9_rad");
  const std::string path = test::write_file(test::fresh_path("simulation_unit/two.csv"), two);
  CHECK(test::input_error_of([&] { read_simulation_csv(path); }) ==
        path + ":1: column \"theta3_rad\" is missing from the header (one per CMG, 3 to 8 of them)");
  std::string no_rate = simulation_csv({numbered_sample(5, 0.0)});
  no_rate.replace(no_rate.find("rate_cmd5_rad_s"), 15, "rate_cmdX_rad_s");
  const std::string path5 = test::write_file(test::fresh_path("simulation_unit/no_rate.csv"), no_rate);
  CHECK(test::input_error_of([&] { read_simulation_csv(path5); }) ==
        path5 + ":1: column \"rate_cmd5_rad_s\" is missing from the header");
}

TEST_CASE("θ0 or the coast state with det(AAᵀ) below 1e-6 is warned about, naming the state and the value") {
  Spacecraft sc = test::table2_spacecraft();
  ManeuverEstimate e;                                   // not kOk: θ0 alone is checked
  CHECK(singular_state_warnings(sc, e, 0.05).empty());  // the roof's θ0 of Table 2: det(AAᵀ) = 0.75
  // The 4-CMG pyramid at 54.74° with the same θ0, as the README's scenario has it: det(AAᵀ) = 2.3e-8.
  sc.array = CmgArray::pyramid(54.74 * std::numbers::pi / 180.0);
  std::vector<SingularStateWarning> w = singular_state_warnings(sc, e, 0.05);
  REQUIRE(w.size() == 1);
  CHECK(w[0].state == GimbalState::kInitial);
  CHECK(w[0].det_AAT == doctest::Approx(2.348e-8).epsilon(1e-3));
  CHECK(w[0].message ==
        "warning: θ0 is singular: det(AAᵀ) = 2.3e-08 < 1e-06; the steering law of Eq. 54 starts on "
        "the singularity robust floor");
  // A floor below det(AAᵀ) (control.epsilon = 1e-9): singular still, but the law is not on its floor.
  CHECK(singular_state_warnings(sc, e, 1e-9).at(0).message == "warning: θ0 is singular: det(AAᵀ) = 2.3e-08 < 1e-06");
  // A coast state on the roof's singular family θ3 = π - θ1, θ4 = π - θ2 (Eq. 25), θ0 regular.
  sc.array = CmgArray::roof();
  e.status = EstimateStatus::kOk;
  e.theta_c_rad = Vector4d(0.3, 0.4, std::numbers::pi - 0.3, std::numbers::pi - 0.4);
  w = singular_state_warnings(sc, e, 0.05);
  REQUIRE(w.size() == 1);
  CHECK(w[0].state == GimbalState::kCoast);
  CHECK(std::abs(w[0].det_AAT) < 1e-12);
  CHECK(w[0].message.rfind("warning: the coast state θ_c is singular: det(AAᵀ) = ", 0) == 0);
  CHECK(w[0].message.find("coasts on the singularity robust floor") != std::string::npos);
  const nlohmann::json j = singular_state_json(w);
  CHECK(j.at(0).at("state") == "theta_c");
  CHECK(j.at(0).at("threshold") == 1e-6);
  CHECK(j.at(0).at("message") == w[0].message);
  // Another array's regular θ0: a 6-CMG standard pyramid at θ = 0 has det(AAᵀ) = 4.0.
  std::vector<Eigen::Vector3d> g, a;
  for (int i = 0; i < 6; ++i) {
    const double psi = std::numbers::pi * i / 3, b = 54.74 * std::numbers::pi / 180.0;
    const Eigen::Vector3d r(std::cos(psi), std::sin(psi), 0.0);
    g.push_back(std::sin(b) * r + std::cos(b) * Eigen::Vector3d::UnitZ()),
        a.push_back(Eigen::Vector3d::UnitZ().cross(r));
  }
  sc.array = CmgArray::custom(g, a, "array");
  sc.theta0_rad = GimbalVector::Zero(6);
  e.status = EstimateStatus::kInfeasible;
  CHECK(singular_state_warnings(sc, e, 0.05).empty());
}

TEST_CASE("A simulation from a singular θ0 carries the warning into simulation.json, a regular one has no key") {
  Scenario s = scenario_from_toml("[array]\nkind = \"pyramid\"\nskew_deg = 54.74\n", "pyramid.toml");
  s.maneuver.angle_deg = 10.0;
  s.control.settle_time_s = 0.5;
  s.control.reference = "approximate";
  const SimulationRun run = run_simulation(s);
  REQUIRE(run.warnings.size() >= 1);
  CHECK(run.warnings[0].state == GimbalState::kInitial);
  // The run's own first det(AAᵀ) is θ0's.
  CHECK(run.warnings[0].det_AAT == doctest::Approx(run.result.samples.front().det_AAT).epsilon(1e-12));
  const nlohmann::json j = simulation_json(run);
  CHECK(j.at("warnings") == singular_state_json(run.warnings));
  Scenario roof = builtin_scenario("table5");
  roof.maneuver.angle_deg = 10.0;
  roof.control.settle_time_s = 0.5;
  roof.control.reference = "approximate";
  const SimulationRun regular = run_simulation(roof);
  CHECK(regular.warnings.empty());
  CHECK_FALSE(simulation_json(regular).contains("warnings"));
}

TEST_CASE("The modification and the simulation reach the target for a 6-, a 3- and a mixed-skew 4-CMG array") {
  // Another spacecraft than the paper's; θ0 a rest state of each array (for CMG 1 failed: the nearest to
  // [0, 0, 120, 300]°, as the config's message gives it).
  const std::string spacecraft =
      "[spacecraft]\nJ_kgm2 = [[1.4, 0.1, 0.05], [0.1, 1.1, 0.0], [0.05, 0.0, 0.9]]\nhw_Nms = 0.02\n";
  const std::string maneuver = "[maneuver]\naxis = [0.3, -0.5, 0.8]\nangle_deg = 20\n";
  const std::pair<int, std::string> arrays[] = {
      {6, "theta0_deg = [0, 0, 0, 0, 0, 0]\n[array]\nkind = \"pyramid\"\nskew_deg = 54.74\ncount = 6\n"},
      {3,
       "theta0_deg = [0.0, -0.0040319080837038866, 119.99328015322934, -59.998655375384686]\n[array]\n"
       "kind = \"pyramid\"\nskew_deg = 54.74\nfailed = [1]\n"},
      {4, "theta0_deg = [0, 0, 0, 0]\n[array]\nkind = \"pyramid\"\nskew_deg = [50, 55, 60, 65]\n"}};
  for (const auto& [n, array_toml] : arrays) {
    const std::string array = array_toml;  // not the binding: clang 14 refuses one in CAPTURE (the sanitizer build)
    CAPTURE(array);
    Scenario s = scenario_from_toml(spacecraft + array + maneuver, "arrays.toml");
    s.control.settle_time_s = 5.0;
    const ModificationRun m = run_modification(s);
    REQUIRE(modification_failure(m).empty());
    REQUIRE(m.modified.theta_rad.front().size() == n);
    const std::string csv = trajectory_csv(m.modified);
    CHECK(csv.find("accel" + std::to_string(n) + "_rad_s2,q1") != std::string::npos);
    const SimulationRun run = run_simulation(s, &m);
    MESSAGE(n << " CMGs: final " << run.result.final_attitude_error_rad * 180 / std::numbers::pi << " deg, settled at "
              << run.result.settled_at_s.value_or(-1) << " s of " << run.reference_duration_s << " + 5 s");
    CHECK(simulation_failure(run).empty());
    REQUIRE(run.result.samples.back().theta_rad.size() == n);
    // The target q(α̂, φ) itself, within the 0.01° that the roof's Table 5 run settles to, within the 5 s settle time.
    CHECK(run.result.final_attitude_error_rad * 180 / std::numbers::pi < 0.01);
    REQUIRE(run.result.settled_at_s.has_value());
    CHECK(*run.result.settled_at_s <= run.reference_duration_s + 5.0);
  }
}
