#include "optimal/time_optimal.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <random>

#include "cmg/attitude.h"
#include "cmg/roof_array.h"
#include "errors/input_error.h"
#include "maneuver/trajectory.h"
#include "optimal/rest_to_rest_estimate.h"

namespace cmgatlas {
std::string_view to_string(FinalGimbals f) { return f == FinalGimbals::kFree ? "free" : "initial"; }
std::string_view to_string(PathConstraint p) { return p == PathConstraint::kFree ? "free" : "eigenaxis"; }
std::string_view to_string(OptimalStatus s) {
  return s == OptimalStatus::kOk ? "ok" : s == OptimalStatus::kUnverified ? "unverified" : "failed";
}
bool is_skipped(StartStatus s) { return s == StartStatus::kSkippedBudget || s == StartStatus::kSkippedAgreed; }

FinalGimbals parse_final_gimbals(std::string_view text, std::string_view field) {
  if (text == "free") return FinalGimbals::kFree;
  if (text == "initial") return FinalGimbals::kInitial;
  throw InputError(std::string(field) + " = \"" + std::string(text) + "\": must be \"free\" or \"initial\"");
}

PathConstraint parse_path(std::string_view text, std::string_view field) {
  if (text == "free") return PathConstraint::kFree;
  if (text == "eigenaxis") return PathConstraint::kEigenaxis;
  throw InputError(std::string(field) + " = \"" + std::string(text) + "\": must be \"free\" or \"eigenaxis\"");
}

std::vector<double> pack_trajectory(const TimeOptimalProblem& p, const OptimalTrajectory& tr,
                                    const std::vector<Eigen::Vector4d>& q_mid) {
  std::vector<double> x(p.num_variables(), 0.0);
  const int n = p.segments(), m = p.gimbals();
  for (int k = 0; k <= n; ++k) {
    for (int i = 0; i < m; ++i) {
      x[p.theta(k) + i] = tr.theta_rad[k][i];
      x[p.rate(k) + i] = tr.rate_rad_s[k][i];
    }
    for (int i = 0; i < 4; ++i) x[p.quat(k) + i] = tr.q[k][i];
  }
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < m; ++i) x[p.ctl(k) + i] = tr.accel_rad_s2[k][i];
    for (int i = 0; i < 4; ++i) x[p.mid(k) + i] = q_mid[k][i];
  }
  x[p.T_index()] = tr.T_s;
  return x;
}

OptimalTrajectory unpack_trajectory(const TimeOptimalProblem& p, const std::vector<double>& x) {
  OptimalTrajectory tr;
  const int n = p.segments(), m = p.gimbals();
  tr.T_s = x[p.T_index()];
  for (int k = 0; k <= n; ++k) {
    tr.theta_rad.push_back(Eigen::Map<const Eigen::VectorXd>(x.data() + p.theta(k), m));
    tr.rate_rad_s.push_back(Eigen::Map<const Eigen::VectorXd>(x.data() + p.rate(k), m));
    tr.q.push_back(Eigen::Map<const Eigen::Vector4d>(x.data() + p.quat(k)));
  }
  for (int k = 0; k < n; ++k) tr.accel_rad_s2.push_back(Eigen::Map<const Eigen::VectorXd>(x.data() + p.ctl(k), m));
  return tr;
}

namespace {

// The eigen-axis path rows' bound in the final solve, |e_j · h_cmg| / hw ≤ 1e-7: the momentum within 1e-7 rad of
// the axis at the nodes, a band like the continuation's steps rather than an equality. (What short maneuvers needed
// was the off-axis attitude band, TranscriptionSetup::attitude_off_axis_band: with this band alone, 5° about
// (1, 1, 1) still did not converge.)
constexpr double kEigenaxisPathTolerance = 1e-7;

// q at the nodes of a guess (g.q, from q(0) = [0, 0, 0, 1]) along a body rate omega(t): RK4 with 8 steps per half
// segment, the Hermite–Simpson midpoints into q_mid. Shared by the approximate guess and the guesses from a control.
template <typename OmegaFn>
void guess_attitude(OptimalTrajectory& g, const OmegaFn& omega, std::vector<Eigen::Vector4d>* q_mid) {
  const int n = static_cast<int>(g.theta_rad.size()) - 1;
  const double h = g.T_s / n;
  Eigen::Vector4d q(0, 0, 0, 1);
  if (q_mid) q_mid->clear();
  g.q.assign(1, q);
  const int sub = 8;
  for (int k = 0; k < n; ++k) {
    for (int half = 0; half < 2; ++half) {
      const double t0 = (k + 0.5 * half) * h, dt = 0.5 * h / sub;
      for (int s = 0; s < sub; ++s) q = attitude_rk4_step(q, t0 + s * dt, dt, omega);
      if (half == 0 && q_mid) q_mid->push_back(q);
    }
    g.q.push_back(q);
  }
}

}  // namespace

OptimalTrajectory approximate_guess(const Spacecraft& sc, const ManeuverEstimate& e, int n, double scale,
                                    std::vector<Eigen::Vector4d>* q_mid) {
  const ApproximateTrajectory traj(sc, e);
  OptimalTrajectory g;
  g.T_s = e.T_s * scale;
  const double h = g.T_s / n;
  for (int k = 0; k <= n; ++k) {
    const double t = k * h / scale;
    g.theta_rad.push_back(traj.theta_rad(t));
    g.rate_rad_s.push_back(traj.theta_rate_rad_s(t) / scale);
  }
  const double a_max = sc.gimbal_accel_max_rad_s2;
  for (int k = 0; k < n; ++k)
    g.accel_rad_s2.push_back(((g.rate_rad_s[k + 1] - g.rate_rad_s[k]) / h).cwiseMax(-a_max).cwiseMin(a_max));
  // Attitude along the (stretched) profile.
  const Eigen::Matrix3d J_inv = sc.J_kgm2.inverse();
  guess_attitude(
      g, [&](double t) { return Eigen::Vector3d(-J_inv * cmg_momentum(sc, traj.theta_rad(t / scale), sc.hw_Nms)); },
      q_mid);
  return g;
}

int initial_segments(const ManeuverEstimate& e) {
  if (!(e.T_s > 0.0) || !(e.T_gimbal_s > 0.0)) return 32;
  // 6 segments in each gimbal phase of the approximate profile; at least 28, which keeps T within 0.35% of N = 32
  // on short maneuvers (measured on latlong:20 at 10° and 30°; 20 and 24 segments cost up to 0.6%).
  const double per_phase = 6.0;
  const int n = static_cast<int>(std::ceil(per_phase * e.T_s / e.T_gimbal_s / 4.0)) * 4;
  return std::clamp(n, 28, 64);
}

OptimalTrajectory trajectory_from_control(const Spacecraft& sc, const std::vector<GimbalVector>& accel, double T,
                                          std::vector<Eigen::Vector4d>* q_mid) {
  OptimalTrajectory g;
  const int n = static_cast<int>(accel.size());
  g.T_s = T;
  g.accel_rad_s2 = accel;
  const double h = T / n;
  g.theta_rad.push_back(sc.theta0_rad);
  g.rate_rad_s.push_back(GimbalVector::Zero(sc.array.size()));
  for (int k = 0; k < n; ++k) {
    g.theta_rad.push_back(g.theta_rad[k] + h * g.rate_rad_s[k] + 0.5 * h * h * accel[k]);
    g.rate_rad_s.push_back(g.rate_rad_s[k] + h * accel[k]);
  }
  // Attitude along the exact piecewise-quadratic θ(t) of the control.
  const Eigen::Matrix3d J_inv = sc.J_kgm2.inverse();
  guess_attitude(
      g,
      [&](double t) {
        const int k = std::clamp(static_cast<int>(t / h), 0, n - 1);
        const double tau = t - k * h;
        const GimbalVector theta = g.theta_rad[k] + tau * g.rate_rad_s[k] + 0.5 * tau * tau * accel[k];
        return Eigen::Vector3d(-J_inv * cmg_momentum(sc, theta, sc.hw_Nms));
      },
      q_mid);
  return g;
}

namespace {

// The wall time since t0 and T / T_approx (0 without an approximate time), set on r and returned.
OptimalResult finished(OptimalResult& r, std::chrono::steady_clock::time_point t0) {
  r.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.ratio = r.T_approx_s > 0.0 ? r.T_s / r.T_approx_s : 0.0;
  return r;
}

// T is searched within [0.2, 4] times the approximate minimum time e.T_s.
TranscriptionSetup transcription_setup(const Spacecraft& sc, const Eigen::Vector3d& axis, double angle,
                                       const OptimalOptions& opt, const ManeuverEstimate& e, int segments) {
  TranscriptionSetup setup;
  setup.spacecraft = sc;
  setup.axis = axis;
  setup.angle_rad = angle;
  setup.final_gimbals = opt.final_gimbals;
  setup.path = opt.path;
  setup.segments = segments;
  setup.T_min_s = 0.2 * e.T_s;
  setup.T_max_s = 4.0 * e.T_s;
  if (opt.path == PathConstraint::kEigenaxis) {
    setup.path_tolerance = kEigenaxisPathTolerance;
    setup.attitude_off_axis_band = 0.1 * std::sin(0.5 * opt.attitude_tolerance_rad);  // a tenth of the tolerance
  }
  return setup;
}

// A guess and where it comes from.
struct Start {
  std::string label;
  OptimalTrajectory guess;
  std::vector<Eigen::Vector4d> q_mid;
  bool refines_kept = false;  ///< the kept solution on a finer grid (Solve::refine)
};

// Approximate start s: the approximate trajectory stretched in time by one of 7 scales; from the 8th on, its controls
// are also perturbed with noise drawn from rng.
Start approximate_start(const Spacecraft& sc, const ManeuverEstimate& e, int segments, int s, std::mt19937_64& rng) {
  const double scales[] = {1.0, 0.9, 1.15, 0.8, 1.3, 0.7, 1.5};
  Start start;
  start.guess = approximate_guess(sc, e, segments, scales[s % 7], &start.q_mid);
  char label[64];
  std::snprintf(label, sizeof label, "approximate x%g%s", scales[s % 7], s >= 7 ? " perturbed" : "");
  start.label = label;
  if (s >= 7) {  // beyond the time-scaled guesses: perturbed controls, states integrated again
    std::normal_distribution<double> noise(0.0, 0.3 * sc.gimbal_accel_max_rad_s2);
    std::vector<GimbalVector> u = start.guess.accel_rad_s2;
    for (auto& uk : u)
      for (int i = 0; i < uk.size(); ++i)
        uk[i] = std::clamp(uk[i] + noise(rng), -sc.gimbal_accel_max_rad_s2, sc.gimbal_accel_max_rad_s2);
    start.guess.accel_rad_s2 = u;
  }
  return start;
}

// A seed's control resampled onto `segments` (by segment midpoints in normalised time) and stretched by T_approx /
// T_approx_seed: θ(t) follows the seed's path in stretched time.
Start seed_start(const Spacecraft& sc, const OptimalSeed& seed, double T_approx, int segments) {
  const int m = static_cast<int>(seed.trajectory.accel_rad_s2.size());
  const double stretch = seed.T_approx_s > 0.0 ? T_approx / seed.T_approx_s : 1.0;
  std::vector<GimbalVector> u(segments);
  for (int k = 0; k < segments; ++k) {
    const int j = std::min(m - 1, static_cast<int>((k + 0.5) * m / segments));
    u[k] = (seed.trajectory.accel_rad_s2[j] / (stretch * stretch))
               .cwiseMax(-sc.gimbal_accel_max_rad_s2)
               .cwiseMin(sc.gimbal_accel_max_rad_s2);
  }
  Start start;
  start.label = "seed " + seed.label;
  start.guess = trajectory_from_control(sc, u, seed.trajectory.T_s * stretch, &start.q_mid);
  return start;
}

// A solution on `factor` times as many segments: the same control, each segment split.
Start refined_start(const Spacecraft& sc, const OptimalTrajectory& tr, int factor) {
  std::vector<GimbalVector> u;
  for (const GimbalVector& uk : tr.accel_rad_s2)
    for (int i = 0; i < factor; ++i) u.push_back(uk);
  Start start;
  start.label = "refined from " + std::to_string(tr.accel_rad_s2.size());
  start.guess = trajectory_from_control(sc, u, tr.T_s, &start.q_mid);
  return start;
}

// The result of a converged NLP solution: its trajectory, verification and status.
OptimalResult start_result(const Spacecraft& sc, const Eigen::Vector3d& axis, double angle, const OptimalOptions& opt,
                           const TimeOptimalProblem& seeded, const NlpSolution& sol) {
  OptimalResult r;
  r.trajectory = unpack_trajectory(seeded, sol.x);
  r.verification = verify_trajectory(sc, axis, angle, r.trajectory, opt.final_gimbals);
  std::vector<double> g(seeded.num_constraints());
  seeded.constraints(sol.x.data(), g.data());
  for (int i = 0; i < seeded.num_defect_rows(); ++i)
    r.verification.max_defect = std::max(r.verification.max_defect, std::abs(g[i]));
  r.T_s = r.trajectory.T_s;
  r.iterations = sol.iterations;
  r.solver_status = std::string(to_string(sol.status));
  r.segments = seeded.segments();
  VerificationCheck check =
      check_verification(r.verification, opt, sc.hw_Nms, opt.final_gimbals, sc.gimbal_rate_max_rad_s);
  r.verification_failure = check.failure;
  r.verification_message = std::move(check.message);
  r.status = check.passed() ? OptimalStatus::kOk : OptimalStatus::kUnverified;
  return r;
}

// True when the array's cancelling pairs cover every CMG and θ is within 1e-3 rad of their family θi + θj = 0
// (mod 2π) for every pair (i, j) (the roof's θ3 = -θ1, θ4 = -θ2); `turns` gets the 2π multiples, one per pair.
bool on_pair_family(const CmgArray& array, const GimbalVector& theta, std::vector<int>& turns) {
  const std::vector<std::pair<int, int>> pairs = array.cancelling_pairs();
  if (pairs.empty() || 2 * static_cast<int>(pairs.size()) != array.size()) return false;
  bool on = true;
  turns.clear();
  for (const auto& [i, j] : pairs) {
    const double sum = theta[i] + theta[j];
    turns.push_back(static_cast<int>(std::lround(sum / (2.0 * std::numbers::pi))));
    on = on && std::abs(sum - 2.0 * std::numbers::pi * turns.back()) < 1e-3;
  }
  return on;
}

// The NLP of `setup` with the start's guess as its starting point. With free final gimbals, a guess that ends on the
// pair family gets that family's end rows (the roof's family: its CMGs 1 and 3, and 2 and 4, share gimbal axes).
TimeOptimalProblem seeded_problem(const Spacecraft& sc, const Start& start, TranscriptionSetup setup) {
  if (setup.final_gimbals == FinalGimbals::kFree)
    setup.final_on_pair_family = on_pair_family(sc.array, start.guess.theta_rad.back(), setup.pair_turns);
  TimeOptimalProblem layout(setup,
                            std::vector<double>(TimeOptimalProblem::variable_count(sc.array.size(), setup.segments)));
  return TimeOptimalProblem(setup, pack_trajectory(layout, start.guess, start.q_mid));
}

// The outcome of a solve that did not converge; with the reason when IPOPT was not reached (a non-finite starting
// point).
void record_not_converged(const NlpSolution& sol, StartOutcome& o) {
  o.status = StartStatus::kNotConverged;
  o.outcome = sol.reached_ipopt || sol.message.empty() ? "not converged" : "not converged: " + sol.message;
}

// One maneuver's solves: every start and refinement goes through run(), which records its outcome and keeps the
// best result (the shortest verified one, else the shortest unverified one).
class Solve {
 public:
  Solve(const Spacecraft& sc, const Eigen::Vector3d& axis, double angle, const OptimalOptions& opt, OptimalResult& best,
        std::chrono::steady_clock::time_point deadline)
      : sc_(sc), axis_(axis), angle_(angle), opt_(opt), best_(best), deadline_(deadline) {
    so_.max_iterations = opt.max_iterations;
    so_.limited_memory_hessian = opt.limited_memory_hessian;
    so_.max_wall_time_s = std::min(so_.max_wall_time_s, opt.max_solve_wall_time_s);
  }

  bool has_any() const { return have_any_; }
  bool has_verified() const { return have_verified_; }
  bool is_out_of_time() const { return out_of_time_; }

  // Solves from `start` with `setup`; returns the converged result, if any (kept as the best when it is better).
  // Past the deadline the start is recorded as skipped.
  std::optional<OptimalResult> run(const Start& start, const TranscriptionSetup& setup, const SolverOptions& so_in) {
    const auto t0 = std::chrono::steady_clock::now();
    SolverOptions so = so_in;
    so.max_wall_time_s = std::min(so.max_wall_time_s, std::chrono::duration<double>(deadline_ - t0).count());
    StartOutcome o;
    o.start = start.label;
    o.segments = setup.segments;
    if (!(so.max_wall_time_s > 0.0)) {
      out_of_time_ = true;
      o.status = StartStatus::kSkippedBudget;
      o.outcome = "skipped: the solve's time budget of " + std::to_string(static_cast<int>(opt_.max_wall_time_s)) +
                  " s is spent";
      best_.outcomes.push_back(o);
      return std::nullopt;
    }
    const TimeOptimalProblem seeded = seeded_problem(sc_, start, setup);
    const NlpSolution sol = solve_nlp(seeded, so);
    o.solver_status = std::string(to_string(sol.status));
    o.iterations = sol.iterations;
    best_.total_iterations += sol.iterations;
    std::optional<OptimalResult> r;
    if ((sol.status == SolveStatus::kConverged || sol.status == SolveStatus::kAcceptable) && !sol.x.empty()) {
      r = start_result(sc_, axis_, angle_, opt_, seeded, sol);
      o.T_s = r->T_s;
      o.status = r->status == OptimalStatus::kOk ? StartStatus::kVerified : StartStatus::kUnverified;
      o.outcome = r->status == OptimalStatus::kOk ? "verified" : r->verification_message;
    } else {
      record_not_converged(sol, o);
      if (!sol.reached_ipopt && !sol.message.empty()) reason_ = sol.message;
    }
    o.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    best_.outcomes.push_back(o);
    // A path-continuation step only leads the way: it does not hold the final constraint.
    if (r && setup.path_tolerance <= kEigenaxisPathTolerance) keep(*r, start.refines_kept);
    return r;
  }

  std::optional<OptimalResult> run(const Start& start, const TranscriptionSetup& setup) {
    return run(start, setup, so_);
  }

  // Why no start converged, for the result's solver status: a start's own reason when IPOPT was not reached, the
  // time budget when starts were skipped.
  std::string failure_reason() const {
    if (!reason_.empty()) return "no start converged: " + reason_;
    if (out_of_time_)
      return "no start converged within the time budget of " + std::to_string(static_cast<int>(opt_.max_wall_time_s)) +
             " s";
    return "no start converged";
  }

  // A converged solve that missed only the attitude tolerance, solved again on finer grids (each warm-started from
  // the last) until it verifies or the cap is reached.
  void refine(const TranscriptionSetup& base) {
    while (best_.status == OptimalStatus::kUnverified && best_.verification_failure == VerificationFailure::kAttitude) {
      const int n = best_.segments, factor = refinement_factor();
      if (factor < 2) {
        best_.verification_message +=
            " at the cap of " + std::to_string(opt_.max_segments) + " segments (" + std::to_string(n) + " used)";
        return;
      }
      TranscriptionSetup setup = base;
      setup.segments = n * factor;
      SolverOptions so = so_;
      so.warm_start = true;
      Start start = refined_start(sc_, best_.trajectory, factor);
      start.refines_kept = true;
      const std::optional<OptimalResult> r = run(start, setup, so);
      ++best_.refinements;
      if (!r) {
        best_.verification_message +=
            "; the refined solve on " + std::to_string(n * factor) + " segments " +
            (is_skipped(best_.outcomes.back().status) ? "was skipped: the time budget was spent" : "did not converge");
        return;
      }
      if (best_.segments != n * factor) {  // kept the coarser one: the finer one was not better
        best_.verification_message += "; refinement to " + std::to_string(n * factor) + " segments did not verify";
        return;
      }
    }
  }

 private:
  // Hermite–Simpson's attitude error falls as N⁻⁴: the smallest integer factor of the kept solution's N that
  // should land at a quarter of the tolerance, at least 2, within the cap (below 2 when the cap leaves no
  // room).
  int refinement_factor() const {
    const double need = best_.verification.final_attitude_error_rad / (0.25 * opt_.attitude_tolerance_rad);
    const int factor = std::max(2, static_cast<int>(std::ceil(std::pow(need, 0.25))));
    return std::min(factor, opt_.max_segments / best_.segments);
  }

  // Keeps r when it is better: shorter, or verified where the best is not; a refinement of the kept solution
  // replaces it while nothing has verified.
  void keep(const OptimalResult& r, bool refines_kept) {
    const bool verified = r.status == OptimalStatus::kOk;
    const bool better = verified ? (!have_verified_ || r.T_s < best_.T_s)
                                 : (!have_verified_ && (!have_any_ || refines_kept || r.T_s < best_.T_s));
    if (better) adopt(r);
    have_verified_ = have_verified_ || verified;
    have_any_ = true;
  }

  // Makes r the best result, keeping best's counts over all starts, its outcomes and its approximate time.
  void adopt(const OptimalResult& r) {
    OptimalResult kept = r;
    kept.final_gimbals = opt_.final_gimbals;
    kept.path = opt_.path;
    kept.total_iterations = best_.total_iterations;
    kept.T_approx_s = best_.T_approx_s;
    kept.refinements = best_.refinements;
    kept.outcomes = std::move(best_.outcomes);
    kept.best_start = static_cast<int>(kept.outcomes.size()) - 1;
    best_ = std::move(kept);
  }

  const Spacecraft& sc_;
  const Eigen::Vector3d& axis_;
  const double angle_;
  const OptimalOptions& opt_;
  OptimalResult& best_;
  SolverOptions so_;
  std::chrono::steady_clock::time_point deadline_;
  bool have_verified_ = false, have_any_ = false, out_of_time_ = false;
  std::string reason_;
};

// The eigen-axis path from the free-path solution: the path rows start at the free solution's largest off-axis
// momentum and are tightened by steps of 10 down to kEigenaxisPathTolerance, each solve started from the last. A
// step that does not converge is tried again halfway (geometrically) from the last one that did, up to 3 times.
// Returns the last solve's result (none when a step did not converge).
std::optional<OptimalResult> eigenaxis_continuation(Solve& solve, const Spacecraft& sc, const OptimalResult& free_path,
                                                    const TranscriptionSetup& base) {
  const Eigen::Vector3d e = eigen_axis_momentum_direction(sc, base.axis);
  double off_axis = 0.0;  // at the nodes, where the path rows apply
  for (const GimbalVector& th : free_path.trajectory.theta_rad)
    off_axis = std::max(off_axis, off_axis_momentum(sc, th, e));
  OptimalTrajectory current = free_path.trajectory;
  double converged_tol = off_axis;  // the free path holds the path rows within its own off-axis momentum
  int retries = 0;
  for (double tol = 0.3 * off_axis;;) {
    const bool last = tol < 1e-4;
    TranscriptionSetup setup = base;
    setup.segments = static_cast<int>(current.accel_rad_s2.size());
    setup.path_tolerance = last ? kEigenaxisPathTolerance : tol;
    Start start = refined_start(sc, current, 1);
    start.label = last ? "eigenaxis continuation" : "eigenaxis continuation step";
    const std::optional<OptimalResult> r = solve.run(start, setup);
    if (!r && retries < 3) {
      ++retries;
      tol = std::sqrt(tol * converged_tol);
      continue;
    }
    if (!r || last) return r;
    current = r->trajectory;
    converged_tol = tol;
    tol *= 0.1;
  }
}

// -1 or +1 when the result's T is on the lower or upper end of the setup's search interval (within 1e-6 relative),
// else 0.
int T_on_bound(const OptimalResult& r, const TranscriptionSetup& setup) {
  if (r.T_s <= setup.T_min_s * (1.0 + 1e-6)) return -1;
  if (r.T_s >= setup.T_max_s * (1.0 - 1e-6)) return 1;
  return 0;
}

// A T on an end of its search interval is no minimum of the transcription: that end is moved by opt.T_widening and
// the solve continued from the solution (then refined), up to opt.max_T_widenings times. A T still on an end, or one
// that the solve over the wider interval neither improved nor verified, is reported unverified. (Measured: hw = 100
// with θ̇max = θ̈max = 1e-3 gave T on 0.2 T_approx.)
void widen_T(Solve& solve, const Spacecraft& sc, TranscriptionSetup setup, const OptimalOptions& opt,
             OptimalResult& best) {
  std::string failure;
  for (int w = 0; failure.empty() && T_on_bound(best, setup) != 0; ++w) {
    const int side = T_on_bound(best, setup);
    const std::string end = side < 0 ? "lower" : "upper";
    if (w == opt.max_T_widenings) {
      failure = "T on the " + end + " end of its search interval after " + std::to_string(w) + " widenings";
      break;
    }
    (side < 0 ? setup.T_min_s : setup.T_max_s) *= side < 0 ? 1.0 / opt.T_widening : opt.T_widening;
    setup.segments = best.segments;
    Start start = refined_start(sc, best.trajectory, 1);
    start.label = std::string(side < 0 ? "T below " : "T above ") + std::to_string(best.T_s) + " s";
    const double T_before = best.T_s;
    const std::optional<OptimalResult> r = solve.run(start, setup);
    solve.refine(setup);
    if (best.T_s == T_before && !(r && r->status == OptimalStatus::kOk))
      failure = "T on the " + end + " end of its search interval; the solve over a wider one did not verify";
  }
  if (!failure.empty() && best.status != OptimalStatus::kFailed) {
    best.status = OptimalStatus::kUnverified;
    best.verification_failure = VerificationFailure::kTOnBound;
    best.verification_message = failure;
  }
}

// The starts a result tried: its outcomes but the skipped ones and the refinements.
int starts_tried(const OptimalResult& r) {
  return static_cast<int>(std::count_if(r.outcomes.begin(), r.outcomes.end(),
                                        [](const StartOutcome& o) { return !is_skipped(o.status); })) -
         r.refinements;
}

// What every solve of one maneuver shares: the problem, its approximate solution, the first resolution and the
// transcription, and the deadline of the whole solve.
struct Maneuver {
  const Spacecraft& sc;
  Eigen::Vector3d axis;
  double angle;
  const OptimalOptions& opt;
  ManeuverEstimate estimate;
  int segments;
  TranscriptionSetup setup;
  std::chrono::steady_clock::time_point t0, deadline;
};

// Whether a start verified the same T as an earlier one (within kSameTRelative), when the options stop there
// (OptimalOptions::stop_when_two_agree); remembers every verified T.
class Agreement {
 public:
  explicit Agreement(bool enabled) : enabled_(enabled) {}
  bool agrees(const std::optional<OptimalResult>& r) {
    if (!r || r->status != OptimalStatus::kOk || !enabled_) return false;
    const bool agrees = std::any_of(verified_T_.begin(), verified_T_.end(),
                                    [&](double T) { return std::abs(T - r->T_s) <= kSameTRelative * r->T_s; });
    verified_T_.push_back(r->T_s);
    return agrees;
  }

 private:
  bool enabled_;
  std::vector<double> verified_T_;
};

// The starts from number `first` on, up to opt.starts in all (at least one per seed): the approximate guess, the
// seeds, then the approximate guess's scalings. Once two verify the same T, the rest are recorded as skipped.
void run_starts(Solve& solve, const Maneuver& m, const std::vector<OptimalSeed>& seeds, int first, Agreement& agreement,
                OptimalResult& best) {
  std::mt19937_64 rng(12345);
  const int total = std::max(m.opt.starts, 1 + static_cast<int>(seeds.size()));
  for (int s = first, approx = 0; s < total; ++s) {
    const int seed = s - 1;
    const bool is_seed = seed >= 0 && seed < static_cast<int>(seeds.size());
    const std::optional<OptimalResult> r =
        solve.run(is_seed ? seed_start(m.sc, seeds[seed], m.estimate.T_s, m.segments)
                          : approximate_start(m.sc, m.estimate, m.segments, approx++, rng),
                  m.setup);
    if (agreement.agrees(r) && s + 1 < total) {
      StartOutcome skipped;
      skipped.start = std::to_string(total - s - 1) + " more";
      skipped.segments = m.segments;
      skipped.status = StartStatus::kSkippedAgreed;
      skipped.outcome = "skipped: two starts verified the same T";
      best.outcomes.push_back(skipped);
      break;
    }
  }
}

// After the starts: the kept solution refined, and T's search interval widened when T is on an end of it.
void refine_and_widen(Solve& solve, const Maneuver& m, OptimalResult& best) {
  solve.refine(m.setup);
  if (solve.has_any()) widen_T(solve, m.sc, m.setup, m.opt, best);
}

// The free path: the starts from the approximate guess and the seeds.
void solve_free_path(Solve& solve, const Maneuver& m, const std::vector<OptimalSeed>& seeds, OptimalResult& best) {
  Agreement agreement(m.opt.stop_when_two_agree);
  run_starts(solve, m, seeds, 0, agreement, best);
  refine_and_widen(solve, m, best);
}

// The eigen-axis path's free-path solves, on a solve and a result of their own: the free-path optimum that the
// eigen-axis path continues from, and the free path solved again from the eigen-axis solution. Their outcomes go
// into the eigen-axis result's (as "free path ..."), their iterations into its total.
class FreePathSolves {
 public:
  FreePathSolves(const Maneuver& m, OptimalResult& eigenaxis)
      : m_(m),
        eigenaxis_(eigenaxis),
        opt_(m.opt),
        setup_(m.setup),
        solve_(m.sc, m.axis, m.angle, opt_, free_, m.deadline) {
    opt_.path = PathConstraint::kFree;
    setup_.path = PathConstraint::kFree;
    free_.final_gimbals = m.opt.final_gimbals;
    free_.T_approx_s = m.estimate.T_s;
  }

  const OptimalResult& result() const { return free_; }

  // The free-path optimum from one start, the approximate guess; true when it converged.
  bool solve_first() {
    std::mt19937_64 rng(12345);
    solve_.run(approximate_start(m_.sc, m_.estimate, m_.segments, 0, rng), setup_);
    report_since(0, 0);
    return solve_.has_any();
  }

  // The eigen-axis solution is a feasible free path. Shorter than the free-path solve it continued from (or that one
  // unverified), it shows that solve in a local minimum: the free path solved from it is at most as long. The best
  // free-path solution, if any, becomes the eigen-axis result's free_path.
  void solve_from_eigenaxis() {
    const size_t before = free_.outcomes.size();
    const int iterations_before = free_.total_iterations;
    if (eigenaxis_.status == OptimalStatus::kOk &&
        (!solve_.has_verified() || eigenaxis_.T_s < free_.T_s * (1.0 - kSameTRelative))) {
      Start start = refined_start(m_.sc, eigenaxis_.trajectory, 1);
      start.label = "from the eigen-axis solution";
      TranscriptionSetup from_eigen = setup_;
      from_eigen.segments = eigenaxis_.segments;
      solve_.run(start, from_eigen);
      solve_.refine(from_eigen);
    }
    report_since(before, iterations_before);
    if (!solve_.has_any()) return;
    free_.starts = starts_tried(free_);
    finished(free_, m_.t0);
    free_.wall_time_s = 0.0;  // its own solves, not the whole eigen-axis solve
    for (const StartOutcome& o : free_.outcomes) free_.wall_time_s += o.wall_time_s;
    eigenaxis_.free_path = std::make_shared<const OptimalResult>(free_);
  }

 private:
  // The free-path outcomes from `first` on into the eigen-axis result, with the iterations since `iterations_before`.
  void report_since(size_t first, int iterations_before) {
    for (size_t i = first; i < free_.outcomes.size(); ++i) {
      StartOutcome o = free_.outcomes[i];
      o.start = "free path " + o.start;
      eigenaxis_.outcomes.push_back(o);
    }
    eigenaxis_.total_iterations += free_.total_iterations - iterations_before;
  }

  const Maneuver& m_;
  OptimalResult& eigenaxis_;
  OptimalOptions opt_;
  TranscriptionSetup setup_;
  OptimalResult free_;
  Solve solve_;
};

// The eigen-axis path: first the free-path optimum (one start from the approximate guess), then the path constraint
// by continuation from it, as one start of the budget: it reaches the eigen-axis optimum far more often than the
// approximate guess, which leaves the path in every gimbal ramp. Then the other starts, and the free path solved
// again from the eigen-axis solution.
void solve_eigenaxis_path(Solve& solve, const Maneuver& m, const std::vector<OptimalSeed>& seeds, OptimalResult& best) {
  FreePathSolves free_path(m, best);
  Agreement agreement(m.opt.stop_when_two_agree);
  if (free_path.solve_first()) agreement.agrees(eigenaxis_continuation(solve, m.sc, free_path.result(), m.setup));
  run_starts(solve, m, seeds, 1, agreement, best);
  refine_and_widen(solve, m, best);
  free_path.solve_from_eigenaxis();
}

}  // namespace

OptimalResult solve_time_optimal(const Spacecraft& sc, const Eigen::Vector3d& axis_in, double angle,
                                 const OptimalOptions& opt, const std::vector<OptimalSeed>& seeds) {
  validate(opt);
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::Vector3d axis = axis_in.normalized();
  OptimalResult best;
  best.final_gimbals = opt.final_gimbals;
  best.path = opt.path;
  const ManeuverEstimate e = solver_estimate(sc, axis, angle);
  best.T_approx_s = e.T_s;
  if (e.status != EstimateStatus::kOk || angle == 0.0) {
    if (angle == 0.0) best.status = OptimalStatus::kOk;
    best.solver_status = angle == 0.0 ? "trivial" : "no approximate guess";
    return finished(best, t0);
  }
  const int segments = opt.segments > 0 ? opt.segments : initial_segments(e);
  const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(opt.max_wall_time_s));
  const Maneuver m{sc, axis,    angle, opt, e, segments, transcription_setup(sc, axis, angle, opt, e, segments),
                   t0, deadline};
  Solve solve(sc, axis, angle, opt, best, deadline);
  if (opt.path == PathConstraint::kEigenaxis)
    solve_eigenaxis_path(solve, m, seeds, best);
  else
    solve_free_path(solve, m, seeds, best);
  best.starts = starts_tried(best);
  if (!solve.has_any()) {
    best.status = OptimalStatus::kFailed;
    best.solver_status = solve.failure_reason();
  }
  return finished(best, t0);
}

}  // namespace cmgatlas

namespace cmgatlas {

ReferenceSamples sample_reference(const Spacecraft& sc, const OptimalTrajectory& tr, double dt) {
  ReferenceSamples r;
  const int n = static_cast<int>(tr.accel_rad_s2.size());
  const double h = tr.T_s / n;
  const Eigen::Matrix3d J_inv = sc.J_kgm2.inverse();
  auto state = [&](double t, GimbalVector& th, GimbalVector& rt) {
    const int k = std::clamp(static_cast<int>(t / h), 0, n - 1);
    const double tau = t - k * h;
    th = tr.theta_rad[k] + tau * tr.rate_rad_s[k] + 0.5 * tau * tau * tr.accel_rad_s2[k];
    rt = tr.rate_rad_s[k] + tau * tr.accel_rad_s2[k];
  };
  auto omega = [&](double t) {
    GimbalVector th, rt;
    state(t, th, rt);
    return Eigen::Vector3d(-J_inv * cmg_momentum(sc, th, sc.hw_Nms));
  };
  const int steps = std::max(1, static_cast<int>(std::ceil(tr.T_s / dt)));
  const double dt_eff = tr.T_s / steps;
  Quaternion q(0, 0, 0, 1);
  for (int s = 0; s <= steps; ++s) {
    const double t = s * dt_eff;
    GimbalVector th, rt;
    state(t, th, rt);
    r.t_s.push_back(t);
    r.theta_rad.push_back(th);
    r.rate_rad_s.push_back(rt);
    r.omega_rad_s.push_back(omega(t));
    r.q.push_back(q);
    if (s == steps) break;
    q = attitude_rk4_step(q, t, dt_eff, omega);
  }
  return r;
}

}  // namespace cmgatlas
