// The plot stage's requests (issue 32): their validation names the library's quantities, checks each figure's own
// options only, and runs before any work, so that a library caller gets the CLI's checks.
#include <array>
#include <filesystem>
#include <string>

#include <doctest/doctest.h>

#include "atlas/stages/plot_figure.h"
#include "errors/input_error.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::atlas;

namespace {

PlotRequest plot_request(PlotFigure figure = PlotFigure::kFig10) {
  PlotRequest q;
  q.figure = figure;
  q.out = "figure.svg";
  return q;
}

}  // namespace

TEST_CASE("plot: page sizes in inches are parsed and checked, a single number a square page") {
  CHECK(parse_size_in("5x3", "size") == std::array<double, 2>{5, 3});
  CHECK(parse_size_in("1x40", "size") == std::array<double, 2>{1, 40});
  CHECK(parse_size_in("4", "size") == std::array<double, 2>{4, 4});
  CHECK_THROWS_WITH_AS(parse_size_in("abc", "size"), "size = abc: expected WIDTHxHEIGHT in inches", InputError);
  CHECK_THROWS_WITH_AS(parse_size_in("50x2", "size"), "size = 50x2: each side must be in [1, 40] inches", InputError);
  CHECK_THROWS_WITH_AS(parse_size_in("0.5x2", "size"), "size = 0.5x2: each side must be in [1, 40] inches", InputError);

  PlotRequest q = plot_request();
  CHECK(test::validation_message(q) == "valid");
  q.size_in = {{0.5, 3}};
  CHECK(test::validation_message(q) == "size_in = 0.5x3: each side must be in [1, 40] inches");
  q.size_in = {{40, 40}};
  CHECK(test::validation_message(q) == "valid");  // 12000 px a side at 300 dpi
  q.print.dpi = 2400;
  CHECK(test::validation_message(q) ==
        "dpi: the figure would be 96000 x 96000 px; at most 16384 on a side (a smaller size or dpi)");
}

TEST_CASE("plot: fig9's taller page, the file format, the panel and the bins are checked for their figure only") {
  // 100 mm high at 2400 dpi: 9449 px, fine for fig10; fig9's four panels are on a page twice as tall.
  PlotRequest q = plot_request(PlotFigure::kFig9);
  q.print.height_mm = 100, q.print.dpi = 2400;
  CHECK(test::validation_message(q).rfind("dpi: the figure would be ", 0) == 0);
  q.figure = PlotFigure::kFig10;
  CHECK(test::validation_message(q) == "valid");

  q = plot_request();
  for (const char* out : {"f.svg", "f.pdf", "f.png"}) {
    q.out = out;
    CHECK(test::validation_message(q) == "valid");
  }
  q.out = "f.jpg";
  CHECK(test::validation_message(q) == "out = f.jpg: the plot format comes from the extension: .svg, .pdf or .png");

  q = plot_request(PlotFigure::kFig10);
  for (const std::string& panel : fig10_panels()) {
    q.panel = panel;
    CHECK(test::validation_message(q) == "valid");
  }
  q.panel = "bad";
  CHECK(test::validation_message(q) == "panel = bad: must be error, det, rates or omega");
  q.figure = PlotFigure::kHeatmap;  // a heat map has no panel
  CHECK(test::validation_message(q) == "valid");

  q = plot_request(PlotFigure::kHistogram);
  for (int bins : {2, 500}) {
    q.bins = bins;
    CHECK(test::validation_message(q) == "valid");
  }
  q.bins = 1;
  CHECK(test::validation_message(q) == "bins = 1: must be in [2, 500]");
  q.bins = 501;
  CHECK(test::validation_message(q) == "bins = 501: must be in [2, 500]");
  q.figure = PlotFigure::kFig9;  // only a histogram has bins
  CHECK(test::validation_message(q) == "valid");
}

TEST_CASE("plot: a folder without the figure's table names the file and the command that writes it") {
  PlotRequest q = plot_request(PlotFigure::kFig9);
  q.dir = test::fresh_path("plot_request_no_modify");
  q.out = test::fresh_path("plot_request_out") + "/f.svg";
  const std::string file = (q.dir / "approximate.csv").string();
  CHECK_THROWS_WITH_AS(plot_figure(q),
                       (file + ": not found (run cmgatlas modify --out " + q.dir.string() + ")").c_str(), InputError);
  q.figure = PlotFigure::kFig10;
  const std::string csv = (q.dir / "simulation.csv").string();
  CHECK_THROWS_WITH_AS(plot_figure(q),
                       (csv + ": not found (run cmgatlas simulate --out " + q.dir.string() + ")").c_str(), InputError);
  CHECK_FALSE(std::filesystem::exists(std::filesystem::path(q.out).parent_path()));
}
