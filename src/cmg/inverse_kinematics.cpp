#include "cmg/inverse_kinematics.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cmg/roof_array.h"

namespace cmgatlas {
namespace {

// Below this |p|² the pair 1–3 is treated as cancelling exactly (the |v| = 0 case).
constexpr double kFreePairRho2 = 1e-24;
// Relative slack for momenta on the envelope itself, which rounding puts a hair outside (|h1| or |p|/2 just above 1).
constexpr double kBoundarySlack = 1e-12;

}  // namespace

IkSolutions inverse_kinematics(const Eigen::Vector3d& h0, double theta4, const Vector4d* theta0) {
  IkSolutions out;
  const double c4 = std::cos(theta4), s4 = std::sin(theta4);
  const double h1 = h0[0] - c4, h2 = h0[1], h3 = h0[2] - s4;  // Eq. 39
  if (std::abs(h1) > 1.0 + kBoundarySlack) return out;
  const double c2 = std::clamp(-h1, -1.0, 1.0);  // Eq. 41
  const double s2_abs = std::sqrt(std::max(0.0, 1.0 - c2 * c2));
  for (int s2_sign : {1, -1}) {
    if (s2_sign < 0 && s2_abs == 0.0) break;  // s2 = 0: one solution, not two equal ones
    const double s2 = s2_sign * s2_abs;
    const double theta2 = std::atan2(s2, c2);
    const double b = h3 - s2;  // the pair 1–3 must give (c1 - c3, s1 + s3) = (h2, b)
    const double rho2 = h2 * h2 + b * b;
    if (rho2 > 4.0 * (1.0 + kBoundarySlack)) continue;  // Eq. 43: D < 0
    if (rho2 < kFreePairRho2) {
      out.has_free_pair = true;
      // θ3 = -θ1. Nearest θ0: θ1 = (a - c)/2 + kπ balances |θ1 - a| and |-θ1 - c|.
      const double a = theta0 ? (*theta0)[0] : 0.0, c = theta0 ? (*theta0)[2] : 0.0;
      for (int k = 0; k < 2; ++k) {
        const double theta1 = wrap_angle(0.5 * (a - c) + k * std::numbers::pi);
        out.solutions[out.count++] = {Vector4d(theta1, theta2, wrap_angle(-theta1), theta4), s2_sign, k == 0 ? 1 : -1};
      }
      continue;
    }
    const double k = std::sqrt(std::max(0.0, 1.0 / rho2 - 0.25));
    for (int sign : {1, -1}) {
      if (sign < 0 && k == 0.0) break;            // D = 0: a double root
      const double c1 = 0.5 * h2 - sign * k * b;  // Eq. 45
      const double s1 = 0.5 * b + sign * k * h2;  // Eq. 44
      const double c3 = c1 - h2, s3 = b - s1;     // Eq. 46
      out.solutions[out.count++] = {Vector4d(std::atan2(s1, c1), theta2, std::atan2(s3, c3), theta4), s2_sign, sign};
    }
  }
  return out;
}

}  // namespace cmgatlas
