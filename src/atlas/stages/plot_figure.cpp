#include "atlas/stages/plot_figure.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include "atlas/stages/agility_figures.h"
#include "atlas/stages/modification.h"
#include "atlas/stages/simulation.h"
#include "atlas/stages/timemap_surface.h"
#include "errors/input_error.h"
#include "render/plot2d.h"

namespace cmgatlas::atlas {
namespace {

bool is_page_side(double side_in) { return side_in >= 1 && side_in <= 40; }

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

void validate_raster(const render::PlotPage& page) {
  render::validate_raster(std::lround(page.width_in * page.dpi), std::lround(page.height_in * page.dpi));
}

render::PlotPage request_page(const PlotRequest& q) {
  render::PlotPage page = render::plot_page(q.print);
  if (q.size_in) page.width_in = (*q.size_in)[0], page.height_in = (*q.size_in)[1];
  return page;
}

// A table of a user's folder; a missing file names the command that makes it.
template <class Reader>
auto read_table(const std::filesystem::path& path, const std::string& how_to_make, Reader read) {
  if (!std::filesystem::exists(path)) throw InputError(path.string() + ": not found (" + how_to_make + ")");
  return read(path);
}

void plot_folder_figure(const PlotRequest& q, const render::PlotPage& page, const PlotStyle& style) {
  if (q.figure == PlotFigure::kFig9) {
    const std::string how = "run cmgatlas modify --out " + q.dir.string();
    const TrajectoryTable a = read_table(q.dir / "approximate.csv", how, read_trajectory_csv);
    const TrajectoryTable m = read_table(q.dir / "modified.csv", how, read_trajectory_csv);
    plot_fig9(a, m, page, q.out, style);
  } else {
    const std::vector<ControlSample> c =
        read_table(q.dir / "simulation.csv", "run cmgatlas simulate --out " + q.dir.string(), read_simulation_csv);
    plot_fig10(c, q.panel, page, q.out, style);
  }
}

void plot_map_figure(const PlotRequest& q, const render::PlotPage& page, const PlotStyle& style) {
  std::vector<TimemapSlice> slices = timemap_slices_from(q.scenario, q.map_dir, q.progress);
  if (q.kind == TimemapKind::kSettleRatio) slices = select_law(std::move(slices), q.law, "law");
  const TimemapSlice& sl = select_slice(slices, q.angle_deg);
  if (q.figure == PlotFigure::kHistogram)
    plot_ratio_histogram(sl, q.bins, page, q.out, style);
  else
    plot_timemap_heatmap(sl, q.kind, page, q.out, style);
}

bool is_agility(PlotFigure f) { return f == PlotFigure::kAgility || f == PlotFigure::kAgilityRatio; }

// An agility figure's panels: one page each, `cols` to a row (composite_layout, two wide), or each of size_in.
struct AgilityPages {
  render::PlotPage panel;
  int cols = 1;
};

AgilityPages agility_pages(const PlotRequest& q) {
  const CompositeLayout layout = composite_layout(q.print, 2);
  AgilityPages p{render::plot_page(layout.panel), layout.cols};
  if (q.size_in) p.panel.width_in = (*q.size_in)[0], p.panel.height_in = (*q.size_in)[1];
  return p;
}

void validate_agility(const PlotRequest& q) {
  if (q.model.empty()) throw InputError("model: required (a `cmgatlas agility --out` file)");
  for (double T : q.times_s)
    if (!(T > 0.0) || !std::isfinite(T)) throw InputError("T_s = " + number(T) + ": must be > 0");
  const std::vector<double>& panels = q.figure == PlotFigure::kAgility ? q.times_s : q.angles_deg;
  if (panels.size() > kMaxAgilityPanels)
    throw InputError(std::string(q.figure == PlotFigure::kAgility ? "T_s" : "angles_deg") + ": " +
                     std::to_string(panels.size()) + " panels; at most " + std::to_string(kMaxAgilityPanels));
  const AgilityPages p = agility_pages(q);
  const size_t n = std::max<size_t>(panels.size(), 5);  // the default times are at most 5, the angles 3
  const size_t cols = std::min<size_t>(p.cols, n), rows = (n + cols - 1) / cols;
  render::validate_raster(std::lround(cols * p.panel.width_in * p.panel.dpi),
                          std::lround(rows * p.panel.height_in * p.panel.dpi));
}

void plot_agility_figure(const PlotRequest& q) {
  const AgilityModel model = AgilityModel::load(q.model);  // InputError naming the file
  const AgilityPages p = agility_pages(q);
  std::vector<render::HeatmapPanel> panels;
  if (q.figure == PlotFigure::kAgility) {
    const std::vector<double> times = q.times_s.empty() ? default_envelope_times_s(model) : q.times_s;
    panels = agility_envelope_panels(model.data(), agility_envelope(model, times));
  } else {
    const std::vector<double> angles = q.angles_deg.empty() ? default_ratio_angles_deg(model.data()) : q.angles_deg;
    panels = agility_ratio_panels(model.data(), angles);
  }
  if (!q.titled)
    for (render::HeatmapPanel& h : panels) h.title.clear();
  const auto parent = std::filesystem::path(q.out).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  render::plot_heatmaps(q.out, p.panel, panels, p.cols);
}

}  // namespace

std::array<double, 2> parse_size_in(const std::string& text, const std::string& field) {
  std::array<double, 2> in{};
  try {
    in[0] = std::stod(text.substr(0, text.find('x')));
    in[1] = std::stod(text.substr(text.find('x') + 1));  // no 'x': npos + 1 is 0, the whole text again
  } catch (const std::logic_error&) {
    throw InputError(field + " = " + text + ": expected WIDTHxHEIGHT in inches");
  }
  if (!is_page_side(in[0]) || !is_page_side(in[1]))
    throw InputError(field + " = " + text + ": each side must be in [1, 40] inches");
  return in;
}

void validate(const PlotRequest& q) {
  render::validate(q.print);
  if (q.size_in) {
    const auto [w, h] = *q.size_in;
    if (!is_page_side(w) || !is_page_side(h))
      throw InputError("size_in = " + number(w) + "x" + number(h) + ": each side must be in [1, 40] inches");
    validate_raster(request_page(q));
  }
  if (q.figure == PlotFigure::kFig9) validate_raster(fig9_page(request_page(q), 4));  // four panels, a taller page
  render::plot_device_for(q.out);                                                     // throws naming out
  if (q.figure == PlotFigure::kFig10) validate_fig10_panel(q.panel);
  if (q.figure == PlotFigure::kHistogram) validate_histogram_bins(q.bins);
  if (is_agility(q.figure)) validate_agility(q);
}

void plot_figure(const PlotRequest& q) {
  validate(q);
  const render::PlotPage page = request_page(q);
  // A folder's figures are not known to be the paper's scenario: no paper figure numbers in their titles.
  const PlotStyle style{q.titled, false};
  if (is_agility(q.figure))
    plot_agility_figure(q);
  else if (q.figure == PlotFigure::kFig9 || q.figure == PlotFigure::kFig10)
    plot_folder_figure(q, page, style);
  else
    plot_map_figure(q, page, style);
}

}  // namespace cmgatlas::atlas
