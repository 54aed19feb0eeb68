// The only translation unit that includes PLplot headers.
#include "render/plot2d.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <plstream.h>

#include "errors/input_error.h"
#include "render/axis_range.h"

namespace cmgatlas::render {
namespace {

// PLplot's character height [mm] for text of page.font_pt on the page. PLplot's cairo drivers draw text at
// h [mm] * 72/25.4 * 1.34 pixels whatever the page's dpi (measured: the cap height of DejaVu Sans, 0.729 em, is
// 27 px for h = 10 mm at both 300 and 600 dpi, 55 px for 20 mm); the text's em is to be font_pt * dpi / 72 px.
double plplot_char_height_mm(const PlotPage& page) {
  constexpr double kCairoTextScale = 1.34;
  return page.font_pt * page.dpi / 72.0 / (72.0 / 25.4 * kCairoTextScale);
}

// A white page with dark ink and a fixed, colour-blind-safe palette for curves (Okabe–Ito).
// SVG and PDF pages count in points (PLplot writes their size as that many pt), so they are drawn at 72 "dpi": the
// page is then its printed size, and the text font_pt.
std::unique_ptr<plstream> open_page(const std::string& path, const PlotPage& raster_page, int cols = 1, int rows = 1) {
  const std::string device = plot_device_for(path);
  PlotPage page = raster_page;
  if (device != "pngcairo") page.dpi = 72.0;
  auto pls = std::make_unique<plstream>();
  if (cols > 1 || rows > 1) pls->ssub(cols, rows);
  pls->sdev(device.c_str());
  pls->sfnam(path.c_str());
  pls->spage(page.dpi, page.dpi, static_cast<PLINT>(std::lround(page.width_in * page.dpi)),
             static_cast<PLINT>(std::lround(page.height_in * page.dpi)), 0, 0);
  pls->scolbg(255, 255, 255);
  pls->init();
  pls->scol0(1, 20, 20, 20);  // ink
  const int palette[][3] = {{0, 114, 178}, {213, 94, 0}, {0, 158, 115}, {204, 121, 167}, {230, 159, 0}, {86, 180, 233}};
  for (int i = 0; i < 6; ++i) pls->scol0(2 + i, palette[i][0], palette[i][1], palette[i][2]);
  pls->col0(1);
  pls->schr(plplot_char_height_mm(page), 1.0);
  return pls;
}

// The em of the page's text in page fractions across (x) and up (y): margins follow the text, not the page.
struct Em {
  double x, y;
};
Em page_em(const PlotPage& page) {
  const double em_in = page.font_pt / 72.0;
  return {em_in / page.width_in, em_in / page.height_in};
}

void use_colormap(plstream& pls, const Colormap& cmap) {
  const int n = 11;
  std::vector<PLFLT> pos(n), r(n), g(n), b(n);
  for (int i = 0; i < n; ++i) {
    pos[i] = static_cast<double>(i) / (n - 1);
    const auto c = cmap(pos[i]);
    r[i] = c[0] / 255.0, g[i] = c[1] / 255.0, b[i] = c[2] / 255.0;
  }
  pls.scmap1n(256);
  pls.scmap1l(true, n, pos.data(), r.data(), g.data(), b.data());
}

void finish(std::unique_ptr<plstream>& pls, const std::string& path) {
  pls.reset();  // closes the file
  if (!std::filesystem::exists(path) || std::filesystem::file_size(path) == 0)
    throw std::runtime_error("PLplot did not write " + path);
}

// The drawable x and y ranges of every series' points (drawable_range), after checking that each point is finite:
// a NaN in a curve is a bug upstream, named here rather than drawn as a gap or a spike.
struct LinesRanges {
  double x0, x1, y0, y1;
};
LinesRanges lines_ranges(const std::vector<PlotSeries>& series) {
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (const PlotSeries& s : series) {
    if (s.x.size() != s.y.size()) throw std::invalid_argument("plot_lines: series \"" + s.label + "\": x and y differ");
    for (size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i]))
        throw InputError("series \"" + s.label + "\": point " + std::to_string(i) + " = (" + std::to_string(s.x[i]) +
                         ", " + std::to_string(s.y[i]) + "): not finite");
      x0 = std::min(x0, s.x[i]), x1 = std::max(x1, s.x[i]), y0 = std::min(y0, s.y[i]), y1 = std::max(y1, s.y[i]);
    }
  }
  const AxisRange x = drawable_range(x0, x1), y = drawable_range(y0, y1);
  return {x.lo, x.hi, y.lo, y.hi};
}

}  // namespace

PlotPage plot_page(const PrintSize& size) {
  return PlotPage{size.width_mm / 25.4, size.height_mm / 25.4, size.dpi, size.font_pt};
}

std::string plot_device_for(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".svg") return "svg";
  if (ext == ".pdf") return "pdfcairo";
  if (ext == ".png") return "pngcairo";
  throw InputError("out = " + path + ": the plot format comes from the extension: .svg, .pdf or .png");
}

void plot_lines(const std::string& path, const PlotPage& page, const std::string& title, const std::string& x_label,
                const std::string& y_label, const std::vector<PlotSeries>& series, XAxis x_axis) {
  const auto [x0, x1, y0, y1] = lines_ranges(series);
  const double pad = 0.05 * (y1 - y0);
  auto pls = open_page(path, page);
  if (x_axis == XAxis::kWhole) {
    // At most about ten labelled ticks, each a whole number of steps.
    const double step = std::max(1.0, std::ceil((x1 - x0) / 10.0));
    pls->adv(0);
    pls->vsta();
    pls->wind(x0 - 0.5, x1 + 0.5, y0 - pad, y1 + pad);
    pls->box("bcnst", step, 0, "bcnstv", 0.0, 0);
  } else {
    pls->env(x0, x1, y0 - pad, y1 + pad, 0, 0);
  }
  pls->lab(x_label.c_str(), y_label.c_str(), title.c_str());
  std::vector<PLINT> opt, colors, styles;
  std::vector<PLFLT> widths;
  std::vector<const char*> texts;
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    pls->col0(2 + static_cast<PLINT>(k % 6));
    pls->lsty(s.dashed ? 2 : 1);
    pls->width(1.6);
    pls->line(static_cast<PLINT>(s.x.size()), s.x.data(), s.y.data());
    if (s.markers) {  // filled circles, larger than PLplot's default symbol size
      pls->ssym(0.0, 2.5);
      pls->poin(static_cast<PLINT>(s.x.size()), s.x.data(), s.y.data(), 17);
      pls->ssym(0.0, 1.0);
    }
    opt.push_back(PL_LEGEND_LINE);
    colors.push_back(2 + static_cast<PLINT>(k % 6));
    styles.push_back(s.dashed ? 2 : 1);
    widths.push_back(1.6);
    texts.push_back(s.label.c_str());
  }
  pls->lsty(1);
  pls->col0(1);
  if (!series.empty()) {
    PLFLT lw, lh;
    std::vector<PLINT> zero_i(series.size(), 0), text_colors(series.size(), 1);
    std::vector<PLFLT> zero_f(series.size(), 0.0);
    std::vector<const char*> no_symbols(series.size(), "");
    pls->legend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
                PL_POSITION_RIGHT | PL_POSITION_TOP | PL_POSITION_INSIDE, 0.02, 0.02, 0.1, 0, 1, 1, 0, 0,
                static_cast<PLINT>(series.size()), opt.data(), 1.0, 1.0, 2.0, 0.0, text_colors.data(), texts.data(),
                zero_i.data(), zero_i.data(), zero_f.data(), zero_f.data(), colors.data(), styles.data(), widths.data(),
                zero_i.data(), zero_f.data(), zero_i.data(), no_symbols.data());
  }
  finish(pls, path);
}

namespace {

// One heat map in the current subpage, its margins in ems of the page's text (em: the em in subpage fractions).
void draw_heatmap(plstream& pls, const HeatmapPanel& p, const Em& em) {
  const std::vector<double>&lat = p.latitude_deg, &lon = p.longitude_deg;
  const int ny = static_cast<int>(lat.size()), nx = static_cast<int>(lon.size());
  if (nx < 2 || ny < 2) throw std::runtime_error("plot_heatmap: need at least a 2 x 2 grid");
  // One filled cell per grid value, centred on it and clipped to the grid's extent: the poles' rows reach only to
  // ±90°, and a closed longitude grid repeats 0° at 360°.
  const double dx = (lon.back() - lon.front()) / (nx - 1), dy = (lat.back() - lat.front()) / (ny - 1);
  const double xmin = lon.front(), xmax = lon.back(), ymin = lat.front(), ymax = lat.back();
  const AxisRange drawable = drawable_range(p.range.lo, p.range.hi);  // the cells' colours and the bar's axis
  const ColorRange range{drawable.lo, drawable.hi};
  use_colormap(pls, p.colormap);
  // Room for the latitude label and ticks (left), the colorbar with its ticks (right), the title (top) and the
  // longitude label and ticks (bottom), in ems of the page's text.
  const double vx0 = 5.5 * em.x, vx1 = 1.0 - 8.5 * em.x, vy0 = 4.0 * em.y, vy1 = 1.0 - 3.0 * em.y;
  pls.vpor(vx0, vx1, vy0, vy1);
  pls.wind(xmin, xmax, ymin, ymax);
  for (int i = 0; i < nx; ++i) {
    for (int j = 0; j < ny; ++j) {
      const double v = p.values[j][i];
      if (!std::isfinite(v)) continue;
      const double x0 = std::max(xmin, lon[i] - 0.5 * dx), x1 = std::min(xmax, lon[i] + 0.5 * dx);
      const double y0 = std::max(ymin, lat[j] - 0.5 * dy), y1 = std::min(ymax, lat[j] + 0.5 * dy);
      PLFLT px[4] = {x0, x1, x1, x0}, py[4] = {y0, y0, y1, y1};
      pls.col1(std::clamp(range.normalise(v), 0.0, 1.0));
      pls.fill(4, px, py);
    }
  }
  pls.col0(1);
  // Longitude ticks every 60° where their labels fit (about 3 ems each), else every 90°, 120° or 180°.
  double lon_step = 60.0;
  for (double step : {60.0, 90.0, 120.0, 180.0}) {
    lon_step = step;
    if (((vx1 - vx0) / em.x) / 3.0 >= 360.0 / step + 1.0) break;
  }
  pls.box("bcnst", lon_step, 2, "bcnstv", 30.0, 3);
  pls.lab("longitude [deg]", "latitude [deg]", p.title.c_str());
  // Colorbar: a gradient image with its own axis.
  const int n = 128;
  std::vector<std::vector<PLFLT>> bar(2, std::vector<PLFLT>(n));
  for (int k = 0; k < n; ++k) bar[0][k] = bar[1][k] = range.lo + (range.hi - range.lo) * k / (n - 1);
  const PLFLT* bar_rows[2] = {bar[0].data(), bar[1].data()};
  pls.vpor(vx1 + 1.5 * em.x, vx1 + 2.5 * em.x, vy0, vy1 - 1.5 * em.y);
  pls.wind(0.0, 1.0, range.lo, range.hi);
  pls.image(bar_rows, 2, n, 0.0, 1.0, range.lo, range.hi, range.lo, range.hi, 0.0, 1.0, range.lo, range.hi);
  pls.box("bc", 0.0, 0, "bcmstv", 0.0, 0);
  pls.mtex("t", 1.0, 0.5, 0.5, p.value_label.c_str());
}

}  // namespace

void plot_heatmaps(const std::string& path, const PlotPage& page, const std::vector<HeatmapPanel>& panels, int cols) {
  if (panels.empty() || cols < 1) throw std::runtime_error("plot_heatmaps: no panels");
  const int n = static_cast<int>(panels.size()), c = std::min(cols, n), r = (n + c - 1) / c;
  PlotPage whole = page;
  whole.width_in *= c, whole.height_in *= r;
  auto pls = open_page(path, whole, c, r);
  const Em em = page_em(page);  // a subpage is one panel's page
  for (int k = 0; k < n; ++k) {
    pls->adv(k + 1);
    draw_heatmap(*pls, panels[static_cast<size_t>(k)], em);
  }
  finish(pls, path);
}

void plot_heatmap(const std::string& path, const PlotPage& page, const std::string& title,
                  const std::vector<double>& lat, const std::vector<double>& lon,
                  const std::vector<std::vector<double>>& values, const Colormap& cmap, const ColorRange& range,
                  const std::string& value_label) {
  plot_heatmaps(path, page, {HeatmapPanel{title, lat, lon, values, cmap, range, value_label}}, 1);
}

namespace {

// [lo, hi] widened around a single value (every ratio equal, or equal but for rounding), so that the bins have a
// width; InputError for a value that is not finite, which no bin holds.
std::pair<double, double> histogram_range(const std::vector<double>& values, double lo, double hi) {
  for (size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw InputError("histogram: value " + std::to_string(i) + " = " + std::to_string(values[i]) + ": not finite");
  const AxisRange r = drawable_range(lo, hi);
  return {r.lo, r.hi};
}

}  // namespace

std::vector<double> histogram_counts(const std::vector<double>& values, double lo_in, double hi_in, int bins) {
  if (bins < 1) throw InputError("bins = " + std::to_string(bins) + ": must be at least 1");
  const auto [lo, hi] = histogram_range(values, lo_in, hi_in);
  std::vector<double> counts(bins, 0.0);
  for (double v : values) {
    const double f = (v - lo) / (hi - lo) * bins;
    const int b = f <= 0.0 ? 0 : f >= bins ? bins - 1 : static_cast<int>(f);
    counts[b] += 1.0;
  }
  return counts;
}

void plot_histogram(const std::string& path, const PlotPage& page, const std::string& title, const std::string& x_label,
                    const std::vector<double>& values, double lo_in, double hi_in, int bins) {
  const auto [lo, hi] = histogram_range(values, lo_in, hi_in);
  const std::vector<double> counts = histogram_counts(values, lo, hi, bins);
  std::vector<double> x(bins);
  for (int b = 0; b < bins; ++b) x[b] = lo + (hi - lo) * b / bins;
  const double top = *std::max_element(counts.begin(), counts.end());
  auto pls = open_page(path, page);
  pls->env(lo, hi, 0.0, 1.1 * std::max(1.0, top), 0, 0);
  pls->lab(x_label.c_str(), "directions", title.c_str());
  pls->col0(2);
  pls->bin(bins, x.data(), counts.data(), PL_BIN_NOEXPAND);
  finish(pls, path);
}

}  // namespace cmgatlas::render
