#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cmg/spacecraft.h"
#include "config/array_config.h"
#include "maneuver/approximate.h"

namespace cmgatlas {

/// [spacecraft]: the paper's Table 2 (or Table 5) parameters, as written in a config (angles in degrees).
struct SpacecraftConfig {
  Eigen::Matrix3d J_kgm2 = Eigen::Vector3d(1.0, 1.2, 1.5).asDiagonal();  ///< [kg*m^2]
  double hw_Nms = 0.05;                                                  ///< [N*m*s]
  double gimbal_rate_max_rad_s = 1.0;                                    ///< [rad/s]
  double gimbal_accel_max_rad_s2 = 2.0;                                  ///< [rad/s^2]
  /// [deg] θ0, one per CMG of the array as built (failed ones included; theirs is ignored); a custom array has its own
  std::vector<double> theta0_deg = {30.0, -30.0, 30.0, -30.0};
};

/// [maneuver]: one rest-to-rest maneuver.
struct ManeuverConfig {
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< [-] rotation axis (normalised when used)
  double angle_deg = 30.0;
  Mode mode = Mode::kPaper;
};

/// [map]: the all-direction maps.
struct MapConfig {
  std::string grid = "latlong:10";
  std::vector<double> angles_deg = {5.0, 10.0, 30.0, 60.0};
};

/// [control]: the attitude control simulation (Section 5, Table 5).
struct ControlConfig {
  double kp_Nm = 5.0;       ///< [N*m] PD proportional gain, Eq. 53
  double kd_Nms_rad = 5.0;  ///< [N*m*s/rad] PD derivative gain, Eq. 53
  /// [kg*m^2] J_r - J, the inertia error of the real spacecraft (Eq. 58)
  Eigen::Matrix3d J_actual_offset_kgm2 =
      (Eigen::Matrix3d() << 0.03, 0.01, 0.02, 0.01, 0.03, 0.01, 0.02, 0.01, 0.03).finished();
  /// [-] floor of det(AAᵀ) in A# (Eq. 55). Not given in the paper. 0.05 (det(AAᵀ) = 0.75 at θ0) was chosen from a
  /// sweep of the Table 5 run (docs/science.md): smaller values drive large gimbal rates through the near-singular
  /// states and track worse; near singularity the feedforward then dominates, as Section 5.2 intends.
  double epsilon = 0.05;
  std::string reference = "modified";  ///< "modified" (Section 5.1) or "approximate" (Section 4.4)
  double settle_time_s = 5.0;          ///< [s] simulated after the reference ends
  double singular_threshold = 0.05;    ///< [-] det(AAᵀ) below this is reported as near-singular
};

/// A whole scenario. The built-in presets are "table2" (the default) and "table5".
struct Scenario {
  std::string preset = "table2";
  SpacecraftConfig spacecraft;
  ArrayConfig array;
  ManeuverConfig maneuver;
  MapConfig map;
  ControlConfig control;
};

/// The names of the built-in presets.
std::vector<std::string> preset_names();

/// A built-in scenario: "table2" (paper Table 2, the map scenario) or "table5" (paper Table 5, the control scenario).
/// Throws InputError for another name.
Scenario builtin_scenario(const std::string& preset);

/// Parses a TOML scenario. Keys it does not set keep the values of its base preset (top-level `preset`, default
/// "table2"). Unknown keys, wrong types and malformed TOML throw InputError naming the key and the source. The result
/// is validated.
Scenario scenario_from_toml(const std::string& text, const std::string& source_name);

/// Reads and parses a TOML file (see scenario_from_toml).
Scenario scenario_from_file(const std::string& path);

/// The scenario as TOML that scenario_from_toml reads back to the same values.
std::string scenario_to_toml(const Scenario& scenario);

/// The valid range of a numeric input: [min, max], or (min, max] when min_open. Chosen from what is physical and what
/// the solvers represent; docs/ranges.md gives each one's reason.
struct ValueRange {
  double min = 0.0, max = 0.0;
  bool min_open = false;
  const char* text = "";  ///< as messages print it: "[1e-6, 1e4]"
  bool contains(double v) const { return (min_open ? v > min : v >= min) && v <= max; }  // false for NaN
};

namespace ranges {
inline constexpr ValueRange kHwNms{1e-6, 1e4, false, "[1e-6, 1e4]"};               ///< [N*m*s]
inline constexpr ValueRange kInertiaKgm2{1e-6, 1e9, false, "[1e-6, 1e9]"};         ///< [kg*m^2] eigenvalues of J
inline constexpr ValueRange kInertiaAnisotropy{1.0, 1e3, false, "[1, 1e3]"};       ///< [-] λmax(J) / λmin(J)
inline constexpr ValueRange kGimbalRateRadS{1e-3, 1e2, false, "[1e-3, 1e2]"};      ///< [rad/s]
inline constexpr ValueRange kGimbalAccelRadS2{1e-3, 1e4, false, "[1e-3, 1e4]"};    ///< [rad/s^2]
inline constexpr ValueRange kGimbalRampS{1e-4, 1e2, false, "[1e-4, 1e2]"};         ///< [s] θ̇max / θ̈max
inline constexpr ValueRange kBodyRateRadS{1e-6, 1e2, false, "[1e-6, 1e2]"};        ///< [rad/s] hw / λ(J)
inline constexpr ValueRange kGimbalAngleDeg{-1e6, 1e6, false, "[-1e6, 1e6]"};      ///< [deg] θ0, reduced mod 360
inline constexpr ValueRange kManeuverAngleDeg{0.0, 180.0, false, "[0, 180]"};      ///< [deg]
inline constexpr ValueRange kRotationAngleDeg{1e-9, 180.0, false, "[1e-9, 180]"};  ///< [deg] a rotation to plan
inline constexpr ValueRange kSkewDeg{1.0, 90.0, false, "[1, 90]"};                 ///< [deg] pyramid skew
inline constexpr ValueRange kCmgCount{3.0, 8.0, false, "[3, 8]"};                  ///< [-] CMGs of a pyramid
inline constexpr ValueRange kGainKp{0.0, 1e10, false, "[0, 1e10]"};                ///< [N*m]
inline constexpr ValueRange kGainKd{0.0, 1e10, false, "[0, 1e10]"};                ///< [N*m*s/rad]
inline constexpr ValueRange kDetFloor{1e-9, 1e2, false, "[1e-9, 1e2]"};            ///< [-] ε, singular threshold
inline constexpr ValueRange kSettleTimeS{0.0, 3600.0, false, "[0, 3600]"};         ///< [s]
inline constexpr ValueRange kInertiaErrorFactor{0.1, 10.0, false, "[0.1, 10]"};    ///< [-] λ(J_r) / λ(J)
}  // namespace ranges

/// Throws InputError unless `value` is in `range`: "FIELD = VALUE: must be in RANGE" (and `why`, when given).
void validate_in_range(double value, const ValueRange& range, const std::string& field, const std::string& why = "");

/// Throws InputError for the first value that breaks a rule, naming the field, the value and the rule: every numeric
/// key within its range (ranges::, docs/ranges.md); J symmetric positive definite; h_cmg(θ0) = 0; axis non-zero; a
/// valid grid; J + J_actual_offset symmetric positive definite.
void validate(const Scenario& scenario);

/// Throws InputError unless the actual inertia J + control.J_actual_offset_kgm2 of a simulation has its smallest and
/// largest principal moments within ranges::kInertiaErrorFactor of J's (the preset's offset, Eq. 58, is in kg*m^2: a
/// spacecraft far from the paper's needs its own).
void validate_actual_inertia(const Scenario& scenario);

/// The spacecraft in SI units for the library, θ0 reduced modulo 360° (to [-180°, 180°]) before it is turned into
/// radians: angles of up to 1e6° keep their full precision.
Spacecraft to_spacecraft(const SpacecraftConfig& config);

/// The spacecraft with the scenario's array (its working CMGs) and θ0 from array_theta0_rad.
Spacecraft to_spacecraft(const Scenario& scenario);
/// The same from the two sections.
Spacecraft to_spacecraft(const SpacecraftConfig& spacecraft, const ArrayConfig& array);

/// The scenario's θ0 [deg] as given, one per CMG of the array as built: array.theta0_deg for a custom array,
/// spacecraft.theta0_deg for the others.
const std::vector<double>& built_theta0_deg(const Scenario& scenario);
/// The scenario's θ0 [rad] of its working CMGs (a failed CMG's angle left out), in to_cmg_array's order: each
/// reduced modulo 360° first (gimbal_angle_rad).
Eigen::VectorXd array_theta0_rad(const Scenario& scenario);
/// The same from the two sections.
Eigen::VectorXd array_theta0_rad(const SpacecraftConfig& spacecraft, const ArrayConfig& array);

/// θ0 [deg] for the scenario's array as built, made a rest state: spacecraft.theta0_deg when it is one (h_cmg = 0 over
/// the working CMGs within 1e-6 hw), else the rest state nearest it (CmgArray::rest_state_near; from all zeros when it
/// has another count of angles), a failed CMG's angle kept. A custom array's own θ0 is left to it (returned as
/// spacecraft.theta0_deg). report --arrays sets each array's θ0 so.
std::vector<double> rest_theta0_deg(const Scenario& scenario);

/// A gimbal angle [deg] in radians, reduced modulo 360° first (exactly: std::remainder), to [-π, π].
double gimbal_angle_rad(double angle_deg);

/// Throws InputError unless angle_deg ∈ [0, 180] and finite.
void validate_angle_deg(double angle_deg, const std::string& field);
/// Throws InputError unless angle_deg ∈ [1e-9, 180]: a maneuver to map, modify or simulate turns the spacecraft (by
/// more than the 1e-9 deg below which its angle in radians loses its digits in the quaternion).
void validate_rotation_angle_deg(double angle_deg, const std::string& field);
/// Throws InputError unless every angle is in [1e-9, 180] and none is given twice (a map has one slice per angle). The
/// first offending index is named; O(n log n), for lists of millions.
void validate_map_angles_deg(const std::vector<double>& angles_deg, const std::string& field);
/// Throws InputError unless the axis is finite and non-zero, with its largest component within [1e-100, 1e100] so
/// that normalising it neither overflows nor underflows.
void validate_axis(const Eigen::Vector3d& axis, const std::string& field);

}  // namespace cmgatlas
