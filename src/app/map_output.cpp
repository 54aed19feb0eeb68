#include "app/map_output.h"

#include <charconv>
#include <cstdio>
#include <numbers>

#include "app/cli_support.h"

namespace cmgatlas::app {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string num(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

std::string sampling_note(const ManeuverMap& map) {
  const DirectionSet& d = map.directions;
  return std::to_string(d.directions.size()) + " directions, " + std::to_string(d.total_cells()) + " cells";
}

}  // namespace

std::string map_csv(const ManeuverMap& map) {
  const DirectionSet& set = map.directions;
  const bool latlong = set.kind == DirectionSet::Kind::kLatLong;
  std::string s =
      "direction_index,axis_x,axis_y,axis_z,latitude_deg,longitude_deg,cells,area_weight,angle_deg,mode,status,T_s,"
      "T_gimbal_s,T_c_s,omega_c_rad_s,h_mag_Nms,h_env_Nms,envelope_type,theta_c1_rad,theta_c2_rad,theta_c3_rad,"
      "theta_c4_rad,gimbal_travel_rad,final_attitude_error_deg,T_paper_mode_s,evaluations,wall_time_s\n";
  for (size_t a = 0; a < map.angles_deg.size(); ++a) {
    for (size_t d = 0; d < set.directions.size(); ++d) {
      const MapEntry& m = map.at(a, d);
      const ManeuverEstimate& e = m.estimate;
      const bool ok = e.status == EstimateStatus::kOk;
      const Eigen::Vector3d& ax = set.directions[d];
      s += std::to_string(d) + "," + num(ax[0]) + "," + num(ax[1]) + "," + num(ax[2]) + ",";
      s += (latlong ? num(set.latitude_deg[d]) + "," + num(set.longitude_deg[d]) : std::string(",")) + ",";
      s += std::to_string(set.cells[d]) + "," + num(set.area_weights[d]) + "," + num(map.angles_deg[a]) + ",";
      s += std::string(to_string(map.mode)) + "," + std::string(to_string(e.status)) + ",";
      if (ok) {
        for (double v : {e.T_s, e.T_gimbal_s, e.T_c_s, e.omega_c_rad_s, e.h_mag_Nms}) s += num(v) + ",";
      } else {
        s += ",,,,,";
      }
      s += num(e.h_env_Nms) + "," + std::string(to_string(e.envelope_type)) + ",";
      if (ok) {
        for (int i = 0; i < 4; ++i) s += num(e.theta_c_rad[i]) + ",";
        s += num(e.gimbal_travel_rad) + ",";
      } else {
        s += ",,,,,";
      }
      s += (m.final_attitude_error_rad ? num(*m.final_attitude_error_rad * kRadToDeg) : std::string()) + ",";
      s += (e.T_paper_mode_s ? num(*e.T_paper_mode_s) : std::string()) + ",";
      s += std::to_string(e.evaluations) + "," + num(m.wall_time_s) + "\n";
    }
  }
  return s;
}

nlohmann::json map_summary_json(const ManeuverMap& map) {
  nlohmann::json angles = nlohmann::json::array();
  for (size_t a = 0; a < map.statistics.size(); ++a) {
    const AngleStatistics& st = map.statistics[a];
    const std::optional<double> paper = paper_approx_mean_s(st.angle_deg);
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
  }
  return {{"angles", angles},
          {"grid", map.directions.spec},
          {"mode", std::string(to_string(map.mode))},
          {"threads", map.threads},
          {"mean_definition", map.directions.kind == DirectionSet::Kind::kLatLong
                                  ? "grid mean over latitude-longitude cells (each pole counts once per cell)"
                                  : "plain mean over directions"}};
}

void print_map_table(const ManeuverMap& map, std::ostream& out) {
  char line[256];
  out << "Table 3 (approximate method, " << to_string(map.mode) << " mode), grid " << map.directions.spec << ": "
      << sampling_note(map) << ", " << map.threads << " threads\n";
  std::snprintf(line, sizeof line, "%8s %9s %9s %8s %11s %8s %8s %6s %8s\n", "phi_f", "mean", "paper", "diff",
                "area-mean", "min", "max", "failed", "wall");
  out << line;
  std::snprintf(line, sizeof line, "%8s %9s %9s %8s %11s %8s %8s %6s %8s\n", "[deg]", "[s]", "[s]", "", "[s]", "[s]",
                "[s]", "", "[s]");
  out << line;
  for (const AngleStatistics& st : map.statistics) {
    const std::optional<double> paper = paper_approx_mean_s(st.angle_deg);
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
  out << "mean: " << map_summary_json(map)["mean_definition"].get<std::string>()
      << "; area-mean: weighted by each direction's share of the sphere.\n";
}

}  // namespace cmgatlas::app
