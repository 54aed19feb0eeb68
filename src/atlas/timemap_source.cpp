#include "atlas/timemap_source.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "atlas/support.h"
#include "atlas/map_table.h"
#include "cmg/input_error.h"
#include "maneuver/maneuver_map.h"

namespace cmgatlas::atlas {
namespace {

void push(TimemapSeries& s, const Eigen::Vector3d& direction, double v, std::optional<double> latitude_deg,
          std::optional<double> longitude_deg) {
  s.directions.push_back(direction);
  s.values.push_back(v);
  if (latitude_deg) {
    s.latitude_deg.push_back(*latitude_deg);
    s.longitude_deg.push_back(*longitude_deg);
  }
}

void push(TimemapSeries& s, const MapTableRow& row, double v) {
  push(s, row.axis, v, row.latitude_deg, row.longitude_deg);
}

}  // namespace

std::vector<TimemapSlice> read_timemap_slices(const std::filesystem::path& dir) {
  const MapTable table = read_map_table(dir.string(), "--map");
  std::map<double, TimemapSlice> slices;
  for (const MapTableRow& row : table.rows) {
    TimemapSlice& s = slices[row.angle_deg];
    s.angle_deg = row.angle_deg;
    if (row.entry.estimate.status != EstimateStatus::kOk) {
      ++s.failed;
      continue;
    }
    push(s.approx, row, row.entry.estimate.T_s);
    if (row.optimal && row.optimal->status == OptimalStatus::kOk) {
      push(s.optimal, row, row.optimal->T_s);
      push(s.ratio, row, row.optimal->ratio);
    }
  }
  std::vector<TimemapSlice> out;
  for (auto& [a, s] : slices) out.push_back(std::move(s));
  return out;
}

std::vector<TimemapSlice> compute_timemap_slices(const Scenario& s) {
  MapOptions mo;
  mo.with_attitude_error = false;
  const ManeuverMap map =
      maneuver_time_map(to_spacecraft(s.spacecraft), make_direction_set(s.map.grid, "map.grid"), s.map.angles_deg, mo);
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
      const bool latlong = !set.latitude_deg.empty();
      push(sl.approx, set.directions[d], e.T_s, latlong ? std::optional(set.latitude_deg[d]) : std::nullopt,
           latlong ? std::optional(set.longitude_deg[d]) : std::nullopt);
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
  if (kind == "ratio")
    cover(sl.ratio);
  else
    cover(sl.approx), cover(sl.optimal);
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

}  // namespace cmgatlas::atlas
