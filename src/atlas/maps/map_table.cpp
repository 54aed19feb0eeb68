#include "atlas/maps/map_table.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <numbers>

#include "atlas/common.h"
#include "errors/input_error.h"
#include "io/csv.h"
#include "io/sha256.h"
#include "io/text_file.h"

namespace cmgatlas::atlas {
namespace {

// The optimal status of a row whose maneuver was not solved (outside the map's shard).
constexpr std::string_view kNotComputed = "not_computed";

// The coast angle columns "theta_cK_rad", one per CMG numbered K (from 1; a failed CMG's number is left out).
std::string theta_column(int number) { return "theta_c" + std::to_string(number) + "_rad"; }

const std::vector<std::string>& base_columns_of_four() {
  static const std::vector<std::string> k = {"direction_index",
                                             "axis_x",
                                             "axis_y",
                                             "axis_z",
                                             "latitude_deg",
                                             "longitude_deg",
                                             "cells",
                                             "area_weight",
                                             "angle_deg",
                                             "mode",
                                             "status",
                                             "T_s",
                                             "T_gimbal_s",
                                             "T_c_s",
                                             "omega_c_rad_s",
                                             "h_mag_Nms",
                                             "h_env_Nms",
                                             "envelope_type",
                                             "theta_c1_rad",
                                             "theta_c2_rad",
                                             "theta_c3_rad",
                                             "theta_c4_rad",
                                             "gimbal_travel_rad",
                                             "final_attitude_error_deg",
                                             "T_paper_mode_s",
                                             "evaluations",
                                             "wall_time_s"};
  return k;
}

// The base columns with one coast angle column per CMG of `numbers`, in place of the four of base_columns_of_four.
std::vector<std::string> base_columns(const std::vector<int>& numbers) {
  std::vector<std::string> k = base_columns_of_four();
  const auto first = std::find(k.begin(), k.end(), theta_column(1));
  const auto at = k.erase(first, first + 4);
  std::vector<std::string> theta;
  for (int n : numbers) theta.push_back(theta_column(n));
  k.insert(at, theta.begin(), theta.end());
  return k;
}

// The CMG numbers of a header's coast angle columns: the run of "theta_cK_rad" after "envelope_type" (none: {}).
std::vector<int> header_cmg_numbers(const std::vector<std::string>& header) {
  std::vector<int> numbers;
  const auto type = std::find(header.begin(), header.end(), "envelope_type");
  for (auto it = type == header.end() ? type : type + 1; it != header.end(); ++it) {
    int k = 0;
    const std::string& h = *it;
    if (h.size() < 12 || !h.starts_with("theta_c") || !h.ends_with("_rad")) break;
    const auto r = std::from_chars(h.data() + 7, h.data() + h.size() - 4, k);
    if (r.ec != std::errc() || r.ptr != h.data() + h.size() - 4 || k < 1 || k > 8) break;
    numbers.push_back(k);
  }
  return numbers;
}

const std::vector<std::string>& optimal_columns() {
  static const std::vector<std::string> k = {"optimal_final_gimbals",
                                             "optimal_path",
                                             "optimal_status",
                                             "optimal_solver_status",
                                             "optimal_T_s",
                                             "optimal_ratio",
                                             "optimal_iterations",
                                             "optimal_starts",
                                             "optimal_best_start",
                                             "optimal_final_attitude_error_deg",
                                             "optimal_max_bound_violation",
                                             "optimal_max_defect",
                                             "optimal_final_momentum_Nms",
                                             "optimal_wall_time_s",
                                             "optimal_segments",
                                             "optimal_refinements",
                                             "optimal_start_outcomes",
                                             "optimal_free_path_status",
                                             "optimal_free_path_T_s",
                                             "optimal_free_path_record"};
  return k;
}

// The columns of an eigen-axis cell's free-path solve (OptimalCell::free_path), at the end of the optimal ones; a
// table written before them has none and reads with no free-path cells.
constexpr size_t kFreePathColumns = 3;

std::string opt_text(const std::optional<double>& v) { return v ? shortest(*v) : std::string(); }

void append_estimate(std::vector<std::string>& f, const MapEntry& m, bool with_times) {
  const ManeuverEstimate& e = m.estimate;
  const bool ok = e.status == EstimateStatus::kOk;
  f.push_back(std::string(to_string(e.status)));
  for (double v : {e.T_s, e.T_gimbal_s, e.T_c_s, e.omega_c_rad_s, e.h_mag_Nms}) f.push_back(ok ? shortest(v) : "");
  f.push_back(shortest(e.h_env_Nms));
  f.push_back(std::string(to_string(e.envelope_type)));
  for (Eigen::Index i = 0; i < e.theta_c_rad.size(); ++i) f.push_back(ok ? shortest(e.theta_c_rad[i]) : "");
  f.push_back(ok ? shortest(e.gimbal_travel_rad) : "");
  f.push_back(m.final_attitude_error_rad ? shortest(*m.final_attitude_error_rad * kRadToDeg) : "");
  f.push_back(opt_text(e.T_paper_mode_s));
  f.push_back(std::to_string(e.evaluations));
  f.push_back(with_times ? shortest(m.wall_time_s) : "");
}

void append_optimal(std::vector<std::string>& f, const OptimalRun& run, const std::optional<OptimalCell>& c,
                    bool with_times) {
  f.push_back(std::string(to_string(run.options.final_gimbals)));
  f.push_back(std::string(to_string(run.options.path)));
  if (!c) {
    f.push_back(std::string(kNotComputed));
    f.resize(f.size() + optimal_columns().size() - 3);
    return;
  }
  const bool solved = c->status != OptimalStatus::kFailed;
  f.push_back(std::string(to_string(c->status)));
  f.push_back(c->solver_status);
  f.push_back(solved ? shortest(c->T_s) : "");
  f.push_back(solved ? shortest(c->ratio) : "");
  for (int v : {c->iterations, c->starts, c->best_start}) f.push_back(std::to_string(v));
  for (double v :
       {c->final_attitude_error_rad * kRadToDeg, c->max_bound_violation, c->max_defect, c->final_momentum_Nms})
    f.push_back(solved ? shortest(v) : "");
  f.push_back(with_times ? shortest(c->wall_time_s) : "");
  f.push_back(std::to_string(c->segments));
  f.push_back(std::to_string(c->refinements));
  f.push_back(c->start_outcomes);
  if (c->free_path.empty()) {
    f.resize(f.size() + kFreePathColumns);
    return;
  }
  const OptimalCell& free_path = c->free_path.front();
  f.push_back(std::string(to_string(free_path.status)));
  f.push_back(free_path.status != OptimalStatus::kFailed ? shortest(free_path.T_s) : "");
  OptimalCell record = free_path;  // every field, to read back exactly; the wall time only with times
  if (!with_times) record.wall_time_s = 0.0;
  f.push_back(serialize_cell(record));
}

// The radians whose conversion to degrees, as the writer does it, gives back exactly `deg`, so that a map read back
// prints the same digits.
double rad_from_deg(double deg) {
  double r = deg / kRadToDeg;
  for (int i = 0; i < 8 && r * kRadToDeg != deg; ++i) r = std::nextafter(r, r * kRadToDeg < deg ? INFINITY : -INFINITY);
  return r;
}

// The value among `values` whose name (its to_string, as the writer writes it) row r holds in `column`, or none for
// the name `absent` when one is given; any other text is refused with the names allowed (CsvReader::choice).
template <class Enum>
std::optional<Enum> read_enum(const io::CsvReader& in, size_t r, const char* column, std::initializer_list<Enum> values,
                              std::string_view absent = {}) {
  std::vector<std::string> names;
  for (Enum v : values) names.emplace_back(to_string(v));
  if (!absent.empty()) names.emplace_back(absent);
  const std::string& text = in.choice(r, in.column(column), names);
  for (Enum v : values)
    if (to_string(v) == text) return v;
  return std::nullopt;
}

// Reads the estimate columns of row r.
void read_estimate(const io::CsvReader& in, size_t r, const std::vector<int>& numbers, MapTableRow& row) {
  ManeuverEstimate& e = row.entry.estimate;
  e.status = *read_enum(in, r, "status", {EstimateStatus::kOk, EstimateStatus::kInfeasible});
  e.axis = row.axis;
  e.angle_rad = row.angle_deg * std::numbers::pi / 180.0;
  auto num = [&](const char* col) {
    return e.status == EstimateStatus::kOk ? in.number(r, in.column(col))
                                           : in.optional_number(r, in.column(col)).value_or(0.0);
  };
  e.T_s = num("T_s");
  if (e.status == EstimateStatus::kOk && !(e.T_s > 0.0))
    throw InputError(in.where(r, in.column("T_s")) + " = " + shortest(e.T_s) + ": an ok row needs T_s > 0");
  e.T_gimbal_s = num("T_gimbal_s");
  e.T_c_s = num("T_c_s");
  e.omega_c_rad_s = num("omega_c_rad_s");
  e.h_mag_Nms = num("h_mag_Nms");
  e.h_env_Nms = in.number(r, in.column("h_env_Nms"));
  e.envelope_type = *read_enum(in, r, "envelope_type",
                               {EnvelopeType::k2Hx, EnvelopeType::k2Hy, EnvelopeType::k4H, EnvelopeType::kNotRoof});
  e.theta_c_rad.resize(static_cast<Eigen::Index>(numbers.size()));
  for (size_t i = 0; i < numbers.size(); ++i)
    e.theta_c_rad[static_cast<Eigen::Index>(i)] = num(theta_column(numbers[i]).c_str());
  e.gimbal_travel_rad = num("gimbal_travel_rad");
  e.T_paper_mode_s = in.optional_number(r, in.column("T_paper_mode_s"));
  e.evaluations = static_cast<int>(in.integer(r, in.column("evaluations"), 0, 1'000'000'000));
  row.entry.wall_time_s = in.optional_number(r, in.column("wall_time_s")).value_or(0.0);
  if (const auto err = in.optional_number(r, in.column("final_attitude_error_deg")))
    row.entry.final_attitude_error_rad = rad_from_deg(*err);
}

std::optional<OptimalCell> read_optimal(const io::CsvReader& in, size_t r) {
  const std::optional<OptimalStatus> status = read_enum(
      in, r, "optimal_status", {OptimalStatus::kOk, OptimalStatus::kUnverified, OptimalStatus::kFailed}, kNotComputed);
  if (!status) return std::nullopt;
  OptimalCell c;
  c.status = *status;
  const bool solved = c.status != OptimalStatus::kFailed;
  auto num = [&](const char* col) {
    return solved ? in.number(r, in.column(col)) : in.optional_number(r, in.column(col)).value_or(0.0);
  };
  c.solver_status = in.text(r, in.column("optimal_solver_status"));
  c.lost_worker = parse_lost_worker(c.solver_status);
  c.T_s = num("optimal_T_s");
  c.ratio = num("optimal_ratio");
  c.iterations = static_cast<int>(in.integer(r, in.column("optimal_iterations"), 0, 1'000'000'000));
  c.starts = static_cast<int>(in.integer(r, in.column("optimal_starts"), 0, 1'000'000));
  c.best_start = static_cast<int>(in.integer(r, in.column("optimal_best_start"), -1, 1'000'000));
  c.final_attitude_error_rad = rad_from_deg(num("optimal_final_attitude_error_deg"));
  c.max_bound_violation = num("optimal_max_bound_violation");
  c.max_defect = num("optimal_max_defect");
  c.final_momentum_Nms = num("optimal_final_momentum_Nms");
  c.wall_time_s = in.optional_number(r, in.column("optimal_wall_time_s")).value_or(0.0);
  c.segments = static_cast<int>(in.integer(r, in.column("optimal_segments"), 0, 1'000'000));
  c.refinements = static_cast<int>(in.integer(r, in.column("optimal_refinements"), 0, 1'000'000));
  c.start_outcomes = in.text(r, in.column("optimal_start_outcomes"));
  c.source = start_outcomes_source(c.start_outcomes);
  if (in.has_column("optimal_free_path_record"))
    if (const std::string& record = in.text(r, in.column("optimal_free_path_record")); !record.empty()) {
      try {
        c.free_path.push_back(deserialize_cell(record));
      } catch (const std::exception& e) {
        throw InputError(in.where(r, in.column("optimal_free_path_record")) + ": not a free-path record (" + e.what() +
                         ")");
      }
    }
  return c;
}

// The table's CMG numbers: 3 to 8 coast angle columns, in increasing order.
std::vector<int> check_cmg_numbers(const io::CsvTable& t) {
  const std::vector<int> numbers = header_cmg_numbers(t.header);
  bool increasing = numbers.size() >= 3 && numbers.size() <= 8;
  for (size_t i = 1; i < numbers.size() && increasing; ++i) increasing = numbers[i] > numbers[i - 1];
  return increasing ? numbers : std::vector<int>{1, 2, 3, 4};  // else the header check names the column
}

void check_header(const io::CsvTable& t, const std::vector<int>& numbers, bool with_optimal) {
  std::vector<std::string> expected = base_columns(numbers);
  if (with_optimal) expected.insert(expected.end(), optimal_columns().begin(), optimal_columns().end());
  // A table from before the free-path columns.
  if (with_optimal && t.header.size() == expected.size() - kFreePathColumns) expected.resize(t.header.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    const std::string got = i < t.header.size() ? t.header[i] : std::string("(nothing)");
    if (got != expected[i])
      throw InputError(t.source + ":1:" + std::to_string(i + 1) + ": column \"" + got + "\", expected \"" +
                       expected[i] + "\" (not a cmgatlas map table; write one with cmgatlas map --out DIR)");
  }
  if (t.header.size() != expected.size())
    throw InputError(t.source + ":1:" + std::to_string(expected.size() + 1) + ": unexpected column \"" +
                     t.header[expected.size()] + "\"");
}

MapTableRow read_row(const io::CsvReader& in, size_t r, const std::vector<int>& numbers, bool with_optimal) {
  MapTableRow row;
  row.line = 0;
  row.direction_index = static_cast<size_t>(in.integer(r, in.column("direction_index"), 0, 100'000'000));
  row.axis = {in.number(r, in.column("axis_x")), in.number(r, in.column("axis_y")), in.number(r, in.column("axis_z"))};
  if (std::abs(row.axis.norm() - 1.0) > 1e-9)
    throw InputError(in.where(r, in.column("axis_x")) + ": the axis is not a unit vector");
  row.latitude_deg = in.optional_number(r, in.column("latitude_deg"));
  row.longitude_deg = in.optional_number(r, in.column("longitude_deg"));
  if (row.latitude_deg.has_value() != row.longitude_deg.has_value())
    throw InputError(in.where(r, in.column("latitude_deg")) + ": latitude and longitude are given together or not");
  row.cells = static_cast<int>(in.integer(r, in.column("cells"), 1, 100'000'000));
  row.area_weight = in.number(r, in.column("area_weight"));
  row.angle_deg = in.number(r, in.column("angle_deg"));
  if (!(row.angle_deg > 0.0 && row.angle_deg <= 180.0))
    throw InputError(in.where(r, in.column("angle_deg")) + " = " + shortest(row.angle_deg) + ": must be in (0, 180]");
  row.mode = in.choice(r, in.column("mode"), {"paper", "exact"}) == "paper" ? Mode::kPaper : Mode::kExact;
  read_estimate(in, r, numbers, row);
  if (with_optimal) row.optimal = read_optimal(in, r);
  return row;
}

}  // namespace

std::string map_csv(const ManeuverMap& map, const OptimalRun* optimal, Times times, const std::vector<int>& numbers) {
  const bool with_times = times == Times::kWith;
  const DirectionSet& set = map.directions;
  const bool latlong = set.kind == DirectionSet::Kind::kLatLong;
  std::vector<std::string> header = base_columns(numbers);
  if (optimal) header.insert(header.end(), optimal_columns().begin(), optimal_columns().end());
  std::string s = io::csv_line(header);
  const size_t rows = map_csv_rows(map);
  std::vector<std::string> f;
  bool reserved = false;
  for (size_t a = 0; a < map.angles_deg.size(); ++a) {
    for (size_t d = 0; d < set.directions.size(); ++d) {
      if (!map.in_shard(d)) continue;
      const Eigen::Vector3d& ax = set.directions[d];
      f = {std::to_string(d),
           shortest(ax[0]),
           shortest(ax[1]),
           shortest(ax[2]),
           latlong ? shortest(set.latitude_deg[d]) : "",
           latlong ? shortest(set.longitude_deg[d]) : "",
           std::to_string(set.cells[d]),
           shortest(set.area_weights[d]),
           shortest(map.angles_deg[a]),
           std::string(to_string(map.mode))};
      append_estimate(f, map.at(a, d), with_times);
      if (optimal) append_optimal(f, *optimal, optimal->cells[a * set.directions.size() + d], with_times);
      const size_t before = s.size();
      io::append_csv_line(s, f);
      // From the first row, with room for longer numbers (a latlong grid starts at a pole, whose numbers are short);
      // a longer table grows as usual.
      if (!reserved) s.reserve(before + (s.size() - before) * rows * 3 / 2), reserved = true;
    }
  }
  return s;
}

MapTable parse_map_table(std::string_view text, const std::string& source, bool allow_empty) {
  const io::CsvTable t = io::parse_csv(text, source);
  const std::vector<int> numbers = check_cmg_numbers(t);
  const bool with_optimal = t.header.size() > base_columns(numbers).size();
  check_header(t, numbers, with_optimal);
  MapTable out;
  out.source = source;
  out.cmg_numbers = numbers;
  out.has_optimal_columns = with_optimal;
  const io::CsvReader in(t);
  for (size_t r = 0; r < t.rows.size(); ++r) {
    out.rows.push_back(read_row(in, r, numbers, with_optimal));
    out.rows.back().line = t.row_lines[r];
    if (with_optimal) {
      const FinalGimbals fg = parse_final_gimbals(in.choice(r, in.column("optimal_final_gimbals"), {"free", "initial"}),
                                                  "optimal_final_gimbals");
      const PathConstraint pc =
          parse_path(in.choice(r, in.column("optimal_path"), {"free", "eigenaxis"}), "optimal_path");
      if (r == 0) out.final_gimbals = fg, out.path = pc;
      if (fg != out.final_gimbals || pc != out.path)
        throw InputError(in.where(r, in.column("optimal_final_gimbals")) +
                         ": the formulation differs from the first row's");
    }
  }
  if (out.rows.empty() && !allow_empty) throw InputError(source + ":2: the map has no rows");
  return out;
}

size_t map_csv_rows(const ManeuverMap& map) {
  size_t rows = 0;
  for (size_t d = 0; d < map.directions.directions.size(); ++d) rows += map.in_shard(d) ? map.angles_deg.size() : 0;
  return rows;
}

nlohmann::json table_record(size_t rows, std::string_view text) {
  return {{"rows", rows}, {"sha256", io::sha256_hex(text)}};
}

namespace {

// summary.json's record of `file` (table_record), or InputError naming what is missing.
nlohmann::json recorded_table(const std::filesystem::path& summary_path, const std::string& file) {
  const std::string where = summary_path.string();
  const std::optional<std::string> text = io::read_text_file(where);
  if (!text)
    throw InputError(where + ": not found; a map folder holds " + file +
                     " and summary.json (write one with cmgatlas map --out DIR)");
  const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(where + ": not a JSON object");
  const nlohmann::json tables = j.value("tables", nlohmann::json());
  const nlohmann::json record = tables.is_object() ? tables.value(file, nlohmann::json()) : nlohmann::json();
  if (!record.is_object() || !record.value("rows", nlohmann::json()).is_number_unsigned() ||
      !record.value("sha256", nlohmann::json()).is_string())
    throw InputError(where + ": tables.\"" + file +
                     "\": missing (written by an older cmgatlas, before summary.json recorded its tables' rows and "
                     "SHA-256; compute the map again)");
  return record;
}

}  // namespace

void check_table_record(const std::string& dir, const std::string& file, size_t rows, std::string_view text) {
  const std::filesystem::path folder(dir), summary = folder / "summary.json";
  const nlohmann::json record = recorded_table(summary, file);
  const std::string path = (folder / file).string();
  const auto recorded_rows = record["rows"].get<std::uint64_t>();
  if (recorded_rows != rows)
    throw InputError(path + ": " + std::to_string(rows) + " rows, " + summary.string() + " says " +
                     std::to_string(recorded_rows) + " (the file is cut short or was edited; compute the map again)");
  if (record["sha256"].get<std::string>() != io::sha256_hex(text))
    throw InputError(path + ": checksum does not match " + summary.string() +
                     " (the file was edited or damaged; compute the map again)");
}

MapTable read_map_table(const std::string& dir, const std::string& field, bool allow_empty) {
  const std::string path = (std::filesystem::path(dir) / "map.csv").string();
  const std::optional<std::string> text = io::read_text_file(path);
  if (!text) throw InputError(field + " = " + dir + ": no map.csv there (write one with cmgatlas map --out DIR)");
  MapTable table = parse_map_table(*text, path, allow_empty);
  check_table_record(dir, "map.csv", table.rows.size(), *text);
  return table;
}

}  // namespace cmgatlas::atlas
