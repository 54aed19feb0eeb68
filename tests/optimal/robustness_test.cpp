#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <span>

#include <doctest/doctest.h>

#include "atlas/maps/optimal_map.h"
#include "cmg/attitude.h"
#include "cmg/roof_array.h"
#include "maneuver/approximate.h"
#include "maneuver/direction_set.h"
#include "optimal/random_maneuvers.h"
#include "optimal/time_optimal.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Eigen::JacobiSVD<Eigen::MatrixXd> svd_of(const Eigen::MatrixXd& m) { return Eigen::JacobiSVD<Eigen::MatrixXd>(m); }

}  // namespace

TEST_CASE("Free/free solves verify over seeded random scenarios, long maneuvers and both theta0 families included") {
  // 12 of the benchmark's random scenarios (cmgatlas bench robust --seed 7 --count 12): J with off-diagonal terms,
  // hw, bounds, theta0, axes anywhere, angles up to 180°.
  const std::vector<RandomManeuver> cases = random_maneuvers(7, 12);
  int verified = 0, pair_family = 0, long_maneuvers = 0;
  for (const RandomManeuver& m : cases) {
    const Vector4d& t0 = m.spacecraft.theta0_rad;
    pair_family += std::abs(t0[0] + t0[2]) < 1e-12;
    const OptimalResult r = solve_time_optimal(m.spacecraft, m.axis, m.angle_rad, OptimalOptions{});
    long_maneuvers += r.T_approx_s > 30.0;
    INFO(m.description);
    INFO(r.solver_status << " " << r.verification_message);
    CHECK(r.status == OptimalStatus::kOk);
    if (r.status != OptimalStatus::kOk) continue;
    ++verified;
    CHECK(r.T_s <= r.T_approx_s * 1.02);  // never much above the approximation it starts from
    CHECK(r.segments == static_cast<int>(r.trajectory.accel_rad_s2.size()));
    CHECK(r.outcomes.size() >= 3);
  }
  MESSAGE(verified << " of " << cases.size() << " verified; " << pair_family << " on the pair family, "
                   << long_maneuvers << " with T_approx > 30 s");
  CHECK(pair_family >= 3);  // the set covers both families of theta0
}

TEST_CASE("On the pair family theta3 = -theta1, theta4 = -theta2 the momentum rows are dependent, the pair rows not") {
  // h_cmg = 0 holds for every (a, b): a 2-D set, so the 3x4 Jacobian of Eq. 9 cannot have rank 3 there.
  for (int i = 0; i < 20; ++i) {
    const double a = test::uniform(-3, 3), b = test::uniform(-3, 3);
    const Vector4d theta(a, b, -a, -b);
    CHECK(cmg_momentum(theta, 1.0).norm() < 1e-14);
    const auto s = svd_of(cmg_jacobian(theta));
    CHECK(s.singularValues()[2] < 1e-12);  // rank 2
    CHECK(s.singularValues()[1] > 1e-3);
  }
  // Off the family (the paper's theta0, [t, -t, t, -t]) the rows are independent.
  const auto s = svd_of(cmg_jacobian(Vector4d(30, -30, 30, -30) * kDeg));
  CHECK(s.singularValues()[2] > 0.1);
  // The problem with the pair rows: its derivatives match central differences and its end rows have full rank.
  Spacecraft sc = test::table2_spacecraft();
  sc.theta0_rad = Vector4d(45, -20, -45, 20) * kDeg;
  TranscriptionSetup setup;
  setup.spacecraft = sc;
  setup.axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  setup.angle_rad = 40 * kDeg;
  setup.segments = 4;
  setup.final_on_pair_family = true;
  const ManeuverEstimate e = approximate_minimum_time(sc, setup.axis, setup.angle_rad);
  std::vector<Eigen::Vector4d> q_mid;
  const OptimalTrajectory g = approximate_guess(sc, e, 4, 1.0, &q_mid);
  const TimeOptimalProblem layout(setup, std::vector<double>(TimeOptimalProblem::variable_count(4, 4)));
  std::vector<double> x = pack_trajectory(layout, g, q_mid);
  for (double& v : x) v += test::uniform(-0.05, 0.05);
  const TimeOptimalProblem p(setup, x);
  CHECK(p.num_constraints() == 16 * 4 + 3 + 2);
  std::vector<double> lambda(p.num_constraints());
  for (double& v : lambda) v = test::uniform(-1, 1);
  const DerivativeCheck c = check_derivatives(p, x, lambda, 1.0);
  CHECK(c.jacobian_max_error < 1e-6);
  CHECK(c.hessian_max_error < 1e-5);
}

TEST_CASE("The pair-family start: theta0 = [45, -20, -45, 20] with free final gimbals and one start verifies") {
  // With the three momentum rows these solves failed (no start converged) for 3 to 5 of 6 directions.
  Spacecraft sc = test::table2_spacecraft();
  sc.theta0_rad = Vector4d(45, -20, -45, 20) * kDeg;
  OptimalOptions o;
  o.starts = 1;
  const DirectionSet set = make_direction_set("fibonacci:6", "test");
  for (double angle : {10.0, 60.0, 150.0}) {
    for (const Eigen::Vector3d& d : set.directions) {
      const OptimalResult r = solve_time_optimal(sc, d, angle * kDeg, o);
      INFO(angle << " deg about " << d.transpose() << ": " << r.solver_status << " " << r.verification_message);
      CHECK(r.status == OptimalStatus::kOk);
      CHECK(r.verification.final_momentum_Nms <= 1e-6 * 4 * sc.hw_Nms);
    }
  }
}

TEST_CASE("Resolution follows the maneuver: a coarse first grid is refined until it verifies, or stops at the cap") {
  // A long maneuver (hw = 0.02, 170°): 16 segments miss the attitude tolerance.
  Spacecraft sc = test::table2_spacecraft();
  sc.hw_Nms = 0.02;
  const Eigen::Vector3d axis(0, 0, 1);
  OptimalOptions o;
  o.starts = 1;
  o.segments = 16;
  const OptimalResult r = solve_time_optimal(sc, axis, 170 * kDeg, o);
  REQUIRE(r.outcomes.size() >= 2);
  CHECK(r.outcomes[0].segments == 16);
  CHECK(r.outcomes[0].status == StartStatus::kUnverified);
  CHECK(r.outcomes[0].outcome.find("final attitude error") == 0);
  REQUIRE(r.status == OptimalStatus::kOk);
  CHECK(r.verification_failure == VerificationFailure::kNone);
  CHECK(r.refinements >= 1);
  CHECK(r.segments > 16);
  CHECK(r.segments % 16 == 0);  // refined by whole factors: the coarse control is exactly the finer one's guess
  CHECK(r.outcomes.back().start.rfind("refined from ", 0) == 0);
  CHECK(r.verification.final_attitude_error_rad <= o.attitude_tolerance_rad);
  // Refinement can only shorten T (the coarse control is feasible on the finer grid) up to the solver tolerance.
  CHECK(r.T_s <= r.outcomes[0].T_s * (1 + 1e-6));
  // With the cap at the first grid, the solve says so.
  o.max_segments = 16;
  const OptimalResult capped = solve_time_optimal(sc, axis, 170 * kDeg, o);
  CHECK(capped.status == OptimalStatus::kUnverified);
  CHECK(capped.verification_failure == VerificationFailure::kAttitude);
  CHECK(capped.verification_message.find("at the cap of 16 segments") != std::string::npos);
  CHECK(capped.refinements == 0);
}

TEST_CASE("A neighbour's solution seeds a solve: it is tried right after the approximate guess and its outcome kept") {
  const Spacecraft sc = test::table2_spacecraft();
  OptimalOptions o;
  o.starts = 1;
  const Eigen::Vector3d a = Eigen::Vector3d(0.3, -0.5, 0.8).normalized(), b = Eigen::Vector3d(0.35, -0.45, 0.8);
  const OptimalResult first = solve_time_optimal(sc, a, 50 * kDeg, o);
  REQUIRE(first.status == OptimalStatus::kOk);
  const OptimalSeed seed{first.trajectory, first.T_approx_s, "a"};
  const OptimalResult r = solve_time_optimal(sc, b, 50 * kDeg, o, {seed});
  REQUIRE(r.outcomes.size() == 2);
  CHECK(r.outcomes[0].start == "approximate x1");
  CHECK(r.outcomes[1].start == "seed a");
  CHECK(r.outcomes[1].outcome == "verified");
  CHECK(r.status == OptimalStatus::kOk);
  // The seed's own maneuver, seeded by its solution, lands on the same T.
  const OptimalResult again = solve_time_optimal(sc, a, 50 * kDeg, o, {seed});
  CHECK(again.outcomes[1].T_s == doctest::Approx(first.T_s).epsilon(1e-6));
}

TEST_CASE("Continuation chains cover each direction once, every parent an earlier and near direction") {
  const DirectionSet set = make_direction_set("latlong:20", "test");
  std::vector<size_t> subset;
  for (size_t d = 0; d < set.directions.size(); ++d) subset.push_back(d);
  const auto chains = continuation_chains(set.directions, subset, 8);
  CHECK(chains.size() == 8);
  std::multiset<size_t> seen;
  int far = 0;
  for (const ContinuationChain& c : chains) {
    REQUIRE(c.parent.size() == c.directions.size());
    CHECK(c.parent[0] == -1);
    for (size_t k = 0; k < c.directions.size(); ++k) {
      seen.insert(c.directions[k]);
      if (k == 0) continue;
      REQUIRE(c.parent[k] >= 0);
      CHECK(c.parent[k] < static_cast<int>(k));
      far += c.directions[k] != c.directions[c.parent[k]] &&
             set.directions[c.directions[k]].dot(set.directions[c.directions[c.parent[k]]]) < std::cos(30 * kDeg);
    }
  }
  CHECK(seen == std::multiset<size_t>(subset.begin(), subset.end()));
  CHECK(far <= 8);  // a piece of Prim's order may jump once where it was cut
  // A shard's directions (every other one) are covered once too.
  std::vector<size_t> shard;
  for (size_t d = 1; d < set.directions.size(); d += 2) shard.push_back(d);
  std::multiset<size_t> in_chains;
  for (const ContinuationChain& c : continuation_chains(set.directions, shard, 8))
    in_chains.insert(c.directions.begin(), c.directions.end());
  CHECK(in_chains == std::multiset<size_t>(shard.begin(), shard.end()));
  // A map's chains, and so its shards, are whole chains of the full set: every direction has one chain.
  const std::vector<int> chain_of = map_chain_of_directions(set.directions);
  for (const ContinuationChain& c : map_continuation_chains(set.directions))
    for (size_t d : c.directions) CHECK(chain_of[d] == chain_of[c.directions[0]]);
}

TEST_CASE(
    "The eigen-axis path is never shorter than the free path, and the continuation from the free path solves it") {
  // 30° about (1, 2, 3) on Table 2's spacecraft: the approximate start did not converge here (N = 28); the free-path
  // optimum, with the path constraint tightened step by step, did.
  const Spacecraft sc = test::table2_spacecraft();
  OptimalOptions o;
  o.starts = 1;
  o.path = PathConstraint::kEigenaxis;
  const OptimalResult r = solve_time_optimal(sc, Eigen::Vector3d(1, 2, 3), 30 * kDeg, o);
  REQUIRE(r.status == OptimalStatus::kOk);
  double free_T = 0.0;
  bool continuation_verified = false;
  for (const StartOutcome& s : r.outcomes) {
    if (s.start.rfind("free path", 0) == 0 && s.outcome == "verified") free_T = s.T_s;
    continuation_verified = continuation_verified || (s.start == "eigenaxis continuation" && s.outcome == "verified");
  }
  REQUIRE(free_T > 0.0);
  CHECK(continuation_verified);
  CHECK(r.T_s >= free_T - 1e-6);  // a constraint added can only cost time
  // The kept solution holds the path: the momentum stays along Jα̂ at the nodes.
  const Eigen::Vector3d Ja = (sc.J_kgm2 * Eigen::Vector3d(1, 2, 3).normalized()).normalized();
  double off_axis = 0.0;
  for (const GimbalVector& th : r.trajectory.theta_rad) {
    const Eigen::Vector3d h0 = cmg_momentum(th, 1.0);
    off_axis = std::max(off_axis, (h0 - h0.dot(Ja) * Ja).norm());
  }
  CHECK(off_axis < 1e-6);
}

TEST_CASE("The eigen-axis NLP bounds its path rows by path_tolerance and its off-axis attitude rows by their band") {
  TranscriptionSetup s;
  s.spacecraft = test::table2_spacecraft();
  s.axis = Eigen::Vector3d(0.3, -0.5, 0.8).normalized();
  s.angle_rad = 30 * kDeg;
  s.path = PathConstraint::kEigenaxis;
  s.segments = 6;
  s.path_tolerance = 0.02;
  s.attitude_off_axis_band = 3e-6;
  const TimeOptimalProblem p(s, std::vector<double>(TimeOptimalProblem::variable_count(4, s.segments)));
  std::vector<double> xl, xu, gl, gu;
  p.bounds(xl, xu, gl, gu);
  const int m = p.num_constraints(), path_rows = 2 * (s.segments - 1), defects = p.num_defect_rows();
  for (int r = 0; r < m; ++r) {
    CAPTURE(r);
    const double band = r >= m - path_rows ? 0.02 : (r == defects + 1 || r == defects + 2) ? 3e-6 : 0.0;
    CHECK(gl[r] == -band);
    CHECK(gu[r] == band);
  }
  // The first attitude row is the error about the axis: zero for any rotation about it, not for one off it.
  std::vector<double> x(p.num_variables(), 0.0), g(m);
  auto attitude_rows = [&](const Eigen::Vector4d& q) {
    for (int i = 0; i < 4; ++i) x[p.quat(s.segments) + i] = q[i];
    p.constraints(x.data(), g.data());
    return Eigen::Vector3d(g[defects], g[defects + 1], g[defects + 2]);
  };
  const Eigen::Vector3d about = attitude_rows(quaternion_from_axis_angle(s.axis, 50 * kDeg));
  CHECK(about.tail<2>().norm() < 1e-15);
  CHECK(std::abs(about[0]) > 0.1);
  const Eigen::Vector3d off = attitude_rows(quaternion_from_axis_angle(s.axis.unitOrthogonal(), 30 * kDeg));
  CHECK(off.tail<2>().norm() > 0.1);
}

TEST_CASE("Eigen-axis solves verify on short maneuvers and are never shorter than the free path's optimum") {
  // Another spacecraft than the paper's: products of inertia, more momentum, other bounds. 5° about (1, 1, 1) did
  // not converge on the paper's spacecraft while the off-axis attitude rows were equalities (see
  // TranscriptionSetup::attitude_off_axis_band).
  Spacecraft sc = test::table2_spacecraft();
  sc.J_kgm2 << 1.2, 0.1, 0.0, 0.1, 1.0, 0.05, 0.0, 0.05, 1.4;
  sc.hw_Nms = 0.08;
  sc.gimbal_rate_max_rad_s = 1.5;
  const struct {
    Eigen::Vector3d axis;
    double angle_deg;
  } cases[] = {{{1, 1, 1}, 5}, {{-0.7, 0.2, 0.1}, 10}, {{0.3, -0.5, 0.8}, 30}, {{0, 0, 1}, 60}};
  for (const auto& c : std::span(cases).first(test::kSanitized ? 2 : 4)) {
    CAPTURE(c.axis.transpose());
    CAPTURE(c.angle_deg);
    const OptimalResult free_path = solve_time_optimal(sc, c.axis, c.angle_deg * kDeg, OptimalOptions{});
    OptimalOptions o;
    o.path = PathConstraint::kEigenaxis;
    const OptimalResult eigen = solve_time_optimal(sc, c.axis, c.angle_deg * kDeg, o);
    REQUIRE(free_path.status == OptimalStatus::kOk);
    REQUIRE(eigen.status == OptimalStatus::kOk);
    CHECK(eigen.T_s >= free_path.T_s * (1.0 - 1e-6));  // a constraint added can only cost time
    CHECK(eigen.verification.final_attitude_error_rad <= o.attitude_tolerance_rad);
    // The path holds at the nodes to its tolerance, and nearly between them.
    const Eigen::Vector3d e = (sc.J_kgm2 * c.axis.normalized()).normalized();
    for (const GimbalVector& th : eigen.trajectory.theta_rad) {
      const Eigen::Vector3d h0 = cmg_momentum(th, 1.0);
      CHECK((h0 - h0.dot(e) * e).norm() < 2e-7);
    }
    CHECK(eigen.verification.max_off_axis_momentum < 0.05);
  }
}

namespace {

// The paper's spacecraft with other gimbal limits, hw and J scale: the corners of docs/ranges.md.
Spacecraft edge_spacecraft(double J_scale, double hw, double rate, double accel) {
  Spacecraft sc = test::table2_spacecraft();
  sc.J_kgm2 *= J_scale;
  sc.hw_Nms = hw;
  sc.gimbal_rate_max_rad_s = rate;
  sc.gimbal_accel_max_rad_s2 = accel;
  return sc;
}

}  // namespace

TEST_CASE("Nothing non-finite reaches IPOPT: a spacecraft whose J⁻¹ overflows fails its starts with the reason") {
  // J_xx = 5e-324 (the issue's; refused by the config's ranges) made MUMPS crash in its analysis.
  Spacecraft sc = test::table2_spacecraft();
  sc.J_kgm2(0, 0) = 5e-324;
  OptimalOptions o;
  o.starts = 1;
  const OptimalResult r = solve_time_optimal(sc, Eigen::Vector3d(0, 0, 1), 30 * kDeg, o);
  CHECK(r.status == OptimalStatus::kFailed);
  INFO(r.solver_status);
  CHECK(r.solver_status.find("not finite") != std::string::npos);
  REQUIRE_FALSE(r.outcomes.empty());
  CHECK(r.outcomes[0].iterations == 0);  // IPOPT was never reached
  CHECK(r.outcomes[0].status == StartStatus::kNotConverged);
  CHECK(r.outcomes[0].outcome.find("not converged: ") == 0);  // with the reason
}

TEST_CASE("At the edges of the ranges the scaled NLP solves: fast gimbals, a station and a slow-gimbal cubesat") {
  struct Case {
    const char* what;
    Spacecraft sc;
    double max_wall_s;
  };
  const Case cases[] = {
      // θ̇max = 100 rad/s, θ̈max = 1e4 rad/s²: unscaled, 266 iterations
      // at 52 ms (MUMPS's workspace grew to 51 times
      // its estimate) and no verified result in 120 s; scaled, verified in 0.4 s.
      {"rate 1e2, accel 1e4", edge_spacecraft(1, 0.05, 1e2, 1e4), 10},
      // A station: J of 1e9 kg·m², hw 1e4 N·m·s, gimbals at 1e-3 rad/s and rad/s²: T ≈ 1.5e4 s.
      {"J 1e9, hw 1e4, rate 1e-3, accel 1e-3", edge_spacecraft(1e9 / 1.5, 1e4, 1e-3, 1e-3), 10},
      // A cubesat: J of 1e-6 kg·m² with hw 1e-6 N·m·s and slow gimbals.
      {"J 1e-6, hw 1e-6, rate 1e-3, accel 10", edge_spacecraft(1e-6, 1e-6, 1e-3, 10), 10},
  };
  for (const Case& c : cases) {
    CAPTURE(c.what);
    const OptimalResult r = solve_time_optimal(c.sc, Eigen::Vector3d(0, 0, 1), 30 * kDeg, OptimalOptions{});
    INFO(r.solver_status << " " << r.verification_message);
    CHECK(r.status == OptimalStatus::kOk);
    CHECK(std::isfinite(r.T_s));
    CHECK(r.T_s <= r.T_approx_s * 1.02);
    CHECK(r.wall_time_s < c.max_wall_s);
  }
}

TEST_CASE("A T on the end of its search interval is searched beyond it, and verified there") {
  // hw = 100 N·m·s on the paper's J with gimbals of 1e-3 rad/s and 1e-3 rad/s²: the approximate time (44 s) is far
  // above the optimum, which lay below the interval's lower end 0.2 T_approx (the solve reported 8.86 s = 0.2 T_approx
  // as optimal).
  const Spacecraft sc = edge_spacecraft(1, 1e2, 1e-3, 1e-3);
  const OptimalResult r = solve_time_optimal(sc, Eigen::Vector3d(0, 0, 1), 30 * kDeg, OptimalOptions{});
  INFO(r.solver_status << " " << r.verification_message);
  REQUIRE(r.status == OptimalStatus::kOk);
  CHECK(r.T_s < 0.2 * r.T_approx_s * (1 - 1e-3));
  const bool searched_below = std::any_of(r.outcomes.begin(), r.outcomes.end(),
                                          [](const StartOutcome& o) { return o.start.rfind("T below", 0) == 0; });
  CHECK(searched_below);
  // The shorter T is a trajectory of its own, integrated independently: it reaches the target within the tolerance.
  const Verification v = verify_trajectory(sc, Eigen::Vector3d(0, 0, 1), 30 * kDeg, r.trajectory, FinalGimbals::kFree);
  CHECK(v.final_attitude_error_rad <= OptimalOptions{}.attitude_tolerance_rad);
  // Without widenings, the T on the end is reported as such: unverified, for that reason and not the verification's.
  OptimalOptions narrow;
  narrow.max_T_widenings = 0;
  const OptimalResult on_end = solve_time_optimal(sc, Eigen::Vector3d(0, 0, 1), 30 * kDeg, narrow);
  CHECK(on_end.status == OptimalStatus::kUnverified);
  CHECK(on_end.verification_failure == VerificationFailure::kTOnBound);
  CHECK(on_end.verification_message == "T on the lower end of its search interval after 0 widenings");
}

TEST_CASE("A solve's time budget is kept: past it the starts are skipped and the result says why") {
  OptimalOptions o;
  o.max_wall_time_s = 0.0;
  const OptimalResult r = solve_time_optimal(test::table2_spacecraft(), Eigen::Vector3d(0, 0, 1), 30 * kDeg, o);
  CHECK(r.status == OptimalStatus::kFailed);
  CHECK(r.solver_status == "no start converged within the time budget of 0 s");
  REQUIRE_FALSE(r.outcomes.empty());
  for (const StartOutcome& s : r.outcomes) {
    CHECK(s.status == StartStatus::kSkippedBudget);
    CHECK(s.outcome.rfind("skipped", 0) == 0);
  }
  CHECK(r.total_iterations == 0);
  CHECK(r.starts == 0);  // skipped starts are not tried
}
