#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <filesystem>

#include <doctest/doctest.h>

#include "maneuver/direction_set.h"
#include "mesh/mesh_cgal.h"
#include "mesh/surface_meshes.h"
#include "render/figure.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::render;

namespace {

constexpr double kHw = 0.05;

struct Scenes {
  MeshData envelope = envelope_mesh(kHw, 3);
  std::vector<MeshData> singular = singular_meshes(kHw, 8);
  MeshData timemap;
  Scenes() {
    const DirectionSet set = make_direction_set("icosphere:3");
    std::vector<double> T;
    for (const auto& d : set.directions) T.push_back(3.0 + d[0] * d[0] - 0.5 * d[2]);
    timemap =
        timemap_mesh("t", set.directions, T, set.triangles, Colormap::by_name("viridis"), ColorRange{2.5, 4.5}, "T_s");
  }
};

const Scenes& scenes() {
  static const Scenes s;
  return s;
}

FigureSpec small(const std::string& title) {
  FigureSpec f;
  f.width_px = 200;
  f.height_px = 150;
  f.dpi = 96;
  f.title = title;
  return f;
}

FigureSpec golden_spec(const std::string& name) {
  FigureSpec f = small(name);
  const Scenes& s = scenes();
  if (name == "envelope") {
    f.layers = {{&s.envelope, 1.0f}};
    f.position_scale = 1 / kHw;
  } else if (name == "singular") {
    for (const MeshData& m : s.singular) f.layers.push_back({&m, m.is_external ? 0.28f : 1.0f});
    f.position_scale = 1 / kHw;
  } else {
    f.layers = {{&s.timemap, 1.0f}};
    f.colorbar = ColorbarSpec{Colormap::by_name("viridis"), ColorRange{2.5, 4.5}, "T [s]"};
  }
  return f;
}

FigureRenderer& renderer() {
  static FigureRenderer r;
  return r;
}

// Fraction of the RGB channels within ±2 of each other. Alpha is left out: 255 everywhere in a figure, it would count
// a quarter of the channels as matching whatever was drawn.
double match_fraction(const Image& a, const Image& b) {
  if (a.rgba.size() != b.rgba.size()) return 0.0;
  size_t within = 0, channels = 0;
  for (size_t i = 0; i < a.rgba.size(); ++i) {
    if (i % 4 == 3) continue;
    ++channels;
    within += std::abs(static_cast<int>(a.rgba[i]) - static_cast<int>(b.rgba[i])) <= 2;
  }
  return channels ? static_cast<double>(within) / channels : 0.0;
}

// Fraction of the pixels of the figure's centre (the middle half in each direction, where each golden scene sits) that
// differ from the white background: the scene was drawn, whatever the golden holds.
double drawn_fraction(const Image& img) {
  size_t drawn = 0, pixels = 0;
  for (int y = img.height / 4; y < 3 * img.height / 4; ++y)
    for (int x = img.width / 4; x < 3 * img.width / 4; ++x, ++pixels) {
      const std::uint8_t* p = &img.rgba[(static_cast<size_t>(y) * img.width + x) * 4];
      drawn += p[0] < 235 || p[1] < 235 || p[2] < 235;
    }
  return pixels ? static_cast<double>(drawn) / pixels : 0.0;
}

// Compares with tests/golden/NAME.png: at least 99% of the RGB channels within ±2. On failure writes the actual image
// and a diff next to the build's test files. CMGATLAS_UPDATE_GOLDEN=1 rewrites the golden instead (the only way to),
// and still checks: the scene is drawn in the figure's centre, and the written golden reads back as the image.
void check_golden(const std::string& name, const Image& actual) {
  const std::string golden = std::string(CMGATLAS_SOURCE_DIR) + "/tests/golden/" + name + ".png";
  const double drawn = drawn_fraction(actual);
  CHECK_MESSAGE(drawn > 0.5, name << ": " << drawn << " of the centre's pixels drawn");
  if (const char* u = std::getenv("CMGATLAS_UPDATE_GOLDEN"); u && std::string(u) == "1") {
    write_png(golden, actual, 96);
    const Image back = read_png(golden);
    REQUIRE(back.width == actual.width);
    REQUIRE(back.height == actual.height);
    CHECK(back.rgba == actual.rgba);
    MESSAGE("updated " << golden);
    return;
  }
  REQUIRE_MESSAGE(std::filesystem::exists(golden),
                  "missing golden " << golden << " (CMGATLAS_UPDATE_GOLDEN=1 writes it)");
  const Image g = read_png(golden);
  REQUIRE(g.width == actual.width);
  REQUIRE(g.height == actual.height);
  const double fraction = match_fraction(g, actual);
  if (fraction < 0.99) {
    Image diff = actual;
    for (size_t i = 0; i < g.rgba.size(); ++i)
      if (i % 4 != 3) diff.rgba[i] = static_cast<std::uint8_t>(std::min(255, 8 * std::abs(g.rgba[i] - actual.rgba[i])));
    const std::string dir = std::string(CMGATLAS_TEST_TMP) + "/golden";
    std::filesystem::create_directories(dir);
    write_png(dir + "/" + name + ".actual.png", actual, 96);
    write_png(dir + "/" + name + ".diff.png", diff, 96);
    MESSAGE("wrote " << dir << "/" << name << ".actual.png and .diff.png");
  }
  CHECK_MESSAGE(fraction >= 0.99, name << ": " << fraction << " of the RGB channels within ±2 of the golden");
}

}  // namespace

TEST_CASE("The golden comparison can fail: another view of the envelope does not match its golden") {
  FigureSpec f = golden_spec("envelope");
  f.view = "+x";
  const Image g = read_png(std::string(CMGATLAS_SOURCE_DIR) + "/tests/golden/envelope.png");
  CHECK(match_fraction(g, renderer().render(f)) < 0.99);
}

TEST_CASE("Golden image: the envelope") { check_golden("envelope", renderer().render(golden_spec("envelope"))); }

TEST_CASE("Golden image: the singular surfaces inside the transparent envelope") {
  check_golden("singular", renderer().render(golden_spec("singular")));
}

TEST_CASE("Golden image: a coloured time map with its colorbar") {
  check_golden("timemap", renderer().render(golden_spec("timemap")));
}

TEST_CASE("Rendering the same scene twice gives identical pixels") {
  const FigureSpec f = golden_spec("singular");
  const Image a = renderer().render(f), b = renderer().render(f);
  CHECK(a.rgba == b.rgba);
}

TEST_CASE("PNG rows are top-down with the requested size and dpi, and the title is at the top") {
  FigureSpec f = golden_spec("envelope");
  f.width_px = 240;
  f.height_px = 180;
  f.dpi = 300;
  f.font_pt = 6;
  const Image img = renderer().render(f);
  const std::string path = std::string(CMGATLAS_TEST_TMP) + "/rows.png";
  std::filesystem::create_directories(CMGATLAS_TEST_TMP);
  write_png(path, img, f.dpi);
  double dpi = 0;
  const Image back = read_png(path, &dpi);
  CHECK(back.width == 240);
  CHECK(back.height == 180);
  CHECK(dpi == doctest::Approx(300).epsilon(1e-3));
  CHECK(back.rgba == img.rgba);
  auto dark_in_rows = [&](int y0, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < img.width; ++x) n += img.rgba[(static_cast<size_t>(y) * img.width + x) * 4] < 100;
    return n;
  };
  CHECK(dark_in_rows(0, 30) > 20);     // the title's glyphs
  CHECK(dark_in_rows(170, 180) == 0);  // no caption: the bottom rows are background
}

TEST_CASE("Transparency is sorted: the result does not depend on the order the transparent parts are given in") {
  FigureSpec a = golden_spec("singular");
  FigureSpec b = a;
  std::reverse(b.layers.begin(), b.layers.end());
  const Image ia = renderer().render(a), ib = renderer().render(b);
  size_t same = 0;
  for (size_t i = 0; i < ia.rgba.size(); ++i) same += std::abs(ia.rgba[i] - ib.rgba[i]) <= 2;
  CHECK(static_cast<double>(same) / ia.rgba.size() > 0.995);
}
