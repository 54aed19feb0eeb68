#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Dense>

#include "cmg/attitude.h"

namespace cmgatlas {

/// The agility model for planners: the minimum time of a rest-to-rest slew with the final gimbals back at θ0, as a
/// function of the rotation between the two attitudes in the body frame (its axis ê and angle φ, Eq. 4). With the
/// gimbals back at θ0 slews chain, so T(ê, φ) is all a scheduler needs.
///
/// The table is T over a latitude-longitude grid of axes (latlong:STEP, latitude -90..90, longitude 0..360-STEP, each
/// pole one direction) × ascending angles that start at 0 (T = 0 there). Between the table's values:
/// - across directions, the bicubic Catmull-Rom interpolant in (latitude, longitude), periodic in longitude and
///   continued over each pole onto the meridian 180° away: C1 on the sphere, exact at every node, local (16 nodes);
/// - across angles, the monotone piecewise-cubic Hermite interpolant (PCHIP, Fritsch-Carlson) in u = φ^(1/3), φ in
///   degrees: at small angles the gimbals' acceleration limit makes T grow as φ^(1/3) (h ∝ t², φ ∝ t³), which
///   is then close to linear in u.
enum class AgilityKind {
  kApproximate,  ///< "approx": the approximate estimate (Section 4)
  kOptimal,      ///< "optimal": the time-optimal solve with the final gimbals at θ0, free path
};
std::string_view to_string(AgilityKind kind);
/// "approx" or "optimal"; throws InputError naming `field` for anything else.
AgilityKind parse_agility_kind(std::string_view text, const std::string& field);

/// Everything an agility file holds (agility_file.h reads and writes it).
struct AgilityData {
  AgilityKind kind = AgilityKind::kApproximate;                   ///< which table slew times come from
  double grid_step_deg = 5.0;                                     ///< the grid latlong:STEP of the directions
  std::vector<double> angles_deg;                                 ///< [deg] ascending, angles_deg[0] = 0
  std::vector<Eigen::Vector3d> directions;                        ///< the grid's unit axes, in make_direction_set order
  std::vector<double> latitude_deg, longitude_deg, area_weights;  ///< per direction
  /// [s] angle-major tables, [a * directions + d]; row 0 (φ = 0) is 0. T_optimal_s and T_eigen_axis_s are empty
  /// unless computed; a cell whose optimal solve did not verify holds the approximate T, and optimal_verified 0.
  std::vector<double> T_approx_s, T_optimal_s, T_eigen_axis_s;
  std::vector<int> optimal_verified, eigen_axis_verified;  ///< 1 or 0 per cell, beside the table of that name
  std::string scenario_toml;    ///< the scenario the tables were computed for (scenario_to_toml)
  std::string provenance_json;  ///< what computed them: version, options, the maps' provenance

  size_t cells() const { return angles_deg.size() * directions.size(); }
  /// The table of `kind` (T_approx_s or T_optimal_s).
  const std::vector<double>& table(AgilityKind kind) const;
};

/// Throws InputError naming `source` and the quantity for data that is not a model: a grid step that does not
/// divide 180, directions that are not that grid's, angles that do not start at 0 or do not ascend or pass 180, tables
/// of another size, and a T that is negative or not finite.
void validate(const AgilityData& data, const std::string& source);

/// One slew as the model answers it.
struct SlewAnswer {
  double T_s = 0.0;                                ///< [s] the interpolated minimum time
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();  ///< [-] unit axis in the body frame of q_from (0 for φ = 0)
  double angle_deg = 0.0;                          ///< [deg] in [0, 180]
};

/// The rotation from q_from to q_to in the body frame of q_from: q_rel = q_from† ⊗ q_to (Eq. 5's
/// q̇ = ½ q ⊗ [ω, 0]), taken with a non-negative scalar part (the short way). Quaternions scalar last, normalised here.
/// Throws InputError naming `field` for one that is not finite or has a norm outside [0.5, 2] (a typing error, not
/// rounding).
SlewAnswer body_rotation(const Quaternion& q_from, const Quaternion& q_to, const std::string& field = "quaternion");

/// The model: loaded once, then slew times in well under a microsecond each.
class AgilityModel {
 public:
  /// validate(data, source), then the lookup tables built (PCHIP slopes at every node).
  explicit AgilityModel(AgilityData data, const std::string& source = "agility model");
  /// Reads an agility file (HDF5, or its CSV twin) (read_agility_file).
  static AgilityModel load(const std::string& path);

  const AgilityData& data() const { return data_; }
  AgilityKind kind() const { return data_.kind; }
  double max_angle_deg() const { return data_.angles_deg.back(); }

  /// T [s] for a rotation by angle_deg about the unit `axis` (body frame). Throws InputError naming "angle_deg" for an
  /// angle outside [0, max_angle_deg()].
  double time_for(const Eigen::Vector3d& axis, double angle_deg) const;
  /// The slew between two attitudes: body_rotation(), then time_for().
  SlewAnswer slew(const Quaternion& q_from, const Quaternion& q_to) const;
  double slew_time(const Quaternion& q_from, const Quaternion& q_to) const { return slew(q_from, q_to).T_s; }
  /// Batch: n pairs, q_from and q_to each n × 4 doubles (x, y, z, w per row), T_s n doubles. A bad row throws
  /// InputError naming its 0-based index ("pair 12: ...").
  void slew_times(const double* q_from, const double* q_to, size_t n, double* T_s) const;

  /// The agility envelope: the largest angle [deg] φ* such that every rotation about `axis` by at most φ* takes at
  /// most T_s (the first crossing of T along the angles); max_angle_deg() when none exceeds it.
  double reach_deg(const Eigen::Vector3d& axis, double T_s) const;

 private:
  // T and its PCHIP slope dT/du at (angle node k, padded grid row r, column c).
  struct Node {
    double T, slope;
  };
  const Node* node(size_t k, int row, int col) const;
  double bicubic(size_t k, double lat_deg, double lon_deg, double* slope) const;
  double time_at(double lat_deg, double lon_deg, double angle_deg) const;

  AgilityData data_;
  std::vector<double> u_;    // φ^(1/3) of each angle node
  int rows_ = 0, cols_ = 0;  // the padded grid: latitude rows with one row beyond each pole, longitude with 1 + 2
  std::vector<Node> nodes_;
};

}  // namespace cmgatlas
