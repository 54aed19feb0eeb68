#include "cmg/envelope.h"

#include <cassert>
#include <cmath>
#include <numbers>

namespace cmgatlas {

std::string_view to_string(EnvelopeType type) {
  switch (type) {
    case EnvelopeType::k2Hx:
      return "2H-x";
    case EnvelopeType::k2Hy:
      return "2H-y";
    case EnvelopeType::k4H:
      return "4H";
    case EnvelopeType::kNotRoof:
      return "-";
  }
  return "?";
}

EnvelopeRadius envelope_radius(const Eigen::Vector3d& direction, double hw) {
  const double n = direction.norm();
  assert(n > 0.0 && "envelope_radius: zero direction");
  const double h1 = std::abs(direction[0]) / n, h2 = std::abs(direction[1]) / n, h3 = std::abs(direction[2]) / n;
  // Compare squares against 1/2 so that the boundary |ĥ1| = √2/2 belongs to the 2H face exactly
  // (Table 1). In the x–y plane one of |ĥ1|, |ĥ2| is ≥ √2/2; decide by the larger so that rounding
  // cannot send it to Eq. 29.
  if (h1 * h1 >= 0.5 || (h3 == 0.0 && h1 >= h2)) return {2.0 * hw / h1, EnvelopeType::k2Hx};  // Eq. 21
  if (h2 * h2 >= 0.5 || h3 == 0.0) return {2.0 * hw / h2, EnvelopeType::k2Hy};                // Eq. 23
  // Eq. 29 with 1 - 4ĥ1²ĥ2² = (1 - 2ĥ1ĥ2)(1 + 2ĥ1ĥ2) = ((ĥ1 - ĥ2)² + ĥ3²)((ĥ1 + ĥ2)² + ĥ3²),
  // which avoids the cancellation near the edges |ĥ1| = |ĥ2| = √2/2, ĥ3 → 0, where the printed form
  // loses all digits.
  const double denom = std::sqrt(((h1 - h2) * (h1 - h2) + h3 * h3) * ((h1 + h2) * (h1 + h2) + h3 * h3));
  return {4.0 * hw * h3 / denom, EnvelopeType::k4H};  // Eq. 29
}

bool is_in_momentum_set(const Eigen::Vector3d& h, double hw) {
  const double r = 2.0 * hw;
  const double x = std::abs(h[0]), y = std::abs(h[1]);
  if (x > r || y > r) return false;
  return std::abs(h[2]) <= std::sqrt(r * r - x * x) + std::sqrt(r * r - y * y);
}

double momentum_set_volume(double hw) { return 32.0 * std::numbers::pi * hw * hw * hw; }

}  // namespace cmgatlas
