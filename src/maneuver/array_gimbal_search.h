#pragma once

#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "cmg/spacecraft.h"
#include "cmg/three_cmg_inverse.h"
#include "maneuver/gimbal_search.h"

namespace cmgatlas {

/// Section 4.3 for any array of 4 CMGs: the gimbal angles nearest θ0 (in ‖wrap(θ - θ0)‖∞) that make a
/// momentum, over a grid of one held CMG's angle (θ4, as on the roof, unless CMGs 1–3 share one gimbal axis). At
/// each grid angle, every solution of the other three; on a continuum (CMGs whose momenta cancel) its member nearest
/// θ0, as the roof's free pair. Built once per θ0 and shared, read-only, by all maneuvers of a map (the roof has
/// GimbalSearch).
class ArrayGimbalSearch {
 public:
  /// How the three CMGs' solutions are found at a grid angle. kExact: ThreeCmgInverse's roots within the travel that
  /// can still matter (array_inverse_kinematics where that closed form degenerates, as on a continuum). kSampled:
  /// array_inverse_kinematics' sampled roots (256 a branch) of every solution, the search before kExact, kept as its
  /// baseline for tests and benchmarks.
  enum class Roots { kExact, kSampled };

  /// `samples` held angles over [-π, π), endpoint excluded (Section 4.3's θ4 grid; the paper uses 100).
  ArrayGimbalSearch(const CmgArray& array, const Vector4d& theta0_rad, int samples, Roots roots = Roots::kExact);

  /// The solution of least travel over every grid angle for h0 = h_cmg / hw [-]: of those within 1e-12 rad of the
  /// least, the first in grid order (and in the order the solutions of one grid angle are found).
  GimbalSearch::Result nearest_on_grid(const Eigen::Vector3d& h0) const;

  /// The travel [rad] of nearest_on_grid(h0)'s result alone, as the search over h_mag asks it (GimbalTravelFn):
  /// exact when it is at most max_travel_rad; otherwise a travel above it or -2; -1 when no grid angle has a solution.
  /// The grid angles are visited in order of the held CMG's own travel, a lower bound of theirs, until it passes the
  /// best travel found or max_travel_rad.
  double travel_on_grid(const Eigen::Vector3d& h0, double max_travel_rad = GimbalSearch::kNoTravelBound) const;

 private:
  // Calls visit(θ [rad], travel [rad]) for every solution at grid angle k of travel at most max_travel_rad (kExact;
  // perhaps some beyond it; kSampled: every one).
  template <class Visit>
  void visit_solutions(int k, const Eigen::Vector3d& h0, double max_travel_rad, const Visit& visit) const;

  CmgArray array_;
  Vector4d theta0_;
  int held_ = 3, samples_ = 0;
  Roots roots_ = Roots::kExact;
  std::array<int, 3> solved_{};                    // the other three, in ThreeCmgInverse::conditioned_order
  std::optional<ThreeCmgInverse> inverse_;         // of solved_
  std::vector<Eigen::Vector3d> held_momentum_;     // [-] the held CMG's unit momentum at each grid angle
  std::vector<double> held_travel_;                // [rad] |wrap(θ_held - θ0_held)| at each grid angle
  std::vector<std::pair<double, int>> by_travel_;  // (held_travel_, k), ascending
};

}  // namespace cmgatlas
