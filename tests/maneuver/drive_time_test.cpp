#include <algorithm>
#include <cmath>

#include <doctest/doctest.h>

#include "maneuver/drive_time.h"
#include "test_support.h"

using namespace cmgatlas;

namespace {

// Largest rest-to-rest travel in time T: the rate is bounded by the acceleration from rest, by θ̇max and by the
// braking to rest, v(t) = min(θ̈max t, θ̇max, θ̈max (T - t)). Integrated with the midpoint rule.
double simulated_travel(double T, double rate_max, double accel_max) {
  const int n = 200000;
  const double dt = T / n;
  double x = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) * dt;
    x += std::min({accel_max * t, rate_max, accel_max * (T - t)}) * dt;
  }
  return x;
}

}  // namespace

TEST_CASE("Triangle drive time: bang-bang 2√(d/θ̈max) (Eq. 35, first case)") {
  CHECK(gimbal_drive_time(0.25, 1.0, 2.0) == doctest::Approx(2.0 * std::sqrt(0.25 / 2.0)));
  CHECK(gimbal_drive_time(0.0, 1.0, 2.0) == 0.0);
}

TEST_CASE("Trapezoid drive time: d/θ̇max + θ̇max/θ̈max (Eq. 35, second case), continuous at the switch") {
  CHECK(gimbal_drive_time(2.0, 1.0, 2.0) == doctest::Approx(2.0 + 0.5));
  const double d_switch = 1.0 * 1.0 / 2.0;  // θ̇max²/θ̈max
  CHECK(gimbal_drive_time(d_switch * (1 - 1e-12), 1.0, 2.0) == doctest::Approx(gimbal_drive_time(d_switch, 1.0, 2.0)));
  CHECK(gimbal_drive_time(d_switch, 1.0, 2.0) == doctest::Approx(2.0 * 1.0 / 2.0));
}

TEST_CASE("Eq. 34 (corrected) inverts Eq. 35 and matches a simulated rest-to-rest profile") {
  for (double rate : {0.5, 1.0, 4.0}) {
    for (double accel : {0.7, 2.0, 4.0}) {
      for (double d : {0.01, 0.2, 1.0, 3.0}) {
        const double T = gimbal_drive_time(d, rate, accel);
        CHECK(gimbal_travel_in_time(T, rate, accel) == doctest::Approx(d).epsilon(1e-12));
        CHECK(simulated_travel(T, rate, accel) == doctest::Approx(d).epsilon(1e-4));
      }
    }
  }
}

TEST_CASE("Eq. 34 as printed (θ̇max T²/4 in the first case) disagrees with the simulated bang-bang travel") {
  // Erratum: with θ̇max = 1, θ̈max = 2 and T = 0.5 the printed form gives 0.0625 rad; the profile covers 0.125 rad.
  const double rate = 1.0, accel = 2.0, T = 0.5;
  const double printed = rate * T * T / 4.0;
  CHECK(simulated_travel(T, rate, accel) == doctest::Approx(0.125).epsilon(1e-4));
  CHECK(gimbal_travel_in_time(T, rate, accel) == doctest::Approx(0.125));
  CHECK(std::abs(printed - 0.125) > 0.05);
}
