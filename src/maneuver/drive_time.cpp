#include "maneuver/drive_time.h"

#include <cmath>

namespace cmgatlas {

double gimbal_drive_time(double d, double rate_max, double accel_max) {
  // The triangle reaches θ̇max exactly when d = θ̇max²/θ̈max; both cases give 2θ̇max/θ̈max there.
  if (d * accel_max < rate_max * rate_max) return 2.0 * std::sqrt(d / accel_max);  // Eq. 35, first case
  return d / rate_max + rate_max / accel_max;                                      // Eq. 35, second case
}

double gimbal_travel_in_time(double T, double rate_max, double accel_max) {
  if (T * accel_max < 2.0 * rate_max) return accel_max * T * T / 4.0;  // Eq. 34 (corrected)
  return rate_max * T - rate_max * rate_max / accel_max;               // Eq. 34
}

}  // namespace cmgatlas
