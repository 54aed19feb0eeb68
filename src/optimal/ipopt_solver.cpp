// The only translation unit that includes IPOPT headers.
#include <chrono>
#include <cmath>

#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpTNLP.hpp>

#include "optimal/nlp.h"

namespace cmgatlas {
namespace {

bool all_finite(const double* v, size_t n) {
  for (size_t i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// Every evaluation is checked for NaN and infinity: returning false makes IPOPT shorten its step (or stop with an
// evaluation error at the starting point) instead of handing MUMPS a matrix it cannot factorise (measured: MUMPS's
// analysis crashed on such matrices, issue 30).
class TnlpAdapter : public Ipopt::TNLP {
 public:
  TnlpAdapter(const NlpProblem& p, NlpSolution& out, std::chrono::steady_clock::time_point deadline)
      : p_(p), out_(out), deadline_(deadline) {}

  // The wall-clock limit, checked every iteration: IPOPT's own max_cpu_time counts CPU time, which on a loaded
  // machine falls far behind the clock.
  bool intermediate_callback(Ipopt::AlgorithmMode, Ipopt::Index, Ipopt::Number, Ipopt::Number, Ipopt::Number,
                             Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                             const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) override {
    return std::chrono::steady_clock::now() < deadline_;
  }

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac, Ipopt::Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = p_.num_variables();
    m = p_.num_constraints();
    const std::vector<double> x0 = p_.starting_point();
    jac_.begin_structure();
    p_.jacobian(x0.data(), jac_);
    std::vector<double> lambda(m, 1.0);
    hes_.begin_structure();
    p_.hessian(x0.data(), 1.0, lambda.data(), hes_);
    nnz_jac = static_cast<Ipopt::Index>(jac_.size());
    nnz_h = static_cast<Ipopt::Index>(hes_.size());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override {
    std::vector<double> xl, xu, gl, gu;
    p_.bounds(xl, xu, gl, gu);
    std::copy(xl.begin(), xl.end(), x_l);
    std::copy(xu.begin(), xu.end(), x_u);
    std::copy(gl.begin(), gl.end(), g_l);
    std::copy(gu.begin(), gu.end(), g_u);
    return static_cast<int>(xl.size()) == n && static_cast<int>(gl.size()) == m;
  }

  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number*, Ipopt::Number*,
                          Ipopt::Index, bool init_lambda, Ipopt::Number*) override {
    if (init_z || init_lambda) return false;
    const std::vector<double> x0 = p_.starting_point();
    if (init_x) std::copy(x0.begin(), x0.end(), x);
    return static_cast<int>(x0.size()) == n;
  }

  bool get_scaling_parameters(Ipopt::Number& obj_scaling, bool& use_x_scaling, Ipopt::Index n, Ipopt::Number* x_scaling,
                              bool& use_g_scaling, Ipopt::Index m, Ipopt::Number* g_scaling) override {
    std::vector<double> xs, gs;
    double fs = 1.0;
    use_x_scaling = use_g_scaling = false;
    if (!p_.scaling(fs, xs, gs)) return false;
    if (static_cast<int>(xs.size()) != n || static_cast<int>(gs.size()) != m) return false;
    obj_scaling = fs;
    use_x_scaling = use_g_scaling = true;
    std::copy(xs.begin(), xs.end(), x_scaling);
    std::copy(gs.begin(), gs.end(), g_scaling);
    return true;
  }

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = p_.objective(x);
    return std::isfinite(f);
  }
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    p_.objective_gradient(x, g);
    return all_finite(g, n);
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index m, Ipopt::Number* g) override {
    p_.constraints(x, g);
    return all_finite(g, m);
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* iRow,
                  Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (!values) {
      for (size_t k = 0; k < jac_.size(); ++k) iRow[k] = jac_.rows()[k], jCol[k] = jac_.cols()[k];
      return true;
    }
    jac_.begin_values(values);
    p_.jacobian(x, jac_);
    return all_finite(values, jac_.size());
  }
  bool eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number sigma, Ipopt::Index,
              const Ipopt::Number* lambda, bool, Ipopt::Index, Ipopt::Index* iRow, Ipopt::Index* jCol,
              Ipopt::Number* values) override {
    if (!values) {
      for (size_t k = 0; k < hes_.size(); ++k) iRow[k] = hes_.rows()[k], jCol[k] = hes_.cols()[k];
      return true;
    }
    hes_.begin_values(values);
    p_.hessian(x, sigma, lambda, hes_);
    return all_finite(values, hes_.size());
  }

  void finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number*,
                         const Ipopt::Number*, Ipopt::Index m, const Ipopt::Number*, const Ipopt::Number* lambda,
                         Ipopt::Number obj, const Ipopt::IpoptData* data, Ipopt::IpoptCalculatedQuantities*) override {
    out_.x.assign(x, x + n);
    out_.lambda.assign(lambda, lambda + m);
    out_.objective = obj;
    if (data) out_.iterations = static_cast<int>(data->iter_count());
  }

 private:
  const NlpProblem& p_;
  NlpSolution& out_;
  std::chrono::steady_clock::time_point deadline_;
  SparseAccumulator jac_, hes_;
};

// Why the problem cannot be handed to IPOPT ("" when it can): a NaN or an infinity in its starting point, bounds
// (infinite bounds are allowed: no bound), objective, constraints or derivatives there.
std::string non_finite_start(const NlpProblem& p) {
  const std::vector<double> x0 = p.starting_point();
  if (static_cast<int>(x0.size()) != p.num_variables() || !all_finite(x0.data(), x0.size()))
    return "the starting point is not finite";
  std::vector<double> xl, xu, gl, gu;
  p.bounds(xl, xu, gl, gu);
  for (const std::vector<double>* b : {&xl, &xu, &gl, &gu})
    for (double v : *b)
      if (std::isnan(v)) return "a bound is NaN";
  std::vector<double> g(p.num_constraints()), grad(p.num_variables()), lambda(p.num_constraints(), 1.0);
  p.constraints(x0.data(), g.data());
  p.objective_gradient(x0.data(), grad.data());
  if (!std::isfinite(p.objective(x0.data())) || !all_finite(grad.data(), grad.size()))
    return "the objective is not finite at the starting point";
  if (!all_finite(g.data(), g.size())) return "the constraints are not finite at the starting point";
  SparseAccumulator jac, hes;
  jac.begin_structure();
  p.jacobian(x0.data(), jac);
  std::vector<double> values(jac.size());
  jac.begin_values(values.data());
  p.jacobian(x0.data(), jac);
  if (!all_finite(values.data(), values.size())) return "the constraint Jacobian is not finite at the starting point";
  hes.begin_structure();
  p.hessian(x0.data(), 1.0, lambda.data(), hes);
  values.assign(hes.size(), 0.0);
  hes.begin_values(values.data());
  p.hessian(x0.data(), 1.0, lambda.data(), hes);
  if (!all_finite(values.data(), values.size())) return "the Hessian is not finite at the starting point";
  return "";
}

}  // namespace

namespace {

// The options of one solve (IPOPT's defaults otherwise).
void set_options(Ipopt::IpoptApplication& app, const NlpProblem& problem, const SolverOptions& options) {
  app.Options()->SetIntegerValue("print_level", options.print_level);
  app.Options()->SetStringValue("sb", "yes");  // no banner
  app.Options()->SetNumericValue("tol", options.tolerance);
  app.Options()->SetNumericValue("constr_viol_tol", options.tolerance);
  app.Options()->SetIntegerValue("max_iter", options.max_iterations);
  app.Options()->SetNumericValue("max_cpu_time", options.max_wall_time_s);
  app.Options()->SetStringValue("hessian_approximation", options.limited_memory_hessian ? "limited-memory" : "exact");
  app.Options()->SetStringValue("mu_strategy", "adaptive");
  double fs = 1.0;  // the problem's own scaling when it has one (NlpProblem::scaling), else IPOPT's gradient-based one
  std::vector<double> xs, gs;
  if (problem.scaling(fs, xs, gs)) app.Options()->SetStringValue("nlp_scaling_method", "user-scaling");
  // MUMPS's workspace: IPOPT's default (1000% over the analysis' estimate) is cleared on every factorisation, which
  // cost 5–7% of a solve here; on a shortfall IPOPT doubles it and factorises again.
  app.Options()->SetIntegerValue("mumps_mem_percent", 20);
  if (options.warm_start) {
    app.Options()->SetNumericValue("mu_init", 1e-6);
    app.Options()->SetNumericValue("bound_push", 1e-6);
    app.Options()->SetNumericValue("bound_frac", 1e-6);
  }
}

}  // namespace

NlpSolution solve_nlp(const NlpProblem& problem, const SolverOptions& options) {
  NlpSolution out;
  const auto t0 = std::chrono::steady_clock::now();
  out.message = non_finite_start(problem);
  if (!out.message.empty()) return out;  // kFailed: nothing that MUMPS cannot represent reaches it
  out.reached_ipopt = true;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  set_options(*app, problem, options);
  // No options file: IPOPT would otherwise read ./ipopt.opt from wherever the tool runs and change its results.
  if (app->Initialize("") != Ipopt::Solve_Succeeded) {
    out.message = "IPOPT failed to initialise";
    return out;
  }
  const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(options.max_wall_time_s));
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new TnlpAdapter(problem, out, deadline);
  const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(nlp);
  switch (s) {
    case Ipopt::Solve_Succeeded:
      out.status = SolveStatus::kConverged;
      break;
    case Ipopt::Solved_To_Acceptable_Level:
    // The step has fallen below machine precision at a point that meets the constraints within their tolerance
    // (measured at the edges of the ranges, e.g. hw/J = 1e-6 rad/s with θ̇max = 100 rad/s, where T ~ 1e5 s); the
    // caller's verification judges it as it judges any solution.
    case Ipopt::Search_Direction_Becomes_Too_Small:
      out.status = SolveStatus::kAcceptable;
      break;
    case Ipopt::Infeasible_Problem_Detected:
      out.status = SolveStatus::kInfeasible;
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
    case Ipopt::User_Requested_Stop:  // the wall-clock limit (intermediate_callback)
      out.status = SolveStatus::kMaxIterations;
      break;
    default:
      out.status = SolveStatus::kFailed;
      break;
  }
  out.message = "IPOPT status " + std::to_string(static_cast<int>(s));
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace cmgatlas
