#include "maneuver/approximate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "cmg/inverse_kinematics.h"
#include "cmg/roof_array.h"
#include "errors/input_error.h"
#include "maneuver/drive_time.h"

namespace cmgatlas {
namespace {

constexpr double kInvPhi = 0.6180339887498949;
constexpr double kInf = std::numeric_limits<double>::infinity();
// [-] relative slack of the travel bound of a probe (see HMagSearch::T_of), far above the rounding of Eqs. 33–35.
constexpr double kBoundSlackRel = 1e-12;
// [-] relative and [rad] absolute widening of that travel bound, far above the rounding of Eq. 34 and the scan's cos.
constexpr double kTravelSlackRel = 1e-9, kTravelSlackRad = 1e-12;

}  // namespace

std::string_view to_string(Mode mode) { return mode == Mode::kPaper ? "paper" : "exact"; }

Mode parse_mode(std::string_view text, std::string_view field) {
  if (text == "paper") return Mode::kPaper;
  if (text == "exact") return Mode::kExact;
  throw InputError(std::string(field) + " = \"" + std::string(text) + "\": must be \"paper\" or \"exact\"");
}

std::string_view to_string(EstimateStatus status) { return status == EstimateStatus::kOk ? "ok" : "infeasible"; }

namespace {

// The roof's θ0 for GimbalSearch; another array's (of any size) is ArrayGimbalSearch's, and the roof's is unused.
Vector4d roof_theta0(const Spacecraft& sc) {
  return sc.array.analytic_roof() ? Vector4d(sc.theta0_rad) : Vector4d::Zero();
}

}  // namespace

ManeuverPlanner::ManeuverPlanner(const Spacecraft& spacecraft, const ApproximateOptions& options)
    : spacecraft_(spacecraft), options_(options), search_(roof_theta0(spacecraft), options.theta4_samples) {
  if (!spacecraft.array.analytic_roof() && options.mode == Mode::kExact)
    throw InputError("mode = exact: the roof array only so far; another array takes mode = paper");
  if (!spacecraft.array.analytic_roof())
    array_search_.emplace(spacecraft.array, spacecraft.theta0_rad, options.theta4_samples);
}

namespace {

// Another array's estimate: the search over h_mag with `search` as the gimbal-angle step.
ManeuverEstimate array_estimate(const Spacecraft& sc, const ArrayGimbalSearch& search, const Eigen::Vector3d& axis,
                                double angle, double h_tolerance_rel) {
  return minimum_time_search(
      sc, axis, angle, h_tolerance_rel, [&](const Eigen::Vector3d& h0) { return search.nearest_on_grid(h0); }, {},
      [&](const Eigen::Vector3d& h0, double max_travel, const GimbalSearch::Segment*) {
        return search.travel_on_grid(h0, max_travel);
      });
}

}  // namespace

ManeuverEstimate ManeuverPlanner::estimate(const Eigen::Vector3d& axis, double angle) const {
  if (array_search_) return array_estimate(spacecraft_, *array_search_, axis, angle, options_.h_tolerance_rel);
  GimbalSearch::Hint hint;  // successive h_mag of the search are close: each call starts from the last winner
  // Each probe's winner, so that the best probe's angles need no second scan.
  struct Winner {
    Eigen::Vector3d h0;
    int index, branch;
  };
  std::vector<Winner> winners;
  winners.reserve(64);  // one per probe: 31 at the default 1e-6 bracket
  const ManeuverEstimate paper = minimum_time_search(
      spacecraft_, axis, angle, options_.h_tolerance_rel,
      [this, &winners](const Eigen::Vector3d& h0) {
        // The best h_mag is always a probe's, with the same h0 (HMagSearch forms both alike); the scan is the
        // fallback all the same.
        for (auto w = winners.rbegin(); w != winners.rend(); ++w)
          if (w->h0 == h0) return search_.result_of(h0, w->index, w->branch);
        return search_.nearest_on_grid(h0);
      },
      {},
      [this, &hint, &winners](const Eigen::Vector3d& h0, double max_travel, const GimbalSearch::Segment* bracket) {
        const double travel = search_.travel_on_grid(h0, hint, max_travel, bracket);
        if (travel >= 0.0) winners.push_back({h0, hint.index, hint.branch});  // a travel is always the exact best's
        return travel;
      });
  if (options_.mode == Mode::kPaper) return paper;
  // Exact mode: continuous θ4, a scan of h_mag against local minima, and paper mode's h_mag as one more candidate,
  // so that it is never slower than paper mode.
  SearchStrategy strategy;
  strategy.scan_points = 16;
  if (paper.status == EstimateStatus::kOk) strategy.seeds_h = {paper.h_mag_Nms};
  ManeuverEstimate exact = minimum_time_search(
      spacecraft_, axis, angle, options_.h_tolerance_rel,
      [this](const Eigen::Vector3d& h0) { return search_.nearest_continuous(h0); }, strategy);
  exact.evaluations += paper.evaluations;
  if (paper.status == EstimateStatus::kOk) exact.T_paper_mode_s = paper.T_s;
  return exact;
}

namespace {

// T(h_mag) along h_dir (Eqs. 31–35) and the best h_mag among every point it evaluated.
class HMagSearch {
 public:
  HMagSearch(const Spacecraft& sc, const GimbalSearchFn& search, const GimbalTravelFn& travel,
             const Eigen::Vector3d& h_dir, double coast_scale, double tol, int& evaluations)
      : sc_(sc),
        search_(search),
        travel_(travel),
        h_dir_(h_dir),
        coast_scale_(coast_scale),
        tol_(tol),
        evaluations_(evaluations) {}

  double best_T() const { return best_T_; }
  double best_h() const { return best_h_; }

  GimbalSearch::Result nearest(double h_mag) const { return search_(h0_of(h_mag)); }

  // The golden-section search's bracket [lo, hi] of h_mag [N*m*s] and the T [s] of the probe it keeps.
  struct Bracket {
    double lo, hi, kept_T;
  };

  // T(h_mag), exact when it is at most `upper`; otherwise it may be any value above `upper` (+∞). The golden-section
  // search compares each new probe only with the probe it keeps, and drops the larger, so a bound there is enough.
  // `bracket`, when given, holds h_mag and lies inside the brackets of the calls before.
  double T_of(double h_mag, double upper = kInf, const Bracket* bracket = nullptr) {
    ++evaluations_;
    const double rate = sc_.gimbal_rate_max_rad_s, accel = sc_.gimbal_accel_max_rad_s2;
    const double coast = coast_scale_ / h_mag;
    double travel = -1.0;
    if (travel_) {
      // T_gimbal + coast ≤ upper (Eq. 33) and T_gimbal ≤ coast (Eq. 31: T_c ≥ 0) bound T_gimbal, so the travel;
      // both loosened past their rounding, so that what the bound prunes is above `upper` or infeasible.
      const double budget = std::min(upper - coast + kBoundSlackRel * upper, coast * (1.0 + kBoundSlackRel));
      if (budget < 0.0) return kInf;
      const double max_travel =
          gimbal_travel_in_time(budget, rate, accel) * (1.0 + kTravelSlackRel) + kTravelSlackRad;  // Eq. 34
      if (bracket) {
        const GimbalSearch::Segment segment{h0_of(bracket->lo), h0_of(bracket->hi), travel_limit(*bracket)};
        travel = travel_(h0_of(h_mag), max_travel, &segment);
      } else {
        travel = travel_(h0_of(h_mag), max_travel, nullptr);
      }
    } else if (const GimbalSearch::Result r = nearest(h_mag); r.found) {
      travel = r.travel_rad;
    }
    if (travel < 0.0) return kInf;
    const double T_gimbal = gimbal_drive_time(travel, rate, accel);  // Eq. 35
    if (coast < T_gimbal) return kInf;                               // Eq. 31 needs T_c ≥ 0
    return T_gimbal + coast;                                         // Eq. 33
  }

  Eigen::Vector3d h0_of(double h_mag) const { return h_dir_ * (h_mag / sc_.hw_Nms); }

  // The largest travel [rad] T_of asks about in the bracket, now or in the probes after (whose `upper` is a later
  // kept T, never above this one): the bound of T_of for the bracket's ends, loosened as T_of loosens its own.
  double travel_limit(const Bracket& bracket) const {
    const double by_upper = bracket.kept_T - coast_scale_ / bracket.hi + kBoundSlackRel * bracket.kept_T;
    const double by_coast = bracket.lo > 0.0 ? coast_scale_ / bracket.lo * (1.0 + kBoundSlackRel) : kInf;
    const double budget = std::min(by_upper, by_coast);
    if (!(budget < kInf)) return GimbalSearch::kNoTravelBound;
    if (budget < 0.0) return 0.0;
    return gimbal_travel_in_time(budget, sc_.gimbal_rate_max_rad_s, sc_.gimbal_accel_max_rad_s2) *
               (1.0 + kTravelSlackRel) +
           2.0 * kTravelSlackRad;  // Eq. 34
  }

  void keep(double x, double f) {
    if (f < best_T_) best_T_ = f, best_h_ = x;
  }

  // Golden-section search over [lo, hi]; every evaluated point is a candidate. When both probes are infeasible (+∞)
  // the bracket moves to smaller h_mag, where T_c grows.
  void golden(double lo, double hi) {
    // Each probe passes its bracket and the kept T on, so that the gimbal search narrows to what the bracket can
    // reach (the brackets are nested, and the kept T never grows).
    double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
    const Bracket first{lo, hi, kInf};
    double f1 = T_of(x1, kInf, &first);
    const Bracket second{lo, hi, f1};
    double f2 = T_of(x2, f1, &second);
    keep(x1, f1);
    keep(x2, f2);
    while (hi - lo > tol_) {
      if (f1 <= f2) {
        hi = x2, x2 = x1, f2 = f1;
        const Bracket bracket{lo, hi, f2};
        x1 = hi - kInvPhi * (hi - lo), f1 = T_of(x1, f2, &bracket), keep(x1, f1);
      } else {
        lo = x1, x1 = x2, f1 = f2;
        const Bracket bracket{lo, hi, f1};
        x2 = lo + kInvPhi * (hi - lo), f2 = T_of(x2, f1, &bracket), keep(x2, f2);
      }
    }
  }

  // T(h_mag) can have several local minima (where the nearest branch changes): scan n points of (0, h_env], then
  // refine the best cell.
  void scan_and_refine(double h_env, int n) {
    int best_k = -1;
    double best_scan = kInf;
    for (int k = 1; k <= n; ++k) {
      const double h = h_env * k / n, T = T_of(h);
      keep(h, T);
      if (T < best_scan) best_scan = T, best_k = k;
    }
    if (best_k > 0) golden(h_env * (best_k - 1) / n, h_env * std::min(best_k + 1, n) / n);
  }

 private:
  const Spacecraft& sc_;
  const GimbalSearchFn& search_;
  const GimbalTravelFn& travel_;
  const Eigen::Vector3d h_dir_;
  const double coast_scale_;  // φf‖Jα̂‖: the coast time φf/ω_c is coast_scale_ / h_mag
  const double tol_;          // [N*m*s] bracket width at which the golden-section search stops
  int& evaluations_;
  double best_T_ = kInf, best_h_ = 0.0;
};

// Fills the estimate at the best h_mag, whose nearest gimbal angles are r.
void set_solution(ManeuverEstimate& e, const Spacecraft& sc, double angle, double J_axis_norm, double best_h,
                  const GimbalSearch::Result& r) {
  e.status = EstimateStatus::kOk;
  e.h_mag_Nms = best_h;
  e.omega_c_rad_s = best_h / J_axis_norm;  // Eq. 32
  e.gimbal_travel_rad = r.travel_rad;
  e.T_gimbal_s = gimbal_drive_time(r.travel_rad, sc.gimbal_rate_max_rad_s, sc.gimbal_accel_max_rad_s2);
  e.T_c_s = angle / e.omega_c_rad_s - e.T_gimbal_s;  // Eq. 31
  e.T_s = 2.0 * e.T_gimbal_s + e.T_c_s;              // Eq. 30
  e.theta_c_rad.resize(sc.theta0_rad.size());
  for (int i = 0; i < sc.theta0_rad.size(); ++i)
    e.theta_c_rad[i] = sc.theta0_rad[i] + wrap_angle(r.theta_rad[i] - sc.theta0_rad[i]);
}

}  // namespace

ManeuverEstimate minimum_time_search(const Spacecraft& sc, const Eigen::Vector3d& axis_in, double angle,
                                     double h_tolerance_rel, const GimbalSearchFn& search,
                                     const SearchStrategy& strategy, const GimbalTravelFn& travel) {
  ManeuverEstimate e;
  e.axis = axis_in.normalized();
  e.angle_rad = angle;
  const Eigen::Vector3d J_axis = sc.J_kgm2 * e.axis;
  const double J_axis_norm = J_axis.norm();
  const Eigen::Vector3d h_dir = -J_axis / J_axis_norm;  // Eq. 32: h_cmg along -Jα̂
  // The roof by Table 1; another array by its support function (Table 1's regions are the roof's).
  const EnvelopeRadius env = sc.array.envelope(h_dir, sc.hw_Nms);
  e.h_env_Nms = env.h_env_Nms;
  e.envelope_type = env.type;
  e.theta_c_rad = sc.theta0_rad;
  if (angle == 0.0) {  // nothing to do: T = 0
    e.status = EstimateStatus::kOk;
    return e;
  }

  const double coast_scale = angle * J_axis_norm;  // φf/ω_c = φf‖Jα̂‖/h_mag
  HMagSearch h_search(sc, search, travel, h_dir, coast_scale, h_tolerance_rel * e.h_env_Nms, e.evaluations);
  h_search.golden(0.0, e.h_env_Nms);  // Section 4.5, as the paper does it
  for (double h : strategy.seeds_h)
    if (h > 0.0 && h <= e.h_env_Nms) h_search.keep(h, h_search.T_of(h));
  if (strategy.scan_points > 1) h_search.scan_and_refine(e.h_env_Nms, strategy.scan_points);
  if (!std::isfinite(h_search.best_T())) return e;  // status stays kInfeasible

  set_solution(e, sc, angle, J_axis_norm, h_search.best_h(), h_search.nearest(h_search.best_h()));
  return e;
}

ManeuverEstimate approximate_minimum_time_reference(const Spacecraft& sc, const Eigen::Vector3d& axis, double angle,
                                                    int theta4_samples, double h_tolerance_rel) {
  const Vector4d theta0 = sc.theta0_rad;
  auto brute_force = [&](const Eigen::Vector3d& h0) {
    GimbalSearch::Result best;
    for (int k = 0; k < theta4_samples; ++k) {
      const double theta4 = -std::numbers::pi + 2.0 * std::numbers::pi * k / theta4_samples;
      const IkSolutions ik = inverse_kinematics(h0, theta4, &theta0);
      for (int s = 0; s < ik.count; ++s) {
        const double travel = gimbal_travel_inf(ik.solutions[s].theta_rad, theta0);
        if (!best.found || travel < best.travel_rad) {
          best.found = true;
          best.travel_rad = travel;
          best.theta_rad = ik.solutions[s].theta_rad;
          best.grid_index = k;
        }
      }
    }
    return best;
  };
  return minimum_time_search(sc, axis, angle, h_tolerance_rel, brute_force);
}

ManeuverEstimate approximate_minimum_time_sampled(const Spacecraft& sc, const Eigen::Vector3d& axis, double angle,
                                                  const ApproximateOptions& options) {
  if (sc.array.analytic_roof())
    throw std::invalid_argument("approximate_minimum_time_sampled: the roof has GimbalSearch");
  const ArrayGimbalSearch search(sc.array, sc.theta0_rad, options.theta4_samples, ArrayGimbalSearch::Roots::kSampled);
  return array_estimate(sc, search, axis, angle, options.h_tolerance_rel);
}

bool has_sampled_baseline(const Spacecraft& sc) { return !sc.array.analytic_roof(); }

ManeuverEstimate approximate_minimum_time(const Spacecraft& spacecraft, const Eigen::Vector3d& axis, double angle,
                                          const ApproximateOptions& options) {
  return ManeuverPlanner(spacecraft, options).estimate(axis, angle);
}

}  // namespace cmgatlas
