// Figs. 9 and 10 as a journal takes them (issue 31, item 2): no legend lies on a curve, by the plot's geometry and by
// the pixels of the same figure drawn without its legend, for the paper's scenario and another.
#include <algorithm>
#include <cmath>
#include <filesystem>

#include <doctest/doctest.h>

#include "atlas/stages/figures.h"
#include "atlas/stages/modification.h"
#include "atlas/stages/simulation.h"
#include "render/png_writer.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::atlas;

namespace {

std::string out_path(const std::string& name) {
  std::filesystem::create_directories(CMGATLAS_TEST_TMP);
  return std::string(CMGATLAS_TEST_TMP) + "/" + name;
}

using Curve = std::vector<std::pair<double, double>>;  // (t [s], value)

// How many points of the curves, sampled every 1/100 of each segment, fall inside `box` (page fractions) within the
// drawn axes of panel `p`.
int samples_in(const std::vector<Curve>& curves, const render::PanelLayout& p, const render::PlotBox& box) {
  const render::PlotBox &w = p.window, &v = p.viewport;
  int n = 0;
  for (const Curve& c : curves)
    for (size_t i = 0; i + 1 < c.size(); ++i)
      for (int k = 0; k <= 100; ++k) {
        const double f = k / 100.0, x = c[i].first + f * (c[i + 1].first - c[i].first);
        const double y = c[i].second + f * (c[i + 1].second - c[i].second);
        const double px = v.x0 + (x - w.x0) / (w.x1 - w.x0) * (v.x1 - v.x0);
        const double py = v.y0 + (y - w.y0) / (w.y1 - w.y0) * (v.y1 - v.y0);
        const bool drawn = px >= v.x0 && px <= v.x1 && py >= v.y0 && py <= v.y1;
        n += drawn && px >= box.x0 && px <= box.x1 && py >= box.y0 && py <= box.y1;
      }
  return n;
}

// Pixels of a colour (a channel 60 or more from another) in `box` (page fractions), a pixel in from its edges: the
// curves' colours, not the grey ink or the white page.
int coloured_pixels(const render::Image& img, const render::PlotBox& b) {
  const int x0 = static_cast<int>(std::ceil(b.x0 * img.width)) + 1, x1 = static_cast<int>(b.x1 * img.width) - 1;
  const int y0 = static_cast<int>(std::ceil((1.0 - b.y1) * img.height)) + 1;
  const int y1 = static_cast<int>((1.0 - b.y0) * img.height) - 1;
  int n = 0;
  for (int y = std::max(0, y0); y <= std::min(img.height - 1, y1); ++y)
    for (int x = std::max(0, x0); x <= std::min(img.width - 1, x1); ++x) {
      const size_t k = (static_cast<size_t>(y) * img.width + x) * 4;
      const int hi = std::max({img.rgba[k], img.rgba[k + 1], img.rgba[k + 2]});
      const int lo = std::min({img.rgba[k], img.rgba[k + 1], img.rgba[k + 2]});
      n += hi - lo >= 60;
    }
  return n;
}

Curve curve(const std::vector<double>& t, const std::vector<double>& v) {
  Curve c;
  for (size_t i = 0; i < t.size(); ++i) c.push_back({t[i], v[i]});
  return c;
}

// The curves a Fig. 10 panel draws, from the samples (what the panel's name says it shows).
std::vector<Curve> fig10_curves(const std::vector<ControlSample>& samples, const std::string& panel) {
  std::vector<Curve> out;
  auto add = [&](auto get) {
    Curve c;
    for (const ControlSample& s : samples) c.push_back({s.t_s, get(s)});
    out.push_back(c);
  };
  if (panel == "error") add([](const ControlSample& s) { return s.error_deg; });
  if (panel == "det") add([](const ControlSample& s) { return s.det_AAT; });
  for (int i = 0; i < 4 && panel == "rates"; ++i) add([i](const ControlSample& s) { return s.rate_rad_s[i]; });
  for (int i = 0; i < 3 && panel == "omega"; ++i) {
    add([i](const ControlSample& s) { return s.omega_rad_s[i]; });
    add([i](const ControlSample& s) { return s.omega_ref_rad_s[i]; });
  }
  return out;
}

// The legend of a layout lies on none of the curves (geometry), and the figure drawn without it has no curve pixel
// where it would be.
void check_clear(const render::PlotLayout& layout, const std::vector<std::vector<Curve>>& panel_curves,
                 const std::string& bare_png) {
  REQUIRE(layout.panels.size() == panel_curves.size());
  if (!layout.legend) return;  // a single curve: its axis label names it
  for (size_t k = 0; k < layout.panels.size(); ++k) {
    CAPTURE(k);
    CHECK(samples_in(panel_curves[k], layout.panels[k], *layout.legend) == 0);
  }
  CHECK(coloured_pixels(render::read_png(bare_png), *layout.legend) == 0);
}

Scenario other_scenario() {
  // J with products of inertia, hw 0.12 N*m*s, the standard pyramid, a 60° turn about (1, 0, 1).
  Scenario s = builtin_scenario("table5");
  s.array.kind = ArrayKind::kPyramid;
  s.array.skew_deg.deg = {54.74};
  s.spacecraft.J_kgm2 << 0.8, 0.05, -0.03, 0.05, 0.9, 0.02, -0.03, 0.02, 1.1;
  s.spacecraft.hw_Nms = 0.12;
  s.maneuver.angle_deg = 60.0;
  s.maneuver.axis = Eigen::Vector3d(1.0, 0.0, 1.0);
  return s;
}

}  // namespace

TEST_CASE("Figs. 9 and 10 of the paper's scenario and of another: no legend pixel lies on a curve") {
  const render::PlotPage page{85.0 / 25.4, 64.0 / 25.4, 150.0, 8.0};
  CHECK(is_paper_control_scenario(builtin_scenario("table5")));
  CHECK_FALSE(is_paper_control_scenario(other_scenario()));
  for (const auto& [name, scenario] :
       {std::pair{std::string("paper"), builtin_scenario("table5")}, {std::string("other"), other_scenario()}}) {
    const std::string case_name = name;  // clang 14 cannot capture a structured binding (CAPTURE's lambda)
    CAPTURE(case_name);
    const ModificationRun m = run_modification(scenario);
    REQUIRE(modification_failure(m).empty());
    const SimulationRun sim = run_simulation(scenario, &m);
    const PlotStyle bare{true, is_paper_control_scenario(scenario), false};
    const std::string fig9 = out_path("fig9_" + name + "_bare.png");
    const render::PlotLayout l9 = plot_fig9(m.approximate, m.modified, page, fig9, bare);
    std::vector<std::vector<Curve>> curves9;
    for (int i = 0; i < 4; ++i) {
      std::vector<double> a, b;
      for (const Vector4d& r : m.approximate.rate_rad_s) a.push_back(r[i]);
      for (const Vector4d& r : m.modified.rate_rad_s) b.push_back(r[i]);
      curves9.push_back({curve(m.approximate.t_s, a), curve(m.modified.t_s, b)});
    }
    REQUIRE(l9.legend.has_value());
    check_clear(l9, curves9, fig9);
    for (const std::string& panel : fig10_panels()) {
      CAPTURE(panel);
      const std::string png = out_path("fig10_" + panel + "_" + name + "_bare.png");
      const render::PlotLayout l10 = plot_fig10(sim.result.samples, panel, page, png, bare);
      CHECK(l10.legend.has_value() == (panel == "rates" || panel == "omega"));
      check_clear(l10, {fig10_curves(sim.result.samples, panel)}, png);
    }
  }
}

namespace {

// The text of a PLplot SVG's <tspan> elements (&#xNN; escapes decoded), without spaces: what a reader sees.
std::string svg_text(const std::string& path) {
  const std::string svg = test::read_text(path);
  std::string out;
  for (size_t p = 0; (p = svg.find("<tspan", p)) != std::string::npos;)
    for (p = svg.find('>', p) + 1; p < svg.size() && svg[p] != '<'; ++p) {
      if (svg.compare(p, 3, "&#x") == 0) {
        const size_t end = svg.find(';', p);
        const char c = static_cast<char>(std::stoi(svg.substr(p + 3, end - p - 3), nullptr, 16));
        if (c != ' ') out += c;
        p = end;
      } else if (svg[p] != ' ') {
        out += svg[p];
      }
    }
  return out;
}

}  // namespace

TEST_CASE("Figs. 9 and 10 carry the paper's figure numbers only when they draw its scenario, and no title on request") {
  const Scenario paper = builtin_scenario("table5");
  const ModificationRun m = run_modification(paper);
  const SimulationRun sim = run_simulation(paper, &m);
  const std::string svg = out_path("fig_title.svg");
  const PlotStyle numbered{true, true}, plain{true, false}, none{false, true};
  plot_fig10(sim.result.samples, "error", render::PlotPage{}, svg, numbered);
  CHECK(svg_text(svg).find("Trackingerror(Fig.10c)") != std::string::npos);
  plot_fig10(sim.result.samples, "error", render::PlotPage{}, svg, plain);
  CHECK(svg_text(svg).find("Trackingerror") != std::string::npos);
  CHECK(svg_text(svg).find("Fig.") == std::string::npos);
  plot_fig10(sim.result.samples, "error", render::PlotPage{}, svg, none);
  CHECK(svg_text(svg).find("Trackingerror") == std::string::npos);
  CHECK(svg_text(svg).find("attitudeerror[deg]") != std::string::npos);  // the axes keep their labels
  plot_fig9(m.approximate, m.modified, render::PlotPage{}, svg, numbered);
  CHECK(svg_text(svg).find("(Fig.9)") != std::string::npos);
  plot_fig9(m.approximate, m.modified, render::PlotPage{}, svg, plain);
  CHECK(svg_text(svg).find("Fig.") == std::string::npos);
  // Another spacecraft or gain is not the paper's scenario.
  Scenario other = paper;
  other.spacecraft.hw_Nms = 0.12;
  CHECK_FALSE(is_paper_control_scenario(other));
  other = paper;
  other.control.kp_Nm = 4.0;
  CHECK_FALSE(is_paper_control_scenario(other));
}
