#include "atlas/maps/map_output.h"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <numbers>

#include "atlas/common.h"
#include "config/scenario_fields.h"

namespace cmgatlas::atlas {
namespace {

// A value of [array] as the provenance writes it, by its member's type (see FieldMember).
nlohmann::json field_json(Mode m) { return std::string(to_string(m)); }
nlohmann::json field_json(ArrayKind k) { return std::string(to_string(k)); }
nlohmann::json field_json(const SkewAngles& s) {
  return s.deg.size() == 1 ? nlohmann::json(s.deg[0]) : nlohmann::json(s.deg);
}
nlohmann::json field_json(const Eigen::Vector3d& r) { return {r[0], r[1], r[2]}; }
nlohmann::json field_json(const Eigen::Matrix3d& m) {
  return {field_json(Eigen::Vector3d(m.row(0))), field_json(Eigen::Vector3d(m.row(1))),
          field_json(Eigen::Vector3d(m.row(2)))};
}
nlohmann::json field_json(const std::vector<Eigen::Vector3d>& rows) {
  nlohmann::json j = nlohmann::json::array();
  for (const Eigen::Vector3d& r : rows) j.push_back(field_json(r));
  return j;
}
template <class T>
nlohmann::json field_json(const T& v) {
  return v;  // a number, a name, a list of numbers
}

std::string sampling_note(const ManeuverMap& map) {
  const DirectionSet& d = map.directions;
  return count_text(static_cast<long long>(d.directions.size()), "direction") + ", " +
         count_text(static_cast<long long>(d.total_cells()), "cell");
}

}  // namespace

namespace {

// Table 3's optimal columns and Table 4's times for one angle; means over cells like the approximate grid mean.
nlohmann::json optimal_statistics(const ManeuverMap& map, const OptimalRun& run, size_t a) {
  const DirectionSet& set = map.directions;
  const size_t n = set.directions.size();
  int solved = 0, failed = 0, unverified = 0;
  double cells = 0.0, sum_T = 0.0, sum_ratio = 0.0, sum_w = 0.0, sum_wT = 0.0, sum_wall = 0.0, sum_wall_approx = 0.0;
  std::optional<double> rmin, rmax, worst_err, worst_bound;
  int timed = 0;
  for (size_t d = 0; d < n; ++d) {
    if (!map.in_shard(d)) continue;
    sum_wall_approx += map.at(a, d).wall_time_s;
    const auto& c = run.cells[a * n + d];
    if (!c) continue;
    sum_wall += c->wall_time_s;
    ++timed;
    if (c->status != OptimalStatus::kOk) {
      ++failed;
      unverified += c->status == OptimalStatus::kUnverified;
      continue;
    }
    ++solved;
    cells += set.cells[d];
    sum_T += set.cells[d] * c->T_s;
    sum_ratio += set.cells[d] * c->ratio;
    sum_w += set.area_weights[d];
    sum_wT += set.area_weights[d] * c->T_s;
    rmin = rmin ? std::min(*rmin, c->ratio) : c->ratio;
    rmax = rmax ? std::max(*rmax, c->ratio) : c->ratio;
    worst_err = std::max(worst_err.value_or(0.0), c->final_attitude_error_rad * kRadToDeg);
    worst_bound = std::max(worst_bound.value_or(0.0), c->max_bound_violation);
  }
  // The paper's Tables 3 and 4 are the roof's: another array's map has no paper values beside it.
  nlohmann::json paper = nullptr, paper_t4 = nullptr;
  if (map.has_paper_values) {
    for (const auto& row : published_values()["table3_maneuver_time"])
      if (std::abs(row["angle_deg"].get<double>() - map.angles_deg[a]) < 1e-9) paper = row;
    for (const auto& row : published_values()["table4_computation_time_per_direction_s"]["rows"])
      if (std::abs(row["angle_deg"].get<double>() - map.angles_deg[a]) < 1e-9) paper_t4 = row;
  }
  const int total = solved + failed;
  return {{"final_gimbals", std::string(to_string(run.options.final_gimbals))},
          {"path", std::string(to_string(run.options.path))},
          {"solved", solved},
          {"failed", failed},
          {"unverified", unverified},
          {"failed_fraction", total ? static_cast<double>(failed) / total : 0.0},
          {"mean_T_s", cells > 0 ? nlohmann::json(sum_T / cells) : nlohmann::json(nullptr)},
          {"area_weighted_mean_T_s", sum_w > 0 ? nlohmann::json(sum_wT / sum_w) : nlohmann::json(nullptr)},
          {"ratio_mean", cells > 0 ? nlohmann::json(sum_ratio / cells) : nlohmann::json(nullptr)},
          {"ratio_max", opt(rmax)},
          {"ratio_min", opt(rmin)},
          {"max_final_attitude_error_deg", opt(worst_err)},
          {"max_bound_violation", opt(worst_bound)},
          {"mean_wall_time_per_direction_s", timed ? nlohmann::json(sum_wall / timed) : nlohmann::json(nullptr)},
          {"approx_mean_wall_time_per_direction_s",
           timed ? nlohmann::json(sum_wall_approx / timed) : nlohmann::json(nullptr)},
          {"paper", paper},
          {"paper_table4", paper_t4}};
}

}  // namespace

nlohmann::json map_summary_json(const ManeuverMap& map, const OptimalRun* optimal) {
  nlohmann::json angles = nlohmann::json::array();
  for (size_t a = 0; a < map.statistics.size(); ++a) {
    const AngleStatistics& st = map.statistics[a];
    const std::optional<double> paper = map.has_paper_values ? paper_approx_mean_s(st.angle_deg) : std::nullopt;
    std::optional<double> max_err;
    for (size_t d = 0; d < map.directions.directions.size(); ++d) {
      const auto& e = map.at(a, d).final_attitude_error_rad;
      if (e) max_err = std::max(max_err.value_or(0.0), *e * kRadToDeg);
    }
    angles.push_back({{"angle_deg", st.angle_deg},
                      {"directions", st.directions},
                      {"cells", st.cells},
                      {"failed", st.failed},
                      {"mean_T_s", opt(st.mean_T_s)},
                      {"area_weighted_mean_T_s", opt(st.area_weighted_mean_T_s)},
                      {"min_T_s", opt(st.min_T_s)},
                      {"max_T_s", opt(st.max_T_s)},
                      {"wall_time_s", st.wall_time_s},
                      {"paper_mean_T_s", opt(paper)},
                      {"mean_rel_diff_vs_paper",
                       opt(paper && st.mean_T_s ? std::optional(*st.mean_T_s / *paper - 1.0) : std::nullopt)},
                      {"max_final_attitude_error_deg", opt(max_err)},
                      {"mean_change_vs_paper_mode", opt(st.mean_change_vs_paper_mode)}});
    if (optimal) angles.back()["optimal"] = optimal_statistics(map, *optimal, a);
  }
  nlohmann::json j = {
      {"angles", angles},
      {"grid", map.directions.spec},
      {"mode", std::string(to_string(map.mode))},
      {"threads", map.threads},
      {"mean_definition", map.directions.kind == DirectionSet::Kind::kLatLong
                              ? "grid mean over latitude-longitude cells (each pole counts once per cell)"
                              : "plain mean over directions"},
      {"shard", std::to_string(map.shard_index) + "/" + std::to_string(map.shard_count)},
      {"angles_deg", map.angles_deg}};
  if (optimal)
    j["optimal"] = {{"final_gimbals", std::string(to_string(optimal->options.final_gimbals))},
                    {"path", std::string(to_string(optimal->options.path))},
                    {"starts", optimal->options.starts},
                    {"nodes", optimal->options.segments},
                    {"max_nodes", optimal->options.max_segments},
                    {"jobs", optimal->jobs}};
  return j;
}

nlohmann::json array_provenance(const ArrayConfig& a) {
  nlohmann::json j = nlohmann::json::object();
  const ArrayConfig defaults{};
  for (const Field<ArrayConfig>& f : kArrayFields)
    if (field_applies(f, a))
      std::visit(
          [&](auto member) {
            if (!f.omit_default || !(a.*member == defaults.*member)) j[f.key] = field_json(a.*member);
          },
          f.member);
  return j;
}

nlohmann::json map_provenance(const SpacecraftConfig& sc, const std::string& grid_spec, Mode mode,
                              const std::vector<double>& angles_deg, bool with_attitude, const OptimalOptions* optimal,
                              const ArrayConfig* array) {
  nlohmann::json J = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) J.push_back({sc.J_kgm2(i, 0), sc.J_kgm2(i, 1), sc.J_kgm2(i, 2)});
  nlohmann::json o = nullptr;
  if (optimal)
    o = {{"final_gimbals", std::string(to_string(optimal->final_gimbals))},
         {"path", std::string(to_string(optimal->path))},
         {"starts", optimal->starts},
         {"nodes", optimal->segments},
         {"max_nodes", optimal->max_segments}};
  nlohmann::json p = {{"spacecraft",
                       {{"J_kgm2", J},
                        {"hw_Nms", sc.hw_Nms},
                        {"gimbal_rate_max_rad_s", sc.gimbal_rate_max_rad_s},
                        {"gimbal_accel_max_rad_s2", sc.gimbal_accel_max_rad_s2},
                        {"theta0_deg", sc.theta0_deg}}},
                      {"grid", grid_spec},
                      {"mode", std::string(to_string(mode))},
                      {"angles_deg", angles_deg},
                      {"attitude", with_attitude},
                      {"optimal", o}};
  if (array && !is_default_array(*array)) p["array"] = array_provenance(*array);
  return p;
}

std::string provenance_differences(const nlohmann::json& a, const nlohmann::json& b, const std::string& a_name,
                                   const std::string& b_name) {
  std::string out;
  auto path = [](const std::string& pointer) {  // "/spacecraft/J_kgm2/0/1" -> "spacecraft.J_kgm2[0][1]"
    std::string p;
    size_t i = 1;
    while (i <= pointer.size()) {
      const size_t j = std::min(pointer.find('/', i), pointer.size());
      const std::string part = pointer.substr(i, j - i);
      const bool index = !part.empty() && part.find_first_not_of("0123456789") == std::string::npos;
      p += index ? "[" + part + "]" : (p.empty() ? "" : ".") + part;
      i = j + 1;
    }
    return p;
  };
  auto add = [&](const std::string& text) { out += (out.empty() ? "" : "; ") + text; };
  const nlohmann::json fa = a.flatten(), fb = b.flatten();
  for (const auto& [k, v] : fa.items())
    if (!fb.contains(k) || fb[k] != v)
      add(path(k) + " = " + v.dump() + " " + a_name + ", " + (fb.contains(k) ? fb[k].dump() : "absent") + " " + b_name);
  for (const auto& [k, v] : fb.items())
    if (!fa.contains(k)) add(path(k) + " absent " + a_name + ", " + v.dump() + " " + b_name);
  return out;
}

std::string provenance_hash(const nlohmann::json& provenance) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a steps from a non-standard offset (map_output.h)
  for (const unsigned char c : provenance.dump()) h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

namespace {

void print_approx_table(const ManeuverMap& map, std::ostream& out) {
  char line[256];
  out << "Table 3 (approximate method, " << to_string(map.mode) << " mode), grid " << map.directions.spec << ": "
      << sampling_note(map) << ", " << count_text(map.threads, "thread") << "\n";
  // φ_f: "%9s", its φ is two bytes and one column.
  std::snprintf(line, sizeof line, "%9s %9s %9s %8s %11s %8s %8s %6s %8s\n", "\u03c6_f", "mean", "paper", "diff",
                "area-mean", "min", "max", "failed", "wall");
  out << line;
  std::snprintf(line, sizeof line, "%8s %9s %9s %8s %11s %8s %8s %6s %8s\n", "[deg]", "[s]", "[s]", "", "[s]", "[s]",
                "[s]", "", "[s]");
  out << line;
  for (const AngleStatistics& st : map.statistics) {
    const std::optional<double> paper = map.has_paper_values ? paper_approx_mean_s(st.angle_deg) : std::nullopt;
    auto f = [](const std::optional<double>& v, const char* fmt) {
      char b[32];
      if (!v) return std::string("-");
      std::snprintf(b, sizeof b, fmt, *v);
      return std::string(b);
    };
    std::optional<double> diff;
    if (paper && st.mean_T_s) diff = 100.0 * (*st.mean_T_s / *paper - 1.0);
    std::snprintf(line, sizeof line, "%8g %9s %9s %8s %11s %8s %8s %6d %8.3f\n", st.angle_deg,
                  f(st.mean_T_s, "%.3f").c_str(), f(paper, "%.3g").c_str(), f(diff, "%+.2f%%").c_str(),
                  f(st.area_weighted_mean_T_s, "%.3f").c_str(), f(st.min_T_s, "%.3f").c_str(),
                  f(st.max_T_s, "%.3f").c_str(), st.failed, st.wall_time_s);
    out << line;
  }
  for (const AngleStatistics& st : map.statistics) {
    if (!st.mean_change_vs_paper_mode) continue;
    std::snprintf(line, sizeof line, "exact mode changes T by %+.3f%% on average against paper mode at %g deg\n",
                  100.0 * *st.mean_change_vs_paper_mode, st.angle_deg);
    out << line;
  }
}

void print_optimal_table(const nlohmann::json& summary, const OptimalRun& run, std::ostream& out) {
  const OptimalRun* optimal = &run;
  char line[256];
  out << "\nTable 3 (optimal, final gimbals " << to_string(optimal->options.final_gimbals) << ", path "
      << to_string(optimal->options.path) << ", " << optimal->options.starts << " starts, N = "
      << (optimal->options.segments > 0 ? std::to_string(optimal->options.segments) : std::string("auto"))
      << "): ours | paper\n";
  std::snprintf(line, sizeof line, "%9s %17s %17s %17s %17s %7s\n", "\u03c6_f", "optimal mean [s]", "ratio mean",
                "ratio max", "ratio min", "failed");
  out << line;
  for (const auto& a : summary["angles"]) {
    const auto& o = a["optimal"];
    // Ours: T to 1 ms, ratios to 4 significant digits; the paper's as published.
    auto pair = [&](const char* ours, const char* paper_key, std::string (*text)(double)) {
      const std::string ob = o[ours].is_null() ? "-" : text(o[ours].get<double>());
      const std::string pb = o["paper"].is_null() ? "-" : shortest(o["paper"][paper_key].get<double>());
      return ob + " | " + pb;
    };
    std::snprintf(
        line, sizeof line, "%8g %17s %17s %17s %17s %3d/%-3d\n", a["angle_deg"].get<double>(),
        pair("mean_T_s", "optimal_mean_s", time_text).c_str(), pair("ratio_mean", "ratio_mean", ratio_text).c_str(),
        pair("ratio_max", "ratio_max", ratio_text).c_str(), pair("ratio_min", "ratio_min", ratio_text).c_str(),
        o["failed"].get<int>(), o["solved"].get<int>() + o["failed"].get<int>());
    out << line;
  }
}

void print_table4(const nlohmann::json& summary, std::ostream& out) {
  char line[256];
  out << "\nTable 4 (mean computation time per direction): ours | paper ("
      << published_values()["table4_computation_time_per_direction_s"]["cpu"].get<std::string>() << ")\n";
  std::snprintf(line, sizeof line, "%9s %26s %24s\n", "\u03c6_f", "approximate [s]", "optimal [s]");
  out << line;
  for (const auto& a : summary["angles"]) {
    const auto& o = a["optimal"];
    char ap[64], op[64];
    std::snprintf(ap, sizeof ap, "%.3g | %s", o["approx_mean_wall_time_per_direction_s"].get<double>(),
                  o["paper_table4"].is_null() ? "-" : shortest(o["paper_table4"]["approx_s"].get<double>()).c_str());
    std::snprintf(op, sizeof op, "%.3g | %s", o["mean_wall_time_per_direction_s"].get<double>(),
                  o["paper_table4"].is_null() ? "-" : shortest(o["paper_table4"]["optimal_s"].get<double>()).c_str());
    std::snprintf(line, sizeof line, "%8g %26s %24s\n", a["angle_deg"].get<double>(), ap, op);
    out << line;
  }
}

}  // namespace

void print_map_table(const ManeuverMap& map, const OptimalRun* optimal, std::ostream& out) {
  print_approx_table(map, out);
  const nlohmann::json summary = map_summary_json(map, optimal);
  if (optimal) {
    print_optimal_table(summary, *optimal, out);
    print_table4(summary, out);
    out << "(optimal times per direction are wall time in one worker process; " << count_text(optimal->jobs, "job")
        << (optimal->jobs == 1 ? " ran" : " ran at once") << ")\n";
  }
  out << "mean: " << summary["mean_definition"].get<std::string>()
      << "; area-mean: weighted by each direction's share of the sphere.\n";
}

}  // namespace cmgatlas::atlas
