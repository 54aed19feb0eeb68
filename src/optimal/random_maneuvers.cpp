#include "optimal/random_maneuvers.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

namespace cmgatlas {
namespace {

// Uniform in [0, 1) from the engine's top 53 bits (portable, unlike std::uniform_real_distribution).
double uniform01(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }
double uniform(std::mt19937_64& rng, double lo, double hi) { return lo + (hi - lo) * uniform01(rng); }

// A unit vector uniform on the sphere: z uniform in [-1, 1], longitude uniform.
Eigen::Vector3d unit_vector(std::mt19937_64& rng) {
  const double z = uniform(rng, -1.0, 1.0), lon = uniform(rng, 0.0, 2.0 * std::numbers::pi);
  const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {r * std::cos(lon), r * std::sin(lon), z};
}

// A uniform random rotation: a uniform unit quaternion (Shoemake's method).
Eigen::Matrix3d rotation(std::mt19937_64& rng) {
  const double u1 = uniform01(rng), u2 = uniform(rng, 0.0, 2.0 * std::numbers::pi),
               u3 = uniform(rng, 0.0, 2.0 * std::numbers::pi);
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  return Eigen::Quaterniond(a * std::cos(u2), a * std::sin(u2), b * std::cos(u3), b * std::sin(u3))
      .normalized()
      .toRotationMatrix();
}

}  // namespace

std::vector<RandomManeuver> random_maneuvers(std::uint64_t seed, int count) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  std::mt19937_64 rng(seed);
  std::vector<RandomManeuver> out;
  for (int i = 0; i < count; ++i) {
    RandomManeuver m;
    const Eigen::Vector3d moments(uniform(rng, 0.3, 3.0), uniform(rng, 0.3, 3.0), uniform(rng, 0.3, 3.0));
    const Eigen::Matrix3d R = rotation(rng);
    m.spacecraft.J_kgm2 = R * moments.asDiagonal() * R.transpose();
    m.spacecraft.J_kgm2 = 0.5 * (m.spacecraft.J_kgm2 + m.spacecraft.J_kgm2.transpose()).eval();
    m.spacecraft.hw_Nms = uniform(rng, 0.02, 0.2);
    m.spacecraft.gimbal_rate_max_rad_s = uniform(rng, 0.5, 4.0);
    m.spacecraft.gimbal_accel_max_rad_s2 = uniform(rng, 0.5, 4.0);
    const double a = uniform(rng, -90.0, 90.0) * kDeg, b = uniform(rng, -90.0, 90.0) * kDeg;
    const bool pair_family = uniform01(rng) < 0.5;
    m.spacecraft.theta0_rad = pair_family ? Vector4d(a, b, -a, -b) : Vector4d(a, -a, a, -a);
    m.axis = unit_vector(rng);
    m.angle_rad = (180.0 - uniform(rng, 0.0, 180.0)) * kDeg;  // (0°, 180°]
    char text[400];
    const Eigen::Matrix3d& J = m.spacecraft.J_kgm2;
    const Vector4d t0 = m.spacecraft.theta0_rad / kDeg;
    std::snprintf(text, sizeof text,
                  "J [[%.4g,%.4g,%.4g],[%.4g,%.4g,%.4g],[%.4g,%.4g,%.4g]] hw %.4g rate %.4g accel %.4g "
                  "theta0 [%.4g,%.4g,%.4g,%.4g] axis [%.4f,%.4f,%.4f] angle %.4g deg",
                  J(0, 0), J(0, 1), J(0, 2), J(1, 0), J(1, 1), J(1, 2), J(2, 0), J(2, 1), J(2, 2), m.spacecraft.hw_Nms,
                  m.spacecraft.gimbal_rate_max_rad_s, m.spacecraft.gimbal_accel_max_rad_s2, t0[0], t0[1], t0[2], t0[3],
                  m.axis[0], m.axis[1], m.axis[2], m.angle_rad / kDeg);
    m.description = text;
    out.push_back(m);
  }
  return out;
}

}  // namespace cmgatlas
