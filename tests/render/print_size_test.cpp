#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <doctest/doctest.h>

#include "errors/input_error.h"
#include "mesh/surface_meshes.h"
#include "render/figure.h"
#include "render/overlay.h"
#include "render/plot2d.h"
#include "render/print_size.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::render;

namespace {

// DejaVu Sans (fonts-dejavu-core), the figures' font: cap height 1493 of 2048 font units per em (the height of its
// H glyph; its OS/2 table is version 1, without sCapHeight). A capital H printed at P pt is this many P-pt ems high.
constexpr double kCapHeightEm = 1493.0 / 2048.0;

// The first run of rows from the top, at or below `from`, that hold a dark pixel: its height in pixels.
int first_ink_run(const Image& img, int from = 0) {
  auto dark = [&](int y) {
    for (int x = 0; x < img.width; ++x)
      if (img.rgba[(static_cast<size_t>(y) * img.width + x) * 4] < 128) return true;
    return false;
  };
  int y = from;
  while (y < img.height && !dark(y)) ++y;
  const int top = y;
  while (y < img.height && dark(y)) ++y;
  return y - top;
}

struct Case {
  double width_mm, font_pt, dpi;
};
const Case kCases[] = {{85, 8, 300}, {85, 6, 600}, {170, 9, 300}, {60, 7, 450}};

}  // namespace

TEST_CASE("The font's metrics are read from its tables: DejaVu Sans's line") {
  const FontMetrics m = read_font_metrics(overlay_font_path());
  CHECK(m.ascender == doctest::Approx(1901.0 / 2048.0));
  CHECK(m.descender == doctest::Approx(-483.0 / 2048.0));
}

TEST_CASE("3-D figures: a title's glyphs are P points high when the figure is printed W mm wide") {
  static FigureRenderer renderer;
  const MeshData env = envelope_mesh(0.05, 2);
  for (const Case& c : kCases) {
    CAPTURE(c.width_mm);
    CAPTURE(c.font_pt);
    CAPTURE(c.dpi);
    PrintSize size{c.width_mm, 0.75 * c.width_mm, c.dpi, c.font_pt};
    FigureSpec f;
    f.width_px = size.width_px(), f.height_px = size.height_px(), f.dpi = size.dpi, f.font_pt = size.font_pt;
    f.layers = {{&env, 1.0f}};
    f.axes_triad = false;
    f.title = "HHHHHH";
    const Image img = renderer.render(f);
    const double expected = kCapHeightEm * c.font_pt * c.dpi / 72.0;  // P pt = P·dpi/72 px
    CHECK(std::abs(first_ink_run(img) - expected) <= 1.5);
  }
}

TEST_CASE("2-D figures: a title's glyphs are P points high when the figure is printed W mm wide") {
  PlotSeries s{"line", {0.0, 1.0}, {0.0, 1.0}};
  for (const Case& c : kCases) {
    CAPTURE(c.width_mm);
    CAPTURE(c.font_pt);
    CAPTURE(c.dpi);
    const PlotPage page = plot_page(PrintSize{c.width_mm, 0.75 * c.width_mm, c.dpi, c.font_pt});
    const std::string path = std::string(CMGATLAS_TEST_TMP) + "/glyphs.png";
    std::filesystem::create_directories(CMGATLAS_TEST_TMP);
    plot_lines(path, page, "HHHHHH", "x", "y", {s});
    const Image img = read_png(path);
    CHECK(img.width == static_cast<int>(std::lround(c.width_mm / 25.4 * c.dpi)));  // PLplot keeps the page asked for
    const double expected = kCapHeightEm * c.font_pt * c.dpi / 72.0;
    CHECK(std::abs(first_ink_run(img) - expected) <= 1.5);
  }
}

TEST_CASE("Print presets and bad print sizes") {
  CHECK(print_preset("single", "--column").width_px() == 1004);  // 85 mm at 300 dpi
  CHECK(print_preset("double", "--column").width_mm == 170.0);
  CHECK_THROWS_AS(print_preset("triple", "--column"), InputError);
  CHECK_THROWS_AS(validate(PrintSize{85, 64, 20, 8}), InputError);
  CHECK_THROWS_AS(validate(PrintSize{85, 64, 300, 2}), InputError);
  CHECK_THROWS_AS(validate(PrintSize{400, 400, 2400, 8}), InputError);  // 37795 px across
}

TEST_CASE("Pixel sizes WIDTHxHEIGHT: each side in [16, 8192], the message naming the field") {
  CHECK(parse_size("1600x1200", "--size") == std::pair(1600, 1200));
  CHECK(parse_size("16x8192", "size") == std::pair(16, 8192));
  auto message = [](const std::string& text) {
    try {
      parse_size(text, "bench.size");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(message("1600") == "bench.size = 1600: expected WIDTHxHEIGHT, e.g. 1600x1200");
  CHECK(message("x1200") == "bench.size = x1200: expected WIDTHxHEIGHT, e.g. 1600x1200");
  CHECK(message("15x100") == "bench.size = 15x100: each side must be in [16, 8192]");
  CHECK(message("100x8193") == "bench.size = 100x8193: each side must be in [16, 8192]");
}

TEST_CASE("A 3-D figure as PDF: the scene a raster at the figure's dpi, the title and colorbar text as text") {
  static FigureRenderer renderer;
  const MeshData env = envelope_mesh(0.05, 2);
  const PrintSize size{85, 64, 450, 8};
  FigureSpec f;
  f.width_px = size.width_px(), f.height_px = size.height_px(), f.dpi = size.dpi, f.font_pt = size.font_pt;
  f.layers = {{&env, 1.0f}};
  f.title = "Vector title 42";
  f.colorbar = ColorbarSpec{Colormap::by_name("viridis"), ColorRange{2.0, 6.0}, "T [s]"};
  const std::string dir = std::string(CMGATLAS_TEST_TMP) + "/pdf";
  std::filesystem::create_directories(dir);
  renderer.render_pdf(f, dir + "/f.pdf");
  // poppler-utils (scripts/setup.sh), an independent reader: the text it extracts, the images and the page size.
  REQUIRE(std::system(("pdftotext '" + dir + "/f.pdf' '" + dir + "/f.txt'").c_str()) == 0);
  const std::string text = test::read_text(dir + "/f.txt");
  CHECK(text.find("Vector title 42") != std::string::npos);
  CHECK(text.find("T [s]") != std::string::npos);
  for (const char* tick : {"2", "3", "4", "5", "6"})
    CHECK(text.find(std::string("\n") + tick + "\n") != std::string::npos);
  REQUIRE(std::system(("pdfimages -list '" + dir + "/f.pdf' > '" + dir + "/images.txt'").c_str()) == 0);
  std::istringstream images(test::read_text(dir + "/images.txt"));
  std::string line;
  std::getline(images, line), std::getline(images, line);  // the header and its rule
  int page = 0, num = 0, width = 0, height = 0, comp = 0, bpc = 0, object = 0, generation = 0, xppi = 0;
  std::string type, colour, enc, interp;
  REQUIRE(static_cast<bool>(images >> page >> num >> type >> width >> height >> colour >> comp >> bpc >> enc >>
                            interp >> object >> generation >> xppi));
  CHECK(width == f.width_px);
  CHECK(height == f.height_px);
  CHECK(xppi == 450);
  std::getline(images, line);                                  // the rest of the image's line
  CHECK_FALSE(static_cast<bool>(std::getline(images, line)));  // one image: the scene
  REQUIRE(std::system(("pdfinfo '" + dir + "/f.pdf' > '" + dir + "/info.txt'").c_str()) == 0);
  const std::string info = test::read_text(dir + "/info.txt");
  const size_t at = info.find("Page size:");
  REQUIRE(at != std::string::npos);
  CHECK(std::stod(info.substr(at + 10)) == doctest::Approx(85.0 / 25.4 * 72.0).epsilon(2e-3));  // 85 mm in pt
}
