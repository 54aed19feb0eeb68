#pragma once

#include <vector>

#include "cmg/cmg_array.h"

namespace cmgatlas {

/// Every gimbal solution of h_cmg(θ) = hw h0 for any array, with the gimbals beyond three held fixed.
///
/// For n CMGs the solutions form an (n − 3)-parameter family: `fixed_rad` gives the angles of the CMGs in `free`
/// (n − 3 of them, e.g. {3} for θ4 of a 4-CMG array, as the roof's Section 4.3); the other three are solved.
/// They are ordered (a, b, c) with b's gimbal axis least parallel to c's. For each θ_a, CMG b's angle follows in
/// closed form from g_c · (h0 − h_a − h_b) = 0: two roots, the branches, which meet where the root's argument
/// reaches ±1. What is left, w = h0 − h_a − h_b ⊥ g_c, must have |w| = 1 for CMG c. The residual |w|² − 1 is
/// scanned along θ_a on both branches, through their meeting points; every sign change is bisected and polished
/// by Newton's method on the three equations, and every local extremum of the residual is searched for a close
/// pair of roots (near a fold). A root where the residual only touches zero within 1e-14 is kept; one that
/// touches it less closely is missed (a measure-zero set of h0).
struct ArrayIkResult {
  std::vector<Eigen::VectorXd> solutions;  ///< [rad], n angles each (the fixed ones as given), distinct to 1e-9
  /// True when the residual vanishes along a whole stretch of a branch: a continuum of solutions for these fixed
  /// angles (CMGs whose momenta cancel, as the roof's CMGs 1 and 3). `solutions` then holds, per stretch, the member
  /// nearest θ0 in ‖wrap(θ - θ0)‖∞ among the samples, when θ0 is given, besides the discrete solutions.
  bool continuum = false;
};

/// h0 = h_cmg / hw [-]; `free` and `fixed_rad` of equal length n − 3 (distinct indices in [0, n)). `samples` per
/// branch of each stretch of θ_a (at least 16): fewer are faster; two roots closer than their spacing are still
/// found by the search at the residual's extrema, unless a third lies between them. When the three solved CMGs
/// share one gimbal axis there is no closed form for the second: no solutions are returned (hold another CMG).
ArrayIkResult array_inverse_kinematics(const CmgArray& array, const Eigen::Vector3d& h0, const std::vector<int>& free,
                                       const Eigen::VectorXd& fixed_rad, int samples = 1024,
                                       const Eigen::VectorXd* theta0_rad = nullptr);

}  // namespace cmgatlas
