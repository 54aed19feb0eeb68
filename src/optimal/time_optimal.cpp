#include "optimal/time_optimal.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "cmg/attitude.h"
#include "cmg/roof_array.h"
#include "errors/input_error.h"
#include "maneuver/trajectory.h"

namespace cmgatlas {
namespace {

// One Dormand–Prince 5(4) integration of q̇ = ½ Ω(ω(θ(t))) q over [0, len] with θ(t) given; adaptive steps.
template <typename OmegaFn>
Eigen::Vector4d dopri5(const OmegaFn& omega, Eigen::Vector4d q, double len, double tol) {
  static const double c[7] = {0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1, 1};
  static const double a[7][6] = {{0},
                                 {1.0 / 5},
                                 {3.0 / 40, 9.0 / 40},
                                 {44.0 / 45, -56.0 / 15, 32.0 / 9},
                                 {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
                                 {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
                                 {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
  static const double b5[7] = {35.0 / 384, 0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84, 0};
  static const double b4[7] = {5179.0 / 57600, 0,       7571.0 / 16695, 393.0 / 640, -92097.0 / 339200,
                               187.0 / 2100,   1.0 / 40};
  auto f = [&](double t, const Eigen::Vector4d& x) { return quaternion_rate(x, omega(t)); };
  double t = 0.0, h = std::min(len, 0.01);
  while (t < len) {
    h = std::min(h, len - t);
    Eigen::Vector4d k[7];
    for (int s = 0; s < 7; ++s) {
      Eigen::Vector4d y = q;
      for (int j = 0; j < s; ++j) y += h * a[s][j] * k[j];
      k[s] = f(t + c[s] * h, y);
    }
    Eigen::Vector4d y5 = q, y4 = q;
    for (int s = 0; s < 7; ++s) y5 += h * b5[s] * k[s], y4 += h * b4[s] * k[s];
    const double err = (y5 - y4).cwiseAbs().maxCoeff() / (tol * (1.0 + q.cwiseAbs().maxCoeff()));
    if (err <= 1.0) {
      t += h;
      q = y5;
    }
    h *= std::clamp(0.9 * std::pow(std::max(err, 1e-10), -0.2), 0.2, 5.0);
  }
  return q;
}

bool is_solved(SolveStatus s) { return s == SolveStatus::kConverged || s == SolveStatus::kAcceptable; }

}  // namespace

std::string_view to_string(FinalGimbals f) { return f == FinalGimbals::kFree ? "free" : "initial"; }
std::string_view to_string(PathConstraint p) { return p == PathConstraint::kFree ? "free" : "eigenaxis"; }
std::string_view to_string(OptimalStatus s) {
  return s == OptimalStatus::kOk ? "ok" : s == OptimalStatus::kUnverified ? "unverified" : "failed";
}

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
  const int n = p.segments();
  for (int k = 0; k <= n; ++k) {
    for (int i = 0; i < 4; ++i) {
      x[p.theta(k) + i] = tr.theta_rad[k][i];
      x[p.rate(k) + i] = tr.rate_rad_s[k][i];
      x[p.quat(k) + i] = tr.q[k][i];
    }
  }
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < 4; ++i) {
      x[p.ctl(k) + i] = tr.accel_rad_s2[k][i];
      x[p.mid(k) + i] = q_mid[k][i];
    }
  }
  x[p.T_index()] = tr.T_s;
  return x;
}

OptimalTrajectory unpack_trajectory(const TimeOptimalProblem& p, const std::vector<double>& x) {
  OptimalTrajectory tr;
  const int n = p.segments();
  tr.T_s = x[p.T_index()];
  for (int k = 0; k <= n; ++k) {
    tr.theta_rad.push_back(Eigen::Map<const Vector4d>(x.data() + p.theta(k)));
    tr.rate_rad_s.push_back(Eigen::Map<const Vector4d>(x.data() + p.rate(k)));
    tr.q.push_back(Eigen::Map<const Eigen::Vector4d>(x.data() + p.quat(k)));
  }
  for (int k = 0; k < n; ++k) tr.accel_rad_s2.push_back(Eigen::Map<const Vector4d>(x.data() + p.ctl(k)));
  return tr;
}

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
  // Attitude along the (stretched) profile, RK4 with 8 steps per half segment.
  const Eigen::Matrix3d J_inv = sc.J_kgm2.inverse();
  auto omega = [&](double t) { return Eigen::Vector3d(-J_inv * cmg_momentum(traj.theta_rad(t / scale), sc.hw_Nms)); };
  Eigen::Vector4d q(0, 0, 0, 1);
  if (q_mid) q_mid->clear();
  g.q.push_back(q);
  const int sub = 8;
  for (int k = 0; k < n; ++k) {
    for (int half = 0; half < 2; ++half) {
      const double t0 = (k + 0.5 * half) * h, dt = 0.5 * h / sub;
      for (int s = 0; s < sub; ++s) {
        const double t = t0 + s * dt;
        q = attitude_rk4_step(q, t, dt, omega);
      }
      if (half == 0 && q_mid) q_mid->push_back(q);
    }
    g.q.push_back(q);
  }
  return g;
}

Verification verify_trajectory(const Spacecraft& sc, const Eigen::Vector3d& axis, double angle,
                               const OptimalTrajectory& tr, FinalGimbals final_gimbals) {
  Verification v;
  const int n = static_cast<int>(tr.accel_rad_s2.size());
  const double h = tr.T_s / n;
  const Eigen::Matrix3d J_inv = sc.J_kgm2.inverse();
  // Only the control is taken from the solution; the states are propagated from the initial state.
  Vector4d th = sc.theta0_rad, rt = Vector4d::Zero();
  Eigen::Vector4d q(0, 0, 0, 1);
  for (int k = 0; k < n; ++k) {
    const Vector4d u = tr.accel_rad_s2[k];
    v.max_bound_violation = std::max(v.max_bound_violation, u.cwiseAbs().maxCoeff() - sc.gimbal_accel_max_rad_s2);
    auto omega = [&](double tau) {
      return Eigen::Vector3d(-J_inv * cmg_momentum(th + tau * rt + 0.5 * tau * tau * u, sc.hw_Nms));
    };
    q = dopri5(omega, q, h, 1e-12);
    q.normalize();
    th += h * rt + 0.5 * h * h * u;
    rt += h * u;
    // θ̇ is linear on the segment, so its extremes are at the nodes.
    v.max_bound_violation = std::max(v.max_bound_violation, rt.cwiseAbs().maxCoeff() - sc.gimbal_rate_max_rad_s);
  }
  v.max_bound_violation = std::max(0.0, v.max_bound_violation);
  v.final_attitude_error_rad = attitude_error_angle(quaternion_from_axis_angle(axis, angle), q);
  v.final_momentum_Nms = cmg_momentum(th, sc.hw_Nms).norm();
  v.final_rate_rad_s = rt.cwiseAbs().maxCoeff();
  if (final_gimbals == FinalGimbals::kInitial) v.final_gimbal_error_rad = gimbal_travel_inf(th, sc.theta0_rad);
  return v;
}

std::string verification_failure(const Verification& v, const OptimalOptions& o, double hw, FinalGimbals fg) {
  constexpr double kDeg = 180.0 / 3.141592653589793;
  auto fmt = [](double x) {
    char b[32];
    std::snprintf(b, sizeof b, "%.3g", x);
    return std::string(b);
  };
  if (!(v.final_attitude_error_rad <= o.attitude_tolerance_rad))
    return "final attitude error " + fmt(v.final_attitude_error_rad * kDeg) + " deg > " +
           fmt(o.attitude_tolerance_rad * kDeg);
  if (!(v.max_bound_violation <= o.bound_tolerance))
    return "bound violation " + fmt(v.max_bound_violation) + " > " + fmt(o.bound_tolerance);
  if (!(v.final_rate_rad_s <= o.final_rate_tolerance_rad_s))
    return "final gimbal rate " + fmt(v.final_rate_rad_s) + " rad/s > " + fmt(o.final_rate_tolerance_rad_s);
  if (!(v.final_momentum_Nms <= o.final_momentum_tolerance * 4.0 * hw))
    return "final momentum " + fmt(v.final_momentum_Nms) + " Nms > " + fmt(o.final_momentum_tolerance * 4.0 * hw);
  if (fg == FinalGimbals::kInitial && !(v.final_gimbal_error_rad <= o.final_gimbal_tolerance_rad))
    return "final gimbals " + fmt(v.final_gimbal_error_rad) + " rad from theta0 > " + fmt(o.final_gimbal_tolerance_rad);
  return "";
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
                                       const OptimalOptions& opt, const ManeuverEstimate& e) {
  TranscriptionSetup setup;
  setup.spacecraft = sc;
  setup.axis = axis;
  setup.angle_rad = angle;
  setup.final_gimbals = opt.final_gimbals;
  setup.path = opt.path;
  setup.segments = opt.segments;
  setup.T_min_s = 0.2 * e.T_s;
  setup.T_max_s = 4.0 * e.T_s;
  return setup;
}

// Start s: the approximate trajectory stretched in time by one of 7 scales; from the 8th start on, its controls are
// also perturbed with noise drawn from rng.
OptimalTrajectory start_guess(const Spacecraft& sc, const ManeuverEstimate& e, const OptimalOptions& opt, int s,
                              std::mt19937_64& rng, std::vector<Eigen::Vector4d>* q_mid) {
  const double scales[] = {1.0, 0.9, 1.15, 0.8, 1.3, 0.7, 1.5};
  OptimalTrajectory guess = approximate_guess(sc, e, opt.segments, scales[s % 7], q_mid);
  if (s >= 7) {  // beyond the time-scaled guesses: perturbed controls
    std::normal_distribution<double> noise(0.0, 0.3 * sc.gimbal_accel_max_rad_s2);
    for (auto& u : guess.accel_rad_s2)
      for (int i = 0; i < 4; ++i)
        u[i] = std::clamp(u[i] + noise(rng), -sc.gimbal_accel_max_rad_s2, sc.gimbal_accel_max_rad_s2);
  }
  return guess;
}

// The result of start s whose NLP solution sol converged: its trajectory, verification and status.
OptimalResult start_result(const Spacecraft& sc, const Eigen::Vector3d& axis, double angle, const OptimalOptions& opt,
                           const TimeOptimalProblem& seeded, const NlpSolution& sol, int s) {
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
  r.best_start = s;
  r.verification_message = verification_failure(r.verification, opt, sc.hw_Nms, opt.final_gimbals);
  r.status = r.verification_message.empty() ? OptimalStatus::kOk : OptimalStatus::kUnverified;
  return r;
}

// Makes r the best result, keeping best's counts over all starts and its approximate time.
void adopt(OptimalResult& best, const OptimalResult& r, const OptimalOptions& opt) {
  const int starts = best.starts, total = best.total_iterations;
  const double T_approx = best.T_approx_s;
  best = r;
  best.final_gimbals = opt.final_gimbals;
  best.path = opt.path;
  best.starts = starts;
  best.total_iterations = total;
  best.T_approx_s = T_approx;
}

}  // namespace

OptimalResult solve_time_optimal(const Spacecraft& sc, const Eigen::Vector3d& axis_in, double angle,
                                 const OptimalOptions& opt) {
  const auto t0 = std::chrono::steady_clock::now();
  const Eigen::Vector3d axis = axis_in.normalized();
  OptimalResult best;
  best.final_gimbals = opt.final_gimbals;
  best.path = opt.path;
  const ManeuverEstimate e = approximate_minimum_time(sc, axis, angle);
  best.T_approx_s = e.T_s;
  if (e.status != EstimateStatus::kOk || angle == 0.0) {
    if (angle == 0.0) best.status = OptimalStatus::kOk;
    best.solver_status = angle == 0.0 ? "trivial" : "no approximate guess";
    return finished(best, t0);
  }
  const TranscriptionSetup setup = transcription_setup(sc, axis, angle, opt, e);
  SolverOptions so;
  so.max_iterations = opt.max_iterations;
  so.limited_memory_hessian = opt.limited_memory_hessian;
  std::mt19937_64 rng(12345);
  bool have_verified = false, have_any = false;
  for (int s = 0; s < opt.starts; ++s) {
    std::vector<Eigen::Vector4d> q_mid;
    const OptimalTrajectory guess = start_guess(sc, e, opt, s, rng, &q_mid);
    TimeOptimalProblem problem(setup, std::vector<double>(20 * opt.segments + 13));
    const std::vector<double> x0 = pack_trajectory(problem, guess, q_mid);
    const TimeOptimalProblem seeded(setup, x0);
    const NlpSolution sol = solve_nlp(seeded, so);
    best.starts = s + 1;
    best.total_iterations += sol.iterations;
    if (!is_solved(sol.status) || sol.x.empty()) continue;
    const OptimalResult r = start_result(sc, axis, angle, opt, seeded, sol, s);
    const bool verified = r.status == OptimalStatus::kOk;
    const bool better =
        verified ? (!have_verified || r.T_s < best.T_s) : (!have_verified && (!have_any || r.T_s < best.T_s));
    if (better) adopt(best, r, opt);
    have_verified = have_verified || verified;
    have_any = true;
  }
  if (!have_any) {
    best.status = OptimalStatus::kFailed;
    best.solver_status = "no start converged";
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
  auto state = [&](double t, Vector4d& th, Vector4d& rt) {
    const int k = std::clamp(static_cast<int>(t / h), 0, n - 1);
    const double tau = t - k * h;
    th = tr.theta_rad[k] + tau * tr.rate_rad_s[k] + 0.5 * tau * tau * tr.accel_rad_s2[k];
    rt = tr.rate_rad_s[k] + tau * tr.accel_rad_s2[k];
  };
  auto omega = [&](double t) {
    Vector4d th, rt;
    state(t, th, rt);
    return Eigen::Vector3d(-J_inv * cmg_momentum(th, sc.hw_Nms));
  };
  const int steps = std::max(1, static_cast<int>(std::ceil(tr.T_s / dt)));
  const double dt_eff = tr.T_s / steps;
  Quaternion q(0, 0, 0, 1);
  for (int s = 0; s <= steps; ++s) {
    const double t = s * dt_eff;
    Vector4d th, rt;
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
