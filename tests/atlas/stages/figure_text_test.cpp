// Text that fits, always (issue 31, item 1): every title, caption, key, tick and label of the 3-D figures is measured
// and placed inside its canvas with no two overlapping, for four scenarios at 8 and 6 pt, in one column and as the
// panels of a two-column composite; and the numbers the captions print are the data's, read back from the PDFs.
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <doctest/doctest.h>

#include "atlas/common.h"
#include "atlas/stages/figures.h"
#include "atlas/stages/modification.h"
#include "atlas/stages/simulation.h"
#include "io/environment.h"
#include "render/overlay.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::atlas;

namespace {

// A map slice of `n` directions of a spiral, T = base * (1 + 0.3 (x + y z)) with long decimals, and optimal values at
// every other one (ratio 0.87..0.97): what a map of that scenario gives the figures.
TimemapSlice spiral_slice(double angle_deg, double base_s, int n) {
  TimemapSlice sl;
  sl.angle_deg = angle_deg;
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - z * z), phi = 2.399963229728653 * i;
    const Eigen::Vector3d d(r * std::cos(phi), r * std::sin(phi), z);
    const double T = base_s * (1.0 + 0.3 * (d.x() + d.y() * d.z())) + 1.0 / 3.0;
    const double ratio = 0.92 + 0.05 * d.z();
    add_to_slice(sl, d, std::nullopt, std::nullopt, T, i % 2 ? std::optional(T * ratio) : std::nullopt,
                 i % 2 ? std::optional(ratio) : std::nullopt);
  }
  return sl;
}

struct TextCase {
  std::string name;
  ArrayConfig array;
  double hw_Nms, angle_deg, base_s;
  std::string title;  ///< "": the figures' own
};

std::vector<TextCase> text_cases() {
  ArrayConfig pyramid;
  pyramid.kind = ArrayKind::kPyramid;
  ArrayConfig skew = pyramid;
  skew.skew_deg.deg = {61.2345};
  return {
      {"paper", builtin_scenario("table2").array, builtin_scenario("table2").spacecraft.hw_Nms, 90.0, 40.0, ""},
      {"pyramid hw 0.12", pyramid, 0.12, 30.0, 2.5, ""},
      {"long numbers", skew, 123.456, 137.5, 12345.678, ""},
      {"long name", pyramid, 1.0, 179.9, 0.01234,
       "Singular surfaces of the spacecraft's four-CMG pyramid cluster at 61.2345° skew with a failed-wheel spare"},
  };
}

struct StyleCase {
  std::string name;
  render::PrintSize size;
};

std::vector<StyleCase> style_cases() {
  const CompositeLayout two = composite_layout(render::print_preset("double", "column"));
  render::PrintSize six = render::print_preset("single", "column");
  six.font_pt = 6.0;
  render::PrintSize six_panel = two.panel;
  six_panel.font_pt = 6.0;
  return {{"one column 8 pt", render::print_preset("single", "column")},
          {"one column 6 pt", six},
          {"two-column panel 8 pt", two.panel},
          {"two-column panel 6 pt", six_panel}};
}

std::vector<SurfaceFigure> figures_of(const TextCase& c) {
  const SurfaceSampling sampling{2, std::nullopt, nullptr};
  const TimemapSlice sl = spiral_slice(c.angle_deg, c.base_s, 62);
  const Colormap cmap = Colormap::by_name("viridis");
  std::vector<SurfaceFigure> out;
  out.push_back(envelope_figure(c.array, c.hw_Nms, 2));
  out.push_back(singular_figure(c.array, c.hw_Nms, 1));
  for (TimemapKind kind : kTimemapKinds) out.push_back(timemap_figure(sl, kind, cmap, &sampling));
  for (SurfaceFigure& f : fig7_panels(sl, cmap, &sampling)) out.push_back(std::move(f));
  if (!c.title.empty())
    for (SurfaceFigure& f : out) f.spec.title = c.title;
  return out;
}

}  // namespace

TEST_CASE("Every text of the 3-D figures lies inside its canvas and overlaps no other, in 4 scenarios and 4 sizes") {
  for (const TextCase& c : text_cases()) {
    std::vector<SurfaceFigure> figures = figures_of(c);
    for (const StyleCase& st : style_cases()) {
      for (SurfaceFigure& f : figures) {
        const render::FigureSpec spec = figure_spec(f, figure_style(st.size));
        const render::OverlayLayout l = render::overlay_layout(spec);
        const std::string where = c.name + ", " + st.name + ": " + spec.title;
        CAPTURE(where);
        const std::vector<std::string> problems = render::overlay_text_problems(l);
        CHECK_MESSAGE(problems.empty(), (problems.empty() ? "" : problems.front()));
        // Every text of the spec is among those placed: the title and caption whole, word for word.
        std::string title, caption;
        for (const render::PlacedText& t : l.texts) {
          if (t.role == "title") title += (title.empty() ? "" : " ") + t.text;
          if (t.role == "caption") caption += (caption.empty() ? "" : " ") + t.text;
        }
        CHECK(title == spec.title);
        CHECK(caption == spec.caption);
        CHECK(l.scene_h >= 0.4 * l.width_px - 1);  // the scene keeps its room; the canvas grew instead
        CHECK(l.height_px >= spec.height_px);
      }
    }
  }
}

TEST_CASE("The text-fit check finds a text off the canvas and two that overlap") {
  render::OverlayLayout l;
  l.width_px = 100, l.height_px = 50;
  l.texts = {{"a", "title", 10, 0, 30, 12}, {"b", "caption", 80, 40, 30, 12}, {"c", "key", 20, 5, 10, 12}};
  const std::vector<std::string> p = render::overlay_text_problems(l);
  REQUIRE(p.size() == 2);
  CHECK(p[0] == "title 'a' overlaps key 'c'");
  CHECK(p[1] == "caption 'b' leaves the 100 x 50 canvas");
}

TEST_CASE("A caption wider than the canvas wraps onto lines that each fit, and a word too long for a line breaks") {
  render::FigureSpec s;
  s.width_px = 600, s.height_px = 450, s.dpi = 300, s.font_pt = 8;
  s.axes_triad = false;
  s.caption = "62 solves (dots), ratio interpolated, approximate T interpolated between the map's own directions";
  s.title = std::string(120, 'W');
  const render::OverlayLayout l = render::overlay_layout(s);
  int captions = 0, titles = 0;
  for (const render::PlacedText& t : l.texts) {
    CHECK(t.x >= 0);
    CHECK(t.x + t.width <= l.width_px);
    captions += t.role == "caption", titles += t.role == "title";
  }
  CHECK(captions >= 2);
  CHECK(titles >= 2);
  CHECK(render::overlay_text_problems(l).empty());
}

namespace {

std::string run(const std::string& cmd) { return cmgatlas::test::shell_output(cmd); }

// Defined below: what is wrong with a PDF's text (a word off its page, two words overlapping).
std::vector<std::string> pdf_text_problems(const std::string& pdf);

}  // namespace

TEST_CASE("Caption numbers read back from the PDFs (pdftotext) are the data's, and the font's widths are poppler's") {
  if (run("command -v pdftotext").empty()) {
    MESSAGE("pdftotext (poppler-utils) is not installed: skipped");
    return;
  }
  render::FigureRenderer renderer;
  const std::string dir = std::string(CMGATLAS_TEST_TMP) + "/figure_text";
  std::filesystem::create_directories(dir);
  for (const TextCase& c : text_cases()) {
    for (const int n : {62, 146}) {
      const TimemapSlice sl = spiral_slice(c.angle_deg, c.base_s, n);
      const SurfaceSampling sampling{2, std::nullopt, nullptr};
      SurfaceFigure f = timemap_figure(sl, TimemapKind::kRatio, Colormap::by_name("viridis"), &sampling);
      render::PrintSize narrow = composite_layout(render::print_preset("double", "column")).panel;
      const std::string pdf = dir + "/ratio_" + std::to_string(n) + ".pdf";
      draw_surface_figure(renderer, f, figure_style(narrow), pdf);
      const std::string text = run("pdftotext " + pdf + " -");
      CAPTURE(c.name);
      CAPTURE(text);
      // "N solves (dots)": N the slice's optimal directions, whole (a clipped caption read "2 solves").
      std::smatch m;
      std::string flat = std::regex_replace(text, std::regex("\\s+"), " ");
      REQUIRE(std::regex_search(flat, m, std::regex("(\\d+) solves")));
      CHECK(std::stoul(m[1].str()) == sl.ratio.values.size());
      // The title's angle, to the digit.
      CHECK(flat.find("= " + shortest(c.angle_deg) + "°") != std::string::npos);
      const std::vector<std::string> problems = pdf_text_problems(pdf);
      CHECK_MESSAGE(problems.empty(), (problems.empty() ? "" : problems.front()));
    }
  }
  // poppler's word boxes from the font's own widths (an independent reader) against the layout's measure.
  SurfaceFigure env = envelope_figure(ArrayConfig{}, 0.05, 1);
  env.spec.title = "Momentum envelope: pyramid WAVY";
  env.spec.axes_triad = false;
  const std::string pdf = dir + "/widths.pdf";
  renderer.render_pdf(figure_spec(env, figure_style(render::print_preset("single", "column"))), pdf);
  const std::string boxes = run("pdftotext -bbox " + pdf + " -");
  const std::regex word("<word xMin=\"([0-9.]+)\" yMin=\"[0-9.]+\" xMax=\"([0-9.]+)\" yMax=\"[0-9.]+\">([^<]+)</word>");
  int words = 0;
  for (auto it = std::sregex_iterator(boxes.begin(), boxes.end(), word); it != std::sregex_iterator(); ++it) {
    const double w_pt = std::stod((*it)[2].str()) - std::stod((*it)[1].str());
    const double mine_pt = render::overlay_text_width((*it)[3].str(), 8.0);  // at 8 px per em: points at 8 pt
    CAPTURE((*it)[3].str());
    CHECK(mine_pt == doctest::Approx(w_pt).epsilon(0.03));
    ++words;
  }
  CHECK(words == 4);
}

namespace {

struct WordBox {
  std::string word;
  double x0, y0, x1, y1;  ///< [pt] from the page's top left
};

// Every word of a PDF's page with its box, as poppler reads it, and the page's size [pt].
std::vector<WordBox> pdf_words(const std::string& pdf, double& width_pt, double& height_pt) {
  const std::string xml = run("pdftotext -bbox " + pdf + " -");
  std::smatch page;
  REQUIRE(std::regex_search(xml, page, std::regex("<page width=\"([0-9.]+)\" height=\"([0-9.]+)\">")));
  width_pt = std::stod(page[1].str()), height_pt = std::stod(page[2].str());
  const std::regex word(
      "<word xMin=\"([0-9.-]+)\" yMin=\"([0-9.-]+)\" xMax=\"([0-9.-]+)\" yMax=\"([0-9.-]+)\">([^<]*)</word>");
  std::vector<WordBox> out;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), word); it != std::sregex_iterator(); ++it)
    out.push_back({(*it)[5].str(), std::stod((*it)[1].str()), std::stod((*it)[2].str()), std::stod((*it)[3].str()),
                   std::stod((*it)[4].str())});
  return out;
}

// What is wrong with a PDF's text: a word off its page, or two words whose boxes overlap by more than 1 pt both
// ways. Empty when every word fits.
std::vector<std::string> pdf_text_problems(const std::string& pdf) {
  double W = 0.0, H = 0.0;
  const std::vector<WordBox> words = pdf_words(pdf, W, H);
  std::vector<std::string> out;
  if (words.empty()) out.push_back("no words");
  for (size_t i = 0; i < words.size(); ++i) {
    const WordBox& a = words[i];
    if (a.x0 < -0.3 || a.y0 < -0.3 || a.x1 > W + 0.3 || a.y1 > H + 0.3) out.push_back("'" + a.word + "' off the page");
    for (size_t j = i + 1; j < words.size(); ++j) {
      const WordBox& b = words[j];
      const double ox = std::min(a.x1, b.x1) - std::max(a.x0, b.x0), oy = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
      // 1 pt of slack: a superscript's box touches its base's corner ("det(AA" and "T" share 0.4 pt).
      if (ox > 1.0 && oy > 1.0) out.push_back("'" + a.word + "' overlaps '" + b.word + "'");
    }
  }
  return out;
}

// A latitude-longitude slice every 30 deg with long values: what a heat map of a latlong map draws.
TimemapSlice latlong_slice(double base_s) {
  TimemapSlice sl;
  sl.angle_deg = 137.5;
  for (double lat = -90; lat <= 90; lat += 30)
    for (double lon = 0; lon < 360; lon += 30) {
      if (std::abs(lat) == 90 && lon > 0) continue;
      const double la = lat * M_PI / 180, lo = lon * M_PI / 180;
      const Eigen::Vector3d d(std::cos(la) * std::cos(lo), std::cos(la) * std::sin(lo), std::sin(la));
      const double T = base_s * (1.0 + 0.2 * d.x() + 0.1 * d.z()) + 1.0 / 7.0, ratio = 0.9 + 0.04 * d.y();
      add_to_slice(sl, d, lat, lon, T, T * ratio, ratio);
    }
  return sl;
}

}  // namespace

TEST_CASE("2-D figures: every word of their PDFs (pdftotext -bbox) lies on the page and overlaps no other") {
  if (run("command -v pdftotext").empty()) {
    MESSAGE("pdftotext (poppler-utils) is not installed: skipped");
    return;
  }
  const std::string dir = std::string(CMGATLAS_TEST_TMP) + "/figure_text";
  std::filesystem::create_directories(dir);
  const render::PrintSize two = composite_layout(render::print_preset("double", "column")).panel;
  render::PrintSize six = render::print_preset("single", "column");
  six.font_pt = 6.0;
  for (const double base : {40.0, 12345.678}) {
    const TimemapSlice sl = latlong_slice(base);
    for (const render::PrintSize& size : {render::print_preset("single", "column"), six, two}) {
      const std::string name =
          dir + "/heat_" + shortest(base) + "_" + shortest(size.width_mm) + "_" + shortest(size.font_pt);
      CAPTURE(name);
      for (TimemapKind kind : {TimemapKind::kApprox, TimemapKind::kRatio}) {
        const std::string pdf = name + std::string(to_string(kind)) + ".pdf";
        plot_timemap_heatmap(sl, kind, render::plot_page(size), pdf);
        const std::vector<std::string> p = pdf_text_problems(pdf);
        CHECK_MESSAGE(p.empty(), (p.empty() ? "" : p.front()));
      }
      render::plot_heatmaps(name + "_row.pdf", render::plot_page(two), heatmap_panels(sl), 3);
      const std::vector<std::string> row = pdf_text_problems(name + "_row.pdf");
      CHECK_MESSAGE(row.empty(), (row.empty() ? "" : row.front()));
      render::PlotSeries s{"a series with a long label θ#d1#u", {0, 1, 2, 3}, {base, 2 * base, 1.5 * base, base}};
      render::plot_lines(name + "_lines.pdf", render::plot_page(size),
                         "A long title of a line plot that cannot fit on one line of a journal's column, φ#df#u",
                         "t [s]", "T [s]", {s});
      const std::vector<std::string> lines = pdf_text_problems(name + "_lines.pdf");
      CHECK_MESSAGE(lines.empty(), (lines.empty() ? "" : lines.front()));
    }
  }
}

TEST_CASE("Figs. 9 and 10 of the paper's scenario and of another as PDF: every word on the page, none overlapping") {
  if (run("command -v pdftotext").empty()) {
    MESSAGE("pdftotext (poppler-utils) is not installed: skipped");
    return;
  }
  const std::string dir = std::string(CMGATLAS_TEST_TMP) + "/figure_text";
  std::filesystem::create_directories(dir);
  Scenario other = builtin_scenario("table5");  // J with products of inertia, hw 0.2, a 100° turn about (0, 1, 1)
  other.spacecraft.J_kgm2 << 1.2, -0.1, 0.04, -0.1, 0.9, 0.06, 0.04, 0.06, 0.7;
  other.spacecraft.hw_Nms = 0.2;
  other.maneuver.angle_deg = 100.0;
  other.maneuver.axis = Eigen::Vector3d(0.0, 1.0, 1.0);
  render::PrintSize six = render::print_preset("single", "column");
  six.font_pt = 6.0;
  for (const auto& [name, scenario] :
       {std::pair{std::string("paper"), builtin_scenario("table5")}, std::pair{std::string("other"), other}}) {
    const ModificationRun m = run_modification(scenario);
    REQUIRE(modification_failure(m).empty());
    const SimulationRun sim = run_simulation(scenario, &m);
    for (const render::PrintSize& size : {render::print_preset("single", "column"), six}) {
      const std::string base = dir + "/" + name + "_" + shortest(size.font_pt);
      const PlotStyle style{true, is_paper_control_scenario(scenario)};
      std::vector<std::string> pdfs{base + "_fig9.pdf"};
      plot_fig9(m.approximate, m.modified, render::plot_page(size), pdfs.back(), style);
      for (const std::string& panel : fig10_panels()) {
        pdfs.push_back(base + "_fig10_" + panel + ".pdf");
        plot_fig10(sim.result.samples, panel, render::plot_page(size), pdfs.back(), style);
      }
      for (const std::string& pdf : pdfs) {
        CAPTURE(pdf);
        const std::vector<std::string> p = pdf_text_problems(pdf);
        CHECK_MESSAGE(p.empty(), (p.empty() ? "" : p.front()));
      }
    }
  }
}

TEST_CASE("A figure's PDF is the same bytes when drawn again: its creation date is SOURCE_DATE_EPOCH's or 1970's") {
  render::FigureRenderer renderer;
  const std::string dir = std::string(CMGATLAS_TEST_TMP) + "/figure_text";
  std::filesystem::create_directories(dir);
  SurfaceFigure env = envelope_figure(ArrayConfig{}, 0.05, 1);
  const FigureStyle style = figure_style(render::print_preset("single", "column"));
  cmgatlas::io::set_environment({});
  draw_surface_figure(renderer, env, style, dir + "/date.pdf");
  CHECK(cmgatlas::test::read_text(dir + "/date.pdf").find("/CreationDate (D:19700101000000Z)") != std::string::npos);
  cmgatlas::io::Environment dated;
  dated.source_date_epoch = "1766534400";  // 2025-12-24
  cmgatlas::io::set_environment(dated);
  draw_surface_figure(renderer, env, style, dir + "/date.pdf");
  render::PlotSeries s{"", {0, 1}, {0, 1}};
  render::plot_lines(dir + "/date_lines.pdf", render::PlotPage{}, "", "t [s]", "y", {s});
  cmgatlas::io::set_environment({});
  CHECK(cmgatlas::test::read_text(dir + "/date.pdf").find("/CreationDate (D:20251224000000Z)") != std::string::npos);
  CHECK(cmgatlas::test::read_text(dir + "/date_lines.pdf").find("/CreationDate (D:20251224000000Z)") !=
        std::string::npos);
}
