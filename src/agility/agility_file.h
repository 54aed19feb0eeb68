#pragma once

#include <string>

#include "agility/agility_model.h"

namespace cmgatlas {

/// The agility file: HDF5 (read with h5py, or any HDF5 library), and its CSV twin with the same table.
///
/// HDF5, format "cmgatlas agility model", format_version 1. Root attributes (strings unless said): format,
/// format_version (integer), kind ("approx" | "optimal": the table slew times come from), grid ("latlong:STEP"),
/// grid_step_deg (double), interpolation_directions and interpolation_angles (the interpolants, in words),
/// units, scenario_toml (the scenario, as `cmgatlas config` reads it), provenance_json. Datasets (doubles unless
/// said; A angles, D directions): angles_deg [A] (ascending, 0 first), directions [D, 3], latitude_deg [D],
/// longitude_deg [D], area_weights [D], T_approx_s [A, D], and when computed T_optimal_s [A, D] with
/// optimal_verified [A, D] (int, 1 or 0: a 0 cell holds the approximate T), T_eigen_axis_s [A, D] with
/// eigen_axis_verified [A, D].
///
/// CSV: one row per (angle, direction), angle-major: angle_deg, direction_index, latitude_deg, longitude_deg,
/// axis_x, axis_y, axis_z, area_weight, T_approx_s, then T_optimal_s and optimal_verified, then T_eigen_axis_s and
/// eigen_axis_verified when the model has them. It has no scenario: a model read from it cannot be checked (--check).
inline constexpr const char* kAgilityFormat = "cmgatlas agility model";
inline constexpr int kAgilityFormatVersion = 1;

/// Writes `data` to `path` (HDF5) and its CSV twin (agility_csv_path), each through a temporary file and a rename.
/// Refuses (InputError naming `field`) a path that is a folder, or an existing file that is not an agility file of
/// this format: a user's file is never overwritten.
void write_agility_file(const AgilityData& data, const std::string& path, const std::string& field = "--out");

/// The CSV twin of an agility file: its path with the extension .csv (FILE.h5 -> FILE.csv, FILE -> FILE.csv).
std::string agility_csv_path(const std::string& path);
/// The CSV text of the table.
std::string agility_csv(const AgilityData& data);

/// Reads an agility file, HDF5 or CSV (by its first bytes). Throws InputError naming the file, and the dataset,
/// attribute or line, for anything that is not a model of this format (validate() included).
AgilityData read_agility_file(const std::string& path);

}  // namespace cmgatlas
