#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "cmg/cmg_array.h"

namespace cmgatlas {

/// [array]: the CMG array. "roof" (the paper's, Eq. 7: the default, and the only one every command computes so far),
/// "pyramid" (the pyramid family with skew angle skew_deg from the pyramid's axis z; 90° is the roof, with the same θ
/// and signs), or "custom" (3 to 8 CMGs given by their gimbal axes and reference directions, with their own θ0).
struct ArrayConfig {
  bool is_roof() const { return kind == "roof"; }
  std::string kind = "roof";
  double skew_deg = 54.74;                      ///< [deg] pyramid only, in [1, 90]
  std::vector<Eigen::Vector3d> gimbal_axes;     ///< [-] custom only: g_i, normalised when used
  std::vector<Eigen::Vector3d> reference_dirs;  ///< [-] custom only: a_i ⊥ g_i, normalised when used
  std::vector<double> theta0_deg;  ///< [deg] custom only: θ0, one per CMG (spacecraft.theta0_deg is for 4)
};

/// The scenario's array as a value (validated as validate() does; throws InputError naming the field).
CmgArray to_cmg_array(const ArrayConfig& config);
/// A short name for figures and tables: "roof", "pyramid 54.74°", "custom (5 CMGs)".
std::string array_label(const ArrayConfig& config);
/// An array named on the command line: "roof", "pyramid" (β = 54.74°) or "pyramid:BETA_DEG". Throws InputError
/// naming `field` for another text or a skew angle outside [1, 90] (ranges::kSkewDeg).
ArrayConfig parse_array_spec(const std::string& text, const std::string& field);
/// The text parse_array_spec reads back to `config`: "roof" or "pyramid:BETA"; "" for a custom array (a config file
/// names it).
std::string array_spec(const ArrayConfig& config);
/// Whether two arrays are the same array (a pyramid's skew angle and a custom array's axes and θ0 compared exactly).
bool same_array(const ArrayConfig& a, const ArrayConfig& b);

}  // namespace cmgatlas
