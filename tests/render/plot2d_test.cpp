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
