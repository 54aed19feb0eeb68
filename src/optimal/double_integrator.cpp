#include "optimal/double_integrator.h"

#include <cmath>

namespace cmgatlas {

DoubleIntegratorProblem::DoubleIntegratorProblem(int segments, double distance, double u_max)
    : n_(segments), distance_(distance), u_max_(u_max) {}

void DoubleIntegratorProblem::bounds(std::vector<double>& xl, std::vector<double>& xu, std::vector<double>& gl,
                                     std::vector<double>& gu) const {
  xl.assign(num_variables(), -1e19);
  xu.assign(num_variables(), 1e19);
  for (int k = 0; k < n_; ++k) xl[ctl(k)] = -u_max_, xu[ctl(k)] = u_max_;
  xl[pos(0)] = xu[pos(0)] = 0.0;
  xl[vel(0)] = xu[vel(0)] = 0.0;
  xl[pos(n_)] = xu[pos(n_)] = distance_;
  xl[vel(n_)] = xu[vel(n_)] = 0.0;
  xl[T_index()] = 1e-3;
  xu[T_index()] = 1e3;
  gl.assign(num_constraints(), 0.0);
  gu.assign(num_constraints(), 0.0);
}

std::vector<double> DoubleIntegratorProblem::starting_point() const {
  std::vector<double> x(num_variables(), 0.0);
  for (int k = 0; k <= n_; ++k) x[pos(k)] = distance_ * k / n_;
  x[T_index()] = 3.0 * std::sqrt(distance_ / u_max_);
  return x;
}

void DoubleIntegratorProblem::objective_gradient(const double*, double* grad) const {
  for (int i = 0; i < num_variables(); ++i) grad[i] = 0.0;
  grad[T_index()] = 1.0;
}

// Row 2k:   x_{k+1} - x_k - h v_k - ½ h² u_k = 0
// Row 2k+1: v_{k+1} - v_k - h u_k = 0,  with h = T/N.
void DoubleIntegratorProblem::constraints(const double* x, double* g) const {
  const double h = x[T_index()] / n_;
  for (int k = 0; k < n_; ++k) {
    g[2 * k] = x[pos(k + 1)] - x[pos(k)] - h * x[vel(k)] - 0.5 * h * h * x[ctl(k)];
    g[2 * k + 1] = x[vel(k + 1)] - x[vel(k)] - h * x[ctl(k)];
  }
}

void DoubleIntegratorProblem::jacobian(const double* x, SparseAccumulator& a) const {
  const double h = x[T_index()] / n_;
  for (int k = 0; k < n_; ++k) {
    const int r = 2 * k;
    a.add(r, pos(k + 1), 1.0);
    a.add(r, pos(k), -1.0);
    a.add(r, vel(k), -h);
    a.add(r, ctl(k), -0.5 * h * h);
    a.add(r, T_index(), (-x[vel(k)] - h * x[ctl(k)]) / n_);
    a.add(r + 1, vel(k + 1), 1.0);
    a.add(r + 1, vel(k), -1.0);
    a.add(r + 1, ctl(k), -h);
    a.add(r + 1, T_index(), -x[ctl(k)] / n_);
  }
}

void DoubleIntegratorProblem::hessian(const double* x, double, const double* lambda, SparseAccumulator& a) const {
  const double h = x[T_index()] / n_, inv_n = 1.0 / n_;
  for (int k = 0; k < n_; ++k) {
    const double l0 = lambda[2 * k], l1 = lambda[2 * k + 1];
    a.add(T_index(), vel(k), -l0 * inv_n);
    a.add(T_index(), ctl(k), -l0 * h * inv_n - l1 * inv_n);
    a.add(T_index(), T_index(), -l0 * x[ctl(k)] * inv_n * inv_n);
  }
}

}  // namespace cmgatlas
