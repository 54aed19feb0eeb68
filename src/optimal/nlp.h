#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace cmgatlas {

/// Records sparse entries during one deterministic sweep and replays their slots on later sweeps, so that one
/// assembly routine gives both the sparsity structure and the values (duplicates are summed into one slot).
class SparseAccumulator {
 public:
  void begin_structure();
  void begin_values(double* values);
  /// Adds v at (row, col); for a symmetric (Hessian) accumulator, pass row ≥ col.
  void add(int row, int col, double v);
  const std::vector<int>& rows() const { return rows_; }
  const std::vector<int>& cols() const { return cols_; }
  size_t size() const { return rows_.size(); }

 private:
  bool structure_ = true;
  size_t cursor_ = 0;
  double* values_ = nullptr;
  std::vector<int> rows_, cols_, call_slots_;
  std::vector<std::pair<long long, int>> lookup_;  // sorted (row * ncols + col, slot), built after the structure sweep
};

/// A nonlinear program  min f(x)  s.t.  g_l ≤ g(x) ≤ g_u,  x_l ≤ x ≤ x_u, with exact sparse first and second
/// derivatives. Implementations contain no solver types; solve_nlp() hands them to IPOPT.
class NlpProblem {
 public:
  virtual ~NlpProblem() = default;
  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;
  virtual void bounds(std::vector<double>& x_l, std::vector<double>& x_u, std::vector<double>& g_l,
                      std::vector<double>& g_u) const = 0;
  virtual std::vector<double> starting_point() const = 0;
  virtual double objective(const double* x) const = 0;
  virtual void objective_gradient(const double* x, double* grad) const = 0;
  virtual void constraints(const double* x, double* g) const = 0;
  /// Adds every Jacobian entry ∂g_row/∂x_col to `acc`, always in the same order.
  virtual void jacobian(const double* x, SparseAccumulator& acc) const = 0;
  /// Adds the lower triangle of σ ∇²f + Σ λ_i ∇²g_i to `acc`, always in the same order.
  virtual void hessian(const double* x, double sigma, const double* lambda, SparseAccumulator& acc) const = 0;
  /// Scale factors under which the problem is O(1): the solver works on s_f f, s_x,i x_i and s_g,j g_j. False (the
  /// default): no scaling of its own (the solver's gradient-based scaling).
  virtual bool scaling(double& objective_scale, std::vector<double>& x_scale, std::vector<double>& g_scale) const {
    (void)objective_scale, (void)x_scale, (void)g_scale;
    return false;
  }
};

enum class SolveStatus { kConverged, kAcceptable, kInfeasible, kMaxIterations, kFailed };
std::string_view to_string(SolveStatus status);

struct SolverOptions {
  int max_iterations = 500;
  double tolerance = 1e-9;
  double max_wall_time_s = 60.0;        ///< [s] by the clock (checked every iteration) and as IPOPT's max_cpu_time
  int print_level = 0;                  ///< IPOPT's print_level (0 = silent)
  bool limited_memory_hessian = false;  ///< quasi-Newton instead of the exact Hessian (a baseline for benchmarks)
  /// The starting point is nearly a solution (a refinement or a continuation step): a small initial barrier
  /// parameter and bound push, so that IPOPT does not move it far into the interior first.
  bool warm_start = false;
};

struct NlpSolution {
  SolveStatus status = SolveStatus::kFailed;
  int iterations = 0;
  std::vector<double> x;
  std::vector<double> lambda;  ///< constraint multipliers
  double objective = 0.0;
  double wall_time_s = 0.0;
  /// IPOPT was handed the problem: false when the starting point was not finite (`message` says where), or when no
  /// solve was started at all.
  bool reached_ipopt = false;
  std::string message;
};

/// Solves with IPOPT (MUMPS, exact Hessian). IPOPT 3.11 with MUMPS is not thread-safe: call it from one thread per
/// process only.
NlpSolution solve_nlp(const NlpProblem& problem, const SolverOptions& options);

/// Largest relative error of the Jacobian and the Hessian of the Lagrangian against central differences of
/// constraints() and of the Lagrangian's gradient, at x with multipliers lambda and objective factor sigma.
struct DerivativeCheck {
  double jacobian_max_error = 0.0;
  double hessian_max_error = 0.0;
};
DerivativeCheck check_derivatives(const NlpProblem& problem, const std::vector<double>& x,
                                  const std::vector<double>& lambda, double sigma, double step = 1e-6);

}  // namespace cmgatlas
