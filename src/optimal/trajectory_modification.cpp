#include "optimal/trajectory_modification.h"

#include <chrono>

#include "maneuver/trajectory.h"

namespace cmgatlas {

ModifiedTrajectory modify_trajectory(const Spacecraft& sc, const Eigen::Vector3d& axis_in, double angle, int n) {
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::Vector3d axis = axis_in.normalized();
  ModifiedTrajectory out;
  out.estimate = approximate_minimum_time(sc, axis, angle);
  out.T_approx_s = out.estimate.T_s;
  if (out.estimate.status != EstimateStatus::kOk || angle == 0.0) return out;
  const ApproximateTrajectory approx(sc, out.estimate);
  TranscriptionSetup setup;
  setup.spacecraft = sc;
  setup.axis = axis;
  setup.angle_rad = angle;
  setup.final_gimbals = FinalGimbals::kInitial;
  setup.segments = n;
  SolverOptions so;
  so.max_iterations = 500;
  const OptimalOptions accept;  // tolerances of the optimal solutions

  auto track = [&](double T) {
    setup.T_min_s = setup.T_max_s = T;
    setup.rate_reference.clear();
    const double stretch = out.T_approx_s / T;
    for (int k = 0; k <= n; ++k) setup.rate_reference.push_back(approx.theta_rate_rad_s(k * T / n * stretch) * stretch);
    std::vector<Eigen::Vector4d> q_mid;
    const OptimalTrajectory guess = approximate_guess(sc, out.estimate, n, T / out.T_approx_s, &q_mid);
    const TimeOptimalProblem layout(setup, std::vector<double>(20 * n + 13));
    const TimeOptimalProblem p(setup, pack_trajectory(layout, guess, q_mid));
    const NlpSolution sol = solve_nlp(p, so);
    out.iterations += sol.iterations;
    if ((sol.status != SolveStatus::kConverged && sol.status != SolveStatus::kAcceptable) || sol.x.empty())
      return false;
    out.trajectory = unpack_trajectory(p, sol.x);
    out.rate_distance = sol.objective;
    out.verification = verify_trajectory(sc, axis, angle, out.trajectory, FinalGimbals::kInitial);
    std::vector<double> g(p.num_constraints());
    p.constraints(sol.x.data(), g.data());
    for (int i = 0; i < p.num_defect_rows(); ++i)
      out.verification.max_defect = std::max(out.verification.max_defect, std::abs(g[i]));
    out.T_s = T;
    return verification_failure(out.verification, accept, sc.hw_Nms, FinalGimbals::kInitial).empty();
  };

  if (track(out.T_approx_s)) {
    out.T_case = "kept_T";
    out.status = OptimalStatus::kOk;
  } else {
    // The smallest feasible T above the approximate one: minimum time with T ≥ T_approx.
    OptimalOptions o;
    o.final_gimbals = FinalGimbals::kInitial;
    o.segments = n;
    o.starts = 1;
    setup.rate_reference.clear();
    setup.T_min_s = out.T_approx_s;
    setup.T_max_s = 4.0 * out.T_approx_s;
    std::vector<Eigen::Vector4d> q_mid;
    const OptimalTrajectory guess = approximate_guess(sc, out.estimate, n, 1.0, &q_mid);
    const TimeOptimalProblem layout(setup, std::vector<double>(20 * n + 13));
    const TimeOptimalProblem p(setup, pack_trajectory(layout, guess, q_mid));
    const NlpSolution sol = solve_nlp(p, so);
    out.iterations += sol.iterations;
    out.T_case = "raised_T";
    if (!sol.x.empty() && (sol.status == SolveStatus::kConverged || sol.status == SolveStatus::kAcceptable))
      out.status = track(sol.x[p.T_index()] * (1.0 + 1e-9)) ? OptimalStatus::kOk : OptimalStatus::kUnverified;
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace cmgatlas
