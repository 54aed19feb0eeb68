// validate() and the range checks the other layers share: every rule of a scenario, named by its key.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>
#include <vector>

#include "cmg/roof_array.h"
#include "config/number_text.h"
#include "config/scenario.h"
#include "errors/input_error.h"
#include "maneuver/direction_set.h"

namespace cmgatlas {
namespace {

using config_internal::matrix_text;
using config_internal::number_text;
using config_internal::vector_text;

bool is_spd(const Eigen::Matrix3d& m) {
  if (!m.allFinite()) return false;
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > 1e-12 * std::max(1.0, m.cwiseAbs().maxCoeff())) return false;
  Eigen::LLT<Eigen::Matrix3d> llt(m);
  return llt.info() == Eigen::Success &&
         Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues().minCoeff() > 0.0;
}

}  // namespace

void validate_in_range(double value, const ValueRange& range, const std::string& field, const std::string& why) {
  if (!range.contains(value))
    throw InputError(field + " = " + number_text(value) + ": must be in " + range.text +
                     (why.empty() ? "" : " (" + why + ")"));
}

void validate_angle_deg(double angle_deg, const std::string& field) {
  validate_in_range(angle_deg, ranges::kManeuverAngleDeg, field);
}

void validate_rotation_angle_deg(double angle_deg, const std::string& field) {
  validate_in_range(angle_deg, ranges::kRotationAngleDeg, field, "a rotation to plan");
}

void validate_map_angles_deg(const std::vector<double>& angles_deg, const std::string& field) {
  if (angles_deg.empty()) throw InputError(field + " = []: must list at least one angle");
  // The first index that is out of range or repeats an earlier angle: the angles sorted with their indices, the
  // second index of each run of equal angles a repeat.
  size_t first = angles_deg.size();
  for (size_t i = 0; i < angles_deg.size() && first == angles_deg.size(); ++i)
    if (!ranges::kRotationAngleDeg.contains(angles_deg[i])) first = i;
  std::vector<std::pair<double, size_t>> sorted;
  sorted.reserve(angles_deg.size());
  for (size_t i = 0; i < first; ++i) sorted.emplace_back(angles_deg[i], i);
  std::sort(sorted.begin(), sorted.end());
  size_t repeat = angles_deg.size();
  for (size_t k = 1; k < sorted.size(); ++k)
    if (sorted[k].first == sorted[k - 1].first) repeat = std::min(repeat, sorted[k].second);
  if (repeat < first)
    throw InputError(field + "[" + std::to_string(repeat) + "] = " + number_text(angles_deg[repeat]) + ": given twice");
  if (first < angles_deg.size())
    validate_rotation_angle_deg(angles_deg[first], field + "[" + std::to_string(first) + "]");
}

void validate_axis(const Eigen::Vector3d& axis, const std::string& field) {
  if (!axis.allFinite() || axis.cwiseAbs().maxCoeff() == 0.0)
    throw InputError(field + " = " + vector_text(axis) + ": must be a finite non-zero vector");
  const double largest = axis.cwiseAbs().maxCoeff();
  if (largest < 1e-100 || largest > 1e100)
    throw InputError(field + " = " + vector_text(axis) + ": its largest component must be within [1e-100, 1e100]");
}

namespace {

// The failed CMGs' text for messages: "with CMG 1 failed, ", or "" when none did.
std::string failed_clause(const ArrayConfig& a) {
  if (a.failed.empty()) return "";
  std::string s;
  for (int k : a.failed) s += (s.empty() ? "" : ", ") + std::to_string(k);
  return std::string("with CMG") + (a.failed.size() > 1 ? "s " : " ") + s + " failed, ";
}

// The array (see to_cmg_array) and its θ0: one angle per CMG as built, and h_cmg(θ0) = 0 over the working CMGs, as a
// rest-to-rest maneuver needs.
void validate_array_theta0(const Scenario& s) {
  const ArrayConfig& a = s.array;
  const CmgArray array = to_cmg_array(a);
  const std::string field = a.kind == ArrayKind::kCustom ? "array.theta0_deg" : "spacecraft.theta0_deg";
  const std::vector<double>& deg = built_theta0_deg(s);
  const int n = built_count(a);
  if (deg.size() != static_cast<size_t>(n))
    throw InputError(field + ": " + std::to_string(deg.size()) + " angles for " + std::to_string(n) +
                     " CMGs; give one per CMG" + (a.failed.empty() ? "" : " (failed ones included)") +
                     (a.kind == ArrayKind::kPyramid && n != 4 ? ", e.g. all 0, which has zero momentum" : ""));
  for (size_t i = 0; i < deg.size(); ++i) {
    if (!std::isfinite(deg[i])) throw InputError(field + "[" + std::to_string(i) + "]: must be finite");
    validate_in_range(deg[i], ranges::kGimbalAngleDeg, field + "[" + std::to_string(i) + "]");
  }
  const Eigen::VectorXd theta0 = array_theta0_rad(s);
  const double h_rel = array.momentum(theta0, 1.0).norm();  // Eq. 7 for the roof
  if (h_rel > 1e-6) {
    std::string hint;
    if (a.kind != ArrayKind::kCustom) {
      const std::vector<double> rest = rest_theta0_deg(s);
      if (rest != deg)
        hint = "; the rest state nearest it is " +
               vector_text(Eigen::Map<const Eigen::VectorXd>(rest.data(), static_cast<Eigen::Index>(n)));
    }
    throw InputError(field + " = " + vector_text(Eigen::Map<const Eigen::VectorXd>(deg.data(), n)) + ": " +
                     failed_clause(a) + "the CMG momentum h_cmg(θ0) must be zero for a rest-to-rest maneuver; it is " +
                     number_text(h_rel) + " hw" + hint);
  }
}

// J: symmetric positive definite, its principal moments within ranges::kInertiaKgm2 and not too unequal.
void validate_inertia(const Eigen::Matrix3d& J, const std::string& field) {
  if (!is_spd(J)) throw InputError(field + " = " + matrix_text(J) + ": must be symmetric positive definite");
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J).eigenvalues();
  for (int i = 0; i < 3; ++i)
    if (!ranges::kInertiaKgm2.contains(moments[i]))
      throw InputError(field + " = " + matrix_text(J) + ": its principal moments " + vector_text(moments) +
                       " must be in " + ranges::kInertiaKgm2.text + " kg*m^2");
  validate_in_range(moments.maxCoeff() / moments.minCoeff(), ranges::kInertiaAnisotropy,
                    field + " (largest / smallest principal moment)");
}

// hw, the gimbal limits and their ratios: the gimbal ramp θ̇max/θ̈max and the body rates hw/λ(J).
void validate_spacecraft(const SpacecraftConfig& c) {
  validate_inertia(c.J_kgm2, "spacecraft.J_kgm2");
  validate_in_range(c.hw_Nms, ranges::kHwNms, "spacecraft.hw_Nms");
  validate_in_range(c.gimbal_rate_max_rad_s, ranges::kGimbalRateRadS, "spacecraft.gimbal_rate_max_rad_s");
  validate_in_range(c.gimbal_accel_max_rad_s2, ranges::kGimbalAccelRadS2, "spacecraft.gimbal_accel_max_rad_s2");
  validate_in_range(c.gimbal_rate_max_rad_s / c.gimbal_accel_max_rad_s2, ranges::kGimbalRampS,
                    "spacecraft.gimbal_rate_max_rad_s / gimbal_accel_max_rad_s2", "the gimbals' time to full rate [s]");
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c.J_kgm2).eigenvalues();
  const double slowest = c.hw_Nms / moments.maxCoeff(), fastest = c.hw_Nms / moments.minCoeff();
  validate_in_range(ranges::kBodyRateRadS.contains(slowest) ? fastest : slowest, ranges::kBodyRateRadS,
                    "spacecraft.hw_Nms / J_kgm2", "hw over each principal moment: the body rate per hw [rad/s]");
  for (size_t i = 0; i < c.theta0_deg.size(); ++i)
    validate_in_range(c.theta0_deg[i], ranges::kGimbalAngleDeg, "spacecraft.theta0_deg[" + std::to_string(i) + "]");
}

// A custom array's vectors within validate_axis's range (normalising them neither overflows nor underflows) and its
// θ0 within range; the array itself is checked by to_cmg_array.
void validate_custom_array(const ArrayConfig& a) {
  for (size_t i = 0; i < a.gimbal_axes.size(); ++i)
    validate_axis(a.gimbal_axes[i], "array.gimbal_axes[" + std::to_string(i) + "]");
  for (size_t i = 0; i < a.reference_dirs.size(); ++i)
    validate_axis(a.reference_dirs[i], "array.reference_dirs[" + std::to_string(i) + "]");
}

// The gains, the determinant floors and the settle time in range; J_r = J + offset positive definite
// (validate_actual_inertia, for a simulation, compares its principal moments with J's).
void validate_control(const ControlConfig& c, const Eigen::Matrix3d& J) {
  validate_in_range(c.kp_Nm, ranges::kGainKp, "control.kp_Nm");
  validate_in_range(c.kd_Nms_rad, ranges::kGainKd, "control.kd_Nms_rad");
  validate_in_range(c.epsilon, ranges::kDetFloor, "control.epsilon");
  validate_in_range(c.settle_time_s, ranges::kSettleTimeS, "control.settle_time_s");
  validate_in_range(c.singular_threshold, ranges::kDetFloor, "control.singular_threshold");
  if (c.reference != "modified" && c.reference != "approximate")
    throw InputError("control.reference = \"" + c.reference + "\": must be \"modified\" or \"approximate\"");
  const std::string field = "control.J_actual_offset_kgm2";
  const Eigen::Matrix3d J_r = J + c.J_actual_offset_kgm2;
  if (!c.J_actual_offset_kgm2.allFinite() || !is_spd(J_r))
    throw InputError(field + " = " + matrix_text(c.J_actual_offset_kgm2) +
                     ": J + offset (the actual inertia J_r, Eq. 58) must be symmetric positive definite");
}

}  // namespace

void validate_actual_inertia(const Scenario& s) {
  const Eigen::Matrix3d& J = s.spacecraft.J_kgm2;
  const Eigen::Vector3d m = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J).eigenvalues();
  const Eigen::Vector3d m_r =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(J + s.control.J_actual_offset_kgm2).eigenvalues();
  const double low = m_r.minCoeff() / m.minCoeff(), high = m_r.maxCoeff() / m.maxCoeff();
  validate_in_range(ranges::kInertiaErrorFactor.contains(low) ? high : low, ranges::kInertiaErrorFactor,
                    "control.J_actual_offset_kgm2 (principal moments of J + offset over J's)",
                    "the actual spacecraft within a factor of 10 of the nominal one; set the offset for this J");
}

void validate(const Scenario& s) {
  validate_spacecraft(s.spacecraft);
  if (s.array.kind == ArrayKind::kCustom) validate_custom_array(s.array);
  validate_array_theta0(s);
  validate_axis(s.maneuver.axis, "maneuver.axis");
  validate_angle_deg(s.maneuver.angle_deg, "maneuver.angle_deg");
  validate_direction_set_spec(s.map.grid, "map.grid");
  validate_map_angles_deg(s.map.angles_deg, "map.angles_deg");
  validate_control(s.control, s.spacecraft.J_kgm2);
}

}  // namespace cmgatlas
