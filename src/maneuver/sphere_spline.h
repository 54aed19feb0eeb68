#pragma once

#include <vector>

#include <Eigen/Dense>

namespace cmgatlas {

/// A smooth interpolant of values given at directions on the unit sphere: the cubic polyharmonic spline in the chordal
/// distance, φ(r) = r³, with a linear polynomial, f(x) = Σ w_i |x - x_i|³ + c0 + c·x, exact at every node and
/// reproducing any linear function of x exactly. A global solve: for hundreds of nodes, not millions.
class SphereSpline {
 public:
  /// Throws std::invalid_argument for fewer than 4 nodes or sizes that differ; nodes closer than 1e-9 count once.
  SphereSpline(const std::vector<Eigen::Vector3d>& directions, const std::vector<double>& values);
  double operator()(const Eigen::Vector3d& direction) const;
  size_t nodes() const { return nodes_.size(); }

 private:
  std::vector<Eigen::Vector3d> nodes_;
  Eigen::VectorXd weights_;
  Eigen::Vector4d linear_;
};

}  // namespace cmgatlas
