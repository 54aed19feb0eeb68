#include "cmg/array_inverse_kinematics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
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

  // |w|² − 1, w = r − h_a − h_b (⊥ g_c by construction).
  double residual(double ta, int branch) const {
    return (r_ - disk(arr_, a_, ta) - disk(arr_, b_, theta_b(ta, branch))).squaredNorm() - 1.0;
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

// Bisects every sign change of the residual between neighbours of `loop` (which share their branch, or meet at an
// edge), handing each root to `add`. Near a fold of the solution set (the three solved CMGs nearly singular) two
// roots can fall between neighbours: at each local extremum of the residual that does not cross zero there, the
// extremum is found, and roots on either side of it, or the extremum itself when it touches zero, are added. A long
// run of zero residual is a continuum.
template <class Add>
void scan_loop(const ThreeCmg& three, const std::vector<std::pair<double, int>>& loop, ArrayIkResult& out,
               const Add& add) {
  std::vector<double> f(loop.size());
  for (size_t k = 0; k < loop.size(); ++k) f[k] = three.residual(loop[k].first, loop[k].second);
  int zero_run = 0;
  for (size_t k = 0; k + 1 < loop.size(); ++k) {
    zero_run = std::abs(f[k]) < 1e-13 ? zero_run + 1 : 0;
    if (zero_run > 8) out.continuum = true;
    const int branch = loop[k].second;
    if (loop[k + 1].second != branch) continue;
    auto res = [&](double t) { return three.residual(t, branch); };
    if ((f[k] <= 0.0) != (f[k + 1] <= 0.0)) {
      add(bisect(res, loop[k].first, loop[k + 1].first), branch);
      continue;
    }
    if (k == 0 || loop[k - 1].second != branch) continue;
    const bool dip = f[k] > 0.0 && f[k] <= f[k - 1] && f[k] <= f[k + 1];
    const bool bump = f[k] <= 0.0 && f[k] >= f[k - 1] && f[k] >= f[k + 1];
    if (!dip && !bump) continue;
    if ((f[k - 1] <= 0.0) != (f[k] <= 0.0)) continue;  // crossed already, bisected above
    const double lo = loop[k - 1].first, hi = loop[k + 1].first;
    const double t = golden_extremum(res, std::min(lo, hi), std::max(lo, hi), dip);
    const double ft = res(t);
    if (std::abs(ft) < 1e-14) {
      add(t, branch);
    } else if ((ft <= 0.0) != (f[k] <= 0.0)) {
      add(bisect(res, lo, t), branch);
      add(bisect(res, t, hi), branch);
    }
  }
}
}  // namespace

ArrayIkResult array_inverse_kinematics(const CmgArray& arr, const Eigen::Vector3d& h0, const std::vector<int>& free,
                                       const Eigen::VectorXd& fixed, int samples) {
  assert(samples >= 16 && "array_inverse_kinematics: too few samples");
  const int n = arr.size();
  assert(static_cast<int>(free.size()) == n - 3 && fixed.size() == n - 3 && "array_inverse_kinematics: n - 3 fixed");
  std::vector<int> solved;
  Eigen::Vector3d r = h0;
  for (int i = 0; i < n; ++i) {
    const auto it = std::find(free.begin(), free.end(), i);
    if (it == free.end())
      solved.push_back(i);
    else
      r -= disk(arr, i, fixed[it - free.begin()]);
  }
  // (a, b, c): b's axis least parallel to c's, for the best-conditioned closed form of θ_b.
  int best[3] = {solved[0], solved[1], solved[2]};
  double best_R = -1.0;
  for (int c = 0; c < 3; ++c)
    for (int b = 0; b < 3; ++b) {
      if (b == c) continue;
      const double R = arr.gimbal_axis(solved[b]).cross(arr.gimbal_axis(solved[c])).norm();
      if (R > best_R) best_R = R, best[0] = solved[3 - b - c], best[1] = solved[b], best[2] = solved[c];
    }
  const ThreeCmg three(arr, best[0], best[1], best[2], r);

  ArrayIkResult out;
  std::vector<Eigen::Vector3d> roots;
  auto add = [&](double ta, int branch) {
    if (const auto t = three.solve_at(ta, branch)) roots.push_back(*t);
  };
  // Every closed loop of (θ_a, branch): a whole-turn window gives one per branch; an edged window one that
  // runs along branch + from lo to hi and back along branch −. Samples crowd towards the edges (cosine spacing),
  // where θ_b moves as the square root of the distance.
  for (const ThreeCmg::Window& w : three.windows()) {
    std::vector<std::pair<double, int>> loop;
    for (int branch : {1, -1}) {
      for (int k = 0; k <= samples; ++k) {
        const double s = static_cast<double>(k) / samples;
        const double u = w.edged ? 0.5 * (1.0 - std::cos(std::numbers::pi * (branch > 0 ? s : 1.0 - s))) : s;
        loop.emplace_back(w.lo + u * (w.hi - w.lo), branch);
      }
      if (!w.edged) {  // the branch closes on itself (θ_a = lo + 2π)
        scan_loop(three, loop, out, add);
        loop.clear();
      }
    }
    if (w.edged) scan_loop(three, loop, out, add);  // + from lo to hi, − from hi back to lo
  }
  if (out.continuum) return out;
  for (const Eigen::Vector3d& t : roots) {
    Eigen::VectorXd th(n);
    for (size_t j = 0; j < free.size(); ++j) th[free[j]] = fixed[j];
    for (int k = 0; k < 3; ++k) th[best[k]] = wrap(t[k]);
    bool known = false;
    for (const Eigen::VectorXd& s : out.solutions) {
      double d = 0.0;
      for (int i = 0; i < n; ++i) d = std::max(d, std::abs(wrap(s[i] - th[i])));
      known = known || d < 1e-9;
    }
    if (!known) out.solutions.push_back(th);
  }
  return out;
}

}  // namespace cmgatlas
