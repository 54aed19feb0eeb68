#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cmg/cmg_array.h"
#include "cmg/spacecraft.h"
#include "maneuver/approximate.h"

namespace cmgatlas {

/// [spacecraft]: the paper's Table 2 (or Table 5) parameters, as written in a config (angles in degrees).
struct SpacecraftConfig {
  Eigen::Matrix3d J_kgm2 = Eigen::Vector3d(1.0, 1.2, 1.5).asDiagonal();  ///< [kg*m^2]
  double hw_Nms = 0.05;                                                  ///< [N*m*s]
  double gimbal_rate_max_rad_s = 1.0;                                    ///< [rad/s]
  double gimbal_accel_max_rad_s2 = 2.0;                                  ///< [rad/s^2]
  Eigen::Vector4d theta0_deg = Eigen::Vector4d(30.0, -30.0, 30.0, -30.0);
};

/// [array]: the CMG array. "roof" (the paper's, Eq. 7: the default, and the only one every command computes so far),
/// "pyramid" (the pyramid family with skew angle skew_deg from the pyramid's axis z; 90° is the roof, with the same θ
/// and signs), or "custom" (3 to 8 CMGs given by their gimbal axes and reference directions, with their own θ0).
struct ArrayConfig {
  bool is_roof() const { return kind == "roof"; }
  std::string kind = "roof";
  double skew_deg = 54.74;                      ///< [deg] pyramid only, in (0, 90]
  std::vector<Eigen::Vector3d> gimbal_axes;     ///< [-] custom only: g_i, normalised when used
  std::vector<Eigen::Vector3d> reference_dirs;  ///< [-] custom only: a_i ⊥ g_i, normalised when used
  std::vector<double> theta0_deg;  ///< [deg] custom only: θ0, one per CMG (spacecraft.theta0_deg is for 4)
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
  /// sweep of the Table 5 run (README): smaller values drive large gimbal rates through the near-singular states and
  /// track worse; near singularity the feedforward then dominates, as Section 5.2 intends.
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

/// Throws InputError for the first value that breaks a rule, naming the field, the value and the rule:
/// J symmetric positive definite; hw, θ̇max, θ̈max > 0 and finite; h_cmg(θ0) = 0; axis non-zero; angles in [0,
/// 180]; a valid grid; kp, kd ≥ 0; J + J_actual_offset symmetric positive definite.
void validate(const Scenario& scenario);

/// The spacecraft in SI units for the library.
Spacecraft to_spacecraft(const SpacecraftConfig& config);

/// The spacecraft with the scenario's array: the roof (no `array`) or another array of 4 CMGs, θ0 from
/// array_theta0_rad. Throws InputError naming array.gimbal_axes for a custom array of another size.
Spacecraft to_spacecraft(const Scenario& scenario);
/// The same from the two sections.
Spacecraft to_spacecraft(const SpacecraftConfig& spacecraft, const ArrayConfig& array);

/// The scenario's array as a value (validated as validate() does; throws InputError naming the field).
CmgArray to_cmg_array(const ArrayConfig& config);
/// A short name for figures and tables: "roof", "pyramid 54.74°", "custom (5 CMGs)".
std::string array_label(const ArrayConfig& config);
/// An array named on the command line: "roof", "pyramid" (β = 54.74°) or "pyramid:BETA_DEG". Throws InputError
/// naming `field` for another text or a skew angle outside (0, 90].
ArrayConfig parse_array_spec(const std::string& text, const std::string& field);
/// The text parse_array_spec reads back to `config`: "roof" or "pyramid:BETA"; "" for a custom array (a config file
/// names it).
std::string array_spec(const ArrayConfig& config);
/// Whether two arrays are the same array (a pyramid's skew angle and a custom array's axes and θ0 compared exactly).
bool same_array(const ArrayConfig& a, const ArrayConfig& b);
/// The scenario's θ0 [rad], one per CMG: spacecraft.theta0_deg for the roof and the pyramid, array.theta0_deg for a
/// custom array.
Eigen::VectorXd array_theta0_rad(const Scenario& scenario);

/// Throws InputError unless angle_deg ∈ [0, 180] and finite.
void validate_angle_deg(double angle_deg, const std::string& field);
/// Throws InputError unless angle_deg ∈ (0, 180]: a maneuver to map, modify or simulate turns the spacecraft.
void validate_rotation_angle_deg(double angle_deg, const std::string& field);
/// Throws InputError unless every angle is in (0, 180] and none is given twice (a map has one slice per angle).
void validate_map_angles_deg(const std::vector<double>& angles_deg, const std::string& field);
/// Throws InputError unless the axis is finite and non-zero, with its largest component within [1e-100, 1e100] so
/// that normalising it neither overflows nor underflows.
void validate_axis(const Eigen::Vector3d& axis, const std::string& field);

}  // namespace cmgatlas
