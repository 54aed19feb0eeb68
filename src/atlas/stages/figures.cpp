#include "atlas/stages/figures.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "atlas/common.h"
#include "errors/input_error.h"
#include "mesh/array_singular_meshes.h"
#include "mesh/mesh_cgal.h"
#include "mesh/surface_meshes.h"
#include "render/overlay.h"
#include "render/png_writer.h"

namespace cmgatlas::atlas {
namespace {

void make_parent(const std::string& path) {
  const auto parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
}

SurfaceFigure momentum_figure(std::vector<MeshData> meshes, bool translucent_external, const std::string& title,
                              double hw_Nms) {
  SurfaceFigure f;
  f.meshes = std::move(meshes);
  for (const MeshData& m : f.meshes) f.alphas.push_back(translucent_external && m.is_external ? 0.28f : 1.0f);
  f.spec.position_scale = 1.0 / hw_Nms;
  f.spec.axis_labels = {"h_x / h_w", "h_y / h_w", "h_z / h_w"};
  f.spec.title = title;
  return f;
}

// The slice's values of one kind on a latitude x longitude grid (a row per latitude; a pole fills its row; the
// longitude circle closed at 360 deg).
struct LatLongGrid {
  std::vector<double> lats, lons;
  std::vector<std::vector<double>> values;
};

std::vector<double> sorted_unique(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

LatLongGrid latlong_grid(const TimemapSeries& ser, TimemapKind kind) {
  if (ser.latitude_deg.empty())
    throw InputError("heatmap: needs a latlong map with " + std::string(to_string(kind)) + " values");
  LatLongGrid g;
  g.lats = sorted_unique(ser.latitude_deg);
  for (size_t i = 0; i < ser.values.size(); ++i)
    if (std::abs(ser.latitude_deg[i]) < 90) g.lons.push_back(ser.longitude_deg[i]);
  g.lons = sorted_unique(g.lons);
  if (g.lats.size() < 2 || g.lons.size() < 2)
    throw InputError("heatmap: the map's latitude-longitude grid is " + std::to_string(g.lats.size()) + " x " +
                     std::to_string(g.lons.size()) + "; a heat map needs at least 2 x 2 (a finer grid)");
  g.values.assign(g.lats.size(), std::vector<double>(g.lons.size(), NAN));
  for (size_t i = 0; i < ser.values.size(); ++i) {
    const size_t row = std::lower_bound(g.lats.begin(), g.lats.end(), ser.latitude_deg[i]) - g.lats.begin();
    if (std::abs(ser.latitude_deg[i]) >= 90)
      std::fill(g.values[row].begin(), g.values[row].end(), ser.values[i]);
    else
      g.values[row][std::lower_bound(g.lons.begin(), g.lons.end(), ser.longitude_deg[i]) - g.lons.begin()] =
          ser.values[i];
  }
  if (std::abs(g.lons.back() + (g.lons[1] - g.lons[0]) - 360.0) < 1e-9) {  // close the circle
    g.lons.push_back(360.0);
    for (auto& row : g.values) row.push_back(row.front());
  }
  return g;
}

// The figure's spec in `style`, its layers pointing into f.meshes; adds the triangles drawn to `triangles`.
render::FigureSpec styled_spec(SurfaceFigure& f, const FigureStyle& style, size_t& triangles) {
  render::FigureSpec spec = f.spec;
  spec.width_px = style.width_px, spec.height_px = style.height_px, spec.dpi = style.dpi, spec.font_pt = style.font_pt;
  spec.view = style.view, spec.perspective = style.perspective;
  if (!style.title.empty()) spec.title = style.title == "none" ? "" : style.title;
  if (!style.caption.empty()) spec.caption = style.caption;
  spec.layers.clear();
  for (size_t i = 0; i < f.meshes.size(); ++i) {
    spec.layers.push_back({&f.meshes[i], f.alphas[i]});
    triangles += f.meshes[i].faces.size();
  }
  return spec;
}

}  // namespace

SurfaceFigure envelope_figure(double hw_Nms, int level) {
  return momentum_figure({envelope_mesh(hw_Nms, level)}, false, "Momentum envelope (Table 1)", hw_Nms);
}

SurfaceFigure singular_figure(double hw_Nms, int level) {
  // The external singular parts are the envelope itself: drawn semi-transparent, they show the internal ones.
  SurfaceFigure f = momentum_figure(singular_meshes(hw_Nms, 1 << level), true, "Singular surfaces (Fig. 2)", hw_Nms);
  // The roof's analytic surfaces are coloured by part, not by class (many of its singular states are degenerate).
  f.spec.key = {{"external: the envelope", kSingularBlue}, {"internal", kSingularOrange}};
  return f;
}

SurfaceFigure envelope_figure(const CmgArray& array, const std::string& label, double hw_Nms, int level) {
  const EnvelopeRadiusFn radius = [&](const Eigen::Vector3d& u) { return array.envelope_radius(u, hw_Nms); };
  return momentum_figure({envelope_mesh(radius, level)}, false, "Momentum envelope: " + label, hw_Nms);
}

SurfaceFigure singular_figure(const CmgArray& array, const std::string& label, double hw_Nms, int level) {
  std::vector<MeshData> meshes = array_singular_meshes(array, hw_Nms, level);
  // Per-vertex alpha: the hyperbolic states (blue) faint, so that the elliptic ones (orange) inside the envelope,
  // which null motion cannot leave, stand out.
  for (MeshData& m : meshes)
    for (const PointArray& a : m.arrays)
      if (a.name == "singular_class")
        for (size_t v = 0; v < a.values.size(); ++v)
          if (a.values[v] < 0.0) m.colors[v][3] = 90;
  // The key: one swatch per class the surfaces have, in the colours array_singular_meshes gives them.
  bool has[3] = {false, false, false};  // elliptic, hyperbolic, degenerate
  std::array<std::uint8_t, 4> colour[3] = {};
  for (const MeshData& m : meshes)
    for (const PointArray& a : m.arrays)
      if (a.name == "singular_class")
        for (size_t v = 0; v < a.values.size(); ++v) {
          const int k = a.values[v] > 0.0 ? 0 : a.values[v] < 0.0 ? 1 : 2;
          has[k] = true, colour[k] = m.colors[v], colour[k][3] = 255;
        }
  SurfaceFigure f = momentum_figure(std::move(meshes), true, "Singular surfaces: " + label, hw_Nms);
  const char* names[3] = {"elliptic", "hyperbolic", "degenerate"};
  for (int k = 0; k < 3; ++k)
    if (has[k]) f.spec.key.push_back({names[k], colour[k]});
  return f;
}

SurfaceFigure envelope_figure(const ArrayConfig& array, double hw_Nms, int level) {
  const CmgArray a = to_cmg_array(array);
  return a.has_paper_values() ? envelope_figure(hw_Nms, level) : envelope_figure(a, array_label(array), hw_Nms, level);
}

SurfaceFigure singular_figure(const ArrayConfig& array, double hw_Nms, int level) {
  const CmgArray a = to_cmg_array(array);
  return a.has_paper_values() ? singular_figure(hw_Nms, level) : singular_figure(a, array_label(array), hw_Nms, level);
}

namespace {

// A small octahedron at each point, of `rgb`: the directions a surface was solved at, drawn on it, or a path.
MeshData point_markers(const std::vector<Eigen::Vector3d>& points, double size,
                       std::array<std::uint8_t, 4> rgb = {45, 45, 45, 255}) {
  MeshData m;
  m.name = "solves";
  m.kind = "markers";
  const Eigen::Vector3d axes[6] = {Eigen::Vector3d::UnitX(),  -Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(),
                                   -Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(),  -Eigen::Vector3d::UnitZ()};
  const int faces[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (const Eigen::Vector3d& p : points) {
    const int base = static_cast<int>(m.positions.size());
    for (const Eigen::Vector3d& a : axes) m.positions.push_back(p + size * a), m.normals.push_back(a);
    for (const auto& f : faces) m.faces.push_back({base + f[0], base + f[1], base + f[2]});
  }
  m.colors.assign(m.positions.size(), rgb);
  return m;
}

}  // namespace

SurfaceFigure timemap_figure(const TimemapSlice& sl, TimemapKind kind, const Colormap& cmap,
                             const SurfaceSampling* sampling, const ColorRange* given) {
  const TimemapSeries& ser = timemap_series(sl, kind);
  const ColorRange range = given ? *given : timemap_range(sl, kind);
  const TimemapKindText text = timemap_kind_text(kind, sl);
  const std::string name(to_string(kind));
  SurfaceFigure f;
  if (sampling) {
    TimemapSurface surface = timemap_surface(sl, kind, cmap, range, *sampling);
    double extent = 0.0;
    for (const Eigen::Vector3d& p : surface.mesh.positions) extent = std::max(extent, p.norm());
    f.meshes.push_back(std::move(surface.mesh));
    if (!surface.solves.empty()) f.meshes.push_back(point_markers(surface.solves, 0.012 * extent));
    f.spec.caption = surface.note;
  } else {
    if (ser.directions.size() < 4)  // timemap_surface checks its own
      throw InputError("kind = " + name + ": the map has no " + name + " values at " + shortest(sl.angle_deg) + " deg");
    f.meshes.push_back(timemap_mesh("timemap", ser.directions, ser.values, unit_sphere_triangulation(ser.directions),
                                    cmap, range, text.value_name));
  }
  f.alphas.assign(f.meshes.size(), 1.0f);
  // The overlay's font has the subscript letters (U+2090...) but no markup: T_opt / T_approx typeset in them.
  f.spec.colorbar = render::ColorbarSpec{cmap, range, text.colorbar};
  f.spec.axis_labels = {"x", "y", "z"};
  f.spec.title = text.title + ", φ_f = " + shortest(sl.angle_deg) + "°";
  return f;
}

CompositeLayout composite_layout(const render::PrintSize& size, int wide_cols) {
  CompositeLayout l{1, size};
  if (size.width_mm >= 150.0) {
    l.cols = wide_cols;
    l.panel.width_mm = size.width_mm / wide_cols;
    l.panel.height_mm = 0.75 * l.panel.width_mm;
  }
  return l;
}

std::vector<SurfaceFigure> fig7_panels(const TimemapSlice& sl, const Colormap& cmap, const SurfaceSampling* sampling,
                                       bool short_titles) {
  std::vector<SurfaceFigure> out;
  const std::string angle = shortest(sl.angle_deg) + "°";
  for (TimemapKind kind : kTimemapKinds) {
    out.push_back(timemap_figure(sl, kind, cmap, sampling));
    if (short_titles) out.back().spec.title = timemap_kind_text(kind, sl).short_title + ", " + angle;
  }
  return out;
}

namespace {

// One kind of a latlong slice as a heat map; `title(what, angle)` from the kind's name ("Optimal T") and the angle.
render::HeatmapPanel heatmap_panel(const TimemapSlice& sl, TimemapKind kind,
                                   const std::function<std::string(const std::string&, const std::string&)>& title) {
  const LatLongGrid g = latlong_grid(timemap_series(sl, kind), kind);
  const TimemapKindText text = timemap_kind_text(kind, sl);
  return {title(text.heatmap_what, shortest(sl.angle_deg) + "°"),
          g.lats,
          g.lons,
          g.values,
          Colormap::by_name("viridis"),
          timemap_range(sl, kind),
          text.plplot_label};
}

}  // namespace

render::HeatmapPanel latlong_heatmap_panel(const std::string& title, const std::vector<double>& latitude_deg,
                                           const std::vector<double>& longitude_deg, const std::vector<double>& values,
                                           const ColorRange& range, const std::string& value_label) {
  TimemapSeries ser;
  ser.latitude_deg = latitude_deg, ser.longitude_deg = longitude_deg, ser.values = values;
  ser.directions.resize(values.size());  // latlong_grid reads the angles only
  const LatLongGrid g = latlong_grid(ser, TimemapKind::kApprox);
  return {title, g.lats, g.lons, g.values, Colormap::by_name("viridis"), range, value_label};
}

std::vector<render::HeatmapPanel> law_heatmap_panels(const TimemapSlice& slice) {
  std::vector<render::HeatmapPanel> out;
  const ColorRange range = timemap_range(slice, TimemapKind::kSettleRatio);
  for (const LawSeries& law : slice.laws) {
    TimemapSlice one = slice;
    one.law = law.law, one.settle_ratio = law.settle_ratio;
    out.push_back(heatmap_panel(one, TimemapKind::kSettleRatio,
                                [](const std::string& what, const std::string& angle) { return what + ", " + angle; }));
    out.back().range = range;
  }
  return out;
}

SurfaceFigure law_path_figure(const ArrayConfig& array, double hw, int level, const ClosedLoopPath& path) {
  SurfaceFigure f = singular_figure(array, hw, level);
  for (float& a : f.alphas) a = std::min(a, 0.15f);                // faint: the path inside shows through
  const std::vector<Eigen::Vector3d>& points = path.momentum_Nms;  // [N*m*s], as the surfaces (drawn in hw)
  f.meshes.push_back(point_markers(points, 0.04 * hw, {200, 0, 0, 255}));
  f.alphas.push_back(1.0f);
  if (!points.empty()) {
    f.meshes.push_back(point_markers({points.front(), points.back()}, 0.08 * hw, {20, 20, 20, 255}));
    f.alphas.push_back(1.0f);
  }
  const Eigen::Vector3d& u = path.axis;
  f.spec.title = "Law " + std::string(to_string(path.law)) + ": momentum path, axis (" + fixed_text(u.x(), 2) + ", " +
                 fixed_text(u.y(), 2) + ", " + fixed_text(u.z(), 2) + "), φ_f = " + shortest(path.angle_deg) + "°";
  return f;
}

std::vector<render::HeatmapPanel> heatmap_panels(const TimemapSlice& sl, bool short_titles) {
  std::vector<render::HeatmapPanel> out;
  for (TimemapKind kind : kTimemapKinds)
    out.push_back(heatmap_panel(sl, kind, [short_titles](const std::string& what, const std::string& angle) {
      return short_titles ? what + ", " + angle : what + ", #gf#df#u = " + angle;
    }));
  return out;
}

DrawnFigure draw_composite(render::FigureRenderer& renderer, std::vector<SurfaceFigure> panels, int cols,
                           const FigureStyle& panel, const std::string& path, bool with_pdf) {
  std::vector<render::FigureSpec> specs;
  DrawnFigure d{0, ""};
  int height = 0;  // every panel as tall as the tallest one's text needs
  for (SurfaceFigure& f : panels) {
    specs.push_back(styled_spec(f, panel, d.triangles));
    d.title += (d.title.empty() ? "" : " | ") + specs.back().title;
    height = std::max(height, render::overlay_layout(specs.back()).height_px);
  }
  for (render::FigureSpec& s : specs) s.height_px = height;
  d.panel_height_px = height;
  make_parent(path);
  const bool pdf = std::filesystem::path(path).extension() == ".pdf";
  if (pdf || with_pdf) renderer.render_pdf(specs, cols, pdf ? path : pdf_twin(path));
  if (!pdf) {
    std::vector<render::Image> images;
    for (const render::FigureSpec& s : specs) images.push_back(renderer.render(s));
    render::write_png(path, render::compose(images, cols), panel.dpi);
  }
  return d;
}

FigureStyle figure_style(const render::PrintSize& size) {
  FigureStyle s;
  s.width_px = size.width_px(), s.height_px = size.height_px(), s.dpi = size.dpi, s.font_pt = size.font_pt;
  return s;
}

DrawnFigure draw_surface_figure(render::FigureRenderer& renderer, SurfaceFigure f, const FigureStyle& style,
                                const std::string& path, bool with_pdf) {
  DrawnFigure d{0, ""};
  const render::FigureSpec spec = styled_spec(f, style, d.triangles);
  d.title = spec.title;
  d.panel_height_px = render::overlay_layout(spec).height_px;
  make_parent(path);
  const bool pdf = std::filesystem::path(path).extension() == ".pdf";
  if (pdf || with_pdf) renderer.render_pdf(spec, pdf ? path : pdf_twin(path));
  if (!pdf) render::write_png(path, renderer.render(spec), spec.dpi);
  return d;
}

render::FigureSpec figure_spec(SurfaceFigure& f, const FigureStyle& style) {
  size_t triangles = 0;
  return styled_spec(f, style, triangles);
}

std::string pdf_twin(const std::string& path) { return std::filesystem::path(path).replace_extension(".pdf").string(); }

bool is_paper_control_scenario(const Scenario& s) {
  const Scenario p = builtin_scenario("table5");
  const SpacecraftConfig &c = s.spacecraft, &pc = p.spacecraft;
  const ControlConfig &k = s.control, &pk = p.control;
  return to_cmg_array(s.array).has_paper_values() && c.J_kgm2 == pc.J_kgm2 && c.hw_Nms == pc.hw_Nms &&
         c.gimbal_rate_max_rad_s == pc.gimbal_rate_max_rad_s &&
         c.gimbal_accel_max_rad_s2 == pc.gimbal_accel_max_rad_s2 && c.theta0_deg == pc.theta0_deg &&
         s.maneuver.axis == p.maneuver.axis && s.maneuver.angle_deg == p.maneuver.angle_deg &&
         s.maneuver.mode == p.maneuver.mode && k.kp_Nm == pk.kp_Nm && k.kd_Nms_rad == pk.kd_Nms_rad &&
         k.J_actual_offset_kgm2 == pk.J_actual_offset_kgm2 && k.epsilon == pk.epsilon && k.reference == pk.reference;
}

namespace {

// A figure's title: `what`, with the paper's figure number when it draws the paper's scenario; "" when not shown.
std::string title_text(const PlotStyle& t, const std::string& what, const std::string& paper_figure) {
  if (!t.shown) return "";
  return t.paper && !paper_figure.empty() ? what + " (" + paper_figure + ")" : what;
}

// θ̇_i, θ with a dot above (U+0307) and subscript i (1-based), in PLplot's text.
std::string gimbal_rate_symbol(size_t i) { return "θ\u0307#d" + std::to_string(i + 1) + "#u"; }

}  // namespace

render::PlotPage fig9_page(const render::PlotPage& page, size_t gimbals) {
  // The page's height for every two gimbals (four: twice it), so that each panel has some 8 ems of 8 pt text.
  render::PlotPage tall = page;
  tall.height_in *= std::max(1.0, static_cast<double>(gimbals) / 2.0);
  return tall;
}

render::PlotLayout plot_fig9(const TrajectoryTable& a, const TrajectoryTable& m, const render::PlotPage& page,
                             const std::string& path, const PlotStyle& style) {
  auto rates = [](const TrajectoryTable& t, size_t i) {
    std::vector<double> v;
    for (const GimbalVector& r : t.rate_rad_s) v.push_back(r[static_cast<Eigen::Index>(i)]);
    return v;
  };
  const size_t n = a.rate_rad_s.empty() ? 0 : static_cast<size_t>(a.rate_rad_s.front().size());
  std::vector<render::LinePanel> panels;
  for (size_t i = 0; i < n; ++i)  // modified first: blue solid; approximate vermillion dashed
    panels.push_back({gimbal_rate_symbol(i) + " [rad/s]",
                      {{"modified", m.t_s, rates(m, i), false}, {"approximate", a.t_s, rates(a, i), true}}});
  const render::PlotPage tall = fig9_page(page, n);
  make_parent(path);
  render::PlotOptions options;
  options.draw_legend = style.draw_legend;
  options.title = title_text(style, "Gimbal rates, approximate and modified", "Fig. 9");
  return render::plot_line_panels(path, tall, options, "t [s]", panels);
}

const std::vector<std::string>& fig10_panels() {
  static const std::vector<std::string> k = {"error", "det", "rates", "omega"};
  return k;
}

void validate_fig10_panel(const std::string& panel) {
  const std::vector<std::string>& known = fig10_panels();
  if (std::find(known.begin(), known.end(), panel) == known.end())
    throw InputError("panel = " + panel + ": must be error, det, rates or omega");
}

render::PlotLayout plot_fig10(const std::vector<ControlSample>& samples, const std::string& panel,
                              const render::PlotPage& page, const std::string& path, const PlotStyle& style) {
  validate_fig10_panel(panel);
  std::vector<double> t;
  for (const ControlSample& c : samples) t.push_back(c.t_s);
  auto column = [&](auto get) {
    std::vector<double> v;
    for (const ControlSample& c : samples) v.push_back(get(c));
    return v;
  };
  // A single curve has no legend: its axis label names it.
  std::vector<render::PlotSeries> series;
  std::string y_label, what, figure;
  if (panel == "error") {
    series = {{"", t, column([](const ControlSample& c) { return c.error_deg; })}};
    y_label = "attitude error [deg]", what = "Tracking error", figure = "Fig. 10 c";
  } else if (panel == "det") {
    series = {{"", t, column([](const ControlSample& c) { return c.det_AAT; })}};
    y_label = "det(AA#uT#d) [-]", what = "Singularity measure", figure = "Fig. 10 d";
  } else if (panel == "rates") {  // one curve per CMG
    const size_t cmgs = samples.empty() ? 0 : static_cast<size_t>(samples.front().rate_rad_s.size());
    for (size_t i = 0; i < cmgs; ++i)
      series.push_back({gimbal_rate_symbol(i), t,
                        column([i](const ControlSample& c) { return c.rate_rad_s[static_cast<Eigen::Index>(i)]; })});
    y_label = "gimbal rate [rad/s]", what = "Applied gimbal rates", figure = "Fig. 10 a";
  } else {  // omega
    for (int i = 0; i < 3; ++i) {
      const std::string n = std::to_string(i + 1);
      series.push_back({"#gw#d" + n + "#u", t, column([i](const ControlSample& c) { return c.omega_rad_s[i]; })});
      series.push_back(
          {"#gw#d" + n + ",ref#u", t, column([i](const ControlSample& c) { return c.omega_ref_rad_s[i]; }), true});
    }
    y_label = "body rate [rad/s]", what = "Body rates and reference", figure = "Fig. 10 b";
  }
  make_parent(path);
  render::PlotOptions options;
  options.draw_legend = style.draw_legend;
  options.title = title_text(style, what, figure);
  return render::plot_lines(path, page, options, "t [s]", y_label, series);
}

void plot_timemap_heatmap(const TimemapSlice& sl, TimemapKind kind, const render::PlotPage& page,
                          const std::string& path, const PlotStyle& style) {
  render::HeatmapPanel panel = heatmap_panel(sl, kind, [](const std::string& what, const std::string& angle) {
    return what + " over rotation axes, #gf#df#u = " + angle;
  });
  if (!style.shown) panel.title.clear();
  make_parent(path);
  render::plot_heatmaps(path, page, {panel}, 1);
}

void validate_histogram_bins(int bins) {
  if (bins < 2 || bins > 500) throw InputError("bins = " + std::to_string(bins) + ": must be in [2, 500]");
}

void plot_ratio_histogram(const TimemapSlice& sl, int bins, const render::PlotPage& page, const std::string& path,
                          const PlotStyle& style) {
  if (sl.ratio.values.empty()) throw InputError("histogram: the map has no optimal ratios (a map with --optimal)");
  validate_histogram_bins(bins);
  const ColorRange range = timemap_range(sl, TimemapKind::kRatio);
  make_parent(path);
  render::plot_histogram(
      path, page, title_text(style, "Optimal / approximate time, #gf#df#u = " + shortest(sl.angle_deg) + "°", ""),
      "T#dopt#u / T#dapprox#u [-]", sl.ratio.values, range.lo, range.hi, bins);
}

}  // namespace cmgatlas::atlas
