#pragma once

#include <array>

#include "cmg/spacecraft.h"

namespace cmgatlas {

/// One inverse-kinematics solution: gimbal angles [rad] and the branch that produced it.
struct IkSolution {
  Vector4d theta_rad = Vector4d::Zero();
  int s2_sign = 1;      ///< sign of s2 in Eq. 41
  int branch_sign = 1;  ///< sign of the root in Eq. 44 (for h2 = 0: sign of c1 in Eq. 47)
};

/// All solutions for one θ4; at most four (sign of s2 × sign in Eq. 44).
struct IkSolutions {
  std::array<IkSolution, 4> solutions{};
  int count = 0;
  /// True when CMGs 1 and 3 must cancel (h2 = 0 and h3 - s2 = 0, "|v| = 0"): then θ3 = -θ1 with θ1 free. The two
  /// family members returned per s2 sign are those nearest θ0 (when given) in the pair's ∞-norm.
  bool has_free_pair = false;
};

/// Gimbal angles producing CMG momentum h0 = h_cmg / hw [-] for a given θ4 [rad] (Section 4.3, Eqs. 39–47).
///
/// Solved as geometry rather than through Eq. 45's division by h2: CMGs 1 and 3 must sum to p = (h2, h3 - s2) in the
/// y–z plane, so (c1, s1) = p/2 ± √(1/|p|² - 1/4) p⊥ with p⊥ = (-(h3 - s2), h2). This equals Eqs. 42–46 (Eq. 42's
/// linear term read as -(h3 - s2) s1) and Eq. 47 at h2 = 0, and it stays accurate as h2 → 0.
IkSolutions inverse_kinematics(const Eigen::Vector3d& h0, double theta4_rad, const Vector4d* theta0_rad = nullptr);

}  // namespace cmgatlas
