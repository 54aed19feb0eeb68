#include "atlas/stages/agility_figures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "atlas/common.h"
#include "errors/input_error.h"
#include "maneuver/direction_set.h"
#include "mesh/surface_meshes.h"

namespace cmgatlas::atlas {
namespace {

// [lo, hi] of the finite values, widened to a span where they are all equal (a colour range needs one).
ColorRange finite_range(const std::vector<std::vector<double>>& per_panel) {
  ColorRange r{INFINITY, -INFINITY};
  for (const auto& values : per_panel)
    for (double v : values)
      if (std::isfinite(v)) r.lo = std::min(r.lo, v), r.hi = std::max(r.hi, v);
  if (!(r.hi >= r.lo)) return {0.0, 1.0};
  if (r.hi - r.lo < 1e-9 * std::max(1.0, std::abs(r.hi))) r.lo -= 0.5, r.hi += 0.5;
  return r;
}

size_t angle_index(const AgilityData& m, double angle_deg) {
  for (size_t a = 0; a < m.angles_deg.size(); ++a)
    if (std::abs(m.angles_deg[a] - angle_deg) < 1e-9) return a;
  std::string list;
  for (double a : m.angles_deg) list += (list.empty() ? "" : ", ") + shortest(a);
  throw InputError("angles_deg = " + shortest(angle_deg) + ": not an angle of the model (" + list + ")");
}

}  // namespace

std::string reach_text(double v) {
  if (std::abs(v) >= 1.0) return fixed_text(v, 1);
  char b[32];
  std::snprintf(b, sizeof b, "%.3g", v);
  return b;
}

std::vector<render::HeatmapPanel> agility_envelope_panels(const AgilityData& m, const std::vector<EnvelopeRow>& rows) {
  std::vector<std::vector<double>> reach;
  for (const EnvelopeRow& r : rows) reach.push_back(r.reach_deg);
  const ColorRange range = finite_range(reach);
  std::vector<render::HeatmapPanel> out;
  for (const EnvelopeRow& r : rows)
    out.push_back(latlong_heatmap_panel(
        "T = " + shortest(r.T_s) + " s: worst " + reach_text(r.worst_deg) + "°, mean " + reach_text(r.mean_deg) + "°",
        m.latitude_deg, m.longitude_deg, r.reach_deg, range, "largest angle in T [deg]"));
  return out;
}

std::vector<double> default_ratio_angles_deg(const AgilityData& m) {
  std::vector<double> out;
  for (double want : {30.0, 90.0, 180.0}) {
    double best = m.angles_deg.back();
    for (double a : m.angles_deg)
      if (a > 0.0 && std::abs(a - want) < std::abs(best - want)) best = a;
    if (std::find(out.begin(), out.end(), best) == out.end()) out.push_back(best);
  }
  return out;
}

std::vector<render::HeatmapPanel> agility_ratio_panels(const AgilityData& m, const std::vector<double>& angles_deg) {
  if (m.T_eigen_axis_s.empty())
    throw InputError("model: has no eigen-axis table (compute it with cmgatlas agility --kind optimal --eigen-axis)");
  const std::vector<double>& T = m.table(m.kind);
  const size_t D = m.directions.size();
  const std::vector<EigenAxisRatioRow> stats = eigen_axis_ratios(m);
  std::vector<std::vector<double>> ratios;
  std::vector<size_t> rows;
  for (double angle : angles_deg) {
    const size_t a = angle_index(m, angle);
    if (a == 0) throw InputError("angles_deg = 0: no slew to compare (T = 0)");
    std::vector<double> r(D, NAN);
    for (size_t d = 0; d < D; ++d) {
      const size_t c = a * D + d;  // as eigen_axis_ratios counts a cell
      const bool verified = m.eigen_axis_verified[c] && (m.kind != AgilityKind::kOptimal || m.optimal_verified[c]);
      if (verified) r[d] = T[c] / m.T_eigen_axis_s[c];
    }
    ratios.push_back(std::move(r));
    rows.push_back(a - 1);  // eigen_axis_ratios' rows start at the first angle after 0
  }
  const ColorRange range = finite_range(ratios);
  std::vector<render::HeatmapPanel> out;
  for (size_t k = 0; k < ratios.size(); ++k) {
    const EigenAxisRatioRow& s = stats[rows[k]];
    const std::string title = "#gf = " + shortest(s.angle_deg) + "°: mean " + fixed_text(s.mean_ratio, 3) + ", " +
                              fixed_text(s.min_ratio, 3) + " to " + fixed_text(s.max_ratio, 3) + " (" +
                              count_text(s.cells, "cell") + ")";
    out.push_back(latlong_heatmap_panel(
        title, m.latitude_deg, m.longitude_deg, ratios[k], range,
        std::string(m.kind == AgilityKind::kOptimal ? "T#dopt#u" : "T#dapprox#u") + " / T#deigen-axis#u [-]"));
  }
  return out;
}

double default_surface_time_s(const AgilityModel& model) {
  const std::vector<double> times = default_envelope_times_s(model);
  return times[times.size() / 2];
}

SurfaceFigure agility_surface_figure(const AgilityModel& model, double T_s, int level, const Colormap& cmap) {
  if (!(T_s > 0.0) || !std::isfinite(T_s)) throw InputError("T_s = " + shortest(T_s) + ": must be > 0");
  const DirectionSet sphere = make_direction_set("icosphere:" + std::to_string(level));
  std::vector<double> reach;
  for (const Eigen::Vector3d& u : sphere.directions) reach.push_back(model.reach_deg(u, T_s));
  const ColorRange range = finite_range({reach});
  const EnvelopeRow row = agility_envelope(model, {T_s}).front();
  SurfaceFigure f;
  f.meshes.push_back(timemap_mesh("agility", sphere.directions, reach, sphere.triangles, cmap, range, "reach_deg"));
  f.alphas = {1.0f};
  f.spec.colorbar = render::ColorbarSpec{cmap, range, "largest angle [deg]"};
  f.spec.axis_labels = {"x [deg]", "y [deg]", "z [deg]"};
  f.spec.title = "Agility envelope: the largest slew in T = " + shortest(T_s) + " s";
  f.spec.caption = "Worst " + reach_text(row.worst_deg) + "°, area-weighted mean " + reach_text(row.mean_deg) +
                   "° over the model's " + std::to_string(model.data().directions.size()) + " directions";
  return f;
}

}  // namespace cmgatlas::atlas
