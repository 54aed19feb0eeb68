#pragma once

#include <functional>
#include <optional>
#include <string_view>
#include <vector>

#include "cmg/envelope.h"
#include "cmg/spacecraft.h"
#include "maneuver/array_gimbal_search.h"
#include "maneuver/gimbal_search.h"

namespace cmgatlas {

/// paper: θ4 on the 100-point grid (reproduces the paper); exact: θ4 refined continuously (beyond the paper).
enum class Mode { kPaper, kExact };

std::string_view to_string(Mode mode);
/// Parses "paper" or "exact"; throws InputError naming `field` otherwise.
Mode parse_mode(std::string_view text, std::string_view field);

struct ApproximateOptions {
  Mode mode = Mode::kPaper;
  int theta4_samples = 100;       ///< θ4 grid over [-π, π), endpoint excluded (Section 4.3)
  double h_tolerance_rel = 1e-6;  ///< golden-section bracket, relative to h_env
};

enum class EstimateStatus { kOk, kInfeasible };
std::string_view to_string(EstimateStatus status);

/// The approximate minimum-time maneuver (Sections 4.1–4.5) for a rest-to-rest rotation.
struct ManeuverEstimate {
  EstimateStatus status = EstimateStatus::kInfeasible;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< [-] unit rotation axis α̂
  double angle_rad = 0.0;                           ///< [rad] φf
  double T_s = 0.0;                                 ///< [s] T = T_gimbal + φf/ω_c (Eq. 33, missing in the paper)
  double T_gimbal_s = 0.0;                          ///< [s] Eq. 35
  double T_c_s = 0.0;                               ///< [s] Eq. 31: φf/ω_c - T_gimbal ≥ 0
  double omega_c_rad_s = 0.0;                       ///< [rad/s] Eq. 32: h_mag/‖Jα̂‖
  double h_mag_Nms = 0.0;                           ///< [N*m*s] chosen CMG momentum magnitude, along -Jα̂
  double h_env_Nms = 0.0;                           ///< [N*m*s] envelope along -Jα̂ (Table 1)
  EnvelopeType envelope_type = EnvelopeType::k4H;
  GimbalVector theta_c_rad = GimbalVector::Zero(4);  ///< [rad] gimbal angles during the coast, θ0 + wrap(θc - θ0)
  double gimbal_travel_rad = 0.0;                    ///< [rad] ‖wrap(θc - θ0)‖∞
  int evaluations = 0;                               ///< T(h_mag) evaluations of the search over h_mag
  std::optional<double> T_paper_mode_s;              ///< [s] exact mode only: paper mode's T for the same maneuver
};

/// Precomputes what all maneuvers of one spacecraft share (the θ4 tables); const methods are thread-safe.
class ManeuverPlanner {
 public:
  ManeuverPlanner(const Spacecraft& spacecraft, const ApproximateOptions& options);

  /// Approximate minimum-time maneuver about `axis` (non-zero; normalised here) by angle_rad ∈ [0, π].
  /// Golden-section search over h_mag ∈ (0, h_env]; a candidate with T_c < 0 or no IK solution counts as +∞.
  ManeuverEstimate estimate(const Eigen::Vector3d& axis, double angle_rad) const;

  const Spacecraft& spacecraft() const { return spacecraft_; }
  const ApproximateOptions& options() const { return options_; }

 private:
  Spacecraft spacecraft_;
  ApproximateOptions options_;
  GimbalSearch search_;
  std::optional<ArrayGimbalSearch> array_search_;  // another array's (ThreeCmgInverse's exact roots)
};

/// The search for the nearest gimbal angles inside the golden-section: h0 = h_cmg / hw [-] -> best candidate.
using GimbalSearchFn = std::function<GimbalSearch::Result(const Eigen::Vector3d&)>;
/// The travel [rad] of that search's best candidate alone (-1: none), when it can be had faster than the result.
/// The second argument [rad] bounds the travel of interest: above it, any value above it may be returned (or -2).
/// The third, when not null, is a segment of h0 that holds this h0 and lies inside the segments of the calls before
/// (the golden-section search's nested brackets; see GimbalSearch::Segment).
using GimbalTravelFn = std::function<double(const Eigen::Vector3d&, double, const GimbalSearch::Segment*)>;

/// Extra candidates for the search over h_mag beyond the paper's single golden-section pass.
struct SearchStrategy {
  std::vector<double> seeds_h;  ///< [N*m*s] h_mag values evaluated as candidates too
  int scan_points = 0;          ///< > 1: scan h_env·k/n, k = 1..n, then a golden-section pass around the best
};

/// The golden-section search of Section 4.5 over h_mag ∈ (0, h_env], with `search` as the gimbal-angle step
/// (Eq. 36), plus the candidates of `strategy`. The best candidate wins. `travel`, when given, is the search's travel
/// alone, used for the candidates; `search` then gives the winner's angles.
ManeuverEstimate minimum_time_search(const Spacecraft& spacecraft, const Eigen::Vector3d& axis, double angle_rad,
                                     double h_tolerance_rel, const GimbalSearchFn& search,
                                     const SearchStrategy& strategy = {}, const GimbalTravelFn& travel = {});

/// Paper mode done the straightforward way: every θ4 of the grid in order, every IK solution turned into angles with
/// atan2 and its ‖wrap(θ - θ0)‖∞ compared. The baseline for tests and for the benchmark's same-run ratio.
ManeuverEstimate approximate_minimum_time_reference(const Spacecraft& spacecraft, const Eigen::Vector3d& axis,
                                                    double angle_rad, int theta4_samples = 100,
                                                    double h_tolerance_rel = 1e-6);

/// Paper mode for another array (spacecraft.array) with array_inverse_kinematics' sampled roots at every grid angle
/// (ArrayGimbalSearch::Roots::kSampled), the search before the planner's exact roots: the baseline for tests and for
/// `bench timemap-figure`. Throws std::invalid_argument for the roof.
ManeuverEstimate approximate_minimum_time_sampled(const Spacecraft& spacecraft, const Eigen::Vector3d& axis,
                                                  double angle_rad, const ApproximateOptions& options = {});
/// Whether approximate_minimum_time_sampled applies: every array but the roof (whose search is GimbalSearch).
bool has_sampled_baseline(const Spacecraft& spacecraft);

/// Convenience for one maneuver.
ManeuverEstimate approximate_minimum_time(const Spacecraft& spacecraft, const Eigen::Vector3d& axis, double angle_rad,
                                          const ApproximateOptions& options = {});

}  // namespace cmgatlas
