#include "cmg/array_inverse_kinematics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace cmgatlas {
namespace {

// CMG i's unit momentum direction at θ: cos θ a_i + sin θ (g_i × a_i).
Eigen::Vector3d disk(const CmgArray& arr, int i, double theta) {
  return std::cos(theta) * arr.reference_dir(i) + std::sin(theta) * arr.gimbal_axis(i).cross(arr.reference_dir(i));
}

double angle_in_plane(const CmgArray& arr, int i, const Eigen::Vector3d& w) {
  return std::atan2(w.dot(arr.gimbal_axis(i).cross(arr.reference_dir(i))), w.dot(arr.reference_dir(i)));
}

// The three solved CMGs and the momentum r they must make.
class ThreeCmg {
 public:
  ThreeCmg(const CmgArray& arr, int a, int b, int c, const Eigen::Vector3d& r) : arr_(arr), a_(a), b_(b), c_(c), r_(r) {
    const Eigen::Vector3d& gc = arr.gimbal_axis(c);
    alpha_ = gc.dot(arr.reference_dir(b));
    beta_ = gc.dot(arr.gimbal_axis(b).cross(arr.reference_dir(b)));
    R_ = std::hypot(alpha_, beta_);  // |P_b g_c| > 0: b's axis not parallel to c's
    phase_ = std::atan2(beta_, alpha_);
    ga_x_aa_ = arr.gimbal_axis(a).cross(arr.reference_dir(a));
    gb_x_ab_ = arr.gimbal_axis(b).cross(arr.reference_dir(b));
  }

  // g_c·h_b(θ_b) = R cos(θ_b − phase) must equal q(θ_a) = g_c·(r − h_a(θ_a)); x = q / R.
  double x(double ta) const { return arr_.gimbal_axis(c_).dot(r_ - disk(arr_, a_, ta)) / R_; }

  // The stretches of θ_a where |x| ≤ 1, from x = (κ − ρ cos(θ_a − φ)) / R, a sinusoid (κ = g_c·r and
  // ρ cos(θ_a − φ) = g_c·h_a(θ_a)). Each is [lo, hi] with hi − lo ≤ 2π; `edged` when |x| = 1 at its ends,
  // where the two branches of θ_b meet; otherwise it is the whole turn and each branch closes on itself.
  struct Window {
    double lo, hi;
    bool edged;
  };
  std::vector<Window> windows() const {
    const Eigen::Vector3d& gc = arr_.gimbal_axis(c_);
    const double mu = gc.dot(arr_.reference_dir(a_)), nu = gc.dot(arr_.gimbal_axis(a_).cross(arr_.reference_dir(a_)));
    const double rho = std::hypot(mu, nu), phi = std::atan2(nu, mu), kappa = gc.dot(r_);
    const double pi = std::numbers::pi;
    if (rho < 1e-12 * R_) {  // x does not depend on θ_a
      if (std::abs(kappa) <= R_) return {{-pi, pi, false}};
      return {};
    }
    const double U = (kappa + R_) / rho, L = (kappa - R_) / rho;  // |x| ≤ 1 ⇔ cos(θ_a − φ) ∈ [L, U]
    if (L > 1.0 || U < -1.0) return {};
    const double psi_lo = U >= 1.0 ? 0.0 : std::acos(U), psi_hi = L <= -1.0 ? pi : std::acos(L);
    if (psi_lo == 0.0 && psi_hi == pi) return {{phi - pi, phi + pi, false}};
    if (psi_lo == 0.0) return {{phi - psi_hi, phi + psi_hi, true}};
    if (psi_hi == pi) return {{phi + psi_lo, phi + 2 * pi - psi_lo, true}};
    return {{phi + psi_lo, phi + psi_hi, true}, {phi - psi_hi, phi - psi_lo, true}};
  }

  // θ_b on a branch (±), with x clamped to [-1, 1] (the caller only asks where |x| ≤ 1 up to rounding).
  double theta_b(double ta, int branch) const { return phase_ + branch * std::acos(std::clamp(x(ta), -1.0, 1.0)); }

  // |w|² − 1, w = r − h_a − h_b (⊥ g_c by construction). θ_b − phase has cosine x and, on the branch, sine
  // ±√(1 − x²), so h_b follows from x without θ_b itself: one sine and cosine per call (the scan's cost).
  double residual(double ta, int branch) const {
    const Eigen::Vector3d ha = std::cos(ta) * arr_.reference_dir(a_) + std::sin(ta) * ga_x_aa_;
    const double xc = std::clamp(arr_.gimbal_axis(c_).dot(r_ - ha) / R_, -1.0, 1.0);
    const double sd = branch * std::sqrt(1.0 - xc * xc), cp = alpha_ / R_, sp = beta_ / R_;
    const Eigen::Vector3d hb = (cp * xc - sp * sd) * arr_.reference_dir(b_) + (sp * xc + cp * sd) * gb_x_ab_;
    return (r_ - ha - hb).squaredNorm() - 1.0;
  }

  // The full three angles at a root (θ_a, branch), polished by Newton's method on h_a + h_b + h_c = r.
  std::optional<Eigen::Vector3d> solve_at(double ta, int branch) const {
    const double tb = theta_b(ta, branch);
    const Eigen::Vector3d w = r_ - disk(arr_, a_, ta) - disk(arr_, b_, tb);
    Eigen::Vector3d t(ta, tb, angle_in_plane(arr_, c_, w));
    const int idx[3] = {a_, b_, c_};
    auto error = [&](const Eigen::Vector3d& th) {
      Eigen::Vector3d f = -r_;
      for (int k = 0; k < 3; ++k) f += disk(arr_, idx[k], th[k]);
      return f;
    };
    // Newton's steps while they reduce the error: near a singular state they may not, and the bisected root stays.
    Eigen::Vector3d f = error(t);
    for (int it = 0; it < 8 && f.norm() > 1e-15; ++it) {
      Eigen::Matrix3d J;
      for (int k = 0; k < 3; ++k) J.col(k) = arr_.gimbal_axis(idx[k]).cross(disk(arr_, idx[k], t[k]));
      const Eigen::Vector3d next = t - J.fullPivLu().solve(f), f_next = error(next);
      if (!(f_next.norm() < f.norm())) break;
      t = next, f = f_next;
    }
    if (!(f.norm() < 1e-9)) return std::nullopt;
    return t;
  }

 private:
  const CmgArray& arr_;
  int a_, b_, c_;
  Eigen::Vector3d r_;
  double alpha_ = 0, beta_ = 0, R_ = 0, phase_ = 0;
  Eigen::Vector3d ga_x_aa_, gb_x_ab_;  // g × a of CMGs a and b
};

// The root of a continuous g between a and b (either order) with g(a) g(b) ≤ 0, by bisection to rounding.
template <class G>
double bisect(const G& g, double a, double b) {
  double ga = g(a);
  for (int it = 0; it < 80 && std::abs(b - a) > 1e-15 * (1.0 + std::abs(a)); ++it) {
    const double mid = 0.5 * (a + b), gm = g(mid);
    if ((gm <= 0.0) == (ga <= 0.0))
      a = mid, ga = gm;
    else
      b = mid;
  }
  return 0.5 * (a + b);
}

double wrap(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

// The extremum of f on [a, b] (unimodal there) by golden section: the least f when `lowest`, else the greatest.
template <class G>
double golden_extremum(const G& f, double a, double b, bool lowest) {
  const double k = 0.5 * (std::sqrt(5.0) - 1.0);
  auto g = [&](double t) { return lowest ? f(t) : -f(t); };
  double c = b - k * (b - a), d = a + k * (b - a), gc = g(c), gd = g(d);
  for (int it = 0; it < 80 && std::abs(b - a) > 1e-15 * (1.0 + std::abs(a)); ++it) {
    if (gc < gd)
      b = d, d = c, gd = gc, c = b - k * (b - a), gc = g(c);
    else
      a = c, c = d, gc = gd, d = a + k * (b - a), gd = g(d);
  }
  return 0.5 * (a + b);
}

// One sample of a loop: θ_a, its branch, and whether it is an edge, where the two branches meet (|x| = 1).
struct LoopPoint {
  double t;
  int branch;
  bool edge;
};

// A closed loop of samples (cyclic: the last one's next is the first), with `period` added to θ_a across that wrap
// (2π for a whole-turn branch, 0 for an edged window, whose wrap is at an edge).
struct Loop {
  std::vector<LoopPoint> points;
  double period = 0.0;
};

// Bisects every sign change of the residual between neighbours of the loop, handing each root to `add`. Between two
// neighbours the branch is the one of the neighbour that is not an edge (at an edge both branches agree). Near a
// fold of the solution set (the three solved CMGs nearly singular) two roots can fall between neighbours: at each
// local extremum of the sampled residual, including those at edges and across the wrap, the extremum on each side is
// found, and the roots on either side of it, or the extremum itself when it touches zero, are added. Runs of zero
// residual (a continuum) are returned as index ranges.
template <class Add>
std::vector<std::pair<size_t, size_t>> scan_loop(const ThreeCmg& three, const Loop& loop, const Add& add) {
  const std::vector<LoopPoint>& p = loop.points;
  const size_t m = p.size();
  std::vector<double> f(m);
  for (size_t k = 0; k < m; ++k) f[k] = three.residual(p[k].t, p[k].branch);
  // The segment from point k to the next: its branch and its θ_a interval.
  struct Segment {
    int branch;
    double t0, t1;
  };
  auto segment = [&](size_t k) {
    const size_t j = (k + 1) % m;
    return Segment{p[k].edge ? p[j].branch : p[k].branch, p[k].t, p[j].t + (j == 0 ? loop.period : 0.0)};
  };
  // Runs of more than 8 zero samples, [first, last]: a continuum, which the root search leaves alone.
  std::vector<std::pair<size_t, size_t>> zero_runs;
  std::vector<char> in_run(m, 0);
  for (size_t k = 0; k < m;) {
    size_t e = k;
    while (e < m && std::abs(f[e]) < 1e-13) ++e;
    if (e - k > 8) {
      zero_runs.emplace_back(k, e - 1);
      std::fill(in_run.begin() + k, in_run.begin() + e, 1);
    }
    k = e > k ? e : k + 1;
  }
  auto crosses = [&](size_t k) { return (f[k] <= 0.0) != (f[(k + 1) % m] <= 0.0); };
  auto near_run = [&](size_t k) { return in_run[k] || in_run[(k + 1) % m] || in_run[(k + m - 1) % m]; };
  for (size_t k = 0; k < m; ++k) {
    if (!crosses(k) || in_run[k] || in_run[(k + 1) % m]) continue;
    const Segment sg = segment(k);
    add(bisect([&](double t) { return three.residual(t, sg.branch); }, sg.t0, sg.t1), sg.branch);
  }
  for (size_t k = 0; k < m; ++k) {
    const size_t before = (k + m - 1) % m, after = (k + 1) % m;
    const bool dip = f[k] > 0.0 && f[k] <= f[before] && f[k] <= f[after];
    const bool bump = f[k] <= 0.0 && f[k] >= f[before] && f[k] >= f[after];
    if ((!dip && !bump) || crosses(before) || crosses(k) || near_run(k)) continue;
    for (const Segment sg : {segment(before), segment(k)}) {
      auto res = [&](double t) { return three.residual(t, sg.branch); };
      const double t = golden_extremum(res, std::min(sg.t0, sg.t1), std::max(sg.t0, sg.t1), dip);
      const double ft = res(t);
      if (std::abs(ft) < 1e-14) {
        add(t, sg.branch);
      } else if ((ft <= 0.0) != (f[k] <= 0.0)) {
        add(bisect(res, sg.t0, t), sg.branch);
        add(bisect(res, t, sg.t1), sg.branch);
      }
    }
  }
  return zero_runs;
}

// The momentum r the three solved CMGs must make (h0 less the free CMGs' momenta at their fixed angles), and the
// indices of those three in `solved`.
Eigen::Vector3d momentum_to_solve(const CmgArray& arr, const Eigen::Vector3d& h0, const std::vector<int>& free,
                                  const Eigen::VectorXd& fixed, std::vector<int>* solved) {
  Eigen::Vector3d r = h0;
  for (int i = 0; i < arr.size(); ++i) {
    const auto it = std::find(free.begin(), free.end(), i);
    if (it == free.end())
      solved->push_back(i);
    else
      r -= disk(arr, i, fixed[it - free.begin()]);
  }
  return r;
}

// The solved CMGs as (a, b, c) and R = |g_b × g_c|.
struct SolvedOrder {
  int abc[3];
  double R;
};

// (a, b, c): b's axis least parallel to c's, for the best-conditioned closed form of θ_b.
SolvedOrder best_order(const CmgArray& arr, const std::vector<int>& solved) {
  SolvedOrder best{{solved[0], solved[1], solved[2]}, -1.0};
  for (int c = 0; c < 3; ++c)
    for (int b = 0; b < 3; ++b) {
      if (b == c) continue;
      const double R = arr.gimbal_axis(solved[b]).cross(arr.gimbal_axis(solved[c])).norm();
      if (R > best.R) best = {{solved[3 - b - c], solved[b], solved[c]}, R};
    }
  return best;
}

// The cosine spacing of `samples`, the same for every call with that count (a table per thread).
const std::vector<double>& cosine_spacing(int samples) {
  thread_local std::vector<double> spacing;
  if (spacing.size() != static_cast<size_t>(samples) + 1) {
    spacing.resize(samples + 1);
    for (int k = 0; k <= samples; ++k) spacing[k] = 0.5 * (1.0 - std::cos(std::numbers::pi * k / samples));
  }
  return spacing;
}

// Every closed loop of (θ_a, branch) of a window: a whole-turn window gives one per branch; an edged window one that
// runs along branch + from lo to hi and back along branch −. Samples crowd towards the edges (cosine spacing),
// where θ_b moves as the square root of the distance.
std::vector<Loop> window_loops(const ThreeCmg::Window& w, const std::vector<double>& spacing, int samples) {
  std::vector<Loop> loops;
  if (w.edged) {
    Loop l;
    l.points.reserve(2 * samples);
    for (int k = 0; k <= samples; ++k)  // + from lo to hi, both edges
      l.points.push_back({w.lo + spacing[k] * (w.hi - w.lo), 1, k == 0 || k == samples});
    for (int k = samples - 1; k >= 1; --k)  // − from hi back to lo, the edges not repeated
      l.points.push_back({w.lo + spacing[k] * (w.hi - w.lo), -1, false});
    loops.push_back(std::move(l));
  } else {
    for (int branch : {1, -1}) {  // each branch closes on itself (θ_a = lo + 2π)
      Loop l;
      l.points.reserve(samples);
      l.period = w.hi - w.lo;
      for (int k = 0; k < samples; ++k) l.points.push_back({w.lo + (w.hi - w.lo) * k / samples, branch, false});
      loops.push_back(std::move(l));
    }
  }
  return loops;
}

// A continuum's member (CMGs whose momenta cancel for every θ_a of the samples [first, last] of `l`) nearest θ0 in
// ‖wrap(θ − θ0)‖∞, `full_angles` giving a member's n angles.
template <class FullAngles>
std::optional<Eigen::Vector3d> nearest_member(const ThreeCmg& three, const Loop& l, size_t first, size_t last,
                                              const FullAngles& full_angles, const Eigen::VectorXd& theta0) {
  double best_travel = std::numeric_limits<double>::infinity();
  std::optional<Eigen::Vector3d> nearest;
  for (size_t k = first; k <= last; ++k) {
    if (const auto t = three.solve_at(l.points[k].t, l.points[k].branch)) {
      const Eigen::VectorXd th = full_angles(*t);
      double travel = 0.0;
      for (int i = 0; i < th.size(); ++i) travel = std::max(travel, std::abs(wrap(th[i] - theta0[i])));
      if (travel < best_travel) best_travel = travel, nearest = t;
    }
  }
  return nearest;
}

// Appends th to `solutions` unless one of them is within 1e-9 of it in ‖wrap(s − th)‖∞.
void add_distinct(std::vector<Eigen::VectorXd>& solutions, const Eigen::VectorXd& th) {
  bool known = false;
  for (const Eigen::VectorXd& s : solutions) {
    double d = 0.0;
    for (int i = 0; i < th.size(); ++i) d = std::max(d, std::abs(wrap(s[i] - th[i])));
    known = known || d < 1e-9;
  }
  if (!known) solutions.push_back(th);
}

}  // namespace

ArrayIkResult array_inverse_kinematics(const CmgArray& arr, const Eigen::Vector3d& h0, const std::vector<int>& free,
                                       const Eigen::VectorXd& fixed, int samples, const Eigen::VectorXd* theta0) {
  assert(samples >= 16 && "array_inverse_kinematics: too few samples");
  const int n = arr.size();
  assert(static_cast<int>(free.size()) == n - 3 && fixed.size() == n - 3 && "array_inverse_kinematics: n - 3 fixed");
  std::vector<int> solved;
  const Eigen::Vector3d r = momentum_to_solve(arr, h0, free, fixed, &solved);
  const SolvedOrder order = best_order(arr, solved);
  const ThreeCmg three(arr, order.abc[0], order.abc[1], order.abc[2], r);

  ArrayIkResult out;
  if (order.R < 1e-12) return out;  // the three solved CMGs share one gimbal axis: hold another (see the header)
  std::vector<Eigen::Vector3d> roots;
  auto add = [&](double ta, int branch) {
    if (const auto t = three.solve_at(ta, branch)) roots.push_back(*t);
  };
  auto full_angles = [&](const Eigen::Vector3d& t) {
    Eigen::VectorXd th(n);
    for (size_t j = 0; j < free.size(); ++j) th[free[j]] = fixed[j];
    for (int k = 0; k < 3; ++k) th[order.abc[k]] = wrap(t[k]);
    return th;
  };
  const std::vector<double>& spacing = cosine_spacing(samples);
  for (const ThreeCmg::Window& w : three.windows()) {
    for (const Loop& l : window_loops(w, spacing, samples)) {
      for (const auto& [first, last] : scan_loop(three, l, add)) {
        out.continuum = true;  // its member nearest θ0, when given, besides the discrete solutions
        if (!theta0) continue;
        if (const auto nearest = nearest_member(three, l, first, last, full_angles, *theta0)) roots.push_back(*nearest);
      }
    }
  }
  for (const Eigen::Vector3d& t : roots) add_distinct(out.solutions, full_angles(t));
  return out;
}

}  // namespace cmgatlas
