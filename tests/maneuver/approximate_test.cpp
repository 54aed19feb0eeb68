#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "cmg/inverse_kinematics.h"
#include "cmg/roof_array.h"
#include "maneuver/approximate.h"
#include "maneuver/direction_set.h"
#include "maneuver/gimbal_search.h"
#include "maneuver/maneuver_map.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

}  // namespace

TEST_CASE("Paper mode with latlong:10 reproduces Table 3's approximate grid means within 1.5%") {
  const nlohmann::json pv =
      nlohmann::json::parse(test::read_text(CMGATLAS_SOURCE_DIR "/assets/paper/published_values.json"));
  std::vector<double> angles, paper;
  for (const auto& row : pv["table3_maneuver_time"]) {
    angles.push_back(row["angle_deg"]);
    paper.push_back(row["approx_mean_s"]);
  }
  REQUIRE(angles.size() == 4);
  MapOptions mo;
  mo.with_attitude_error = false;
  const ManeuverMap map = maneuver_time_map(test::table2_spacecraft(), make_direction_set("latlong:10"), angles, mo);
  for (size_t a = 0; a < angles.size(); ++a) {
    const AngleStatistics& st = map.statistics[a];
    CHECK(st.failed == 0);
    REQUIRE(st.mean_T_s);
    MESSAGE(angles[a] << " deg: grid mean " << *st.mean_T_s << " s, paper " << paper[a] << " s, area-weighted "
                      << *st.area_weighted_mean_T_s << " s");
    CHECK(std::abs(*st.mean_T_s / paper[a] - 1.0) < 0.015);
    CHECK(*st.area_weighted_mean_T_s > *st.mean_T_s);  // the grid over-counts the fast polar cells
  }
}

TEST_CASE("The branch-and-bound search gives the same T as the straightforward scan of every IK solution") {
  // The paper's spacecraft, and one with off-diagonal inertia, a round hw, other gimbal bounds and another θ0: the
  // bounds that prune the scan (the last winner's value, and the travel that the kept probe's T leaves) differ.
  Spacecraft other = test::table2_spacecraft();
  other.J_kgm2 << 1.2, 0.1, 0.0, 0.1, 1.0, 0.05, 0.0, 0.05, 1.4;
  other.hw_Nms = 0.02;
  other.gimbal_rate_max_rad_s = 0.5;
  other.gimbal_accel_max_rad_s2 = 3.0;
  other.theta0_rad = Eigen::Vector4d(45, -45, 45, -45) * kDeg;
  const DirectionSet set = make_direction_set("fibonacci:150");
  for (const Spacecraft& sc : {test::table2_spacecraft(), other}) {
    const ManeuverPlanner planner(sc, ApproximateOptions{});
    for (double angle_deg : {5.0, 10.0, 30.0, 60.0, 180.0}) {
      for (const Eigen::Vector3d& axis : set.directions) {
        const ManeuverEstimate fast = planner.estimate(axis, angle_deg * kDeg);
        const ManeuverEstimate ref = approximate_minimum_time_reference(sc, axis, angle_deg * kDeg);
        REQUIRE(fast.status == EstimateStatus::kOk);
        REQUIRE(fast.T_s == doctest::Approx(ref.T_s).epsilon(1e-9));
        REQUIRE(fast.gimbal_travel_rad == doctest::Approx(ref.gimbal_travel_rad).epsilon(1e-9));
      }
    }
  }
}

TEST_CASE("An estimate is self-consistent: Eqs. 30–33, the momentum of θc, and the travel") {
  const Spacecraft sc = test::table2_spacecraft();
  const ManeuverPlanner planner(sc, ApproximateOptions{});
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d axis = test::random_unit_vector();
    const double angle = test::uniform(1, 180) * kDeg;
    const ManeuverEstimate e = planner.estimate(axis, angle);
    REQUIRE(e.status == EstimateStatus::kOk);
    CHECK(e.T_s == doctest::Approx(2 * e.T_gimbal_s + e.T_c_s));                         // Eq. 30
    CHECK(e.T_c_s >= 0.0);                                                               // Eq. 31's condition
    CHECK(e.omega_c_rad_s == doctest::Approx(e.h_mag_Nms / (sc.J_kgm2 * axis).norm()));  // Eq. 32
    CHECK(e.T_s == doctest::Approx(e.T_gimbal_s + angle / e.omega_c_rad_s));             // Eq. 33
    CHECK(e.h_mag_Nms <= e.h_env_Nms);
    const Eigen::Vector3d h_expected = -e.h_mag_Nms * (sc.J_kgm2 * axis).normalized();
    CHECK((cmg_momentum(e.theta_c_rad, sc.hw_Nms) - h_expected).norm() < 1e-12);
    CHECK(gimbal_travel_inf(e.theta_c_rad, sc.theta0_rad) == doctest::Approx(e.gimbal_travel_rad));
    CHECK((e.theta_c_rad - sc.theta0_rad).cwiseAbs().maxCoeff() <= std::numbers::pi + 1e-12);
  }
}

TEST_CASE("Exact mode is never slower than paper mode by more than the search tolerance") {
  const Spacecraft sc = test::table2_spacecraft();
  const ManeuverPlanner paper(sc, ApproximateOptions{Mode::kPaper});
  const ManeuverPlanner exact(sc, ApproximateOptions{Mode::kExact});
  const DirectionSet set = make_direction_set("fibonacci:200");
  double mean_gain = 0.0;
  int n = 0;
  for (double angle_deg : {5.0, 30.0, 60.0}) {
    for (const Eigen::Vector3d& axis : set.directions) {
      const ManeuverEstimate p = paper.estimate(axis, angle_deg * kDeg), e = exact.estimate(axis, angle_deg * kDeg);
      REQUIRE(e.status == EstimateStatus::kOk);
      // The search brackets h_mag to 1e-6 h_env; T moves by at most about T·1e-6 within the bracket.
      REQUIRE(e.T_s <= p.T_s * (1.0 + 1e-5));
      mean_gain += 1.0 - e.T_s / p.T_s;
      ++n;
    }
  }
  MESSAGE("exact mode shortens T by " << 100 * mean_gain / n << "% on average");
  CHECK(mean_gain > 0.0);
}

TEST_CASE("A zero angle needs no time, and bigger angles take longer about the same axis") {
  const Spacecraft sc = test::table2_spacecraft();
  const ManeuverPlanner planner(sc, ApproximateOptions{});
  const Eigen::Vector3d axis(0.3, -0.5, 0.8);
  CHECK(planner.estimate(axis, 0.0).T_s == 0.0);
  double last = 0.0;
  for (double a : {1.0, 5.0, 10.0, 30.0, 60.0, 120.0, 180.0}) {
    const double T = planner.estimate(axis, a * kDeg).T_s;
    CHECK(T > last);
    last = T;
  }
}

TEST_CASE("Every gimbal solution either mode finds reproduces its momentum, on reach edges too (|h1| = 1)") {
  const Vector4d theta0 = Vector4d(30, -30, 30, -30) * (std::numbers::pi / 180.0);
  const GimbalSearch search(theta0, 100);
  std::vector<Eigen::Vector3d> targets = {{-1, 0, 0}, {1, 0, 0},  {0, -1, 0}, {0, 0, 1},   {-2, 0, 0},
                                          {0, 0, -4}, {-1, 1, 0}, {1, 0, 2},  {-1, 0, -1}, {2, 2, 0}};
  for (int i = 0; i < 300; ++i) targets.push_back(test::random_unit_vector() * test::uniform(0.0, 3.0));
  int found = 0;
  for (const Eigen::Vector3d& h0 : targets) {
    CAPTURE(h0.transpose());
    for (const GimbalSearch::Result& r : {search.nearest_on_grid(h0), search.nearest_continuous(h0)}) {
      if (!r.found) continue;
      ++found;
      CHECK((cmg_momentum(r.theta_rad, 1.0) - h0).norm() < 1e-9);
    }
  }
  CHECK(found > 500);
}

TEST_CASE("Among θ4 values of equal travel the scan keeps the one whose own travel is least") {
  // With h0x = 0 every θ4 with θ2 = -θ4 leaves gimbals 1 and 3 the same angles, so whenever one of them sets the
  // travel, many θ4 tie: the answer must be the tied θ4 nearest θ04, not one picked by rounding. Ties (travel
  // within 1e-13 rad; real ties agree to about 1e-15) are judged from every IK solution at every grid θ4, with the
  // travel from atan2; a case with a travel 1e-13 to 1e-10 rad above the least is neither tie nor not, and is left out.
  std::mt19937_64 gen(20261222);
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen); };
  int tied = 0, judged = 0;
  for (int k = 0; k < 300; ++k) {
    const Vector4d theta0(uniform(-3, 3), uniform(-3, 3), uniform(-3, 3), uniform(-3, 3));
    const GimbalSearch search(theta0, 100);
    const Eigen::Vector3d h0(0.0, uniform(-1.5, 1.5), uniform(-1.5, 1.5));
    const GimbalSearch::Result r = search.nearest_on_grid(h0);
    if (!r.found) continue;
    struct Candidate {
      double travel, own;  // ‖wrap(θ - θ0)‖∞ and |wrap(θ4 - θ04)|
      int index;
    };
    std::vector<Candidate> candidates;
    for (int j = 0; j < 100; ++j) {
      const double theta4 = -std::numbers::pi + 2.0 * std::numbers::pi * j / 100;
      const IkSolutions ik = inverse_kinematics(h0, theta4, &theta0);
      for (int i = 0; i < ik.count; ++i)
        candidates.push_back(
            {gimbal_travel_inf(ik.solutions[i].theta_rad, theta0), std::abs(wrap_angle(theta4 - theta0[3])), j});
    }
    double least = 10.0;
    for (const Candidate& c : candidates) least = std::min(least, c.travel);
    bool ambiguous = false;
    double least_own = 10.0;
    std::vector<int> tied_theta4;
    for (const Candidate& c : candidates) {
      ambiguous = ambiguous || (c.travel >= least + 1e-13 && c.travel < least + 1e-10);
      if (c.travel < least + 1e-13) least_own = std::min(least_own, c.own), tied_theta4.push_back(c.index);
    }
    if (ambiguous) continue;
    std::sort(tied_theta4.begin(), tied_theta4.end());
    const auto distinct = std::unique(tied_theta4.begin(), tied_theta4.end()) - tied_theta4.begin();
    CAPTURE(k);
    CHECK(r.travel_rad == doctest::Approx(least).epsilon(1e-12));
    CHECK(std::abs(wrap_angle(r.theta_rad[3] - theta0[3])) == doctest::Approx(least_own).epsilon(1e-9));
    ++judged;
    tied += distinct > 1;
  }
  CHECK(judged > 250);
  CHECK(tied > 50);  // the ties this test is about do occur
}

TEST_CASE("The θ4 scan narrowed to nested segments of h0 answers as the scan of the whole grid, in fewer θ4") {
  // Random θ0 and momentum directions (not the paper's); the segments shrink as the golden-section brackets do, at
  // random places, and their travel bound shrinks too. Every probe on a segment, with a bound at most the segment's,
  // must give exactly what the whole grid gives with a fresh hint: the same travel, or -2 (none within the bound).
  std::mt19937_64 gen(20261221);  // this test's own cases, whatever ran before it
  auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen); };
  int probes = 0, bounded = 0, deep = 0;
  double deep_window = 0.0;
  for (int k = 0; k < 150; ++k) {
    const Vector4d theta0(uniform(-3, 3), uniform(-3, 3), uniform(-3, 3), uniform(-3, 3));
    const GimbalSearch search(theta0, 100);
    const Eigen::Vector3d u = Eigen::Vector3d(uniform(-1, 1), uniform(-1, 1), uniform(-1, 1)).normalized();
    double lo = 0.0, hi = uniform(0.5, 3.5), max_travel = GimbalSearch::kNoTravelBound;
    GimbalSearch::Hint hint;
    for (int level = 0; level < 30; ++level) {
      const GimbalSearch::Segment segment{u * lo, u * hi, max_travel};
      for (int j = 0; j < 3; ++j) {
        const Eigen::Vector3d h0 = u * uniform(lo, hi);
        const double bound =
            max_travel < GimbalSearch::kNoTravelBound ? max_travel * uniform(0.5, 1.0) : GimbalSearch::kNoTravelBound;
        GimbalSearch::Hint fresh;
        const double whole = search.travel_on_grid(h0, fresh, bound);
        CAPTURE(k);
        CAPTURE(level);
        REQUIRE(search.travel_on_grid(h0, hint, bound, &segment) == whole);
        ++probes;
        bounded += whole == -2.0;
        // From the fifth level on, the travel bound follows the answers, as the kept probe's T does.
        if (level >= 4 && whole >= 0.0) max_travel = std::min(max_travel, whole + uniform(0.0, 0.3));
      }
      if (level == 29 && hint.window.narrowed) ++deep, deep_window += static_cast<double>(hint.window.points.size());
      const double width = (hi - lo) * uniform(0.5, 0.7), start = lo + (hi - lo - width) * uniform(0, 1);
      lo = start, hi = start + width;
    }
  }
  CHECK(bounded > probes / 20);      // the bound did prune: both answers of the scan were compared
  CHECK(deep > 100);                 // most searches narrowed (not every one: a bound can empty a window)
  CHECK(deep_window / deep < 10.0);  // and kept far fewer than the grid's 100 θ4
}

TEST_CASE("The planner's narrowed search gives the estimate of the same search over the whole grid, bit for bit") {
  // The same golden-section search with the travel of the whole grid at every probe (no segment): T, h_mag and the
  // coast angles must be equal, not close. On the paper's spacecraft and another one.
  Spacecraft other = test::table2_spacecraft();
  other.J_kgm2 << 1.2, 0.1, 0.0, 0.1, 1.0, 0.05, 0.0, 0.05, 1.4;
  other.hw_Nms = 0.02;
  other.theta0_rad = Eigen::Vector4d(45, -45, 45, -45) * kDeg;
  const DirectionSet set = make_direction_set("fibonacci:150");
  for (const Spacecraft& sc : {test::table2_spacecraft(), other}) {
    const ManeuverPlanner planner(sc, ApproximateOptions{});
    const GimbalSearch search(sc.theta0_rad, 100);
    for (double angle_deg : {5.0, 10.0, 30.0, 60.0, 180.0}) {
      for (const Eigen::Vector3d& axis : set.directions) {
        GimbalSearch::Hint hint;
        const ManeuverEstimate whole = minimum_time_search(
            sc, axis, angle_deg * kDeg, 1e-6, [&](const Eigen::Vector3d& h0) { return search.nearest_on_grid(h0); }, {},
            [&](const Eigen::Vector3d& h0, double max_travel, const GimbalSearch::Segment*) {
              return search.travel_on_grid(h0, hint, max_travel);
            });
        const ManeuverEstimate narrowed = planner.estimate(axis, angle_deg * kDeg);
        REQUIRE(narrowed.T_s == whole.T_s);
        REQUIRE(narrowed.h_mag_Nms == whole.h_mag_Nms);
        REQUIRE(narrowed.theta_c_rad == whole.theta_c_rad);
      }
    }
  }
}

TEST_CASE("A travel bound on the θ4 scan returns the exact travel within it and only a pruned answer beyond it") {
  // Random momenta inside the envelope and random θ0 (not the paper's): with the bound just above the exact travel
  // the answer is that travel; just below it, the scan must not return the travel or anything within the bound.
  int pruned = 0, exact = 0;
  for (int k = 0; k < 400; ++k) {
    const Vector4d theta0(test::uniform(-3, 3), test::uniform(-3, 3), test::uniform(-3, 3), test::uniform(-3, 3));
    const GimbalSearch search(theta0, 100);
    const Eigen::Vector3d h0 = test::random_unit_vector() * test::uniform(0.05, 2.5);
    GimbalSearch::Hint free_hint;
    const double travel = search.travel_on_grid(h0, free_hint);
    if (travel < 0.0) continue;
    CAPTURE(k);
    GimbalSearch::Hint above_hint, below_hint;
    CHECK(search.travel_on_grid(h0, above_hint, travel + 1e-6) == travel);
    const double below = search.travel_on_grid(h0, below_hint, travel - 1e-6);
    CHECK((below < 0.0 || below > travel - 1e-6));
    pruned += below < 0.0;
    ++exact;
  }
  CHECK(exact > 300);
  CHECK(pruned > 0.9 * exact);  // the scan does stop early, not just answer the full search
}

TEST_CASE("Another array's exact roots give the T of the sampled search, maneuver by maneuver") {
  // Not the paper's: the pyramid at 60° and a custom array of no symmetry, on a spacecraft with products of inertia,
  // hw = 0.12, other gimbal bounds and another θ0. The planner's ThreeCmgInverse against the search before it
  // (array_inverse_kinematics sampled at 256 a branch, every solution at every θ4), the same golden-section search
  // over h_mag around both: T within the search's own tolerance, h_tolerance_rel = 1e-6 (measured: 1e-14).
  Spacecraft sc = test::table2_spacecraft();
  sc.J_kgm2 << 1.3, 0.08, -0.05, 0.08, 0.9, 0.04, -0.05, 0.04, 1.6;
  sc.hw_Nms = 0.12;
  sc.gimbal_rate_max_rad_s = 0.8;
  sc.gimbal_accel_max_rad_s2 = 1.5;
  sc.theta0_rad = Vector4d(20, -40, 35, -10) * kDeg;
  std::vector<Eigen::Vector3d> g = {{0.9, 0.2, 0.4}, {-0.1, 0.8, 0.5}, {-0.7, -0.3, 0.6}, {0.2, -0.9, 0.3}}, a;
  for (Eigen::Vector3d& gi : g) gi.normalize(), a.push_back(gi.unitOrthogonal());
  const DirectionSet set = make_direction_set(test::kSanitized ? "fibonacci:6" : "fibonacci:14");
  double worst = 0.0;
  int compared = 0;
  for (const CmgArray& arr : {CmgArray::pyramid(60 * kDeg), CmgArray::custom(g, a, "array")}) {
    sc.array = arr;
    const ManeuverPlanner planner(sc, ApproximateOptions{});
    for (double angle_deg : {10.0, 60.0, 150.0}) {
      for (const Eigen::Vector3d& axis : set.directions) {
        const ManeuverEstimate fast = planner.estimate(axis, angle_deg * kDeg);
        const ManeuverEstimate sampled = approximate_minimum_time_sampled(sc, axis, angle_deg * kDeg);
        CAPTURE(angle_deg);
        CAPTURE(axis.transpose());
        REQUIRE(fast.status == sampled.status);
        if (fast.status != EstimateStatus::kOk) continue;
        worst = std::max(worst, std::abs(fast.T_s - sampled.T_s) / sampled.T_s);
        CHECK(fast.gimbal_travel_rad == doctest::Approx(sampled.gimbal_travel_rad).epsilon(1e-6));
        ++compared;
      }
    }
  }
  MESSAGE(compared << " maneuvers, max relative difference in T " << worst);
  CHECK(compared > (test::kSanitized ? 30 : 70));
  CHECK(worst <= ApproximateOptions{}.h_tolerance_rel);
  sc.array = CmgArray::roof();
  CHECK_THROWS_AS(approximate_minimum_time_sampled(sc, Eigen::Vector3d::UnitZ(), 0.5), std::invalid_argument);
}
