#include "optimal/nlp.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace cmgatlas {

std::string_view to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged:
      return "converged";
    case SolveStatus::kAcceptable:
      return "acceptable";
    case SolveStatus::kInfeasible:
      return "infeasible";
    case SolveStatus::kMaxIterations:
      return "max_iterations";
    case SolveStatus::kFailed:
      return "failed";
  }
  return "?";
}

void SparseAccumulator::begin_structure() {
  structure_ = true;
  rows_.clear();
  cols_.clear();
  call_slots_.clear();
  lookup_.clear();
}

void SparseAccumulator::begin_values(double* values) {
  if (structure_) {
    structure_ = false;
    // Slots are fixed now; later sweeps only replay call_slots_.
  }
  cursor_ = 0;
  values_ = values;
  std::fill(values_, values_ + rows_.size(), 0.0);
}

void SparseAccumulator::add(int row, int col, double v) {
  if (structure_) {
    const long long key = (static_cast<long long>(row) << 32) | static_cast<unsigned>(col);
    auto it = std::lower_bound(lookup_.begin(), lookup_.end(), std::pair<long long, int>{key, -1});
    int slot;
    if (it != lookup_.end() && it->first == key) {
      slot = it->second;
    } else {
      slot = static_cast<int>(rows_.size());
      rows_.push_back(row);
      cols_.push_back(col);
      lookup_.insert(it, {key, slot});
    }
    call_slots_.push_back(slot);
    return;
  }
  assert(cursor_ < call_slots_.size() && "SparseAccumulator: more entries than in the structure sweep");
  values_[call_slots_[cursor_++]] += v;
}

DerivativeCheck check_derivatives(const NlpProblem& p, const std::vector<double>& x0, const std::vector<double>& lambda,
                                  double sigma, double step) {
  const int n = p.num_variables(), m = p.num_constraints();
  DerivativeCheck out;
  // Jacobian.
  SparseAccumulator jac;
  jac.begin_structure();
  p.jacobian(x0.data(), jac);
  std::vector<double> jv(jac.size());
  jac.begin_values(jv.data());
  p.jacobian(x0.data(), jac);
  std::vector<double> dense_j(static_cast<size_t>(m) * n, 0.0);
  for (size_t k = 0; k < jv.size(); ++k) dense_j[static_cast<size_t>(jac.rows()[k]) * n + jac.cols()[k]] += jv[k];
  // Gradient of the Lagrangian: σ ∇f + Jᵀ λ.
  auto lagrangian_gradient = [&](const std::vector<double>& x) {
    std::vector<double> g(n);
    p.objective_gradient(x.data(), g.data());
    for (double& v : g) v *= sigma;
    SparseAccumulator a;
    a.begin_structure();
    p.jacobian(x.data(), a);
    std::vector<double> vals(a.size());
    a.begin_values(vals.data());
    p.jacobian(x.data(), a);
    for (size_t k = 0; k < vals.size(); ++k) g[a.cols()[k]] += lambda[a.rows()[k]] * vals[k];
    return g;
  };
  SparseAccumulator hes;
  hes.begin_structure();
  p.hessian(x0.data(), sigma, lambda.data(), hes);
  std::vector<double> hv(hes.size());
  hes.begin_values(hv.data());
  p.hessian(x0.data(), sigma, lambda.data(), hes);
  std::vector<double> dense_h(static_cast<size_t>(n) * n, 0.0);
  for (size_t k = 0; k < hv.size(); ++k) {
    dense_h[static_cast<size_t>(hes.rows()[k]) * n + hes.cols()[k]] += hv[k];
    if (hes.rows()[k] != hes.cols()[k]) dense_h[static_cast<size_t>(hes.cols()[k]) * n + hes.rows()[k]] += hv[k];
  }
  std::vector<double> gp(m), gm(m);
  for (int j = 0; j < n; ++j) {
    std::vector<double> xp = x0, xm = x0;
    const double h = step * std::max(1.0, std::abs(x0[j]));
    xp[j] += h;
    xm[j] -= h;
    p.constraints(xp.data(), gp.data());
    p.constraints(xm.data(), gm.data());
    for (int i = 0; i < m; ++i) {
      const double fd = (gp[i] - gm[i]) / (2 * h), an = dense_j[static_cast<size_t>(i) * n + j];
      out.jacobian_max_error = std::max(out.jacobian_max_error, std::abs(fd - an) / std::max(1.0, std::abs(an)));
    }
    const std::vector<double> lp = lagrangian_gradient(xp), lm = lagrangian_gradient(xm);
    for (int i = 0; i < n; ++i) {
      const double fd = (lp[i] - lm[i]) / (2 * h), an = dense_h[static_cast<size_t>(i) * n + j];
      out.hessian_max_error = std::max(out.hessian_max_error, std::abs(fd - an) / std::max(1.0, std::abs(an)));
    }
  }
  return out;
}

}  // namespace cmgatlas
