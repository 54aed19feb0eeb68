#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <doctest/doctest.h>

#include "cmg/roof_array.h"
#include "cmg/three_cmg_inverse.h"
#include "maneuver/approximate.h"
#include "maneuver/array_gimbal_search.h"
#include "maneuver/direction_set.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The standard n-pyramid (β = 54.74°) of CmgArray::pyramid.
CmgArray standard_pyramid(int n) { return CmgArray::pyramid(n, {54.74 * kDeg}); }

// Not the paper's spacecraft: products of inertia, hw = 0.02 N m s, other gimbal bounds (0.8 rad/s, 1.5 rad/s^2).
Spacecraft other_spacecraft(const CmgArray& array, const GimbalVector& theta0) {
  return test::other_spacecraft(array, theta0, 0.8, 1.5);
}

GimbalVector angles_deg(std::initializer_list<double> deg) {
  GimbalVector v(static_cast<int>(deg.size()));
  int i = 0;
  for (double d : deg) v[i++] = d * kDeg;
  return v;
}

double travel_inf(const GimbalVector& theta, const GimbalVector& theta0) {
  double m = 0.0;
  for (int i = 0; i < theta.size(); ++i) m = std::max(m, std::abs(wrap_angle(theta[i] - theta0[i])));
  return m;
}

// A momentum [-] inside the envelope: along a random direction, a random fraction (0.05 to 0.95) of the radius; a
// generator of this file's own, so that every run (and every selection of test cases) draws the same.
Eigen::Vector3d random_h0(const CmgArray& arr, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  Eigen::Vector3d u;
  for (int i = 0; i < 3; ++i) u[i] = normal(rng);
  u.normalize();
  return u * (arr.envelope_radius(u, 1.0) * std::uniform_real_distribution<double>(0.05, 0.95)(rng));
}

// The least travel [rad] over the full grid of held angles (`samples` for every held CMG), every grid point whose
// held travel is below the best so far, with ThreeCmgInverse's roots: the brute force the search is measured against.
// -1: no solution.
double brute_force_travel(const CmgArray& arr, const GimbalVector& theta0, const std::vector<int>& held, int samples,
                          const Eigen::Vector3d& h0) {
  std::array<int, 3> others{};
  for (int i = 0, n = 0; i < arr.size(); ++i)
    if (std::find(held.begin(), held.end(), i) == held.end()) others[n++] = i;
  const std::array<int, 3> abc = ThreeCmgInverse::conditioned_order(arr, others);
  const ThreeCmgInverse inverse(arr, abc, Eigen::Vector3d(theta0[abc[0]], theta0[abc[1]], theta0[abc[2]]));
  const int m = static_cast<int>(held.size());
  double best = -1.0;
  std::vector<Eigen::Vector3d> out;
  std::vector<int> k(m, 0);
  for (bool more = true; more;) {
    double held_travel = 0.0;
    for (int j = 0; j < m; ++j)
      held_travel =
          std::max(held_travel,
                   std::abs(wrap_angle(-std::numbers::pi + 2.0 * std::numbers::pi * k[j] / samples - theta0[held[j]])));
    if (best < 0.0 || held_travel < best) {
      Eigen::Vector3d r = h0;
      for (int j = 0; j < m; ++j)
        r -= arr.cmg_direction(held[j], -std::numbers::pi + 2.0 * std::numbers::pi * k[j] / samples);
      out.clear();
      REQUIRE(inverse.solve(r, best < 0.0 ? 10.0 : best, out) == ThreeCmgInverse::Outcome::kSolved);
      for (const Eigen::Vector3d& t : out) {
        double travel = held_travel;
        for (int j = 0; j < 3; ++j) travel = std::max(travel, std::abs(wrap_angle(t[j] - theta0[abc[j]])));
        if (best < 0.0 || travel < best) best = travel;
      }
    }
    more = false;
    for (int j = 0; j < m && !more; ++j) {
      more = ++k[j] < samples;
      if (!more) k[j] = 0;
    }
  }
  return best;
}

}  // namespace

TEST_CASE("3 CMGs (the pyramid with CMG 1 failed): T is that of the least-travel ThreeCmgInverse solution at h0") {
  const CmgArray arr = standard_pyramid(4).without({1}, "array.failed");
  REQUIRE(arr.size() == 3);
  const Spacecraft sc = other_spacecraft(arr, angles_deg({-30, 30, -30}));
  const ArrayGimbalSearch search(arr, sc.theta0_rad, 100);
  CHECK(search.held().empty());
  // The direct choice: every solution of the three CMGs at h0, the least ‖wrap(θ - θ0)‖∞.
  const std::array<int, 3> abc = ThreeCmgInverse::conditioned_order(arr, {0, 1, 2});
  const ThreeCmgInverse inverse(arr, abc,
                                Eigen::Vector3d(sc.theta0_rad[abc[0]], sc.theta0_rad[abc[1]], sc.theta0_rad[abc[2]]));
  auto direct = [&](const Eigen::Vector3d& h0) {
    std::vector<Eigen::Vector3d> out;
    REQUIRE(inverse.solve(h0, 10.0, out) == ThreeCmgInverse::Outcome::kSolved);
    GimbalSearch::Result best;
    for (const Eigen::Vector3d& t : out) {
      GimbalVector theta(3);
      for (int j = 0; j < 3; ++j) theta[abc[j]] = t[j];
      const double travel = travel_inf(theta, sc.theta0_rad);
      if (best.found && travel >= best.travel_rad) continue;
      best.found = true, best.travel_rad = travel, best.theta_rad = theta;
    }
    return best;
  };
  const ManeuverPlanner planner(sc, ApproximateOptions{});
  int ok = 0, infeasible = 0;
  for (double angle_deg : {10.0, 60.0, 150.0})
    for (const Eigen::Vector3d& axis : make_direction_set("fibonacci:20").directions) {
      const ManeuverEstimate e = planner.estimate(axis, angle_deg * kDeg);
      const ManeuverEstimate d = minimum_time_search(sc, axis, angle_deg * kDeg, 1e-6, direct);
      CAPTURE(angle_deg);
      CAPTURE(axis.transpose());
      REQUIRE(e.status == d.status);
      if (e.status != EstimateStatus::kOk) {
        ++infeasible;
        continue;
      }
      ++ok;
      CHECK(e.T_s == doctest::Approx(d.T_s).epsilon(1e-12));
      CHECK(e.gimbal_travel_rad == doctest::Approx(d.gimbal_travel_rad).epsilon(1e-12));
      REQUIRE(e.theta_c_rad.size() == 3);
      // θc makes the coast momentum, h_mag along -Jα̂ (Eq. 32).
      const Eigen::Vector3d h = cmg_momentum(sc, e.theta_c_rad, sc.hw_Nms);
      CHECK((h + e.h_mag_Nms * (sc.J_kgm2 * axis).normalized()).norm() < 1e-9 * sc.hw_Nms);
    }
  MESSAGE(ok << " maneuvers, " << infeasible << " infeasible");
  CHECK(ok > 50);
}

TEST_CASE("3, 5 and 6 CMGs: the exact roots give the T of the sampled search, maneuver by maneuver") {
  // Coarser held grids than the paper's (the sampled search costs 256 samples a branch at every grid point).
  struct Case {
    CmgArray array;
    GimbalVector theta0;
    int samples;
  };
  const std::vector<Case> cases = {{standard_pyramid(4).without({1}, "array.failed"), angles_deg({-30, 30, -30}), 100},
                                   {standard_pyramid(5), angles_deg({10, -20, 30, 0, -15}), 24},
                                   {standard_pyramid(6), angles_deg({0, 0, 0, 0, 0, 0}), 12}};
  double worst = 0.0;
  int compared = 0;
  for (const Case& c : cases) {
    const Spacecraft sc = other_spacecraft(c.array, c.theta0);
    ApproximateOptions options;
    options.theta4_samples = c.samples;
    const ManeuverPlanner planner(sc, options);
    for (double angle_deg : {20.0, 120.0})
      for (const Eigen::Vector3d& axis :
           make_direction_set(test::kSanitized ? "fibonacci:3" : "fibonacci:6").directions) {
        const ManeuverEstimate fast = planner.estimate(axis, angle_deg * kDeg);
        const ManeuverEstimate sampled = approximate_minimum_time_sampled(sc, axis, angle_deg * kDeg, options);
        CAPTURE(c.array.size());
        CAPTURE(angle_deg);
        CAPTURE(axis.transpose());
        REQUIRE(fast.status == sampled.status);
        if (fast.status != EstimateStatus::kOk) continue;
        worst = std::max(worst, std::abs(fast.T_s - sampled.T_s) / sampled.T_s);
        CHECK(fast.gimbal_travel_rad == doctest::Approx(sampled.gimbal_travel_rad).epsilon(1e-6));
        CHECK(fast.theta_c_rad.size() == c.array.size());
        ++compared;
      }
  }
  MESSAGE(compared << " maneuvers, max relative difference in T " << worst);
  CHECK(compared > (test::kSanitized ? 12 : 25));
  CHECK(worst <= ApproximateOptions{}.h_tolerance_rel);
}

TEST_CASE("5 and 6 CMGs: the search's least travel against a brute-force scan of the full grid of held angles") {
  // Random h0 inside the envelope. 5 CMGs: the search's grid is the full one (100 x 100), and it must find the same
  // least travel. 6 CMGs: its third held CMG has a fifth of the angles (a subset of the full grid's), so it can never
  // beat the full grid; the test measures how far above it stays.
  struct Case {
    CmgArray array;
    GimbalVector theta0;
    int draws;
  };
  const std::vector<Case> cases = {{standard_pyramid(5), angles_deg({10, -20, 30, 0, -15}), 60},
                                   {standard_pyramid(6), angles_deg({0, 0, 0, 0, 0, 0}), 25}};
  std::mt19937_64 rng(33);
  for (const Case& c : cases) {
    const ArrayGimbalSearch search(c.array, c.theta0, 100);
    REQUIRE(static_cast<int>(search.held().size()) == c.array.size() - 3);
    int equal = 0, found = 0;
    double worst_excess = 0.0, excess_sum = 0.0;
    for (int d = 0; d < c.draws; ++d) {
      const Eigen::Vector3d h0 = random_h0(c.array, rng);
      const double brute = brute_force_travel(c.array, c.theta0, search.held(), 100, h0);
      const GimbalSearch::Result r = search.nearest_on_grid(h0);
      CAPTURE(h0.transpose());
      REQUIRE(r.found == (brute >= 0.0));
      if (!r.found) continue;
      ++found;
      CHECK(search.travel_on_grid(h0) == doctest::Approx(r.travel_rad).epsilon(1e-12));
      CHECK(search.travel_on_grid(h0, r.travel_rad + 1e-6) == doctest::Approx(r.travel_rad).epsilon(1e-12));
      const double below = search.travel_on_grid(h0, 0.9 * r.travel_rad);
      CHECK((below == -2.0 || below > 0.9 * r.travel_rad));  // nothing within the bound
      CHECK((c.array.momentum(r.theta_rad, 1.0) - h0).norm() < 1e-9);
      CHECK(r.travel_rad == doctest::Approx(travel_inf(r.theta_rad, c.theta0)).epsilon(1e-12));
      CHECK(r.travel_rad >= brute - 1e-9);
      const double excess = r.travel_rad - brute;
      equal += excess <= 1e-9;
      worst_excess = std::max(worst_excess, excess);
      excess_sum += excess;
    }
    MESSAGE(c.array.size() << " CMGs: " << equal << " of " << found << " at the full grid's least travel; mean excess "
                           << excess_sum / found << " rad, worst " << worst_excess << " rad");
    CHECK(found == c.draws);
    if (c.array.size() == 5) CHECK(equal == found);
    // 6 CMGs: the third held CMG's grid spacing is 18° (0.314 rad); measured: MESSAGE above.
    if (c.array.size() == 6) CHECK(excess_sum / found < 0.06);
    if (c.array.size() == 6) CHECK(worst_excess < 0.314);
  }
}

TEST_CASE("The held CMGs leave three well-conditioned ones: CMG 4 of four, as on the roof, and n - 3 of any n") {
  CHECK(ArrayGimbalSearch(standard_pyramid(4), GimbalVector::Zero(4), 100).held() == std::vector<int>{3});
  for (int n = 3; n <= 8; ++n) {
    const CmgArray arr = standard_pyramid(n);
    const ArrayGimbalSearch search(arr, GimbalVector::Zero(n), 100);
    CAPTURE(n);
    REQUIRE(static_cast<int>(search.held().size()) == n - 3);
    double best = 0.0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        const auto& h = search.held();
        if (std::find(h.begin(), h.end(), i) == h.end() && std::find(h.begin(), h.end(), j) == h.end())
          best = std::max(best, arr.gimbal_axis(i).cross(arr.gimbal_axis(j)).norm());
      }
    CHECK(best >= 0.5);
    for (int j = 0; j < n - 3; ++j) CHECK(search.held_samples()[j] == (j < 2 ? 100 : n == 6 ? 20 : 10));
  }
  CHECK_THROWS_AS(ArrayGimbalSearch(standard_pyramid(5), GimbalVector::Zero(4), 100), std::invalid_argument);
}
