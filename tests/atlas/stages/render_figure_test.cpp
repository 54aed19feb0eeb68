// The render stage's requests (issue 32): their validation names the library's quantities, checks each figure's own
// options only, and runs before any work, so that a library caller gets the CLI's checks.
#include <filesystem>
#include <string>

#include <doctest/doctest.h>

#include "atlas/stages/render_figure.h"
#include "errors/input_error.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::atlas;

namespace {

RenderRequest render_request(RenderFigure figure = RenderFigure::kEnvelope) {
  RenderRequest q;
  q.figure = figure;
  q.out = "figure.png";
  return q;
}

}  // namespace

TEST_CASE("render: a request's pixel size, file, view, level and colormap are checked by name") {
  CHECK(test::validation_message(render_request()) == "valid");
  RenderRequest q = render_request();
  q.size_px = {{16, 8192}};  // the ends of the range
  CHECK(test::validation_message(q) == "valid");
  q.size_px = {{15, 100}};
  CHECK(test::validation_message(q) == "size_px = 15x100: each side must be in [16, 8192]");
  q.size_px = {{100, 8193}};
  CHECK(test::validation_message(q) == "size_px = 100x8193: each side must be in [16, 8192]");

  q = render_request();
  q.out = "figures/a.pdf";
  CHECK(test::validation_message(q) == "valid");
  q.out = "figures/a.jpg";
  CHECK(test::validation_message(q) == "out = figures/a.jpg: must end in .png or .pdf");
  q.out = "figures/a.PNG";  // the extension as written
  CHECK(test::validation_message(q) == "out = figures/a.PNG: must end in .png or .pdf");

  q = render_request();
  q.view = "30,20";
  CHECK(test::validation_message(q) == "valid");
  q.view = "0,91";
  CHECK(test::validation_message(q).rfind("view = 0,91: expected iso", 0) == 0);
  q.view = "top";
  CHECK(test::validation_message(q).rfind("view = top: expected iso", 0) == 0);

  q = render_request();
  for (int level : {1, 7}) {
    q.level = level;
    CHECK(test::validation_message(q) == "valid");
  }
  q.level = 0;
  CHECK(test::validation_message(q) == "level = 0: must be in [1, 7]");
  q.level = 8;
  CHECK(test::validation_message(q) == "level = 8: must be in [1, 7]");

  q = render_request();
  q.colormap = "gray";
  CHECK(test::validation_message(q) == "valid");
  q.colormap = "jet";
  CHECK(test::validation_message(q) == "colormap = \"jet\": unknown colour map; expected viridis or gray");

  q = render_request();
  q.print.dpi = 20;
  CHECK(test::validation_message(q) == "dpi = 20: must be in [50, 2400]");

  CHECK(parse_timemap_drawing("hull", "surface") == TimemapDrawing::kHull);
  CHECK_THROWS_WITH_AS(parse_timemap_drawing("bumpy", "surface"), "surface = bumpy: must be smooth or hull",
                       InputError);
}

TEST_CASE("render: fig7 takes no pixel size, title or caption, and its three panels fit the raster limit") {
  RenderRequest q = render_request(RenderFigure::kFig7);
  CHECK(test::validation_message(q) == "valid");
  q.title = "none";
  CHECK(test::validation_message(q) == "valid");
  q.title = "Fig. 7";
  CHECK(test::validation_message(q) == "title = Fig. 7: not for fig7 (only none)");
  q = render_request(RenderFigure::kFig7);
  q.size_px = {{400, 300}};
  CHECK(test::validation_message(q) == "size_px: not for fig7 (its three panels are fixed)");
  q = render_request(RenderFigure::kFig7);
  q.caption = "";
  CHECK(test::validation_message(q) == "caption: not for fig7 (its three panels are fixed)");

  // One column 100 mm high at 2400 dpi: 9449 px a panel, fine for one figure; fig7 stacks three (28347 px).
  q = render_request(RenderFigure::kFig7);
  q.print.height_mm = 100, q.print.dpi = 2400;
  CHECK(test::validation_message(q).rfind("dpi: the figure would be " + std::to_string(q.print.width_px()) + " x ",
                                          0) == 0);
  RenderRequest one = q;
  one.figure = RenderFigure::kTimemap;
  CHECK(test::validation_message(one) == "valid");
  // Two columns set the three panels in a row of a third of the width each: 3 x 5354 px.
  q.print.width_mm = 170, q.print.height_mm = 110;
  CHECK(test::validation_message(q) == "valid");
}

TEST_CASE("render: a request that fails validation writes nothing") {
  RenderRequest q = render_request(RenderFigure::kTimemap);
  q.out = test::fresh_path("render_request_invalid") + "/t.jpg";
  q.map_dir = test::fresh_path("render_request_no_map");  // never read: the request is refused first
  CHECK_THROWS_WITH_AS(render_figure(q), ("out = " + q.out + ": must end in .png or .pdf").c_str(), InputError);
  CHECK_FALSE(std::filesystem::exists(std::filesystem::path(q.out).parent_path()));
}
