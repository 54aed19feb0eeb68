#include "app/timemap_source.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "app/cli_support.h"
#include "cmg/input_error.h"
#include "maneuver/maneuver_map.h"

namespace cmgatlas::app {
namespace {

void push(TimemapSeries& s, const Eigen::Vector3d& d, double v, const std::string& lat, const std::string& lon) {
  s.directions.push_back(d);
  s.values.push_back(v);
  if (!lat.empty()) {
    s.latitude_deg.push_back(std::stod(lat));
    s.longitude_deg.push_back(std::stod(lon));
  }
}

}  // namespace

std::vector<TimemapSlice> read_timemap_slices(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "map.csv";
  std::ifstream in(path);
  if (!in) throw InputError("--map = " + dir.string() + ": no map.csv there (write one with cmgatlas map --out DIR)");
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split_csv_line(line);
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < header.size(); ++i) col[header[i]] = i;
  for (const char* k : {"axis_x", "axis_y", "axis_z", "angle_deg", "status", "T_s", "latitude_deg", "longitude_deg"})
    if (!col.count(k)) throw InputError("--map = " + path.string() + ": column " + k + " is missing");
  std::map<double, TimemapSlice> slices;
  int row = 1;
  while (std::getline(in, line)) {
    ++row;
    const std::vector<std::string> f = split_csv_line(line);
    if (f.size() != header.size())
      throw InputError("--map = " + path.string() + ": row " + std::to_string(row) + " has " + std::to_string(f.size()) +
                       " fields, expected " + std::to_string(header.size()));
    try {
      const double angle = std::stod(f[col["angle_deg"]]);
      TimemapSlice& s = slices[angle];
      s.angle_deg = angle;
      if (f[col["status"]] != "ok") {
        ++s.failed;
        continue;
      }
      const Eigen::Vector3d d(std::stod(f[col["axis_x"]]), std::stod(f[col["axis_y"]]), std::stod(f[col["axis_z"]]));
      const std::string& lat = f[col["latitude_deg"]];
      const std::string& lon = f[col["longitude_deg"]];
      push(s.approx, d, std::stod(f[col["T_s"]]), lat, lon);
      if (col.count("optimal_status") && f[col["optimal_status"]] == "ok") {
        push(s.optimal, d, std::stod(f[col["optimal_T_s"]]), lat, lon);
        push(s.ratio, d, std::stod(f[col["optimal_ratio"]]), lat, lon);
      }
    } catch (const std::logic_error&) {
      throw InputError("--map = " + path.string() + ": row " + std::to_string(row) + " has a malformed number");
    }
  }
  std::vector<TimemapSlice> out;
  for (auto& [a, s] : slices) out.push_back(std::move(s));
  if (out.empty()) throw InputError("--map = " + path.string() + ": the map has no rows");
  return out;
}

std::vector<TimemapSlice> compute_timemap_slices(const Scenario& s) {
  MapOptions mo;
  mo.with_attitude_error = false;
  const ManeuverMap map = maneuver_time_map(to_spacecraft(s.spacecraft), make_direction_set(s.map.grid, "map.grid"),
                                            s.map.angles_deg, mo);
  std::vector<TimemapSlice> out;
  const DirectionSet& set = map.directions;
  for (size_t a = 0; a < map.angles_deg.size(); ++a) {
    TimemapSlice sl;
    sl.angle_deg = map.angles_deg[a];
    for (size_t d = 0; d < set.directions.size(); ++d) {
      const ManeuverEstimate& e = map.at(a, d).estimate;
      if (e.status != EstimateStatus::kOk) {
        ++sl.failed;
        continue;
      }
      sl.approx.directions.push_back(set.directions[d]);
      sl.approx.values.push_back(e.T_s);
      if (!set.latitude_deg.empty()) {
        sl.approx.latitude_deg.push_back(set.latitude_deg[d]);
        sl.approx.longitude_deg.push_back(set.longitude_deg[d]);
      }
    }
    out.push_back(std::move(sl));
  }
  return out;
}

const TimemapSlice& select_slice(const std::vector<TimemapSlice>& slices, std::optional<double> angle_deg) {
  if (!angle_deg) return slices.front();
  for (const TimemapSlice& s : slices)
    if (std::abs(s.angle_deg - *angle_deg) < 1e-9) return s;
  throw InputError("--angle-deg = " + shortest(*angle_deg) + ": the map has no such angle");
}

ColorRange timemap_range(const TimemapSlice& sl, const std::string& kind) {
  ColorRange r{INFINITY, -INFINITY};
  auto cover = [&](const TimemapSeries& s) {
    for (double v : s.values) r.lo = std::min(r.lo, v), r.hi = std::max(r.hi, v);
  };
  if (kind == "ratio") cover(sl.ratio);
  else cover(sl.approx), cover(sl.optimal);
  if (!(r.hi >= r.lo)) r = {0.0, 1.0};
  return r;
}

std::string latlong_grid_csv(const TimemapSeries& s) {
  std::map<double, std::map<double, double>> grid;
  std::vector<double> lons;
  for (size_t i = 0; i < s.values.size(); ++i) {
    grid[s.latitude_deg[i]][s.longitude_deg[i]] = s.values[i];
    if (std::abs(s.latitude_deg[i]) < 90.0) lons.push_back(s.longitude_deg[i]);
  }
  std::sort(lons.begin(), lons.end());
  lons.erase(std::unique(lons.begin(), lons.end()), lons.end());
  std::ostringstream o;
  o << std::setprecision(17) << "latitude_deg\\longitude_deg";
  for (double l : lons) o << "," << l;
  o << "\n";
  for (const auto& [lat, row] : grid) {
    o << lat;
    for (double l : lons) {
      const auto it = std::abs(lat) >= 90.0 ? row.begin() : row.find(l);
      o << ",";
      if (it != row.end()) o << it->second;
    }
    o << "\n";
  }
  return o.str();
}

}  // namespace cmgatlas::app
