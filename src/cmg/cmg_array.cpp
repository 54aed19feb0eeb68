#include "cmg/cmg_array.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cmg/roof_array.h"
#include "errors/input_error.h"

namespace cmgatlas {

CmgArray::CmgArray(std::vector<Eigen::Vector3d> g, std::vector<Eigen::Vector3d> a)
    : g_(std::move(g)), a_(std::move(a)), numbers_(g_.size()) {
  for (size_t i = 0; i < numbers_.size(); ++i) numbers_[i] = static_cast<int>(i) + 1;
}

CmgArray CmgArray::roof() {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
  CmgArray roof({x, y, -x, -y}, {y, -x, -y, x});
  roof.analytic_roof_ = true;
  return roof;
}

std::vector<std::pair<int, int>> CmgArray::cancelling_pairs() const {
  if (!analytic_roof_) return {};
  return {{0, 2}, {1, 3}};
}

namespace {

// Gauss–Newton from θ for h(θ) = 0 (see rest_state_near); the converged angles wrapped to (-π, π], or none.
std::optional<Eigen::VectorXd> rest_state_from(const CmgArray& array, Eigen::VectorXd theta) {
  double h = array.momentum(theta, 1.0).norm();
  for (int it = 0; it < 100 && h > 1e-13; ++it) {
    const Eigen::MatrixXd A = array.jacobian(theta);
    const Eigen::Matrix3d AAt = A * A.transpose() + 1e-12 * Eigen::Matrix3d::Identity();
    const Eigen::VectorXd step = -A.transpose() * AAt.ldlt().solve(array.momentum(theta, 1.0));
    double t = 1.0, h_new = h;
    for (; t > 1e-6; t *= 0.5)
      if ((h_new = array.momentum(theta + t * step, 1.0).norm()) < h) break;
    if (!(h_new < h)) return std::nullopt;  // stuck on a singular state
    theta += t * step, h = h_new;
  }
  if (!(h <= 1e-13)) return std::nullopt;
  for (Eigen::Index i = 0; i < theta.size(); ++i) theta[i] = wrap_angle(theta[i]);
  return theta;
}

}  // namespace

std::optional<Eigen::VectorXd> CmgArray::rest_state_near(GimbalAngles start) const {
  const Eigen::VectorXd s0 = start;
  std::optional<Eigen::VectorXd> best = rest_state_from(*this, s0);
  auto travel = [&](const Eigen::VectorXd& t) {
    double m = 0.0;
    for (Eigen::Index i = 0; i < t.size(); ++i) m = std::max(m, std::abs(wrap_angle(t[i] - s0[i])));
    return m;
  };
  // Further starts: s0 plus the points of a low-discrepancy (Kronecker) sequence over the torus.
  for (int k = 1; k <= 64; ++k) {
    Eigen::VectorXd x = s0;
    for (Eigen::Index i = 0; i < x.size(); ++i)
      x[i] += 2.0 * std::numbers::pi * std::fmod(k * std::sqrt(2.0 + 3.0 * static_cast<double>(i)), 1.0);
    if (const auto r = rest_state_from(*this, x); r && (!best || travel(*r) < travel(*best) - 1e-12)) best = r;
  }
  return best;
}

EnvelopeRadius CmgArray::envelope(const Eigen::Vector3d& direction, double hw) const {
  if (analytic_roof_) return cmgatlas::envelope_radius(direction, hw);  // Table 1
  return {envelope_radius(direction, hw), EnvelopeType::kNotRoof};
}

CmgArray CmgArray::pyramid(double skew_rad) {
  const double s = std::sin(skew_rad), c = std::cos(skew_rad);
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  std::vector<Eigen::Vector3d> g = {s * x + c * z, s * y + c * z, -s * x + c * z, -s * y + c * z};
  for (auto& gi : g) gi.normalize();
  return CmgArray(g, {y, -x, -y, x});
}

namespace {

// (cos ψ, sin ψ) of ψ = 2π k / n, exact at the quadrants (so that n = 4 gives the unit axes).
Eigen::Vector3d azimuth_dir(int k, int n) {
  if ((4 * k) % n == 0) {
    static const double c[4] = {1.0, 0.0, -1.0, 0.0}, s[4] = {0.0, 1.0, 0.0, -1.0};
    const int q = (4 * k / n) % 4;
    return {c[q], s[q], 0.0};
  }
  const double psi = 2.0 * std::numbers::pi * k / n;
  return {std::cos(psi), std::sin(psi), 0.0};
}

}  // namespace

CmgArray CmgArray::pyramid(int count, const std::vector<double>& skews) {
  if (count == 4 && skews.size() == 1) return pyramid(skews[0]);  // the same signed zeros as ever
  std::vector<Eigen::Vector3d> g(static_cast<size_t>(count)), a(static_cast<size_t>(count));
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  for (int i = 0; i < count; ++i) {
    const double beta = skews[skews.size() == 1 ? 0 : static_cast<size_t>(i)];
    const Eigen::Vector3d r = azimuth_dir(i, count);
    // As pyramid(β) forms it: s x + c z with the sign of the quadrant's axis.
    g[i] = (std::sin(beta) * r + std::cos(beta) * z).normalized();
    a[i] = z.cross(r);
  }
  return CmgArray(g, a);
}

CmgArray CmgArray::without(const std::vector<int>& failed, const std::string& field) const {
  std::vector<bool> out(g_.size(), false);
  for (size_t k = 0; k < failed.size(); ++k) {
    const std::string at = field + "[" + std::to_string(k) + "] = " + std::to_string(failed[k]);
    const auto it = std::find(numbers_.begin(), numbers_.end(), failed[k]);
    if (it == numbers_.end())
      throw InputError(at + ": not a CMG of the array (its CMGs are 1 to " + std::to_string(numbers_.back()) + ")");
    const size_t i = static_cast<size_t>(it - numbers_.begin());
    if (out[i]) throw InputError(at + ": given twice");
    out[i] = true;
  }
  std::vector<Eigen::Vector3d> g, a;
  std::vector<int> numbers;
  for (size_t i = 0; i < g_.size(); ++i)
    if (!out[i]) g.push_back(g_[i]), a.push_back(a_[i]), numbers.push_back(numbers_[i]);
  if (g.size() < 3)
    throw InputError(field + ": " + std::to_string(failed.size()) + " of " + std::to_string(g_.size()) +
                     " CMGs failed; an array needs at least 3 working CMGs");
  bool spans = false;
  for (size_t i = 1; i < g.size() && !spans; ++i) spans = g[0].cross(g[i]).norm() > 1e-9;
  if (!spans)
    throw InputError(field +
                     ": the working CMGs' gimbal axes are all parallel; they cannot make momentum "
                     "along them");
  CmgArray left(g, a);
  left.numbers_ = numbers;
  return left;
}

CmgArray CmgArray::custom(const std::vector<Eigen::Vector3d>& gimbal_axes,
                          const std::vector<Eigen::Vector3d>& reference_dirs, const std::string& field) {
  const size_t n = gimbal_axes.size();
  if (n < 3 || n > 8)
    throw InputError(field + ".gimbal_axes: " + std::to_string(n) + " rows; an array has 3 to 8 CMGs");
  if (reference_dirs.size() != n)
    throw InputError(field + ".reference_dirs: " + std::to_string(reference_dirs.size()) + " rows for " +
                     std::to_string(n) + " gimbal axes; give one per CMG");
  std::vector<Eigen::Vector3d> g(n), a(n);
  for (size_t i = 0; i < n; ++i) {
    const std::string row = "[" + std::to_string(i) + "]";
    if (!(gimbal_axes[i].norm() > 0.0) || !gimbal_axes[i].allFinite())
      throw InputError(field + ".gimbal_axes" + row + ": must be a finite non-zero vector");
    if (!(reference_dirs[i].norm() > 0.0) || !reference_dirs[i].allFinite())
      throw InputError(field + ".reference_dirs" + row + ": must be a finite non-zero vector");
    g[i] = gimbal_axes[i].normalized();
    a[i] = reference_dirs[i].normalized();
    if (std::abs(g[i].dot(a[i])) > 1e-9)
      throw InputError(field + ".reference_dirs" + row + ": not perpendicular to gimbal_axes" + row + " (cosine " +
                       std::to_string(g[i].dot(a[i])) + ")");
  }
  // Full rank: the momentum set spans 3-D exactly when the gimbal planes do, i.e. the axes g_i are not all parallel
  // (two different gimbal planes span every direction).
  bool spans = false;
  for (size_t i = 1; i < n && !spans; ++i) spans = g[0].cross(g[i]).norm() > 1e-9;
  if (!spans) throw InputError(field + ".gimbal_axes: all parallel; the array cannot produce momentum along them");
  return CmgArray(g, a);
}

Eigen::Vector3d CmgArray::disk_direction(int i, double theta) const {
  return std::cos(theta) * a_[i] + std::sin(theta) * g_[i].cross(a_[i]);
}

Eigen::Vector3d CmgArray::project(int i, const Eigen::Vector3d& u) const { return u - g_[i] * g_[i].dot(u); }

Eigen::Vector3d CmgArray::momentum(GimbalAngles theta, double hw) const {
  if (analytic_roof_) return cmg_momentum(Vector4d(theta), hw);  // Eq. 7
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  for (int i = 0; i < size(); ++i) h += hw * disk_direction(i, theta[i]);
  return h;
}

GimbalJacobian CmgArray::jacobian(GimbalAngles theta) const {
  if (analytic_roof_) return cmg_jacobian(Vector4d(theta));  // Eq. 9
  GimbalJacobian A(3, size());
  for (int i = 0; i < size(); ++i) A.col(i) = g_[i].cross(disk_direction(i, theta[i]));
  return A;
}

Eigen::Vector3d CmgArray::second_derivative(GimbalAngles theta, int i) const {
  if (analytic_roof_) return cmg_second_derivative(Vector4d(theta), i);
  return -disk_direction(i, theta[i]);
}

double CmgArray::support(const Eigen::Vector3d& u, double hw) const {
  double s = 0.0;
  for (int i = 0; i < size(); ++i) s += project(i, u).norm();
  return hw * s;
}

double CmgArray::envelope_radius(const Eigen::Vector3d& direction, double hw, Eigen::Vector3d* u_out) const {
  const Eigen::Vector3d d = direction.normalized();
  // A basis (b1, b2) of the plane ⊥ d; u = d + B v.
  const Eigen::Vector3d b1 = d.unitOrthogonal(), b2 = d.cross(b1);
  Eigen::Matrix<double, 3, 2> B;
  B << b1, b2;
  Eigen::Vector2d v = Eigen::Vector2d::Zero();
  // s_ε(v) = Σ √(|P_i u|² + ε²): smooth and strictly convex; its minimum is within n ε of s's.
  auto smoothed = [&](const Eigen::Vector2d& w, double eps) {
    const Eigen::Vector3d u = d + B * w;
    double f = 0.0;
    for (int i = 0; i < size(); ++i) f += std::sqrt(project(i, u).squaredNorm() + eps * eps);
    return f;
  };
  for (double eps = 1e-2; eps >= 1e-12; eps *= 0.1) {
    for (int it = 0; it < 50; ++it) {
      const Eigen::Vector3d u = d + B * v;
      Eigen::Vector2d grad = Eigen::Vector2d::Zero();
      Eigen::Matrix2d hess = Eigen::Matrix2d::Zero();
      for (const Eigen::Vector3d& g : g_) {
        const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - g * g.transpose();
        const Eigen::Vector3d r = P * u;
        const double s = std::sqrt(r.squaredNorm() + eps * eps);
        const Eigen::Matrix<double, 3, 2> PB = P * B;
        grad += PB.transpose() * r / s;
        hess += PB.transpose() * (Eigen::Matrix3d::Identity() / s - r * r.transpose() / (s * s * s)) * PB;
      }
      const Eigen::Vector2d step = -hess.ldlt().solve(grad);
      // Backtracking: Newton's step, halved until it does not increase s_ε.
      const double f0 = smoothed(v, eps);
      double t = 1.0;
      while (t > 1e-12 && smoothed(v + t * step, eps) > f0) t *= 0.5;
      v += t * step;
      if ((t * step).norm() < 1e-15 * (1.0 + v.norm())) break;
    }
  }
  const Eigen::Vector3d u = d + B * v;
  if (u_out) *u_out = u;
  return support(u, hw);
}

Eigen::VectorXd CmgArray::singular_angles(const Eigen::Vector3d& u, const std::vector<int>& signs,
                                          const Eigen::Vector3d& seam_tangent) const {
  Eigen::VectorXd theta(size());
  for (int i = 0; i < size(); ++i) {
    const Eigen::Vector3d pu = project(i, u);
    // ε_i P_i u (its length does not matter), or on a seam the limit along the tangent.
    const Eigen::Vector3d dir = signs[i] * (pu.norm() > 1e-12 * u.norm() ? pu : project(i, seam_tangent));
    theta[i] = std::atan2(dir.dot(g_[i].cross(a_[i])), dir.dot(a_[i]));
  }
  return theta;
}

Eigen::Vector3d CmgArray::singular_momentum(const Eigen::Vector3d& u, const std::vector<int>& signs, double hw) const {
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  for (int i = 0; i < size(); ++i) h += hw * signs[i] * project(i, u).normalized();
  return h;
}

CmgArray::SingularClass CmgArray::singular_class(const Eigen::VectorXd& theta, const Eigen::Vector3d& u_in) const {
  const Eigen::Vector3d u = u_in.normalized();
  const Eigen::Matrix3Xd A = jacobian(theta);
  // The null space of A: the right singular vectors beyond its rank (2 at a singular state of a full-rank array).
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeFullV);
  const int rank = static_cast<int>((svd.singularValues().array() > 1e-9 * svd.singularValues()[0]).count());
  const Eigen::MatrixXd E = svd.matrixV().rightCols(size() - rank);
  Eigen::VectorXd p(size());  // h_i·u / hw
  for (int i = 0; i < size(); ++i) p[i] = disk_direction(i, theta[i]).dot(u);
  const Eigen::MatrixXd Q = E.transpose() * p.asDiagonal() * E;
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Q).eigenvalues();
  if (eig.size() == 0 || eig.cwiseAbs().minCoeff() < 1e-12) return SingularClass::kDegenerate;
  return (eig.minCoeff() > 0.0 || eig.maxCoeff() < 0.0) ? SingularClass::kElliptic : SingularClass::kHyperbolic;
}

}  // namespace cmgatlas
