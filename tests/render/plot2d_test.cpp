#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <vector>

#include <doctest/doctest.h>

#include "errors/input_error.h"
#include "render/plot2d.h"
#include "render/png_writer.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::render;

namespace {

std::string out_path(const std::string& name) {
  std::filesystem::create_directories(CMGATLAS_TEST_TMP);
  return std::string(CMGATLAS_TEST_TMP) + "/" + name;
}

// The text of an SVG's <tspan> elements, with the &#xNN; escapes that PLplot's cairo driver writes decoded.
std::string svg_text(const std::string& svg) {
  std::string out;
  for (size_t p = 0; (p = svg.find("<tspan", p)) != std::string::npos;) {
    p = svg.find('>', p) + 1;
    for (; p < svg.size() && svg[p] != '<'; ++p) {
      if (svg.compare(p, 3, "&#x") == 0) {
        const size_t end = svg.find(';', p);
        out += static_cast<char>(std::stoi(svg.substr(p + 3, end - p - 3), nullptr, 16));
        p = end;
      } else {
        out += svg[p];
      }
    }
    out += ' ';
  }
  return out;
}

// One <text> element of a PLplot SVG: its text (svg_text of it), its text-anchor, and the offset of its transform
// (PLplot's page coordinates, y up).
struct SvgLabel {
  std::string text, anchor;
  double x = 0.0, y = 0.0;
};

std::vector<SvgLabel> svg_labels(const std::string& svg) {
  std::vector<SvgLabel> out;
  auto attribute = [](const std::string& element, const std::string& name) {
    const size_t p = element.find(name + "=\"");
    if (p == std::string::npos) return std::string();
    const size_t from = p + name.size() + 2;
    return element.substr(from, element.find('"', from) - from);
  };
  for (size_t p = 0; (p = svg.find("<text", p)) != std::string::npos;) {
    const size_t end = svg.find("</text>", p);
    const std::string element = svg.substr(p, end - p);
    SvgLabel l;
    l.text = svg_text(element);
    if (!l.text.empty()) l.text.pop_back();  // svg_text's trailing space
    l.anchor = attribute(element, "text-anchor");
    std::istringstream m(attribute(element, "transform").substr(std::string("matrix(").size()));
    double a, b, c, d;
    m >> a >> b >> c >> d >> l.x >> l.y;
    out.push_back(l);
    p = end;
  }
  return out;
}

}  // namespace

TEST_CASE("Line plots come out as SVG, PDF and PNG at the page size asked for") {
  PlotSeries a{"sin", {}, {}}, b{"cos", {}, {}, true};
  for (int i = 0; i <= 100; ++i) {
    a.x.push_back(i * 0.1), a.y.push_back(std::sin(i * 0.1));
    b.x.push_back(i * 0.1), b.y.push_back(std::cos(i * 0.1));
  }
  PlotPage page;
  page.width_in = 4.0;
  page.height_in = 3.0;
  page.dpi = 100;
  plot_lines(out_path("lines.svg"), page, "Two curves", "t [s]", "value", {a, b});
  plot_lines(out_path("lines.pdf"), page, "Two curves", "t [s]", "value", {a, b});
  plot_lines(out_path("lines.png"), page, "Two curves", "t [s]", "value", {a, b});
  const std::string svg = test::read_text(out_path("lines.svg"));
  CHECK(svg.find("<svg") != std::string::npos);
  const std::string text = svg_text(svg);
  CHECK(text.find("Two curves") != std::string::npos);
  CHECK(text.find("t [s]") != std::string::npos);
  CHECK(test::read_text(out_path("lines.pdf")).rfind("%PDF", 0) == 0);
  // The vector pages are the printed size, 4 x 3 in = 288 x 216 pt, whatever the dpi of the raster.
  CHECK(svg.find("width=\"288pt\"") != std::string::npos);
  CHECK(svg.find("height=\"216pt\"") != std::string::npos);
  REQUIRE(std::system(("pdfinfo '" + out_path("lines.pdf") + "' > '" + out_path("lines_info.txt") + "'").c_str()) == 0);
  CHECK(test::read_text(out_path("lines_info.txt")).find("Page size:       288 x 216 pts") != std::string::npos);
  const Image png = read_png(out_path("lines.png"));
  CHECK(png.width == 400);
  CHECK(png.height == 300);
  CHECK_THROWS_AS(plot_device_for("figure.jpg"), InputError);
}

TEST_CASE("A heat map puts each value's colour on its cell, the poles' rows included") {
  const std::vector<double> lat = {-90, -45, 0, 45, 90}, lon = {0, 90, 180, 270, 360};
  std::vector<std::vector<double>> v(5, std::vector<double>(5));
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 5; ++i) v[j][i] = j == 0 ? 0.0 : j == 4 ? 1.0 : 0.5;  // south pole 0, north pole 1
  PlotPage page{6.4, 4.0, 100.0, 8.0};
  const Colormap viridis = Colormap::by_name("viridis");
  plot_heatmap(out_path("heat.png"), page, "cells", lat, lon, v, viridis, ColorRange{0.0, 1.0}, "value");
  const Image img = read_png(out_path("heat.png"));
  // The plot box leaves 5.5 ems left, 8.5 right, 4 below and 3 above (an 8 pt em is 0.017 of 6.4 in, 0.028 of 4 in):
  // about (0.10..0.85) x (0.11..0.92) of the page. The poles' rows are its top and bottom eighths; sample inside them.
  auto pixel = [&](double fx, double fy) {
    const int x = static_cast<int>(fx * img.width), y = static_cast<int>((1.0 - fy) * img.height);
    const size_t k = (static_cast<size_t>(y) * img.width + x) * 4;
    return std::array<int, 3>{img.rgba[k], img.rgba[k + 1], img.rgba[k + 2]};
  };
  const auto top = pixel(0.42, 0.85), bottom = pixel(0.42, 0.17);  // clear of the tick marks
  const auto yellow = viridis(1.0), purple = viridis(0.0);
  for (int c = 0; c < 3; ++c) {
    CHECK(std::abs(top[c] - yellow[c]) <= 6);
    CHECK(std::abs(bottom[c] - purple[c]) <= 6);
  }
}

TEST_CASE("A histogram counts each value once, in its bin, the ends included, and labels its plot") {
  // Bins of 0.01 over [0.8, 1.0]: 0.805 and 0.8 in the first, 0.8951 in the tenth, 1.0 and 1.2 (outside) in the last.
  const std::vector<double> counts = histogram_counts({0.805, 0.8, 0.8951, 1.0, 1.2, 0.5}, 0.8, 1.0, 20);
  REQUIRE(counts.size() == 20);
  CHECK(counts[0] == 3.0);  // 0.805, 0.8 and 0.5 (below lo)
  CHECK(counts[9] == 1.0);
  CHECK(counts[19] == 2.0);
  double total = 0.0;
  for (double c : counts) total += c;
  CHECK(total == 6.0);
  // One value only (every ratio equal): one bin holds it, in the middle, and nothing is indexed out of range.
  const std::vector<double> one = histogram_counts({0.93, 0.93}, 0.93, 0.93, 20);
  CHECK(one[10] == 2.0);
  std::vector<double> values(37, 0.905);
  plot_histogram(out_path("hist.svg"), PlotPage{}, "ratios", "ratio", values, 0.8, 1.0, 20);
  const std::string text = svg_text(test::read_text(out_path("hist.svg")));
  CAPTURE(text);
  CHECK(text.find("ratios") != std::string::npos);
  CHECK(text.find("directions") != std::string::npos);
  // The count axis reaches past the one bar of 37: its tick labels (right-aligned, in one column left of the plot)
  // read 0 to 40 in steps of 10 from the bottom up, evenly spaced.
  std::vector<SvgLabel> ticks;
  for (const SvgLabel& l : svg_labels(test::read_text(out_path("hist.svg"))))
    if (l.anchor == "end") ticks.push_back(l);
  std::sort(ticks.begin(), ticks.end(), [](const SvgLabel& a, const SvgLabel& b) { return a.y < b.y; });
  std::vector<std::string> labels;
  for (const SvgLabel& l : ticks) labels.push_back(l.text);
  CHECK(labels == std::vector<std::string>{"0", "10", "20", "30", "40"});
  for (size_t i = 1; i < ticks.size(); ++i) {
    CHECK(ticks[i].x == doctest::Approx(ticks[0].x));
    CHECK(ticks[i].y - ticks[i - 1].y == doctest::Approx(ticks[1].y - ticks[0].y).epsilon(1e-3));
  }
}

namespace {

// A page-fraction point of panel `p` from its plot coordinates.
std::pair<double, double> on_page(const PanelLayout& p, double x, double y) {
  const PlotBox &w = p.window, &v = p.viewport;
  return {v.x0 + (x - w.x0) / (w.x1 - w.x0) * (v.x1 - v.x0), v.y0 + (y - w.y0) / (w.y1 - w.y0) * (v.y1 - v.y0)};
}

// How many of the curves' points, sampled every 1/200 of each segment and clipped to the axes, lie in `box`.
int curve_samples_in(const std::vector<PlotSeries>& series, const PanelLayout& p, const PlotBox& box) {
  int inside = 0;
  for (const PlotSeries& s : series)
    for (size_t i = 0; i + 1 < s.x.size(); ++i)
      for (int k = 0; k <= 200; ++k) {
        const double f = k / 200.0;
        const auto [px, py] = on_page(p, s.x[i] + f * (s.x[i + 1] - s.x[i]), s.y[i] + f * (s.y[i + 1] - s.y[i]));
        const PlotBox& v = p.viewport;
        const bool drawn = px >= v.x0 && px <= v.x1 && py >= v.y0 && py <= v.y1;
        if (drawn && px >= box.x0 && px <= box.x1 && py >= box.y0 && py <= box.y1) ++inside;
      }
  return inside;
}

// The pixels of a page-fraction box, `inset` pixels in from its edges.
struct PixelBox {
  int x0, x1, y0, y1;
};
PixelBox pixels_of(const Image& img, const PlotBox& b, int inset) {
  return {static_cast<int>(std::ceil(b.x0 * img.width)) + inset, static_cast<int>(b.x1 * img.width) - inset,
          static_cast<int>(std::ceil((1.0 - b.y1) * img.height)) + inset,
          static_cast<int>((1.0 - b.y0) * img.height) - inset};
}

// Pixels of a colour (a channel at least 60 from another): the curves' Okabe–Ito colours, not the grey ink or the
// white page.
int coloured_pixels(const Image& img, const PixelBox& b) {
  int n = 0;
  for (int y = std::max(0, b.y0); y <= std::min(img.height - 1, b.y1); ++y)
    for (int x = std::max(0, b.x0); x <= std::min(img.width - 1, b.x1); ++x) {
      const size_t k = (static_cast<size_t>(y) * img.width + x) * 4;
      const int hi = std::max({img.rgba[k], img.rgba[k + 1], img.rgba[k + 2]});
      const int lo = std::min({img.rgba[k], img.rgba[k + 1], img.rgba[k + 2]});
      n += hi - lo >= 60;
    }
  return n;
}

// The share of dark pixels (ink) along row y between x0 and x1.
double dark_share(const Image& img, int y, int x0, int x1) {
  int dark = 0;
  for (int x = x0; x <= x1; ++x) {
    const size_t k = (static_cast<size_t>(y) * img.width + x) * 4;
    dark += img.rgba[k] + img.rgba[k + 1] + img.rgba[k + 2] < 3 * 128;
  }
  return static_cast<double>(dark) / (x1 - x0 + 1);
}

// The legend of a plot drawn to PNG: no curve under it, by its geometry and by the pixels of the same plot drawn
// without it; and drawn where the layout says (its frame's top edge is a dark row).
void check_legend_clear(const std::string& name, const std::vector<PlotSeries>& series, const PanelLayout& panel,
                        const PlotLayout& layout) {
  CAPTURE(name);
  REQUIRE(layout.legend.has_value());
  CHECK(curve_samples_in(series, panel, *layout.legend) == 0);
  const Image with = read_png(out_path(name + ".png"));
  const PixelBox b = pixels_of(with, *layout.legend, 0);
  double frame = 0.0;  // the darkest row within a pixel of the box's top edge
  for (int y = b.y0 - 1; y <= b.y0 + 1; ++y) frame = std::max(frame, dark_share(with, y, b.x0 + 2, b.x1 - 2));
  CHECK(frame > 0.9);
}

}  // namespace

TEST_CASE("A line plot's legend covers no curve: in a corner that none crosses, else outside the axes") {
  PlotPage page{85.0 / 25.4, 64.0 / 25.4, 150.0, 8.0};
  // Rising curves fill the top right and the bottom left: the legend must go to the top left.
  std::vector<PlotSeries> rising;
  for (int c = 0; c < 4; ++c) {
    PlotSeries s{"#gh#d" + std::to_string(c + 1) + "#u", {}, {}, c % 2 == 1};
    for (int i = 0; i <= 100; ++i) s.x.push_back(i * 0.1), s.y.push_back(i * 0.1 + 0.3 * c);
    rising.push_back(s);
  }
  // Curves that sweep the whole box (a dense oscillation with its envelope at the axes' ends): no corner is free.
  std::vector<PlotSeries> filling;
  for (int c = 0; c < 6; ++c) {
    PlotSeries s{"series " + std::to_string(c + 1), {}, {}, c >= 3};
    for (int i = 0; i <= 2000; ++i) s.x.push_back(i * 0.01), s.y.push_back(std::sin(i * 0.05 + c));
    filling.push_back(s);
  }
  for (const auto& [name, series] : {std::pair{std::string("legend_rising"), rising}, {"legend_filling", filling}}) {
    PlotOptions options;
    options.title = "";
    const PlotLayout drawn = plot_lines(out_path(name + ".png"), page, options, "t [s]", "y [-]", series);
    options.draw_legend = false;
    const PlotLayout bare = plot_lines(out_path(name + "_bare.png"), page, options, "t [s]", "y [-]", series);
    REQUIRE(drawn.panels.size() == 1);
    REQUIRE(bare.legend.has_value());
    CHECK(bare.legend->x0 == drawn.legend->x0);
    check_legend_clear(name, series, drawn.panels.front(), drawn);
    // The plot without its legend shows no curve pixel where the legend goes.
    const Image img = read_png(out_path(name + "_bare.png"));
    CHECK(coloured_pixels(img, pixels_of(img, *drawn.legend, 1)) == 0);
    // And the curves do reach the legend's box when it is drawn at the top right regardless (the old placement).
    const PlotBox& v = drawn.panels.front().viewport;
    const double w = drawn.legend->x1 - drawn.legend->x0, h = drawn.legend->y1 - drawn.legend->y0;
    CHECK(curve_samples_in(series, drawn.panels.front(), {v.x1 - w, v.x1, v.y1 - h, v.y1}) > 0);
  }
  const PlotLayout r = plot_lines(out_path("legend_rising.svg"), page, "", "t [s]", "y [-]", rising);
  CHECK_FALSE(r.legend_outside);
  CHECK(r.legend->x0 < 0.5 * (r.panels[0].viewport.x0 + r.panels[0].viewport.x1));  // the top left
  const PlotLayout f = plot_lines(out_path("legend_filling.svg"), page, "", "t [s]", "y [-]", filling);
  CHECK(f.legend_outside);
  CHECK(f.legend->x0 > f.panels[0].viewport.x1);
}

TEST_CASE("Small multiples: one panel each, stacked on one x axis, their legend above them") {
  PlotPage page{85.0 / 25.4, 128.0 / 25.4, 150.0, 8.0};
  std::vector<LinePanel> panels;
  for (int p = 0; p < 4; ++p) {
    LinePanel lp{"#gh#d" + std::to_string(p + 1) + "#u [rad/s]", {}};
    PlotSeries mod{"modified", {}, {}, false}, approx{"approximate", {}, {}, true};
    for (int i = 0; i <= 200; ++i) {
      const double t = i * 0.02;
      mod.x.push_back(t), mod.y.push_back((p + 1) * std::sin(t * 3.0));
      approx.x.push_back(t), approx.y.push_back((p + 1) * std::sin(t * 3.0) + 0.2);
    }
    lp.series = {mod, approx};
    panels.push_back(lp);
  }
  PlotOptions options;
  options.title = "Gimbal rates";
  const PlotLayout l = plot_line_panels(out_path("panels.png"), page, options, "t [s]", panels);
  REQUIRE(l.panels.size() == 4);
  REQUIRE(l.legend.has_value());
  CHECK(l.legend_outside);
  for (size_t k = 0; k < 4; ++k) {
    CAPTURE(k);
    CHECK(l.panels[k].window.x0 == l.panels[0].window.x0);  // one x axis
    CHECK(l.panels[k].window.y1 == l.panels[0].window.y1);  // one y range: gimbal 4 swings 4 times gimbal 1
    CHECK(l.panels[k].viewport.x0 == l.panels[0].viewport.x0);
    if (k > 0) CHECK(l.panels[k].viewport.y1 < l.panels[k - 1].viewport.y0);  // below the one before, apart
    CHECK(curve_samples_in(panels[k].series, l.panels[k], *l.legend) == 0);
  }
  CHECK(l.legend->y0 > l.panels[0].viewport.y1);
  check_legend_clear("panels", panels[0].series, l.panels[0], l);
}

TEST_CASE("Tick labels are plain numbers: a ratio axis near 1 reads 0.90 ... 1.00, with no power of ten") {
  PlotSeries ratio{"", {}, {}};
  for (int i = 0; i <= 50; ++i) ratio.x.push_back(i), ratio.y.push_back(0.90 + 0.002 * i);
  plot_lines(out_path("ratio_ticks.svg"), PlotPage{}, "", "direction [-]", "T#dopt#u / T#dapprox#u [-]", {ratio});
  plot_histogram(out_path("ratio_hist.svg"), PlotPage{}, "", "T#dopt#u / T#dapprox#u [-]", ratio.y, 0.9, 1.0, 20);
  for (const char* name : {"ratio_ticks.svg", "ratio_hist.svg"}) {
    const std::string text = svg_text(test::read_text(out_path(name)));
    CAPTURE(text);
    CHECK(text.find("x10") == std::string::npos);
    CHECK(text.find("0.9") != std::string::npos);
    CHECK(text.find("1.00") != std::string::npos);
  }
}
