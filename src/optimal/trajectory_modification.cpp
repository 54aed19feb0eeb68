#include "optimal/trajectory_modification.h"

#include <algorithm>
#include <chrono>

#include "maneuver/trajectory.h"
#include "optimal/rest_to_rest_estimate.h"

namespace cmgatlas {
namespace {

// The two solves of the modification, on one transcription with the gimbals returning to θ0: tracking the
// approximate rates at a fixed T, and minimum time with T ≥ T_approx. Their iterations are added to out's.
class Modification {
 public:
  Modification(const Spacecraft& sc, const Eigen::Vector3d& axis, double angle, int n, ModifiedTrajectory& out,
               std::chrono::steady_clock::time_point deadline)
      : sc_(sc),
        axis_(axis),
        angle_(angle),
        n_(n),
        m_(sc.array.size()),
        out_(out),
        approx_(sc, out.estimate),
        deadline_(deadline) {
    setup_.spacecraft = sc;
    setup_.axis = axis;
    setup_.angle_rad = angle;
    setup_.final_gimbals = FinalGimbals::kInitial;
    setup_.segments = n;
    so_.max_iterations = 500;
  }

  // Tracks the approximate rates, stretched to T, with T fixed; true when the solution passes the verification. A
  // solved NLP sets out's trajectory, rate distance, verification and T.
  bool track(double T) {
    const int n = n_;
    setup_.T_min_s = setup_.T_max_s = T;
    setup_.rate_reference.clear();
    const double stretch = out_.T_approx_s / T;
    for (int k = 0; k <= n; ++k)
      setup_.rate_reference.push_back(approx_.theta_rate_rad_s(k * T / n * stretch) * stretch);
    std::vector<Eigen::Vector4d> q_mid;
    const OptimalTrajectory guess = approximate_guess(sc_, out_.estimate, n, T / out_.T_approx_s, &q_mid);
    const TimeOptimalProblem layout(setup_, std::vector<double>(TimeOptimalProblem::variable_count(m_, n)));
    const TimeOptimalProblem p(setup_, pack_trajectory(layout, guess, q_mid));
    const NlpSolution sol = solve(p);
    out_.iterations += sol.iterations;
    if ((sol.status != SolveStatus::kConverged && sol.status != SolveStatus::kAcceptable) || sol.x.empty())
      return false;
    out_.trajectory = unpack_trajectory(p, sol.x);
    out_.rate_distance = sol.objective;
    out_.verification = verify_trajectory(sc_, axis_, angle_, out_.trajectory, FinalGimbals::kInitial);
    std::vector<double> g(p.num_constraints());
    p.constraints(sol.x.data(), g.data());
    for (int i = 0; i < p.num_defect_rows(); ++i)
      out_.verification.max_defect = std::max(out_.verification.max_defect, std::abs(g[i]));
    out_.T_s = T;
    return check_verification(out_.verification, accept_, sc_.hw_Nms, FinalGimbals::kInitial, sc_.gimbal_rate_max_rad_s)
        .passed();
  }

  // The smallest feasible T above the approximate one (minimum time with T ≥ T_approx), then tracking at it.
  void raise_T() {
    const int n = n_;
    OptimalOptions o;
    o.final_gimbals = FinalGimbals::kInitial;
    o.segments = n;
    o.starts = 1;
    setup_.rate_reference.clear();
    setup_.T_min_s = out_.T_approx_s;
    setup_.T_max_s = 4.0 * out_.T_approx_s;
    std::vector<Eigen::Vector4d> q_mid;
    const OptimalTrajectory guess = approximate_guess(sc_, out_.estimate, n, 1.0, &q_mid);
    const TimeOptimalProblem layout(setup_, std::vector<double>(TimeOptimalProblem::variable_count(m_, n)));
    const TimeOptimalProblem p(setup_, pack_trajectory(layout, guess, q_mid));
    const NlpSolution sol = solve(p);
    out_.iterations += sol.iterations;
    out_.T_case = "raised_T";
    if (!sol.x.empty() && (sol.status == SolveStatus::kConverged || sol.status == SolveStatus::kAcceptable))
      out_.status = track(sol.x[p.T_index()] * (1.0 + 1e-9)) ? OptimalStatus::kOk : OptimalStatus::kUnverified;
  }

 private:
  // One solve within what is left of the budget (none past it: out's message says so).
  NlpSolution solve(const TimeOptimalProblem& p) {
    SolverOptions so = so_;
    so.max_wall_time_s = std::min(so.max_wall_time_s,
                                  std::chrono::duration<double>(deadline_ - std::chrono::steady_clock::now()).count());
    if (!(so.max_wall_time_s > 0.0)) {
      out_.message = "the time budget of " + std::to_string(static_cast<int>(kModificationBudget_s)) + " s is spent";
      return NlpSolution{};
    }
    NlpSolution sol = solve_nlp(p, so);
    if (sol.status != SolveStatus::kConverged && sol.status != SolveStatus::kAcceptable)
      out_.message = "the solve on " + std::to_string(n_) + " segments ended " + std::string(to_string(sol.status)) +
                     " (" + sol.message + ")";
    return sol;
  }

  const Spacecraft& sc_;
  const Eigen::Vector3d& axis_;
  const double angle_;
  const int n_, m_;  // segments, CMGs
  ModifiedTrajectory& out_;
  const ApproximateTrajectory approx_;
  TranscriptionSetup setup_;
  SolverOptions so_;
  std::chrono::steady_clock::time_point deadline_;
  const OptimalOptions accept_;  // tolerances of the optimal solutions
};

}  // namespace

ModifiedTrajectory modify_trajectory(const Spacecraft& sc, const Eigen::Vector3d& axis_in, double angle, int n) {
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::Vector3d axis = axis_in.normalized();
  ModifiedTrajectory out;
  out.estimate = solver_estimate(sc, axis, angle);
  out.T_approx_s = out.estimate.T_s;
  if (out.estimate.status != EstimateStatus::kOk || angle == 0.0) {
    out.message = angle == 0.0 ? "the rotation angle is zero" : "no approximate maneuver for this axis and angle";
    return out;
  }
  // The resolution follows the maneuver: a result that misses only the attitude tolerance is solved again on twice
  // as many segments, up to 8 times the first.
  const OptimalOptions accept;
  const ManeuverEstimate estimate = out.estimate;
  const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(kModificationBudget_s));
  for (int segments = n;; segments *= 2) {
    if (segments > n && std::chrono::steady_clock::now() >= deadline) break;  // keep the coarser result
    const int iterations = out.iterations;
    out = ModifiedTrajectory{};
    out.estimate = estimate;
    out.T_approx_s = estimate.T_s;
    out.iterations = iterations;
    Modification modification(sc, axis, angle, segments, out, deadline);
    if (modification.track(out.T_approx_s)) {
      out.T_case = "kept_T";
      out.status = OptimalStatus::kOk;
    } else {
      modification.raise_T();
    }
    const bool attitude_only =
        out.status != OptimalStatus::kOk && !out.trajectory.accel_rad_s2.empty() &&
        check_verification(out.verification, accept, sc.hw_Nms, FinalGimbals::kInitial, sc.gimbal_rate_max_rad_s)
                .failure == VerificationFailure::kAttitude;
    if (!attitude_only || segments >= 8 * n) break;
  }
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace cmgatlas
