#pragma once

#include <algorithm>
#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "cmg/spacecraft.h"
#include "cmg/three_cmg_inverse.h"
#include "maneuver/gimbal_search.h"

namespace cmgatlas {

/// Section 4.3 for any array of 3 to 8 CMGs but the roof (whose search is GimbalSearch): the gimbal angles nearest θ0
/// (in ‖wrap(θ - θ0)‖∞) that make a momentum. m = n - 3 CMGs are held on a grid of angles (Section 4.3's θ4 grid,
/// per held CMG) and the other three are solved at each grid point: every solution, and on a continuum (CMGs whose
/// momenta cancel) its member nearest θ0, as the roof's free pair. Built once per θ0 and shared, read-only, by all
/// maneuvers of a map.
///
/// - n = 3: nothing is held; the solutions at h0 themselves, the least travel.
/// - n = 4: one held CMG (CMG 4 unless that leaves three ill-conditioned CMGs); every grid angle.
/// - n ≥ 5: the grid is the product of the held CMGs' grids: `samples` angles for the first two held CMGs, and
///   extra_samples() for each further one (a fifth for n = 6, a tenth for n = 7 and 8), as the cost of a search grows
///   with the product (the test against a brute-force scan of the full grid of `samples` angles for every held CMG
///   measures what the coarser grids lose: array_gimbal_search_test.cpp).
/// Every grid point that can matter is visited: depth first over the held CMGs, each one's angles in order of its
/// own travel |wrap(θ_i − θ0_i)|, a lower bound of every solution's travel there, while it stays below the best
/// travel found. The result is the grid's least travel, as the paper's θ4 grid gives it.
class ArrayGimbalSearch {
 public:
  /// How the three CMGs' solutions are found at a grid point. kExact: ThreeCmgInverse's roots within the travel that
  /// can still matter (array_inverse_kinematics where that closed form degenerates, as on a continuum). kSampled:
  /// array_inverse_kinematics' sampled roots (256 a branch) of every solution, the search before kExact, kept as its
  /// baseline for tests and benchmarks.
  enum class Roots { kExact, kSampled };

  /// `samples` held angles over [-π, π) per held CMG, endpoint excluded (Section 4.3's θ4 grid; the paper uses 100).
  /// `theta0_rad` has one angle per CMG of `array`.
  ArrayGimbalSearch(const CmgArray& array, GimbalAngles theta0_rad, int samples, Roots roots = Roots::kExact);

  /// The solution of least travel for h0 = h_cmg / hw [-]: of those within 1e-12 rad of the least, the first in
  /// grid order for n = 4, in the depth-first order of the scan for n ≥ 5 (and in the order the solutions of one grid
  /// point are found).
  /// grid_index: the grid point (the held angles' indices, the first held CMG's slowest), 0 for n = 3.
  GimbalSearch::Result nearest_on_grid(const Eigen::Vector3d& h0) const;

  /// The travel [rad] of nearest_on_grid(h0)'s result alone, as the search over h_mag asks it (GimbalTravelFn):
  /// exact when it is at most max_travel_rad; otherwise a travel above it or -2; -1 when nothing has a solution.
  /// The scan stops where the held CMGs' own travel passes the best travel found or max_travel_rad.
  double travel_on_grid(const Eigen::Vector3d& h0, double max_travel_rad = GimbalSearch::kNoTravelBound) const;

  /// The held CMGs [0-based], m = n - 3 of them: the last CMGs whose removal leaves three well conditioned for
  /// ThreeCmgInverse (two gimbal axes at least 30° apart), else the set that leaves the best conditioned three.
  const std::vector<int>& held() const { return held_; }
  /// The grid angles of each held CMG, over [-π, π), endpoint excluded.
  const std::vector<int>& held_samples() const { return sizes_; }
  /// The grid angles of the third and further held CMGs (n ≥ 6, m = n - 3 held) for `samples` of the first two: a
  /// fifth for m = 3, a tenth beyond, at least 4.
  static int extra_samples(int samples, int m) { return std::max(4, m == 3 ? (samples + 4) / 5 : (samples + 9) / 10); }

 private:
  using GridPoint = std::array<int, 5>;  // the held CMGs' angle indices
  // The best solution so far: travel [rad], angles [rad] and grid point.
  struct Best {
    bool found = false;
    double travel_rad = 0.0;
    GimbalVector theta_rad;
    GridPoint k{};
  };
  // What a scan keeps: none above `max_travel_rad`; then with `ties`, a solution below the best by more than a tie
  // (nearest_on_grid's rule), without, any below the best (travel_on_grid's value).
  struct Scan {
    Best best;
    double max_travel_rad = GimbalSearch::kNoTravelBound;
    bool ties = true;
    bool cut = false;  // a grid point within max_travel_rad was skipped by the bound
  };
  // Calls visit(θ [rad], travel [rad]) for every solution at grid point k, where the held CMGs make all but r [-] of
  // h0 and travel `held_rad`, of travel at most max_travel_rad (kExact; perhaps some beyond it; kSampled: every one).
  template <class Visit>
  void visit_solutions(const GridPoint& k, const Eigen::Vector3d& r, double held_rad, const Eigen::Vector3d& h0,
                       double max_travel_rad, const Visit& visit) const;
  // Visits grid point k (see visit_solutions) and keeps what `scan` keeps.
  void improve(const GridPoint& k, const Eigen::Vector3d& r, double held_rad, const Eigen::Vector3d& h0,
               Scan& scan) const;
  // The depth-first scan from held CMG j on, the others before it at k with momentum r left and travel held_rad.
  void scan_from(int j, GridPoint& k, const Eigen::Vector3d& r, double held_rad, const Eigen::Vector3d& h0,
                 Scan& scan) const;
  // The bound a grid point's held travel must stay below (with ties: by more than a tie) to be visited.
  static double visit_bound(const Scan& scan);
  GimbalSearch::Result result_of(const Best& best) const;

  CmgArray array_;
  GimbalVector theta0_;
  std::vector<int> held_, sizes_, offsets_;  // held CMGs, their grid sizes, and where their tables start
  int samples_ = 0;
  Roots roots_ = Roots::kExact;
  std::array<int, 3> solved_{};                   // the other three, in ThreeCmgInverse::conditioned_order
  std::optional<ThreeCmgInverse> inverse_;        // of solved_
  std::vector<Eigen::Vector3d> held_momentum_;    // [-] held CMG j's unit momentum at grid angle k: [offsets_[j] + k]
  std::vector<double> held_angle_, held_travel_;  // [rad] its angle and |wrap(θ_j - θ0_j)| there
  std::vector<std::vector<std::pair<double, int>>> by_travel_;  // per held CMG: (its travel, k), ascending
};

}  // namespace cmgatlas
