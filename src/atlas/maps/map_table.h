#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "atlas/common.h"
#include "atlas/maps/map_output.h"
#include "maneuver/maneuver_map.h"

namespace cmgatlas::atlas {

/// The map table (map.csv): its one schema, written by `map` and `merge`, read by `merge`, `mesh --map`, `render
/// --map`, `plot --map` and the report. The header is the schema: a reader accepts exactly the columns the writer
/// writes (with or without the optimal columns) and names file, line and column for anything else.

/// The CSV text: one row per (angle, direction) of the map's shard. Fields that a failed row lacks are empty, and so
/// are the wall times without `Times::kWith` (a reader takes an empty wall time as 0).
/// The coast angles take one column per CMG, "theta_cK_rad" with K from `cmg_numbers` (1-based, as
/// CmgArray::number gives them: a failed CMG's is left out).
std::string map_csv(const ManeuverMap& map, const OptimalRun* optimal = nullptr, Times times = Times::kWith,
                    const std::vector<int>& cmg_numbers = {1, 2, 3, 4});

/// One row of a map table, typed.
struct MapTableRow {
  size_t direction_index = 0;
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();     ///< [-] unit rotation axis
  std::optional<double> latitude_deg, longitude_deg;  ///< latlong grids only
  int cells = 1;
  double area_weight = 0.0;
  double angle_deg = 0.0;
  Mode mode = Mode::kPaper;
  MapEntry entry;                      ///< the estimate (axis and angle filled in)
  std::optional<OptimalCell> optimal;  ///< when the table has optimal columns and it was solved
  int line = 0;                        ///< 1-based line in the file
};

struct MapTable {
  std::string source;
  bool has_optimal_columns = false;
  std::vector<int> cmg_numbers = {1, 2, 3, 4};  ///< the CMGs of the coast angle columns (1-based)
  FinalGimbals final_gimbals = FinalGimbals::kFree;  ///< of the optimal columns (the first row's)
  PathConstraint path = PathConstraint::kFree;
  std::vector<MapTableRow> rows;
};

/// Parses map.csv text; throws InputError "SOURCE:LINE:COLUMN (NAME): rule" for anything it does not understand:
/// another header, a non-numeric or non-finite number, an unknown status, an axis that is not a unit vector, and no
/// rows unless `allow_empty` (a shard may hold no direction of a small grid).
MapTable parse_map_table(std::string_view text, const std::string& source, bool allow_empty = false);

/// The number of rows map_csv writes for `map`: one per angle and direction of its shard.
size_t map_csv_rows(const ManeuverMap& map);

/// What summary.json records of a table file of its folder, under "tables" and the file's name: {"rows": data rows,
/// "sha256": of its bytes}, so that a reader knows a file cut short at a row boundary or edited.
nlohmann::json table_record(size_t rows, std::string_view text);

/// Checks DIR/FILE (its `rows` data rows and bytes `text`) against DIR/summary.json's record of it (table_record).
/// Throws InputError naming the file: "DIR/map.csv: 1000 rows, DIR/summary.json says 2456", "DIR/map.csv: checksum
/// does not match DIR/summary.json", and for a summary.json that is missing or has no record of the file (written
/// before summary.json held one: there is no format version that could make it trusted, so it is refused with what
/// to do, as for a summary without provenance).
void check_table_record(const std::string& dir, const std::string& file, size_t rows, std::string_view text);

/// Reads DIR/map.csv (see parse_map_table) and checks it against DIR/summary.json (check_table_record), in that
/// order, so that a malformed cell is named by line and column first; a missing file is an InputError naming `field`
/// (e.g. "--map").
MapTable read_map_table(const std::string& dir, const std::string& field, bool allow_empty = false);

}  // namespace cmgatlas::atlas
