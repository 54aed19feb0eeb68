#pragma once

#include <array>
#include <vector>

#include "cmg/spacecraft.h"

namespace cmgatlas {

/// The gimbal angles nearest θ0 (in ‖wrap(θ - θ0)‖∞) that produce a momentum, over a θ4 grid (Section 4.3,
/// Eq. 36).
/// Built once per θ0 and shared, read-only, by all maneuvers of a map.
class GimbalSearch {
 public:
  /// theta4_samples equally spaced θ4 over [-π, π), endpoint excluded (the paper uses 100).
  GimbalSearch(const Vector4d& theta0_rad, int theta4_samples);

  /// Best candidate of one search. `cos_travel` = min_i cos(θi - θ0i): the larger, the shorter the travel.
  struct Result {
    bool found = false;
    double cos_travel = -2.0;
    double travel_rad = 0.0;  ///< [rad] ‖wrap(θ - θ0)‖∞
    GimbalVector theta_rad = GimbalVector::Zero(4);
    int grid_index = -1;
  };

  /// Paper mode: the best of all branch solutions at the grid θ4 values, for h0 = h_cmg / hw [-]. Of candidates that
  /// tie (their cos travel within rounding), the first in scan order wins: the least θ4 travel.
  /// Branch and bound: θ4 values are visited in order of their own travel, and the scan stops once θ4's travel alone
  /// exceeds the best candidate's. Uses cos(Δθ) = c·c0 + s·s0 to rank travel, so it takes no atan2 in the loop.
  Result nearest_on_grid(const Eigen::Vector3d& h0) const;

  /// One θ4 of the grid [-], as the scan reads it.
  struct GridPoint {
    double c4 = 1.0, s4 = 0.0;
    double cos_d4 = 1.0;  ///< cos(θ4 - θ04)
    int index = -1;       ///< in the grid
  };

  /// The θ4 a scan on a segment of h0 can need, in scan order (`narrowed`: `points` holds them; else all of them).
  /// Kept are the θ4 that Eqs. 41 and 43 (as the scan tests them) can solve somewhere on the segment, whose own travel
  /// is within the segment's largest, and (when the last winner's branch has a solution on the whole segment) some
  /// branch of which can reach that branch's lower bound there, less a tie. `length` [-]: the segment's at the last
  /// narrowing (-1: none seen yet); `lo`, `hi`, `max_travel_rad`: the last segment's box and travel bound.
  struct Window {
    std::vector<GridPoint> points;
    double length = -1.0;
    bool narrowed = false;
    Eigen::Vector3d lo = Eigen::Vector3d::Zero(), hi = Eigen::Vector3d::Zero();
    double max_travel_rad = 0.0;
  };

  /// The last result's grid index and branch, carried from one call of travel_on_grid() to the next, and the window
  /// of the segments the calls gave.
  struct Hint {
    int index = -1, branch = -1;
    Window window;
  };

  /// A segment of h0 [-] (a-b) that holds a call's h0 and lies inside the segment of every earlier call with one on
  /// the same hint (the golden-section search's nested brackets), and the largest travel [rad] any call on it, now
  /// or later, asks about.
  struct Segment {
    Eigen::Vector3d a, b;
    double max_travel_rad = kNoTravelBound;
  };
  /// The travel [rad] of nearest_on_grid(h0) alone (the same θ4 and branch; the angles are not formed), or -1 when
  /// no θ4 has a solution. For the search over h_mag, whose successive h0 are close: the hint's value for this h0
  /// bounds the scan from below, so fewer θ4 are visited, and the winner is the same (ties as nearest_on_grid's).
  /// `hint` is updated to this call's winner.
  /// `max_travel_rad` bounds the answer: when no candidate's travel is at most it, the scan may stop early and
  /// return -2 (the hint is then left as it was). A candidate within the bound is always found and returned exactly.
  /// `segment`, when given, must hold h0. While the segments of successive calls on one hint are nested and their
  /// travel bounds do not grow (as the golden-section search's brackets are), the scan reads the hint's window (see
  /// Window), narrowed again once a segment is 20× shorter than at the last narrowing: the same answer with fewer θ4
  /// visited. A segment outside the last one, or with a larger travel bound, starts the window afresh.
  double travel_on_grid(const Eigen::Vector3d& h0, Hint& hint, double max_travel_rad = kNoTravelBound,
                        const Segment* segment = nullptr) const;
  static constexpr double kNoTravelBound = 10.0;  ///< [rad] above any travel (at most π)

  /// The result of grid index `index` and branch `branch` at h0: nearest_on_grid(h0) when they are the winner that
  /// travel_on_grid(h0, hint) left in its hint.
  Result result_of(const Eigen::Vector3d& h0, int index, int branch) const;

  /// Exact mode: the grid result of each branch, refined by a bounded 1-D minimiser in θ4 between the neighbouring
  /// grid values; the best refined branch wins. Never worse than nearest_on_grid().
  Result nearest_continuous(const Eigen::Vector3d& h0) const;

  int theta4_samples() const { return static_cast<int>(c4_.size()); }

 private:
  struct Branch {
    double cos_travel = -2.0;
    int index = -1;
  };
  // min_i cos(θi - θ0i) for branch b ∈ [0, 4) at θ4 = (c4, s4), or -2 when the branch has no solution there.
  double branch_cos_travel(const Eigen::Vector3d& h0, double c4, double s4, int branch, Vector4d* theta) const;
  Result make_result(const Eigen::Vector3d& h0, double c4, double s4, int branch, int index) const;
  // The branch-and-bound scan of nearest_on_grid over `points`: the winner's min-cos (`best`), the largest min-cos
  // seen (`top`; more than `best` by at most a tie), the winner's grid index (-1: none) and branch. θ4 values and
  // branches that cannot reach `bound` are skipped.
  struct Scan {
    double best = -2.0, top = -2.0;
    int index = -1, branch = -1;
  };
  Scan scan_grid(const Eigen::Vector3d& h0, double bound, const std::vector<GridPoint>& points) const;
  // The window policy of travel_on_grid for one more segment: start afresh, keep, or narrow.
  void follow(const Segment& segment, Hint& hint) const;
  // Keeps in the window only the θ4 described at Window, for the segment and the last winner (index -1: none).
  void narrow(const Segment& segment, int hint_index, int hint_branch, Window& window) const;
  GridPoint scan_point(int index) const { return {c4_[index], s4_[index], cos_d4_[index], index}; }
  double min_cos_travel(const double c[4], const double s[4]) const;  // min_i cos(θi - θ0i) [-]
  // cos and sin of θ1..θ4 for a branch (false when it has no solution there).
  bool branch_angles(const Eigen::Vector3d& h0, double c4, double s4, int branch, double c[4], double s[4]) const;

  Vector4d theta0_;
  std::array<double, 4> c0_{}, s0_{};
  std::vector<double> c4_, s4_, cos_d4_;
  std::vector<GridPoint> scan_;  // the grid by decreasing cos(θ4 - θ04): the scan order
  double free_pair_cos_ = 1.0;
  int free_pair_root_bit_ = 0;
};

}  // namespace cmgatlas
