#pragma once

namespace cmgatlas {

/// Minimum rest-to-rest drive time [s] of one gimbal over travel_rad [rad] with rate and acceleration bounds, Eq. 35:
/// 2√(d/θ̈max) (triangle, while that is < 2θ̇max/θ̈max), else d/θ̇max + θ̇max/θ̈max (trapezoid).
double gimbal_drive_time(double travel_rad, double rate_max_rad_s, double accel_max_rad_s2);

/// Largest travel [rad] a gimbal covers rest-to-rest in time T [s], the inverse of Eq. 35 (Eq. 34):
/// θ̈max T²/4 for T < 2θ̇max/θ̈max, else θ̇max T - θ̇max²/θ̈max.
/// Erratum: Eq. 34's first case is printed with θ̇max; it must be θ̈max (a bang-bang profile at ±θ̈max for T/2 each).
double gimbal_travel_in_time(double T_s, double rate_max_rad_s, double accel_max_rad_s2);

}  // namespace cmgatlas
