#include "maneuver/gimbal_search.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <numeric>
#include <optional>

#include "cmg/roof_array.h"

namespace cmgatlas {
namespace {

constexpr double kFreePairRho2 = 1e-24;  // |p|² below which CMGs 1 and 3 cancel exactly (IK's |v| = 0 case)
constexpr double kThetaTol = 1e-10;      // [rad] bracket of the exact-mode refinement in θ4
constexpr double kInvPhi = 0.6180339887498949;
// |h1| beyond 1 by less than this is the rounding of cos θ4 at a reachable edge, not out of reach.
constexpr double kReachSlack = 1e-12;
// Margins of the scan's square-root-free test of Eq. 43, far above the rounding of the squares it compares: on R²
// = 4 - h2² (the rounding of 4 - h2² + b² matters when R is small) and on R itself [-].
constexpr double kReachPrefilterSq = 1e-12, kReachPrefilter = 1e-9;
// [-] rounding between the cos values of branch_cos_travel() and of the scan's own arithmetic (a few ulp of 1).
constexpr double kCosRounding = 1e-12;
// Candidates whose cos values m differ by less than kTieRel·(1 - m) + kTieAbs [-] tie, and the first in scan order
// (the least θ4 travel) wins. Ties are common (with h0x = 0 every θ4 with θ2 = -θ4 gives gimbals 1 and 3 the same
// angles), and rounding (seen up to 1.5e-15 in cos at 1.95 rad of travel) would otherwise pick among them. In travel
// that is below 1.4e-12 rad at 1.95 rad and 1.2e-13 rad at 0.01 rad.
constexpr double kTieRel = 1e-12, kTieAbs = 1e-15;
constexpr double tie_above(double m) { return m + kTieRel * (1.0 - m) + kTieAbs; }
// Every bound that prunes candidates (the hint's value, the caller's travel, the window's floors) is loosened by
// this [-]: the rounding between cos values, and the widest tie (at m = -1), so that no candidate a tie could make
// the winner is ever pruned.
constexpr double kPruneMargin = kCosRounding + 2.0 * kTieRel + kTieAbs;
// A segment narrows the window once it is this much shorter than the one it was last narrowed to: each narrowing
// costs a pass over the window, each probe a pass over part of it (0.05 measured fastest of 0.03, 0.05, 0.1, 0.2
// and 0.3 on bench approx's maneuvers).
constexpr double kNarrowRatio = 0.05;
// [-] the rounding of h0 = h_dir·h_mag/hw along a segment, whose components are O(1).
constexpr double kBoxEps = 1e-12;

// A closed interval of reals, for bounds over a box of h0.
struct Interval {
  double lo, hi;
};
Interval operator+(Interval a, Interval b) { return {a.lo + b.lo, a.hi + b.hi}; }
Interval operator-(Interval a, Interval b) { return {a.lo - b.hi, a.hi - b.lo}; }
Interval operator-(Interval a) { return {-a.hi, -a.lo}; }
Interval operator*(double k, Interval a) {
  return k >= 0.0 ? Interval{k * a.lo, k * a.hi} : Interval{k * a.hi, k * a.lo};
}
Interval operator*(Interval a, Interval b) {
  const double p1 = a.lo * b.lo, p2 = a.lo * b.hi, p3 = a.hi * b.lo, p4 = a.hi * b.hi;
  return {std::min({p1, p2, p3, p4}), std::max({p1, p2, p3, p4})};
}
Interval square(Interval a) {
  const double l2 = a.lo * a.lo, h2 = a.hi * a.hi;
  if (a.lo <= 0.0 && a.hi >= 0.0) return {0.0, std::max(l2, h2)};
  return {std::min(l2, h2), std::max(l2, h2)};
}
Interval min3(Interval a, Interval b, Interval c) {
  return {std::min({a.lo, b.lo, c.lo}), std::min({a.hi, b.hi, c.hi})};
}
// √max(0, x) over x ∈ [lo, hi] widened by kSqrtArgSlack [-]: the scan's argument x is the same expression of
// the same inputs, so it lies in [lo, hi] up to its own rounding, a few ulp of the O(1) terms it subtracts.
constexpr double kSqrtArgSlack = 1e-15;
Interval sqrt_of(double lo, double hi) {
  return {std::sqrt(std::max(0.0, lo - kSqrtArgSlack)), std::sqrt(std::max(0.0, hi + kSqrtArgSlack))};
}

// Branch b encodes (s2 sign, root sign): bit 1 set for s2 < 0, bit 0 set for the minus root.
constexpr int s2_sign_of(int b) { return (b & 2) ? -1 : 1; }
constexpr int root_sign_of(int b) { return (b & 1) ? -1 : 1; }

// The ranges [-] of the scan's value min_i cos(θi - θ0i) at one θ4 over a box of h0, for the two branches with one
// sign of s2 (plus: the + root of Eq. 44, minus: the - root), widened past rounding; `everywhere`: both branches have
// a solution at every h0 of the box.
struct SignRanges {
  Interval plus, minus;
  bool everywhere;
};
// None when neither branch has a solution anywhere in the box lo–hi. The intervals follow the scan's own arithmetic,
// operation by operation, so they hold the scan's rounded values too; the widening covers what rounding remains.
std::optional<SignRanges> sign_cos_ranges(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                          const GimbalSearch::GridPoint& p, int s2_sign,
                                          const std::array<double, 4>& c0, const std::array<double, 4>& s0) {
  constexpr double kWiden = 1e-11;  // [-] far above the rounding of the scan's values and of these
  // ρ² below which the ranges give up: kk = √(1/ρ² - 1/4) grows without bound as ρ → 0, and the free
  // pair's own case (ρ² < kFreePairRho2) lies there.
  constexpr double kNearFreePair = 1e-6;
  const Interval h1_raw{lo[0] - p.c4, hi[0] - p.c4};
  if (h1_raw.lo > 1.0 || h1_raw.hi < -1.0) return std::nullopt;  // Eq. 41 fails everywhere
  const Interval h1{std::max(h1_raw.lo, -1.0), std::min(h1_raw.hi, 1.0)};
  const Interval h1_sq = square(h1);
  const Interval s2_abs = sqrt_of(1.0 - h1_sq.hi, 1.0 - h1_sq.lo);
  const Interval s2 = s2_sign > 0 ? s2_abs : -s2_abs;
  const Interval m2_raw = c0[1] * -h1 + s0[1] * s2;  // c2 = -h1
  const Interval m2{std::min(p.cos_d4, m2_raw.lo), std::min(p.cos_d4, m2_raw.hi)};
  const Interval h2{lo[1], hi[1]}, h3{lo[2] - p.s4, hi[2] - p.s4};
  const Interval b = h3 - s2;
  const Interval rho2 = square(h2) + square(b);
  if (rho2.lo > 4.0 + kWiden) return std::nullopt;  // Eq. 43 fails everywhere
  if (rho2.lo < kNearFreePair) return SignRanges{{-2.0, m2.hi + kWiden}, {-2.0, m2.hi + kWiden}, false};
  const bool everywhere = h1_raw.lo >= -1.0 && h1_raw.hi <= 1.0 && rho2.hi <= 4.0 - kWiden;
  const Interval kk = sqrt_of(1.0 / rho2.hi - 0.25, 1.0 / rho2.lo - 0.25);  // decreasing in ρ²
  // As the scan: cos(θ1 - θ01) = A1 + sk·B1 and cos(θ3 - θ03) = A3 + sk·B3, sk = ±kk (Eqs. 44–46).
  const Interval A1 = (0.5 * c0[0]) * h2 + (0.5 * s0[0]) * b, B1 = s0[0] * h2 - c0[0] * b;
  const Interval A3 = (0.5 * s0[2]) * b - (0.5 * c0[2]) * h2, B3 = -(c0[2] * b + s0[2] * h2);
  const Interval kB1 = kk * B1, kB3 = kk * B3;
  const Interval plus = min3(m2, A1 + kB1, A3 + kB3), minus = min3(m2, A1 - kB1, A3 - kB3);
  return SignRanges{{plus.lo - kWiden, plus.hi + kWiden}, {minus.lo - kWiden, minus.hi + kWiden}, everywhere};
}

}  // namespace

GimbalSearch::GimbalSearch(const Vector4d& theta0, int n) : theta0_(theta0) {
  assert(n >= 1 && "GimbalSearch: need at least one θ4 sample");
  for (int i = 0; i < 4; ++i) {
    c0_[i] = std::cos(theta0[i]);
    s0_[i] = std::sin(theta0[i]);
  }
  c4_.resize(n);
  s4_.resize(n);
  cos_d4_.resize(n);
  for (int k = 0; k < n; ++k) {
    const double theta4 = -std::numbers::pi + 2.0 * std::numbers::pi * k / n;  // [-π, π), endpoint excluded
    c4_[k] = std::cos(theta4);
    s4_[k] = std::sin(theta4);
    cos_d4_[k] = c4_[k] * c0_[3] + s4_[k] * s0_[3];
  }
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cos_d4_[a] > cos_d4_[b]; });
  scan_.reserve(n);
  for (const int k : order) scan_.push_back(scan_point(k));
  // Free pair (θ3 = -θ1): the best member has cos = |cos((θ01 + θ03)/2)| for both gimbals.
  const double free_pair_cos = std::cos(0.5 * (theta0[0] + theta0[2]));
  free_pair_cos_ = std::abs(free_pair_cos);
  free_pair_root_bit_ = free_pair_cos >= 0.0 ? 0 : 1;  // which member (θ1 or θ1 + π) attains it
}

GimbalSearch::Scan GimbalSearch::scan_grid(const Eigen::Vector3d& h0, double bound,
                                           const std::vector<GridPoint>& points) const {
  // The winner and θ0's cos and sin are kept in locals: the compiler need not reload members at each θ4.
  double best = -2.0, beat = tie_above(best), top = -2.0;  // a later candidate wins only above `beat`
  int best_k = -1, best_b = -1;
  const double h2 = h0[1], h2_half = 0.5 * h0[1], h2sq = h0[1] * h0[1];
  if (h2sq > 4.0) return {};  // ρ ≥ |h2| > 2 on every branch (Eq. 43)
  // Eq. 43 needs |b| ≤ R = √(4 - h2²), b = h3 - s2; loosened by far more than its rounding, so that the test below
  // only skips branches that the exact test would reject too.
  const double R = std::sqrt(4.0 - h2sq + kReachPrefilterSq) + kReachPrefilter;
  const double h0x = h0[0], h0z = h0[2];
  const double c01 = c0_[0], s01 = s0_[0], c02 = c0_[1], s02 = s0_[1], c03 = c0_[2], s03 = s0_[2];
  for (const GridPoint& p : points) {
    const double cd4 = p.cos_d4;
    // θ4's own travel already exceeds the best (or the bound): so does every later θ4.
    if (cd4 <= beat || cd4 < bound) break;
    const double h1 = h0x - p.c4;
    if (std::abs(h1) > 1.0) continue;
    const double c2 = -h1;  // Eq. 41
    const double s2_sq = std::max(0.0, 1.0 - c2 * c2);
    const double h3 = h0z - p.s4;
    // Which signs of s2 = ±√s2_sq can give |h3 - s2| ≤ R, from s2_sq alone: most θ4 have neither, and skip the
    // square root.
    const double hi = h3 + R, lo = h3 - R;
    const bool plus = hi >= 0.0 && s2_sq <= hi * hi && (lo <= 0.0 || s2_sq >= lo * lo);
    const bool minus = lo <= 0.0 && s2_sq <= lo * lo && (hi >= 0.0 || s2_sq >= hi * hi);
    if (!plus && !minus) continue;
    const double s2_abs = std::sqrt(s2_sq);
    for (int bs = 0; bs < 2; ++bs) {
      if (bs == 1 && s2_abs == 0.0) break;
      if (!(bs == 0 ? plus : minus)) continue;
      const double s2 = bs == 0 ? s2_abs : -s2_abs;
      const double m2 = std::min(cd4, c2 * c02 + s2 * s02);
      if (m2 <= beat || m2 < bound) continue;
      const double b = h3 - s2;
      const double rho2 = h2sq + b * b;
      if (rho2 > 4.0) continue;  // Eq. 43: D < 0
      if (rho2 < kFreePairRho2) {
        const double m = std::min(m2, free_pair_cos_);
        top = std::max(top, m);
        if (m > beat) best = m, beat = tie_above(m), best_k = p.index, best_b = 2 * bs + free_pair_root_bit_;
        continue;
      }
      const double kk = std::sqrt(std::max(0.0, 1.0 / rho2 - 0.25));
      // Eqs. 44–46 for both roots sk = ±kk at once: c1 = h2/2 - sk·b, s1 = b/2 + sk·h2, c3 = c1 - h2, s3 = b - s1
      // give cos(θ1 - θ01) = A1 + sk·B1 and cos(θ3 - θ03) = A3 + sk·B3 (here B1 and B3 carry the factor kk).
      const double A1 = h2_half * c01 + 0.5 * b * s01, B1 = kk * (h2 * s01 - b * c01);
      const double A3 = 0.5 * b * s03 - h2_half * c03, B3 = -kk * (b * c03 + h2 * s03);
      const double m_plus = std::min({m2, A1 + B1, A3 + B3});
      top = std::max(top, m_plus);
      if (m_plus > beat) best = m_plus, beat = tie_above(m_plus), best_k = p.index, best_b = 2 * bs;
      if (kk == 0.0) continue;  // one root
      const double m_minus = std::min({m2, A1 - B1, A3 - B3});
      top = std::max(top, m_minus);
      if (m_minus > beat) best = m_minus, beat = tie_above(m_minus), best_k = p.index, best_b = 2 * bs + 1;
    }
  }
  return {best, top, best_k, best_b};
}

GimbalSearch::Result GimbalSearch::result_of(const Eigen::Vector3d& h0, int index, int branch) const {
  assert(index >= 0 && index < theta4_samples() && branch >= 0 && branch < 4);
  return make_result(h0, c4_[index], s4_[index], branch, index);
}

GimbalSearch::Result GimbalSearch::nearest_on_grid(const Eigen::Vector3d& h0) const {
  const Scan r = scan_grid(h0, -2.0, scan_);
  if (r.index < 0) return {};
  return make_result(h0, c4_[r.index], s4_[r.index], r.branch, r.index);
}

double GimbalSearch::travel_on_grid(const Eigen::Vector3d& h0, Hint& hint, double max_travel_rad,
                                    const Segment* segment) const {
  const std::vector<GridPoint>* points = &scan_;
  if (segment) {
    follow(*segment, hint);
    if (hint.window.narrowed) points = &hint.window.points;
  }
  // The hint's value is a candidate's value, so at most the best: a bound that prunes without changing the winner.
  double bound = -2.0;
  double c[4], s[4];
  const bool hint_solved = hint.index >= 0 && branch_angles(h0, c4_[hint.index], s4_[hint.index], hint.branch, c, s);
  if (hint_solved) bound = min_cos_travel(c, s) - kPruneMargin;
  // The caller's bound, as a cos loosened past the rounding of the scan's cos values (a few ulp of 1): every
  // candidate it prunes has a travel above max_travel_rad.
  const double cos_limit = max_travel_rad < std::numbers::pi ? std::cos(max_travel_rad) - kCosRounding : -2.0;
  const bool limited = cos_limit - kPruneMargin > bound;
  if (limited) bound = cos_limit - kPruneMargin;
  Scan r = scan_grid(h0, bound, *points);
  // Limited: the largest value is at least cos_limit when any candidate's is (the scan visits all of those); below
  // it, or none, means no travel within max_travel_rad.
  if (limited && (r.index < 0 || r.top < cos_limit)) return -2.0;
  if (r.index < 0 && bound > -2.0) r = scan_grid(h0, -2.0, *points);  // the hint was no solution here after all
  if (r.index < 0) return hint.index = -1, hint.branch = -1, -1.0;
  const bool same = hint_solved && r.index == hint.index && r.branch == hint.branch;  // its angles are at hand
  hint.index = r.index, hint.branch = r.branch;
  if (!same && !branch_angles(h0, c4_[r.index], s4_[r.index], r.branch, c, s)) return -1.0;
  // ‖wrap(θ - θ0)‖∞ is the travel of the gimbal with the smallest cos(θi - θ0i); its angle from one atan2.
  int worst = 0;
  double worst_cos = 2.0;
  for (int i = 0; i < 4; ++i) {
    const double cd = c[i] * c0_[i] + s[i] * s0_[i];
    if (cd < worst_cos) worst_cos = cd, worst = i;
  }
  return std::abs(std::atan2(s[worst] * c0_[worst] - c[worst] * s0_[worst], worst_cos));
}

void GimbalSearch::follow(const Segment& segment, Hint& hint) const {
  Window& w = hint.window;
  const Eigen::Vector3d lo = segment.a.cwiseMin(segment.b), hi = segment.a.cwiseMax(segment.b);
  // A segment outside the last one, or asking about a larger travel, starts a new search: the window no longer holds.
  const bool nested = w.length >= 0.0 && (lo.array() >= w.lo.array() - kBoxEps).all() &&
                      (hi.array() <= w.hi.array() + kBoxEps).all() && segment.max_travel_rad <= w.max_travel_rad;
  if (!nested) w = Window{};
  w.lo = lo, w.hi = hi, w.max_travel_rad = segment.max_travel_rad;
  const double length = (segment.b - segment.a).norm();
  if (w.length < 0.0) {
    w.length = length;  // the first segment (the whole range of h_mag) would keep nearly every θ4
  } else if (length < kNarrowRatio * w.length) {
    narrow(segment, hint.index, hint.branch, w);
    w.length = length;
  }
}

void GimbalSearch::narrow(const Segment& segment, int hint_index, int hint_branch, Window& window) const {
  // Interval bounds of the scan's tests over the segment's box, loosened past the rounding of h0 along it.
  const Eigen::Vector3d lo = segment.a.cwiseMin(segment.b).array() - kBoxEps;
  const Eigen::Vector3d hi = segment.a.cwiseMax(segment.b).array() + kBoxEps;
  if (!window.narrowed) window.points = scan_, window.narrowed = true;
  std::vector<GridPoint>& w = window.points;
  const double h2_sq_min = lo[1] > 0.0 ? lo[1] * lo[1] : (hi[1] < 0.0 ? hi[1] * hi[1] : 0.0);
  if (h2_sq_min > 4.0) {  // Eq. 43 fails everywhere on the segment
    w.clear();
    return;
  }
  const double R = std::sqrt(4.0 - h2_sq_min + kReachPrefilterSq) + 2.0 * kReachPrefilter;  // the scan's R at most
  // The scan stops at the first θ4 whose cos(θ4 - θ04) is below its bound, which is at least this.
  const double cos_floor = segment.max_travel_rad < std::numbers::pi
                               ? std::cos(segment.max_travel_rad) - kCosRounding - kPruneMargin - kCosRounding
                               : -2.0;
  // The hint's branch, where it has a solution on the whole segment, bounds every scan's best on it from below: a θ4
  // whose every branch stays below that bound (less a tie) can never win there.
  double best_floor = -3.0;
  if (hint_index >= 0) {
    const std::optional<SignRanges> r =
        sign_cos_ranges(lo, hi, scan_point(hint_index), s2_sign_of(hint_branch), c0_, s0_);
    if (r && r->everywhere) best_floor = (root_sign_of(hint_branch) > 0 ? r->plus : r->minus).lo - kPruneMargin;
  }
  size_t kept = 0;
  for (const GridPoint& p : w) {
    if (p.cos_d4 < cos_floor) break;
    // Eq. 41: h1 = h0x - c4 over [h1_lo, h1_hi] must meet [-1, 1].
    const double h1_lo = lo[0] - p.c4, h1_hi = hi[0] - p.c4;
    if (h1_lo > 1.0 || h1_hi < -1.0) continue;
    const double ca = std::max(h1_lo, -1.0), cb = std::min(h1_hi, 1.0);
    const double h1_sq_max = std::max(ca * ca, cb * cb);
    const double h1_sq_min = (ca <= 0.0 && cb >= 0.0) ? 0.0 : std::min(ca * ca, cb * cb);
    // |s2| over [s_min, s_max] (squares below); s2 = +|s2| or -|s2| must lie in [s2_lo, s2_hi] = [h3_min - R,
    // h3_max + R] (Eq. 43).
    const double s_min_sq = std::max(0.0, 1.0 - h1_sq_max) - kBoxEps, s_max_sq = 1.0 - h1_sq_min + kBoxEps;
    const double s2_lo = lo[2] - p.s4 - R, s2_hi = hi[2] - p.s4 + R;
    const bool plus = (s2_lo <= 0.0 || s_max_sq >= s2_lo * s2_lo) && s2_hi >= 0.0 && s_min_sq <= s2_hi * s2_hi;
    const bool minus = s2_lo <= 0.0 && s_min_sq <= s2_lo * s2_lo && (s2_hi >= 0.0 || s_max_sq >= s2_hi * s2_hi);
    if (!plus && !minus) continue;
    if (best_floor > -2.0) {
      bool can_win = false;
      for (const int sign : {1, -1}) {
        if (!(sign > 0 ? plus : minus)) continue;
        const std::optional<SignRanges> r = sign_cos_ranges(lo, hi, p, sign, c0_, s0_);
        if (r && std::max(r->plus.hi, r->minus.hi) >= best_floor) {
          can_win = true;
          break;
        }
      }
      if (!can_win) continue;
    }
    w[kept++] = p;
  }
  w.resize(kept);
}

bool GimbalSearch::branch_angles(const Eigen::Vector3d& h0, double c4, double s4, int branch, double c[4],
                                 double s[4]) const {
  double h1 = h0[0] - c4;
  const double h2 = h0[1], h3 = h0[2] - s4;
  if (std::abs(h1) > 1.0 + kReachSlack) return false;
  h1 = std::clamp(h1, -1.0, 1.0);  // on the edge |h1| = 1 up to the rounding of cos θ4
  c[1] = -h1;
  s[1] = s2_sign_of(branch) * std::sqrt(std::max(0.0, 1.0 - c[1] * c[1]));
  const double b = h3 - s[1];
  const double rho2 = h2 * h2 + b * b;
  if (rho2 > 4.0) return false;
  if (rho2 < kFreePairRho2) {
    const double theta1 = 0.5 * (theta0_[0] - theta0_[2]) + (root_sign_of(branch) > 0 ? 0.0 : std::numbers::pi);
    c[0] = std::cos(theta1), s[0] = std::sin(theta1), c[2] = c[0], s[2] = -s[0];
  } else {
    const double sk = root_sign_of(branch) * std::sqrt(std::max(0.0, 1.0 / rho2 - 0.25));
    c[0] = 0.5 * h2 - sk * b, s[0] = 0.5 * b + sk * h2, c[2] = c[0] - h2, s[2] = b - s[0];
  }
  c[3] = c4, s[3] = s4;
  return true;
}

double GimbalSearch::branch_cos_travel(const Eigen::Vector3d& h0, double c4, double s4, int branch,
                                       Vector4d* theta) const {
  double c[4], s[4];
  if (!branch_angles(h0, c4, s4, branch, c, s)) return -2.0;
  if (theta)
    *theta = Vector4d(std::atan2(s[0], c[0]), std::atan2(s[1], c[1]), std::atan2(s[2], c[2]), std::atan2(s[3], c[3]));
  return min_cos_travel(c, s);
}

double GimbalSearch::min_cos_travel(const double c[4], const double s[4]) const {
  return std::min({c[0] * c0_[0] + s[0] * s0_[0], c[1] * c0_[1] + s[1] * s0_[1], c[2] * c0_[2] + s[2] * s0_[2],
                   c[3] * c0_[3] + s[3] * s0_[3]});
}

GimbalSearch::Result GimbalSearch::make_result(const Eigen::Vector3d& h0, double c4, double s4, int branch,
                                               int index) const {
  Result r;
  r.found = true;
  r.grid_index = index;
  Vector4d theta;
  r.cos_travel = branch_cos_travel(h0, c4, s4, branch, &theta);
  if (r.cos_travel < -1.0) return {};  // the branch is not reachable there: never a result with unset angles
  r.theta_rad = theta;
  r.travel_rad = gimbal_travel_inf(theta, theta0_);
  return r;
}

GimbalSearch::Result GimbalSearch::nearest_continuous(const Eigen::Vector3d& h0) const {
  std::array<Branch, 4> branches{};
  for (const GridPoint& p : scan_) {
    const int k = p.index;
    const double cd4 = p.cos_d4;
    double worst_branch = 2.0;
    for (const Branch& br : branches) worst_branch = std::min(worst_branch, br.cos_travel);
    if (cd4 <= worst_branch) break;  // no branch can improve here or at any later θ4
    for (int b = 0; b < 4; ++b) {
      if (cd4 <= branches[b].cos_travel) continue;
      const double v = branch_cos_travel(h0, c4_[k], s4_[k], b, nullptr);
      if (v > branches[b].cos_travel) branches[b] = {v, k};
    }
  }
  const int n = theta4_samples();
  const double step = 2.0 * std::numbers::pi / n;
  double best = -2.0, best_theta4 = 0.0;
  int best_b = -1, best_k = -1;
  bool best_refined = false;
  for (int b = 0; b < 4; ++b) {
    if (branches[b].index < 0) continue;
    const double t_grid = -std::numbers::pi + step * branches[b].index;
    auto f = [&](double t4) { return branch_cos_travel(h0, std::cos(t4), std::sin(t4), b, nullptr); };
    // Golden-section maximisation of the branch's cos-travel over the two neighbouring grid intervals.
    double lo = t_grid - step, hi = t_grid + step;
    double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
    double f1 = f(x1), f2 = f(x2);
    double b_val = branches[b].cos_travel, b_t = t_grid;
    while (hi - lo > kThetaTol) {
      if (f1 >= f2) {
        hi = x2, x2 = x1, f2 = f1;
        x1 = hi - kInvPhi * (hi - lo), f1 = f(x1);
      } else {
        lo = x1, x1 = x2, f1 = f2;
        x2 = lo + kInvPhi * (hi - lo), f2 = f(x2);
      }
      if (f1 > b_val) b_val = f1, b_t = x1;
      if (f2 > b_val) b_val = f2, b_t = x2;
    }
    if (b_val > best)
      best = b_val, best_theta4 = b_t, best_b = b, best_k = branches[b].index, best_refined = b_t != t_grid;
  }
  if (best_b < 0) return {};
  // Unrefined, the grid's own cos and sin: std::cos of the recomputed θ4 can round past a reachable edge.
  if (!best_refined) return make_result(h0, c4_[best_k], s4_[best_k], best_b, best_k);
  return make_result(h0, std::cos(best_theta4), std::sin(best_theta4), best_b, best_k);
}

}  // namespace cmgatlas
