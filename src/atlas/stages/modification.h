#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "atlas/common.h"
#include "config/scenario.h"
#include "optimal/trajectory_modification.h"

namespace cmgatlas::io {
class CsvReader;
}  // namespace cmgatlas::io

namespace cmgatlas::atlas {

/// A gimbal trajectory sampled in time, as the modification stage's tables and Fig. 9 hold it: the gimbal vectors
/// have one entry per CMG.
struct TrajectoryTable {
  std::vector<double> t_s;
  std::vector<GimbalVector> theta_rad, rate_rad_s, accel_rad_s2;  ///< [rad], [rad/s], [rad/s^2]
  std::vector<Eigen::Vector4d> q;                                 ///< attitude quaternion (x, y, z, w)
  std::vector<Eigen::Vector3d> omega_rad_s;                       ///< body rate
};

/// The trajectory modification (Section 5.1, Fig. 9) of the scenario's maneuver.
struct ModificationRun {
  Scenario scenario;  ///< what ran (maneuver.axis, maneuver.angle_deg, spacecraft)
  int nodes = 48;
  ModifiedTrajectory result;
  double approx_final_attitude_error_deg = 0.0;
  TrajectoryTable approximate, modified;  ///< empty when the approximate maneuver failed
};

/// The nodes the modification uses unless asked otherwise (the simulation's reference uses the same).
inline constexpr int kModificationNodes = 48;

/// Runs the modification. Throws InputError naming maneuver.axis or maneuver.angle_deg, or "nodes".
ModificationRun run_modification(const Scenario& scenario, int nodes = kModificationNodes);

/// A modification written to its folder, as `cmgatlas modify` asks for it.
struct ModificationRequest {
  Scenario scenario;  ///< maneuver.axis, maneuver.angle_deg, the spacecraft and its array
  int nodes = kModificationNodes;
  /// The folder (an OutputFolder of kind "modify", replaced whole) of approximate.csv, modified.csv and modify.json.
  std::filesystem::path out;
};

/// Throws InputError for the first rule the request breaks: maneuver.axis finite and non-zero, maneuver.angle_deg a
/// rotation (in [1e-9, 180]), nodes in [4, 400] ("nodes = 3: must be in [4, 400]").
void validate(const ModificationRequest& request);

/// The modification of a request and what was written of it.
struct ModificationOutput {
  ModificationRun run;
  nlohmann::json json;  ///< modify.json, as written
  std::string failure;  ///< why the result is not a verified trajectory (modification_failure(); "" when it is)
};

/// Runs the modification (InputError as validate() throws it), then claims `out` (InputError naming out) and writes
/// the folder whole (write_modification_folder()).
ModificationOutput run_modification(const ModificationRequest& request);

/// Why the result is not a verified trajectory ("" when it is).
std::string modification_failure(const ModificationRun& run);

/// modify.json: status, T, errors, verification and the table files by name (relative to its folder).
nlohmann::json modification_json(const ModificationRun& run, Times times = Times::kWith);

/// Writes DIR/approximate.csv, DIR/modified.csv (when there is a trajectory) and DIR/modify.json.
void write_modification_folder(const ModificationRun& run, const std::filesystem::path& dir,
                               Times times = Times::kWith);

/// A TrajectoryTable as CSV (t_s, theta1..n_rad, rate1..n_rad_s, accel1..n_rad_s2, q1..4, omega1..3_rad_s for n
/// CMGs, named by index from 1), and back for any n (plot fig9 --dir reads a user's folder); the reader throws
/// InputError naming file, line and column.
/// An optimal trajectory at its nodes t_k = kT/N: θ, θ̇, the segment's θ̈ (zero at the last node), q and the body
/// rate ω = -J⁻¹ h_cmg(θ) (Eq. 52).
TrajectoryTable trajectory_table(const Spacecraft& spacecraft, const OptimalTrajectory& trajectory);
std::string trajectory_csv(const TrajectoryTable& table);
TrajectoryTable read_trajectory_csv(const std::filesystem::path& path);

/// The CMGs n of a table that names one column per CMG, STEM1UNIT to STEMnUNIT (theta1_rad, ...): the columns
/// present from 1 on. Throws InputError naming `source` and the column for n < 3 (the first one missing) or n > 8.
int gimbal_column_count(const io::CsvReader& table, const std::string& source, const std::string& stem,
                        const std::string& unit);

}  // namespace cmgatlas::atlas
