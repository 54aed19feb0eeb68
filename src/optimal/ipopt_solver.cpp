// The only translation unit that includes IPOPT headers.
#include <chrono>

#include <IpIpoptApplication.hpp>
#include <IpIpoptData.hpp>
#include <IpTNLP.hpp>

#include "optimal/nlp.h"

namespace cmgatlas {
namespace {

class TnlpAdapter : public Ipopt::TNLP {
 public:
  TnlpAdapter(const NlpProblem& p, NlpSolution& out) : p_(p), out_(out) {}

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

  bool eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& f) override {
    f = p_.objective(x);
    return true;
  }
  bool eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* g) override {
    p_.objective_gradient(x, g);
    return true;
  }
  bool eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) override {
    p_.constraints(x, g);
    return true;
  }
  bool eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index, Ipopt::Index* iRow,
                  Ipopt::Index* jCol, Ipopt::Number* values) override {
    if (!values) {
      for (size_t k = 0; k < jac_.size(); ++k) iRow[k] = jac_.rows()[k], jCol[k] = jac_.cols()[k];
      return true;
    }
    jac_.begin_values(values);
    p_.jacobian(x, jac_);
    return true;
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
    return true;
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
  SparseAccumulator jac_, hes_;
};

}  // namespace

NlpSolution solve_nlp(const NlpProblem& problem, const SolverOptions& options) {
  NlpSolution out;
  const auto t0 = std::chrono::steady_clock::now();
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  app->Options()->SetIntegerValue("print_level", options.print_level);
  app->Options()->SetStringValue("sb", "yes");  // no banner
  app->Options()->SetNumericValue("tol", options.tolerance);
  app->Options()->SetNumericValue("constr_viol_tol", options.tolerance);
  app->Options()->SetIntegerValue("max_iter", options.max_iterations);
  app->Options()->SetNumericValue("max_cpu_time", options.max_wall_time_s);
  app->Options()->SetStringValue("hessian_approximation", options.limited_memory_hessian ? "limited-memory" : "exact");
  app->Options()->SetStringValue("mu_strategy", "adaptive");
  // MUMPS's workspace: IPOPT's default (1000% over the analysis' estimate) is cleared on every factorisation, which
  // cost 5–7% of a solve here; on a shortfall IPOPT doubles it and factorises again.
  app->Options()->SetIntegerValue("mumps_mem_percent", 20);
  if (options.warm_start) {
    app->Options()->SetNumericValue("mu_init", 1e-6);
    app->Options()->SetNumericValue("bound_push", 1e-6);
    app->Options()->SetNumericValue("bound_frac", 1e-6);
  }
  // No options file: IPOPT would otherwise read ./ipopt.opt from wherever the tool runs and change its results.
  if (app->Initialize("") != Ipopt::Solve_Succeeded) {
    out.message = "IPOPT failed to initialise";
    return out;
  }
  Ipopt::SmartPtr<Ipopt::TNLP> nlp = new TnlpAdapter(problem, out);
  const Ipopt::ApplicationReturnStatus s = app->OptimizeTNLP(nlp);
  switch (s) {
    case Ipopt::Solve_Succeeded:
      out.status = SolveStatus::kConverged;
      break;
    case Ipopt::Solved_To_Acceptable_Level:
      out.status = SolveStatus::kAcceptable;
      break;
    case Ipopt::Infeasible_Problem_Detected:
      out.status = SolveStatus::kInfeasible;
      break;
    case Ipopt::Maximum_Iterations_Exceeded:
    case Ipopt::Maximum_CpuTime_Exceeded:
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
