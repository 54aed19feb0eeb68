// The only translation unit that includes PLplot headers.
#include "render/plot2d.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include <unistd.h>

#include <plstream.h>

#include "errors/input_error.h"
#include "render/axis_range.h"
#include "render/camera.h"
#include "render/overlay.h"
#include "render/plot_text.h"
#include "render/png_writer.h"

namespace cmgatlas::render {
namespace {

// PLplot's character height [mm] for text of page.font_pt on the page. PLplot's cairo drivers draw text at
// h [mm] * 72/25.4 * 1.34 pixels whatever the page's dpi (measured: the cap height of DejaVu Sans, 0.729 em, is
// 27 px for h = 10 mm at both 300 and 600 dpi, 55 px for 20 mm); the text's em is to be font_pt * dpi / 72 px.
double plplot_char_height_mm(const PlotPage& page) {
  constexpr double kCairoTextScale = 1.34;
  return page.font_pt * page.dpi / 72.0 / (72.0 / 25.4 * kCairoTextScale);
}

// Okabe–Ito's colour-blind-safe palette, the chromatic colours first (yellow, faint on white, last of them) and
// black, the axes' colour, only for an eighth curve.
constexpr int kPaletteSize = 8;
constexpr int kPalette[kPaletteSize][3] = {{0, 114, 178}, {213, 94, 0},   {0, 158, 115},  {204, 121, 167},
                                           {230, 159, 0}, {86, 180, 233}, {240, 228, 66}, {0, 0, 0}};
constexpr int kTickLabelDigits = 8;

// A white page with dark ink and a fixed, colour-blind-safe palette for curves (kPalette in colours 2...).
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
  for (int i = 0; i < kPaletteSize; ++i) pls->scol0(2 + i, kPalette[i][0], kPalette[i][1], kPalette[i][2]);
  // Tick labels as plain numbers: PLplot's default of at most 5 characters turns 0.905 into 9.05 "(x10^-1)".
  pls->sxax(kTickLabelDigits, 0);
  pls->syax(kTickLabelDigits, 0);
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
  if (std::filesystem::path(path).extension() == ".pdf") make_pdf_reproducible(path);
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

namespace {

// A curve's colour (cmap0 index) and PLplot line style: the k-th series of a panel its own colour, dashed or solid
// as asked; past the palette, the colours again in other dash patterns.
struct LineStyle {
  PLINT color, style;
};
LineStyle line_style(size_t k, const PlotSeries& s) {
  const auto round = static_cast<PLINT>(k / kPaletteSize);
  return {2 + static_cast<PLINT>(k % kPaletteSize), round == 0 ? (s.dashed ? 2 : 1) : 3 + (round - 1) % 6};
}

// The legend's entries: the series with a label, in their styles.
struct LegendEntries {
  std::vector<std::string> labels;
  std::vector<LineStyle> styles;
  bool empty() const { return labels.empty(); }
};
LegendEntries legend_entries(const std::vector<PlotSeries>& series) {
  LegendEntries e;
  for (size_t k = 0; k < series.size(); ++k)
    if (!series[k].label.empty()) e.labels.push_back(series[k].label), e.styles.push_back(line_style(k, series[k]));
  return e;
}

// A legend's rows apart [character heights]: PLplot's box ends half of it below the last row's middle, which a
// subscript (θ#d4#u) needs 1.3 of.
constexpr double kLegendRowSpacing = 2.6;

// A legend of `rows` x `cols` entries with its top left at `at` (page fractions) while the viewport is `vp`: its
// sample lines 2.5 ems long whatever the viewport. Returns its size in page fractions, as PLplot measured it.
struct Size {
  double w, h;
};
Size draw_legend(plstream& pls, const LegendEntries& e, const PlotBox& vp, double at_x, double at_y, int rows, int cols,
                 const Em& em) {
  const auto n = static_cast<PLINT>(e.labels.size());
  std::vector<PLINT> opt(n, PL_LEGEND_LINE), zero_i(n, 0), text_colors(n, 1), colors, styles;
  std::vector<PLFLT> zero_f(n, 0.0), widths(n, 1.6);
  std::vector<const char*> texts, no_symbols(n, "");
  for (PLINT k = 0; k < n; ++k) {
    texts.push_back(e.labels[k].c_str());
    colors.push_back(e.styles[k].color), styles.push_back(e.styles[k].style);
  }
  const double vw = vp.x1 - vp.x0, vh = vp.y1 - vp.y0;
  PLFLT lw = 0.0, lh = 0.0;
  pls.vpor(vp.x0, vp.x1, vp.y0, vp.y1);
  // INSIDE | TOP | LEFT: the offsets are the box's top left corner from the viewport's, in viewport fractions.
  pls.legend(&lw, &lh, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_LEFT | PL_POSITION_TOP | PL_POSITION_INSIDE, (at_x - vp.x0) / vw, (vp.y1 - at_y) / vh,
             2.5 * em.x / vw, 0, 1, 1, rows, cols, n, opt.data(), 1.0, 1.0, kLegendRowSpacing, 0.0, text_colors.data(),
             texts.data(), zero_i.data(), zero_i.data(), zero_f.data(), zero_f.data(), colors.data(), styles.data(),
             widths.data(), zero_i.data(), zero_f.data(), zero_i.data(), no_symbols.data());
  return {lw * vw, lh * vh};
}

// The size of the legend as `path`'s device draws it on `page`, measured on a scratch page of the same device that is
// deleted after: PLplot measures text only as it draws it, and where the legend goes depends on its size.
Size legend_size(const std::string& path, const PlotPage& page, const LegendEntries& e, int rows, int cols,
                 const PlotBox& vp) {
  static std::atomic<int> counter{0};
  const std::filesystem::path scratch = std::filesystem::temp_directory_path() /
                                        ("cmgatlas-legend-" + std::to_string(::getpid()) + "-" +
                                         std::to_string(counter++) + std::filesystem::path(path).extension().string());
  Size size{0.0, 0.0};
  {
    auto pls = open_page(scratch.string(), page);
    pls->adv(0);
    pls->vpor(vp.x0, vp.x1, vp.y0, vp.y1);
    pls->wind(0.0, 1.0, 0.0, 1.0);
    size = draw_legend(*pls, e, vp, vp.x0, vp.y1, rows, cols, page_em(page));
  }
  std::error_code ignored;
  std::filesystem::remove(scratch, ignored);
  return size;
}

// Whether the segment a-b meets the box (Liang–Barsky clipping); a single point when a == b.
bool segment_meets(double ax, double ay, double bx, double by, const PlotBox& box) {
  const double dx = bx - ax, dy = by - ay;
  const double p[4] = {-dx, dx, -dy, dy}, q[4] = {ax - box.x0, box.x1 - ax, ay - box.y0, box.y1 - ay};
  double t0 = 0.0, t1 = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
    } else if (p[i] < 0.0) {
      t0 = std::max(t0, q[i] / p[i]);
    } else {
      t1 = std::min(t1, q[i] / p[i]);
    }
    if (t0 > t1) return false;
  }
  return true;
}

// A page-fraction box in a panel's plot coordinates.
PlotBox to_window(const PlotBox& b, const PanelLayout& p) {
  auto x = [&](double f) {
    return p.window.x0 + (f - p.viewport.x0) / (p.viewport.x1 - p.viewport.x0) * (p.window.x1 - p.window.x0);
  };
  auto y = [&](double f) {
    return p.window.y0 + (f - p.viewport.y0) / (p.viewport.y1 - p.viewport.y0) * (p.window.y1 - p.window.y0);
  };
  return {x(b.x0), x(b.x1), y(b.y0), y(b.y1)};
}

// Whether any segment of any series meets `box` (page fractions) in panel `p`.
bool curves_meet(const std::vector<PlotSeries>& series, const PanelLayout& p, const PlotBox& box) {
  const PlotBox w = to_window(box, p);
  for (const PlotSeries& s : series)
    for (size_t i = 0; i < s.x.size(); ++i) {
      const size_t j = i + 1 < s.x.size() ? i + 1 : i;
      if (segment_meets(s.x[i], s.y[i], s.x[j], s.y[j], w)) return true;
    }
  return false;
}

// Where a panel's legend of `size` goes: the first corner of its axes (top right, top left, bottom right, bottom left)
// whose box, with half an em of room, no curve meets; else outside to the right, the axes narrowed to make room.
PlotBox place_legend(const std::vector<PlotSeries>& series, PanelLayout& p, const Size& size, const Em& em,
                     bool& outside) {
  const PlotBox& v = p.viewport;
  const double mx = 0.8 * em.x, my = 0.8 * em.y, room_x = 0.5 * em.x, room_y = 0.5 * em.y;
  for (const auto [right, top] : {std::pair{true, true}, {false, true}, {true, false}, {false, false}}) {
    const double x0 = right ? v.x1 - mx - size.w : v.x0 + mx, y1 = top ? v.y1 - my : v.y0 + my + size.h;
    const PlotBox box{x0, x0 + size.w, y1 - size.h, y1};
    if (box.x0 < v.x0 || box.y0 < v.y0) break;  // larger than the axes
    if (!curves_meet(series, p, {box.x0 - room_x, box.x1 + room_x, box.y0 - room_y, box.y1 + room_y})) {
      outside = false;
      return box;
    }
  }
  outside = true;
  p.viewport.x1 -= size.w + 1.2 * em.x;
  const double x0 = p.viewport.x1 + 0.8 * em.x;
  return {x0, x0 + size.w, p.viewport.y1 - size.h, p.viewport.y1};
}

// The tick step for `span` with at most about `ticks` (at least 2) ticks: 1, 2 or 5 times a power of ten.
double nice_step(double span, double ticks) {
  const double raw = span / std::max(2.0, ticks), p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * p >= raw) return m * p;
  return 10.0 * p;
}

// The axes of one panel in its viewport and window: ticks inward, numbers on the left and, when `x_numbers`, below.
void draw_axes(plstream& pls, const PanelLayout& p, XAxis x_axis, bool x_numbers, const Em& em) {
  pls.vpor(p.viewport.x0, p.viewport.x1, p.viewport.y0, p.viewport.y1);
  pls.wind(p.window.x0, p.window.x1, p.window.y0, p.window.y1);
  pls.col0(1);
  pls.lsty(1);
  pls.width(1.0);
  // At most about ten labelled ticks on a whole axis, each a whole number of steps; on a continuous one, numbers at
  // least 3 ems apart across and 2 up, so that a small panel's labels do not run into each other.
  const double x_span = p.window.x1 - p.window.x0, y_span = p.window.y1 - p.window.y0;
  const double x_step = x_axis == XAxis::kWhole ? std::max(1.0, std::ceil((x_span - 1.0) / 10.0))
                                                : nice_step(x_span, (p.viewport.x1 - p.viewport.x0) / em.x / 3.0);
  const double y_step = nice_step(y_span, (p.viewport.y1 - p.viewport.y0) / em.y / 2.0);
  pls.box(x_numbers ? "bcnst" : "bcst", x_step, 0, "bcnstv", y_step, 0);
}

// [ems] the widest of the numbers on [lo, hi] every `step` (as tick_label writes them; PLplot's agree).
double numbers_em(double lo, double hi, double step) {
  double w = 0.0;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * std::abs(step); v += step)
    w = std::max(w, plplot_text_em(tick_label(std::abs(v) < 1e-12 * step ? 0.0 : v, step)));
  return w;
}

// [ems] the widest y number draw_axes writes for panel `p` when it is `height` page fractions tall.
double y_numbers_em(const PanelLayout& p, double height, const Em& em) {
  return numbers_em(p.window.y0, p.window.y1, nice_step(p.window.y1 - p.window.y0, height / em.y / 2.0));
}

// The distance [PLplot's character heights, mtex's unit: an em is 1.34 of them] from an axis of a label beyond
// numbers `numbers_w` ems wide (their gap, then half the label's line), and the margin [page fractions] that holds
// both.
constexpr double kCharsPerEm = 1.34;
double label_disp(double numbers_w) { return kCharsPerEm * (std::max(2.0, numbers_w) + 1.3); }
double left_margin(double numbers_w, const Em& em) { return (std::max(2.0, numbers_w) + 2.6) * em.x; }
double y_label_disp(double numbers_w) { return label_disp(numbers_w); }

void draw_curves(plstream& pls, const std::vector<PlotSeries>& series) {
  for (size_t k = 0; k < series.size(); ++k) {
    const PlotSeries& s = series[k];
    const LineStyle style = line_style(k, s);
    pls.col0(style.color);
    pls.lsty(style.style);
    pls.width(1.6);
    pls.line(static_cast<PLINT>(s.x.size()), s.x.data(), s.y.data());
    if (s.markers) {  // filled circles, larger than PLplot's default symbol size
      pls.ssym(0.0, 2.5);
      pls.poin(static_cast<PLINT>(s.x.size()), s.x.data(), s.y.data(), 17);
      pls.ssym(0.0, 1.0);
    }
  }
  pls.lsty(1);
  pls.col0(1);
}

// A title's lines, each at most `width` page fractions wide (words kept whole; a word wider than that alone).
std::vector<std::string> title_lines(const std::string& title, const Em& em, double width = 0.96) {
  std::vector<std::string> lines;
  std::string line, word;
  auto push = [&] {
    if (word.empty()) return;
    const std::string joined = line.empty() ? word : line + " " + word;
    if (line.empty() || plplot_text_em(joined) * em.x <= width)
      line = joined;
    else
      lines.push_back(line), line = word;
    word.clear();
  };
  for (char c : title) c == ' ' ? push() : void(word += c);
  push();
  if (!line.empty()) lines.push_back(line);
  return lines;
}

// The title centred at the top of the page (or subpage), wrapped onto as many lines as it needs.
void draw_title(plstream& pls, const std::string& title, const Em& em) {
  if (title.empty()) return;
  pls.vpor(0.0, 1.0, 0.0, 1.0);
  pls.wind(0.0, 1.0, 0.0, 1.0);
  const std::vector<std::string> lines = title_lines(title, em);
  for (size_t i = 0; i < lines.size(); ++i)
    pls.ptex(0.5, 1.0 - (1.3 + 1.25 * static_cast<double>(i)) * em.y, 1.0, 0.0, 0.5, lines[i].c_str());
}

// The page's top margin [page fractions] for a title of that many lines (none: a line's room for the top numbers).
double title_margin(const std::string& title, const Em& em) {
  if (title.empty()) return 1.2 * em.y;
  return (3.0 + 1.25 * static_cast<double>(title_lines(title, em).size() - 1)) * em.y;
}

// The plot area of a page in page fractions: room for the y numbers and label (left), the x numbers and label
// (below), half a number (right) and the title's lines (above), in ems of the page's text.
PlotBox plot_area(const Em& em, const std::string& title) {
  return {5.5 * em.x, 1.0 - 1.5 * em.x, 4.0 * em.y, 1.0 - title_margin(title, em)};
}

}  // namespace

PlotLayout plot_lines(const std::string& path, const PlotPage& page, const PlotOptions& options,
                      const std::string& x_label, const std::string& y_label, const std::vector<PlotSeries>& series) {
  const auto [x0, x1, y0, y1] = lines_ranges(series);
  const double pad = 0.05 * (y1 - y0), half = options.x_axis == XAxis::kWhole ? 0.5 : 0.0;
  const Em em = page_em(page);
  PlotLayout layout;
  layout.panels.push_back({{x0 - half, x1 + half, y0 - pad, y1 + pad}, plot_area(em, options.title)});
  PanelLayout& p = layout.panels.front();
  const double numbers_w = y_numbers_em(p, p.viewport.y1 - p.viewport.y0, em);
  p.viewport.x0 = left_margin(numbers_w, em);
  const LegendEntries entries = legend_entries(series);
  if (!entries.empty())
    layout.legend =
        place_legend(series, p, legend_size(path, page, entries, 0, 1, p.viewport), em, layout.legend_outside);
  auto pls = open_page(path, page);
  pls->adv(0);
  draw_axes(*pls, p, options.x_axis, true, em);
  pls->mtex("b", 3.2, 0.5, 0.5, x_label.c_str());
  pls->mtex("l", y_label_disp(numbers_w), 0.5, 0.5, y_label.c_str());
  draw_curves(*pls, series);
  if (layout.legend && options.draw_legend)
    draw_legend(*pls, entries, p.viewport, layout.legend->x0, layout.legend->y1, 0, 1, em);
  draw_title(*pls, options.title, em);
  finish(pls, path);
  return layout;
}

PlotLayout plot_lines(const std::string& path, const PlotPage& page, const std::string& title,
                      const std::string& x_label, const std::string& y_label, const std::vector<PlotSeries>& series,
                      XAxis x_axis) {
  return plot_lines(path, page, PlotOptions{title, x_axis}, x_label, y_label, series);
}

PlotLayout plot_line_panels(const std::string& path, const PlotPage& page, const PlotOptions& options,
                            const std::string& x_label, const std::vector<LinePanel>& panels) {
  if (panels.empty()) throw std::invalid_argument("plot_line_panels: no panels");
  std::vector<PlotSeries> all;
  for (const LinePanel& lp : panels) all.insert(all.end(), lp.series.begin(), lp.series.end());
  const auto [x0, x1, y0, y1] = lines_ranges(all);
  const double pad = 0.05 * (y1 - y0), half = options.x_axis == XAxis::kWhole ? 0.5 : 0.0;
  const Em em = page_em(page);
  PlotBox area = plot_area(em, options.title);
  // The y numbers of every panel (one y range) as wide as the shortest panel's step makes them.
  const double numbers_w = y_numbers_em({{x0, x1, y0 - pad, y1 + pad}, area},
                                        (area.y1 - area.y0) / static_cast<double>(panels.size()) - em.y, em);
  area.x0 = left_margin(numbers_w, em);
  const LegendEntries entries = legend_entries(panels.front().series);
  PlotLayout layout;
  if (!entries.empty()) {  // one row above the axes, at their left
    const Size size = legend_size(path, page, entries, 1, static_cast<int>(entries.labels.size()), area);
    layout.legend = PlotBox{area.x0, area.x0 + size.w, area.y1 - size.h, area.y1};
    layout.legend_outside = true;
    area.y1 -= size.h + 0.6 * em.y;
  }
  const auto n = static_cast<double>(panels.size());
  const double gap = 1.0 * em.y, h = (area.y1 - area.y0 - (n - 1.0) * gap) / n;
  auto pls = open_page(path, page);
  pls->adv(0);
  for (size_t k = 0; k < panels.size(); ++k) {
    const double top = area.y1 - static_cast<double>(k) * (h + gap);
    layout.panels.push_back({{x0 - half, x1 + half, y0 - pad, y1 + pad}, {area.x0, area.x1, top - h, top}});
    draw_axes(*pls, layout.panels.back(), options.x_axis, k + 1 == panels.size(), em);
    pls->mtex("l", y_label_disp(numbers_w), 0.5, 0.5, panels[k].y_label.c_str());
    draw_curves(*pls, panels[k].series);
  }
  pls->mtex("b", 3.2, 0.5, 0.5, x_label.c_str());
  if (layout.legend && options.draw_legend)
    draw_legend(*pls, entries, layout.panels.front().viewport, layout.legend->x0, layout.legend->y1, 1,
                static_cast<int>(entries.labels.size()), em);
  draw_title(*pls, options.title, em);
  finish(pls, path);
  return layout;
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
  // The colorbar's numbers as wide as the widest of PLplot's likely steps makes them.
  double bar_w = 3.0;
  for (double k : {3.0, 5.0, 8.0})
    bar_w = std::max(bar_w, numbers_em(range.lo, range.hi, nice_step(range.hi - range.lo, k)));
  const double vx0 = 5.5 * em.x, vx1 = 1.0 - (bar_w + 5.4) * em.x, vy0 = 4.0 * em.y,
               vy1 = 1.0 - title_margin(p.title, em);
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
  pls.lab("longitude [deg]", "latitude [deg]", "");
  // Colorbar: a gradient image with its own axis.
  const int n = 128;
  std::vector<std::vector<PLFLT>> bar(2, std::vector<PLFLT>(n));
  for (int k = 0; k < n; ++k) bar[0][k] = bar[1][k] = range.lo + (range.hi - range.lo) * k / (n - 1);
  const PLFLT* bar_rows[2] = {bar[0].data(), bar[1].data()};
  pls.vpor(vx1 + 1.5 * em.x, vx1 + 2.5 * em.x, vy0, vy1);
  pls.wind(0.0, 1.0, range.lo, range.hi);
  pls.image(bar_rows, 2, n, 0.0, 1.0, range.lo, range.hi, range.lo, range.hi, 0.0, 1.0, range.lo, range.hi);
  pls.box("bc", 0.0, 0, "bcmstv", 0.0, 0);
  // The bar's label along its right side, beyond its numbers: above it, a long one (T#dopt#u / T#dapprox#u) would
  // reach over the map.
  pls.mtex("r", label_disp(bar_w), 0.5, 0.5, p.value_label.c_str());
  draw_title(pls, p.title, em);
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
  const double y1 = 1.1 * std::max(1.0, top);
  const PlotBox area = plot_area(page_em(page), title);
  pls->adv(0);
  pls->vpor(area.x0, area.x1, area.y0, area.y1);
  pls->wind(lo, hi, 0.0, y1);
  pls->box("bcnst", 0.0, 0, "bcnstv", std::max(1.0, nice_step(y1, 5.0)), 0);  // counts: whole-number ticks
  pls->lab(x_label.c_str(), "directions", "");
  pls->col0(2);
  pls->bin(bins, x.data(), counts.data(), PL_BIN_NOEXPAND);
  pls->col0(1);
  draw_title(*pls, title, page_em(page));
  finish(pls, path);
}

}  // namespace cmgatlas::render
