#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "cmg/spacecraft.h"

namespace cmgatlas {

/// One maneuver of a random scenario: a spacecraft and a rest-to-rest rotation.
struct RandomManeuver {
  Spacecraft spacecraft;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< [-] unit rotation axis, uniform on the sphere
  double angle_rad = 0.0;                           ///< [rad] uniform in (0, π]
  std::string description;                          ///< every value, for a failure report
};

/// `count` seeded random valid scenarios and maneuvers, the same for the same seed on every platform (the draws use
/// std::mt19937_64 and the engine's raw output only, not std's distributions, whose results vary between libraries):
/// - J: principal moments in [0.3, 3] kg*m^2 turned by a uniform random rotation (off-diagonal terms);
/// - hw in [0.02, 0.2] N*m*s, gimbal rate bound in [0.5, 4] rad/s, acceleration bound in [0.5, 4] rad/s^2;
/// - θ0 of zero momentum: [a, b, -a, -b] or [a, -a, a, -a] (the two families of Eq. 7), a and b in [-90°, 90°];
/// - the axis uniform on the sphere, the angle uniform in (0°, 180°].
std::vector<RandomManeuver> random_maneuvers(std::uint64_t seed, int count);

}  // namespace cmgatlas
