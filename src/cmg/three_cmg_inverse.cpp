#include "cmg/three_cmg_inverse.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <numbers>

#include "cmg/roof_array.h"

namespace cmgatlas {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int kDeg = 8;
using Poly = std::array<double, kDeg + 1>;  // ascending powers
// P below this times its terms' size, for every coefficient, is zero: the two equations hold for every θ_a (a
// continuum), far above the rounding of the terms (1e-16) and far below any P of isolated roots seen.
constexpr double kVanishingRel = 1e-10;
// D below this times its parts' size, for every coefficient: the two equations are dependent for every θ_a.
constexpr double kDependentRel = 1e-12;
// |D(t)| below this times D's size at a root: Cramer's rule is ill-conditioned there, and θ_b comes from the first
// equation alone (its two roots, the one the second equation fits better).
constexpr double kCramerRel = 1e-8;
// [-] a bracket narrower than this in t holds one candidate (two roots closer, or a touch).
constexpr double kBracketWidth = 1e-13;
// [rad] the unpolished candidate's travel may exceed the bound by this much and still be polished: far above the
// error of a root from P (about 1e-8 at a fold, the square root of the rounding) and of its θ_b where Cramer's rule
// is ill-conditioned (2.4e-5 rad seen for a root 2e-14 off in t, a pyramid's maneuver on latlong:5 whose 1e-6 slack
// dropped it), far below any gap that matters.
constexpr double kCandidateSlackRad = 1e-3;
constexpr double kPolishTolerance = 1e-9;  // [-] the momentum error a polished solution must reach (as solve_at)
constexpr double kDistinctRad = 1e-9;      // solutions closer than this in every angle are one
constexpr double kReachSlack = 1e-9;       // [-] far above the rounding of the reach tests' momenta

// (k0 + k1 cos φ + k2 sin φ)(1 + t²) with t = tan(φ/2): a quadratic in t.
std::array<double, 3> quadratic(double k0, double k1, double k2) { return {k0 + k1, 2.0 * k2, k0 - k1}; }

template <size_t N, size_t M>
std::array<double, N + M - 1> product(const std::array<double, N>& p, const std::array<double, M>& q) {
  std::array<double, N + M - 1> out{};
  for (size_t i = 0; i < N; ++i)
    for (size_t j = 0; j < M; ++j) out[i + j] += p[i] * q[j];
  return out;
}

template <size_t N>
double value(const std::array<double, N>& p, double x) {
  double v = p[N - 1];
  for (size_t k = N - 1; k-- > 0;) v = v * x + p[k];
  return v;
}

// M with b = M p: the Bernstein coefficients on s ∈ [-1, 1] (u = (s + 1)/2 ∈ [0, 1]) of p's powers of s.
struct BernsteinMatrix {
  double m[kDeg + 1][kDeg + 1] = {};
  BernsteinMatrix() {
    double binom[kDeg + 1][kDeg + 1] = {};
    for (int n = 0; n <= kDeg; ++n) {
      binom[n][0] = 1.0;
      for (int k = 1; k <= n; ++k) binom[n][k] = binom[n - 1][k - 1] + (k <= n - 1 ? binom[n - 1][k] : 0.0);
    }
    // s^k = (2u - 1)^k = Σ_j C(k, j) 2^j (-1)^(k-j) u^j, and u^j has Bernstein coefficients C(i, j) / C(n, j).
    for (int k = 0; k <= kDeg; ++k)
      for (int j = 0; j <= k; ++j) {
        const double c = binom[k][j] * std::ldexp(1.0, j) * ((k - j) % 2 ? -1.0 : 1.0);
        for (int i = j; i <= kDeg; ++i) m[i][k] += binom[i][j] / binom[kDeg][j] * c;
      }
  }
};

Poly bernstein(const Poly& p) {
  static const BernsteinMatrix M;
  Poly b{};
  for (int i = 0; i <= kDeg; ++i)
    for (int k = 0; k <= kDeg; ++k) b[i] += M.m[i][k] * p[k];
  return b;
}

int sign_changes(const Poly& b) {
  int changes = 0;
  double last = 0.0;
  for (double v : b) {
    if (v == 0.0) continue;
    if (last != 0.0 && (v < 0.0) != (last < 0.0)) ++changes;
    last = v;
  }
  return changes;
}

// de Casteljau: b's Bernstein coefficients on [0, m] and [m, 1] of its interval.
void split(const Poly& b, double m, Poly& left, Poly& right) {
  Poly t = b;
  left[0] = t[0], right[kDeg] = t[kDeg];
  for (int r = 1; r <= kDeg; ++r) {
    for (int i = 0; i <= kDeg - r; ++i) t[i] += m * (t[i + 1] - t[i]);
    left[r] = t[0], right[kDeg - r] = t[kDeg - r];
  }
}

// The root of p in [lo, hi], where p(lo) (= p_lo) and p(hi) differ in sign: Newton's method kept in the bracket.
double bracketed_root(const Poly& p, const std::array<double, kDeg>& dp, double lo, double hi, double p_lo) {
  double x = 0.5 * (lo + hi);
  for (int it = 0; it < 100; ++it) {
    const double f = value(p, x);
    if (f == 0.0) return x;
    if ((f < 0.0) == (p_lo < 0.0))
      lo = x, p_lo = f;
    else
      hi = x;
    const double d = value(dp, x);
    double next = d != 0.0 ? x - f / d : 0.5 * (lo + hi);
    if (!(next > std::min(lo, hi) && next < std::max(lo, hi))) next = 0.5 * (lo + hi);
    if (std::abs(next - x) <= 1e-16 * (1.0 + std::abs(x)) || std::abs(hi - lo) <= 1e-16 * (1.0 + std::abs(x)))
      return next;
    x = next;
  }
  return x;
}

// The real roots of a polynomial on an interval, by subdivision of its Bernstein form.
class RootIsolation {
 public:
  // The roots of p (powers of t) in [lo, hi], through q(s) = p(m + h s) on s ∈ [-1, 1].
  RootIsolation(const Poly& p, double lo, double hi) : m_(0.5 * (lo + hi)), h_(0.5 * (hi - lo)), q_(p) {
    for (int i = 0; i < kDeg; ++i)  // Taylor shift by m
      for (int k = kDeg - 1; k >= i; --k) q_[k] += m_ * q_[k + 1];
    double h_k = 1.0;
    for (int k = 0; k <= kDeg; ++k, h_k *= h_) q_[k] *= h_k;
    for (int k = 0; k < kDeg; ++k) dq_[k] = (k + 1) * q_[k + 1];
    isolate(bernstein(q_), -1.0, 1.0);
  }
  const double* begin() const { return roots_.data(); }
  const double* end() const { return roots_.data() + count_; }

 private:
  void add(double s) {
    if (count_ < static_cast<int>(roots_.size())) roots_[count_++] = m_ + h_ * s;
  }
  void isolate(const Poly& b, double lo, double hi) {
    const int changes = sign_changes(b);
    if (changes == 0) return;
    if (changes == 1 && b[0] != 0.0 && b[kDeg] != 0.0) return add(bracketed_root(q_, dq_, lo, hi, b[0]));
    if ((hi - lo) * h_ < kBracketWidth) return add(0.5 * (lo + hi));
    double m = 0.5;
    Poly left, right;
    split(b, m, left, right);
    if (left[kDeg] == 0.0) {  // a root at the midpoint itself: taken, and the split moved off it
      add(lo + m * (hi - lo));
      m = 0.5 + 1.0 / 1024.0;
      split(b, m, left, right);
    }
    const double mid = lo + m * (hi - lo);
    isolate(left, lo, mid);
    isolate(right, mid, hi);
  }
  double m_, h_;
  Poly q_;
  std::array<double, kDeg> dq_{};
  std::array<double, 4 * kDeg> roots_{};
  int count_ = 0;
};

}  // namespace

std::array<int, 3> ThreeCmgInverse::conditioned_order(const CmgArray& arr, const std::array<int, 3>& cmgs) {
  std::array<int, 3> best = cmgs;
  double best_R = -1.0;
  for (int c = 0; c < 3; ++c)
    for (int b = 0; b < 3; ++b) {
      if (b == c) continue;
      const double R = arr.gimbal_axis(cmgs[b]).cross(arr.gimbal_axis(cmgs[c])).norm();
      if (R > best_R) best_R = R, best = {cmgs[3 - b - c], cmgs[b], cmgs[c]};
    }
  return best;
}

ThreeCmgInverse::ThreeCmgInverse(const CmgArray& arr, const std::array<int, 3>& cmgs, const Eigen::Vector3d& theta0)
    : theta0_(theta0), momentum0_(Eigen::Vector3d::Zero()) {
  for (int k = 0; k < 3; ++k) {
    g_[k] = arr.gimbal_axis(cmgs[k]);
    a_[k] = arr.reference_dir(cmgs[k]);
    e_[k] = g_[k].cross(a_[k]);
    c0_[k] = unit_momentum(k, theta0[k]);
    s0_[k] = g_[k].cross(c0_[k]);
    momentum0_ += c0_[k];
  }
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < 3; ++i) g_c0_[k][i] = g_[k].dot(c0_[i]), g_s0_[k][i] = g_[k].dot(s0_[i]);
  alpha_ = g_[2].dot(a_[1]), beta_ = g_[2].dot(e_[1]);
  for (int i = 0; i < 2; ++i) {
    Stretch& s = stretches_[i];
    s.gamma = theta0[0] + i * kPi;
    s.A = unit_momentum(0, s.gamma);
    s.E = g_[0].cross(s.A);
    s.gc_A = g_[2].dot(s.A), s.gc_E = g_[2].dot(s.E);
    s.A_ab = s.A.dot(a_[1]), s.E_ab = s.E.dot(a_[1]);
    s.A_eb = s.A.dot(e_[1]), s.E_eb = s.E.dot(e_[1]);
    for (int k = 0; k < 2; ++k) s.P[k] = g_[2 - k].dot(s.A), s.Q[k] = g_[2 - k].dot(s.E);
  }
  degenerate_ = !(std::hypot(alpha_, beta_) > 1e-12);
  static std::atomic<std::uint64_t> constructed{0};
  id_ = ++constructed;
}

bool ThreeCmgInverse::candidate(const Stretch& s, double t, const Eigen::Vector3d& r, const double* X, const double* Y,
                                const double* D, double D_scale, Eigen::Vector3d& theta) const {
  const double w = 1.0 + t * t;
  const Eigen::Vector3d ha = (1.0 - t * t) / w * s.A + 2.0 * t / w * s.E;  // cos φ, sin φ from t
  const double D_t = D[0] + t * (D[1] + t * D[2]);
  double theta_b = 0.0;
  if (std::abs(D_t) > kCramerRel * D_scale) {
    const double X_t = X[0] + t * (X[1] + t * (X[2] + t * (X[3] + t * X[4])));
    const double Y_t = Y[0] + t * (Y[1] + t * (Y[2] + t * (Y[3] + t * Y[4])));
    theta_b = std::atan2(Y_t / (D_t * w), X_t / (D_t * w));
  } else {
    const double R = std::hypot(alpha_, beta_), phase = std::atan2(beta_, alpha_);
    const double x = std::clamp(g_[2].dot(r - ha) / R, -1.0, 1.0);
    double best = std::numeric_limits<double>::infinity();
    for (const double branch : {1.0, -1.0}) {
      const double tb = phase + branch * std::acos(x);
      const double misfit = std::abs((r - ha - unit_momentum(1, tb)).squaredNorm() - 1.0);
      if (misfit < best) best = misfit, theta_b = tb;
    }
  }
  const Eigen::Vector3d wc = r - ha - unit_momentum(1, theta_b);  // CMG c's momentum
  theta = {s.gamma + 2.0 * std::atan(t), theta_b, std::atan2(wc.dot(e_[2]), wc.dot(a_[2]))};
  return theta.allFinite();
}

bool ThreeCmgInverse::polish(const Eigen::Vector3d& r, Eigen::Vector3d& theta) const {
  auto error = [&](const Eigen::Vector3d& th) {
    Eigen::Vector3d f = -r;
    for (int k = 0; k < 3; ++k) f += unit_momentum(k, th[k]);
    return f;
  };
  // Newton's steps while they reduce the error: near a singular state they may not, and the root stays.
  Eigen::Vector3d f = error(theta);
  for (int it = 0; it < 8 && f.norm() > 1e-15; ++it) {
    Eigen::Matrix3d J;
    for (int k = 0; k < 3; ++k) J.col(k) = g_[k].cross(unit_momentum(k, theta[k]));
    const Eigen::Vector3d next = theta - J.fullPivLu().solve(f), f_next = error(next);
    if (!(f_next.norm() < f.norm())) break;
    theta = next, f = f_next;
  }
  return f.norm() < kPolishTolerance;
}

void ThreeCmgInverse::keep(Eigen::Vector3d theta, const Eigen::Vector3d& r, double tau, size_t first,
                           std::vector<Eigen::Vector3d>& out) const {
  double travel = 0.0;
  for (int k = 0; k < 3; ++k) travel = std::max(travel, std::abs(wrap_angle(theta[k] - theta0_[k])));
  if (travel > tau + kCandidateSlackRad || !polish(r, theta)) return;
  travel = 0.0;
  for (int k = 0; k < 3; ++k) {
    theta[k] = std::remainder(theta[k], 2.0 * kPi);
    travel = std::max(travel, std::abs(wrap_angle(theta[k] - theta0_[k])));
  }
  if (travel > tau) return;
  for (size_t j = first; j < out.size(); ++j) {
    double d = 0.0;
    for (int k = 0; k < 3; ++k) d = std::max(d, std::abs(std::remainder(out[j][k] - theta[k], 2.0 * kPi)));
    if (d < kDistinctRad) return;
  }
  out.push_back(theta);
}

bool ThreeCmgInverse::add_solutions(const Stretch& s, const std::array<double, 2>* ranges, int count,
                                    const Eigen::Vector3d& r, double tau, size_t first,
                                    std::vector<Eigen::Vector3d>& out) const {
  // The equations' coefficients, each times 1 + t²: α cb + β sb = q and A cb + B sb = C (see the header).
  const auto q = quadratic(g_[2].dot(r), -s.gc_A, -s.gc_E);
  const auto A = quadratic(r.dot(a_[1]), -s.A_ab, -s.E_ab), B = quadratic(r.dot(e_[1]), -s.A_eb, -s.E_eb);
  const std::array<double, 3> one_plus_t2{1.0, 0.0, 1.0};
  const auto C = product(quadratic(0.5 * (r.squaredNorm() + 1.0), -r.dot(s.A), -r.dot(s.E)), one_plus_t2);
  std::array<double, 5> X = product(q, B), Y = product(q, A);
  for (int k = 0; k < 5; ++k) X[k] -= beta_ * C[k], Y[k] = alpha_ * C[k] - Y[k];
  std::array<double, 3> D;
  for (int k = 0; k < 3; ++k) D[k] = alpha_ * B[k] - beta_ * A[k];
  const auto W = product(D, one_plus_t2);
  const auto X2 = product(X, X), Y2 = product(Y, Y), W2 = product(W, W);
  Poly P;
  double size = 0.0, P_max = 0.0, D_max = 0.0, AB_max = 0.0;
  for (int k = 0; k <= kDeg; ++k) {
    P[k] = X2[k] + Y2[k] - W2[k];
    size = std::max(size, std::abs(X2[k]) + std::abs(Y2[k]) + std::abs(W2[k]));
    P_max = std::max(P_max, std::abs(P[k]));
  }
  for (int k = 0; k < 3; ++k)
    D_max = std::max({D_max, std::abs(D[k])}), AB_max = std::max({AB_max, std::abs(A[k]), std::abs(B[k])});
  if (!(P_max > kVanishingRel * size) || !(D_max > kDependentRel * (std::abs(alpha_) + std::abs(beta_)) * AB_max))
    return false;
  for (int j = 0; j < count; ++j)
    for (const double t : RootIsolation(P, ranges[j][0], ranges[j][1])) {
      Eigen::Vector3d theta;
      if (candidate(s, t, r, X.data(), Y.data(), D.data(), D_max, theta)) keep(theta, r, tau, first, out);
    }
  return true;
}

namespace {

// [-] the admissible ranges of t are widened by this: far above the rounding of their ends.
constexpr double kRangeWiden = 1e-9;

// Appends to out the pieces (at most 2) of [lo, hi] where a t² + b t + c ≥ 0, each widened a hair; their count.
int nonnegative(double a, double b, double c, double lo, double hi, std::array<double, 2>* out) {
  int n = 0;
  auto add = [&](double from, double to) {
    from = std::max(lo, from - kRangeWiden), to = std::min(hi, to + kRangeWiden);
    if (from <= to) out[n++] = {from, to};
  };
  const double disc = b * b - 4.0 * a * c;
  if (a == 0.0 && b == 0.0) {
    if (c >= 0.0) add(lo, hi);
    return n;
  }
  if (a == 0.0) {  // b t + c ≥ 0
    const double root = -c / b;
    b > 0.0 ? add(root, hi) : add(lo, root);
    return n;
  }
  if (disc < 0.0) {  // one sign throughout: a's
    if (a > 0.0) add(lo, hi);
    return n;
  }
  const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));  // the roots q/a and c/q without cancellation
  const double r1 = q / a, r2 = q != 0.0 ? c / q : r1;
  const double t1 = std::min(r1, r2), t2 = std::max(r1, r2);
  if (a > 0.0) {
    add(lo, t1);
    add(t2, hi);
  } else {
    add(t1, t2);
  }
  return n;
}

// The support along u of an arc of travel τ about c0 [-] whose gimbal plane holds c0 and s0, from p = u·c0 and
// q = u·s0: ρ = |(p, q)| where u's angle ψ from c0 in the plane is within τ, else ρ cos(|ψ| - τ) = p cos τ + |q| sin τ.
double arc_support(double p, double q, double cos_tau, double sin_tau) {
  const double rho = std::sqrt(p * p + q * q);
  return p >= cos_tau * rho ? rho : p * cos_tau + std::abs(q) * sin_tau;
}

}  // namespace

const ThreeCmgInverse::TauTerms& ThreeCmgInverse::tau_terms(double tau) const {
  thread_local TauTerms terms;
  if (terms.owner == id_ && terms.tau == tau) return terms;
  terms.owner = id_, terms.tau = tau;
  terms.cos_tau = std::cos(tau), terms.sin_tau = std::sin(tau), terms.chord = 2.0 * std::sin(0.5 * tau);
  // t = tan(φ/2) at the stretches' ends, each a hair wider
  constexpr double kWiden = 1e-12;
  terms.t_near = std::tan(0.5 * std::min(tau, 0.5 * kPi)) * (1.0 + kWiden);
  terms.t_far = tau > 0.5 * kPi ? std::tan(0.5 * (kPi - tau)) * (1.0 - kWiden) : 1.0;
  for (int k = 0; k < 3; ++k)
    for (int side = 0; side < 2; ++side) {
      const double sign = side == 0 ? 1.0 : -1.0;
      terms.axis_reach[k][side] = 0.0;
      for (int i = 0; i < 3; ++i) {
        terms.arc_reach[k][i][side] =
            i == k ? 0.0 : arc_support(sign * g_c0_[k][i], sign * g_s0_[k][i], terms.cos_tau, terms.sin_tau);
        terms.axis_reach[k][side] += terms.arc_reach[k][i][side];
      }
    }
  return terms;
}

bool ThreeCmgInverse::out_of_reach(const Eigen::Vector3d& r, const TauTerms& terms) const {
  if (r.squaredNorm() > (3.0 + kReachSlack) * (3.0 + kReachSlack)) return true;  // three unit momenta
  if (terms.tau >= kPi) return false;
  // Along ±g_k CMG k makes nothing: the other two arcs (within τ of θ0) must make ±g_k·r. The cheapest test, and of
  // the standard pyramid's grid points that pass the one along u below, a third fail it.
  for (int k = 0; k < 3; ++k) {
    const double g_r = g_[k].dot(r);
    if (g_r > terms.axis_reach[k][0] + kReachSlack || -g_r > terms.axis_reach[k][1] + kReachSlack) return true;
  }
  // Each CMG within τ of θ0 stays on the arc cos φ c0 + sin φ s0, |φ| ≤ τ: within the chord 2 sin(τ/2) of c0.
  // The three arcs' sum must reach u·r along u = (r - Σ c0) / |r - Σ c0|.
  const Eigen::Vector3d d = r - momentum0_;
  const double d_norm = d.norm();
  if (d_norm > 3.0 * terms.chord + kReachSlack) return true;
  if (!(d_norm > 0.0)) return false;
  const Eigen::Vector3d u = d / d_norm;
  double reach = 0.0, along = d_norm;  // the arcs' support along u, and u·r = u·Σ c0 + |d|
  for (int k = 0; k < 3; ++k) {
    const double p = u.dot(c0_[k]), q = u.dot(s0_[k]);
    reach += arc_support(p, q, terms.cos_tau, terms.sin_tau);
    along += p;
  }
  return along > reach + kReachSlack;
}

int ThreeCmgInverse::admissible_ranges(const Stretch& s, const std::array<double, 2>* base, int count,
                                       const Eigen::Vector3d& r, const TauTerms& terms,
                                       std::array<double, 2>* out) const {
  // g_c·h_a = g_c·r - g_c·h_b, and g_c·h_b within [-S_b(-g_c), S_b(g_c)] (S_b: CMG b's arc support); so along g_b.
  // With g_k·h_a = P cos φ + Q sin φ and t = tan(φ/2), L ≤ g_k·h_a ≤ U is two quadratic inequalities in t:
  // -(P + L) t² + 2Q t + P - L ≥ 0 and (U + P) t² - 2Q t + U - P ≥ 0.
  double L[2], U[2];
  for (int k = 0; k < 2; ++k) {
    const int axis = k == 0 ? 2 : 1, other = k == 0 ? 1 : 2;
    const double along = g_[axis].dot(r);
    L[k] = along - terms.arc_reach[axis][other][0] - kReachSlack;
    U[k] = along + terms.arc_reach[axis][other][1] + kReachSlack;
  }
  // Each inequality keeps at most 2 pieces of a range: the four in turn, at most 16 pieces of a base range (fewer in
  // fact: where L ≤ P cos φ + Q sin φ ≤ U is at most two arcs of φ).
  std::array<double, 2> pieces[2][16];
  int n = 0;
  for (int i = 0; i < count; ++i) {
    int have = 1;
    pieces[0][0] = base[i];
    for (int c = 0; c < 4 && have > 0; ++c) {
      const int k = c / 2;  // along g_c, then along g_b
      const double P = s.P[k], Q = s.Q[k];
      const double a = c % 2 == 0 ? -(P + L[k]) : U[k] + P, b = c % 2 == 0 ? 2.0 * Q : -2.0 * Q;
      const double cc = c % 2 == 0 ? P - L[k] : U[k] - P;
      std::array<double, 2>* from = pieces[c % 2];
      std::array<double, 2>* to = pieces[1 - c % 2];
      int next = 0;
      for (int j = 0; j < have; ++j) next += nonnegative(a, b, cc, from[j][0], from[j][1], to + next);
      have = next;
    }
    for (int j = 0; j < have; ++j) out[n++] = pieces[0][j];
  }
  return n;
}

ThreeCmgInverse::Outcome ThreeCmgInverse::solve(const Eigen::Vector3d& r, double max_travel,
                                                std::vector<Eigen::Vector3d>& out) const {
  if (degenerate_) return Outcome::kDegenerate;
  const double tau = std::min(max_travel, kPi) + kTravelSlackRad;
  const TauTerms& terms = tau_terms(tau);
  if (out_of_reach(r, terms)) return Outcome::kSolved;
  const size_t first = out.size();
  // |φ| ≤ min(τ, π/2) about θ0_a; beyond π/2, |φ'| ≥ π - τ about θ0_a + π (two ends, unless they nearly meet),
  // each narrowed to where CMGs b and c can make the rest (admissible_ranges).
  std::array<double, 2> ranges[kMaxRanges];
  const std::array<double, 2> near{-terms.t_near, terms.t_near};
  int count = admissible_ranges(stretches_[0], &near, 1, r, terms, ranges);
  bool solved = count == 0 || add_solutions(stretches_[0], ranges, count, r, tau, first, out);
  if (solved && tau > 0.5 * kPi) {
    const std::array<double, 2> ends[2] = {{-1.0, -terms.t_far}, {terms.t_far, 1.0}}, whole{-1.0, 1.0};
    count = terms.t_far > 0.05 ? admissible_ranges(stretches_[1], ends, 2, r, terms, ranges)
                               : admissible_ranges(stretches_[1], &whole, 1, r, terms, ranges);
    solved = count == 0 || add_solutions(stretches_[1], ranges, count, r, tau, first, out);
  }
  if (solved) return Outcome::kSolved;
  out.resize(first);
  return Outcome::kDegenerate;
}

}  // namespace cmgatlas
