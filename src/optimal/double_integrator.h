#pragma once

#include "optimal/nlp.h"

namespace cmgatlas {

/// Minimum-time rest-to-rest double integrator x'' = u, |u| ≤ u_max, x: 0 → distance, transcribed like the CMG
/// problem (piecewise-constant u on N equal segments, states integrated exactly, free T). With N even the bang-bang
/// optimum is representable: T = 2√(distance/u_max) (tf = 2 for distance = u_max = 1).
class DoubleIntegratorProblem : public NlpProblem {
 public:
  DoubleIntegratorProblem(int segments, double distance, double u_max);
  int num_variables() const override { return 3 * n_ + 3; }
  int num_constraints() const override { return 2 * n_; }
  void bounds(std::vector<double>& x_l, std::vector<double>& x_u, std::vector<double>& g_l,
              std::vector<double>& g_u) const override;
  std::vector<double> starting_point() const override;
  double objective(const double* x) const override { return x[T_index()]; }
  void objective_gradient(const double* x, double* grad) const override;
  void constraints(const double* x, double* g) const override;
  void jacobian(const double* x, SparseAccumulator& acc) const override;
  void hessian(const double* x, double sigma, const double* lambda, SparseAccumulator& acc) const override;

  int T_index() const { return 3 * n_ + 2; }
  int pos(int k) const { return k; }               ///< x_k, k = 0..N
  int vel(int k) const { return n_ + 1 + k; }      ///< v_k, k = 0..N
  int ctl(int k) const { return 2 * n_ + 2 + k; }  ///< u_k, k = 0..N-1

 private:
  int n_;
  double distance_, u_max_;
};

}  // namespace cmgatlas
