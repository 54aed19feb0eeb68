#include <cmath>
#include <filesystem>

#include <doctest/doctest.h>

#include "cmg/input_error.h"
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
  CHECK(test::read_text(out_path("lines.pdf")).rfind("%PDF", 0) == 0);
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
  PlotPage page;
  page.dpi = 100;
  const Colormap viridis = Colormap::by_name("viridis");
  plot_heatmap(out_path("heat.png"), page, "cells", lat, lon, v, viridis, ColorRange{0.0, 1.0}, "value");
  const Image img = read_png(out_path("heat.png"));
  // The plot box is the viewport (0.1..0.8) x (0.15..0.88) of the page; sample just inside its top and bottom edges.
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

TEST_CASE("A histogram is written") {
  std::vector<double> values;
  for (int i = 0; i < 200; ++i) values.push_back(0.9 + 0.1 * std::sin(i));
  plot_histogram(out_path("hist.svg"), PlotPage{}, "ratios", "ratio", values, 0.8, 1.0, 20);
  CHECK(test::read_text(out_path("hist.svg")).find("<svg") != std::string::npos);
}
