#include "maneuver/sphere_spline.h"

#include <stdexcept>

namespace cmgatlas {
namespace {

double cube(double r) { return r * r * r; }  // φ(r) = r³, evaluated nodes × directions times per surface

}  // namespace

SphereSpline::SphereSpline(const std::vector<Eigen::Vector3d>& dirs, const std::vector<double>& values) {
  if (dirs.size() != values.size()) throw std::invalid_argument("SphereSpline: one value per direction");
  std::vector<double> f;
  for (size_t i = 0; i < dirs.size(); ++i) {
    const Eigen::Vector3d u = dirs[i].normalized();
    bool seen = false;
    for (const Eigen::Vector3d& n : nodes_) seen = seen || (n - u).norm() < 1e-9;
    if (!seen) nodes_.push_back(u), f.push_back(values[i]);
  }
  const int n = static_cast<int>(nodes_.size());
  if (n < 4) throw std::invalid_argument("SphereSpline: needs at least 4 distinct directions");
  // [Φ P; Pᵀ 0] [w; c] = [f; 0], Φ_ij = |x_i - x_j|³, P_i = [1, x_i]: the polynomial conditions Pᵀw = 0 make the
  // interpolant unique and the system non-singular for nodes not all on one plane.
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(n + 4, n + 4);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n + 4);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) A(i, j) = cube((nodes_[i] - nodes_[j]).norm());
    A(i, n) = A(n, i) = 1.0;
    for (int k = 0; k < 3; ++k) A(i, n + 1 + k) = A(n + 1 + k, i) = nodes_[i][k];
    b[i] = f[i];
  }
  const Eigen::VectorXd x = A.fullPivLu().solve(b);
  if (!x.allFinite() || (A * x - b).norm() > 1e-8 * (1.0 + b.norm()))
    throw std::invalid_argument("SphereSpline: the directions do not determine a spline (all on one plane?)");
  weights_ = x.head(n);
  linear_ = x.tail(4);
}

double SphereSpline::operator()(const Eigen::Vector3d& direction) const {
  const Eigen::Vector3d u = direction.normalized();
  double v = linear_[0] + linear_.tail<3>().dot(u);
  for (size_t i = 0; i < nodes_.size(); ++i) v += weights_[static_cast<Eigen::Index>(i)] * cube((u - nodes_[i]).norm());
  return v;
}

}  // namespace cmgatlas
