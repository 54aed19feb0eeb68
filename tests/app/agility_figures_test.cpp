// The agility figures and the report's agility section as a user runs them (issue 35, items 4 and 5): `plot agility`,
// `plot agility-ratio` and `render agility` at the printed size asked, a file that is not a model refused, and
// `report --agility` whose table is agility_envelope() of the model it wrote, for the paper's scenario and another
// spacecraft through one cache.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "agility/agility_file.h"
#include "agility/agility_model.h"
#include "app/cli_run.h"
#include "atlas/agility/agility_compute.h"
#include "atlas/stages/agility_figures.h"
#include "render/png_writer.h"

using cmgatlas::test::run;
using cmgatlas::test::write_config;
using namespace cmgatlas;
using namespace cmgatlas::atlas;

namespace {

const std::string kTmp = CMGATLAS_TEST_TMP;

// Another spacecraft than the paper's, on the standard pyramid.
const char* kOtherSpacecraft =
    "[spacecraft]\nJ_kgm2 = [[1.4, 0.1, 0.05], [0.1, 1.1, 0], [0.05, 0, 0.9]]\nhw_Nms = 0.02\n"
    "gimbal_rate_max_rad_s = 1\ngimbal_accel_max_rad_s2 = 1.5\n[array]\nkind = \"pyramid\"\n";

// A small approximate model of the paper's scenario, computed once for the file's tests.
const std::string& small_model() {
  static const std::string path = [] {
    const std::string p = kTmp + "/agility_figures/model.h5";
    std::filesystem::remove_all(kTmp + "/agility_figures");
    const auto r = run("agility --grid latlong:15 --angles-deg 0:180:30 --out " + p);
    REQUIRE_MESSAGE(r.status == 0, r.err);
    return p;
  }();
  return path;
}

// [px] a page's side as PLplot rasters it.
int page_px(double mm, double dpi) { return static_cast<int>(std::lround(mm / 25.4 * dpi)); }

std::vector<std::vector<std::string>> read_csv(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    rows.push_back(cells);
  }
  return rows;
}

// The model of `base` (a quick report with --agility): its section's table is agility_envelope() of the model it
// wrote, at the default times, to the table's two decimals.
void check_report_table(const std::string& base) {
  const AgilityModel model = AgilityModel::load(base + "/data/agility.h5");
  CHECK(std::filesystem::exists(base + "/data/agility.csv"));
  const std::vector<double> times = default_envelope_times_s(model);
  const std::vector<EnvelopeRow> rows = agility_envelope(model, times);
  const auto table = read_csv(base + "/tables/agility_envelope.csv");
  REQUIRE(table.size() == rows.size() + 1);
  CHECK(table[0] == std::vector<std::string>{"T [s]", "worst [deg]", "mean [deg]", "best [deg]"});
  for (size_t k = 0; k < rows.size(); ++k) {
    CAPTURE(k);
    REQUIRE(table[k + 1].size() == 4);
    CHECK(std::stod(table[k + 1][0]) == doctest::Approx(rows[k].T_s).epsilon(1e-12));
    CHECK(std::abs(std::stod(table[k + 1][1]) - rows[k].worst_deg) <= 0.005 + 1e-9);
    CHECK(std::abs(std::stod(table[k + 1][2]) - rows[k].mean_deg) <= 0.005 + 1e-9);
    CHECK(std::abs(std::stod(table[k + 1][3]) - rows[k].best_deg) <= 0.005 + 1e-9);
  }
  // The sentence of the first time is its row's numbers, and the page links the model.
  std::ifstream in(base + "/index.html");
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  CHECK(html.find("Agility envelope") != std::string::npos);
  CHECK(html.find("href=\"data/agility.h5\"") != std::string::npos);
  char sentence[96];
  std::snprintf(sentence, sizeof sentence, "s every axis reaches %.1f°", rows.front().worst_deg);
  CHECK_MESSAGE(html.find(sentence) != std::string::npos, sentence);
  for (const char* f : {"figures/agility_envelope.png", "figures/agility_surface.png", "figures/agility_surface.pdf"})
    CHECK_MESSAGE(std::filesystem::exists(base + "/" + f), f);
}

std::string shell_output(const std::string& cmd) {
  std::string out;
  if (FILE* f = popen(cmd.c_str(), "r")) {
    char b[4096];
    for (size_t n; (n = fread(b, 1, sizeof b, f)) > 0;) out.append(b, n);
    pclose(f);
  }
  return out;
}

// What is wrong with a PDF's text as poppler reads it (pdftotext -bbox): a word off its page, or two words whose boxes
// overlap by more than 1 pt both ways (a clipped or colliding label). Empty when every word fits.
std::vector<std::string> pdf_text_problems(const std::string& pdf) {
  struct Box {
    std::string word;
    double x0, y0, x1, y1;
  };
  const std::string xml = shell_output("pdftotext -bbox " + pdf + " -");
  std::smatch page;
  if (!std::regex_search(xml, page, std::regex("<page width=\"([0-9.]+)\" height=\"([0-9.]+)\">"))) return {"no page"};
  const double W = std::stod(page[1].str()), H = std::stod(page[2].str());
  const std::regex word(
      "<word xMin=\"([0-9.-]+)\" yMin=\"([0-9.-]+)\" xMax=\"([0-9.-]+)\" yMax=\"([0-9.-]+)\">([^<]*)</word>");
  std::vector<Box> words;
  for (auto it = std::sregex_iterator(xml.begin(), xml.end(), word); it != std::sregex_iterator(); ++it)
    words.push_back({(*it)[5].str(), std::stod((*it)[1].str()), std::stod((*it)[2].str()), std::stod((*it)[3].str()),
                     std::stod((*it)[4].str())});
  std::vector<std::string> out;
  if (words.empty()) out.push_back("no words");
  for (size_t i = 0; i < words.size(); ++i) {
    const Box& a = words[i];
    if (a.x0 < -0.3 || a.y0 < -0.3 || a.x1 > W + 0.3 || a.y1 > H + 0.3) out.push_back("'" + a.word + "' off the page");
    for (size_t j = i + 1; j < words.size(); ++j) {
      const Box& b = words[j];
      const double ox = std::min(a.x1, b.x1) - std::max(a.x0, b.x0), oy = std::min(a.y1, b.y1) - std::max(a.y0, b.y0);
      if (ox > 1.0 && oy > 1.0) out.push_back("'" + a.word + "' overlaps '" + b.word + "'");
    }
  }
  return out;
}

// The small model with an eigen-axis table: T_eigen = T (1 + 0.3 |z| + 0.1 φ/180), two cells of 90 deg unverified,
// so that the ratios vary over the sphere and the angles.
AgilityData model_with_eigen_axis() {
  AgilityData d = read_agility_file(small_model());
  d.kind = AgilityKind::kOptimal;
  d.T_optimal_s = d.T_approx_s;
  d.optimal_verified.assign(d.cells(), 1);
  d.T_eigen_axis_s.resize(d.cells());
  d.eigen_axis_verified.assign(d.cells(), 1);
  const size_t D = d.directions.size();
  for (size_t a = 0; a < d.angles_deg.size(); ++a)
    for (size_t k = 0; k < D; ++k)
      d.T_eigen_axis_s[a * D + k] =
          d.T_optimal_s[a * D + k] * (1.0 + 0.3 * std::abs(d.directions[k].z()) + 0.1 * d.angles_deg[a] / 180.0);
  d.eigen_axis_verified[3 * D + 5] = 0, d.optimal_verified[3 * D + 7] = 0;
  return d;
}

const std::string& eigen_model() {
  static const std::string path = [] {
    const std::string p = kTmp + "/agility_figures/with_eigen.h5";
    std::filesystem::remove(p);
    write_agility_file(model_with_eigen_axis(), p);
    return p;
  }();
  return path;
}

}  // namespace

TEST_CASE("plot agility: a panel per T at the printed size asked, one column or two to a row") {
  const std::string& model = small_model();
  const std::string one = kTmp + "/agility_figures/envelope.png";
  auto r =
      run("plot agility --model " + model + " --T-s 10,20,40 --width-mm 120 --height-mm 80 --dpi 150 --out " + one);
  REQUIRE_MESSAGE(r.status == 0, r.err);
  render::Image img = render::read_png(one);
  CHECK(img.width == page_px(120, 150));
  CHECK(img.height == page_px(3 * 80, 150));  // three panels stacked
  // At 150 mm and wider two to a row, each half the width and three quarters of that tall: 3 panels in 2 rows.
  const std::string two = kTmp + "/agility_figures/envelope_double.png";
  r = run("plot agility --model " + model + " --T-s 10:30:10 --width-mm 180 --height-mm 100 --dpi 120 --out " + two);
  REQUIRE_MESSAGE(r.status == 0, r.err);
  img = render::read_png(two);
  CHECK(img.width == page_px(180, 120));
  CHECK(img.height == page_px(2 * 0.75 * 90, 120));
  // The default times: as many panels as default_envelope_times_s gives.
  const std::string dflt = kTmp + "/agility_figures/envelope_default.png";
  r = run("plot agility --model " + model + " --dpi 100 --out " + dflt);
  REQUIRE_MESSAGE(r.status == 0, r.err);
  const size_t n = default_envelope_times_s(AgilityModel::load(model)).size();
  CHECK(render::read_png(dflt).height == page_px(64.0 * static_cast<double>(n), 100));
  CHECK(run("plot agility --model " + model + " --T-s 0,10 --out " + dflt).status == 2);
}

TEST_CASE("render agility: the surface at the printed width asked, as tall as its text needs") {
  const std::string out = kTmp + "/agility_figures/surface.png";
  const auto r = run("render agility --model " + small_model() + " --T-s 20 --width-mm 120 --height-mm 90 --dpi 150 " +
                     "--resolution 4 --json --out " + out);
  REQUIRE_MESSAGE(r.status == 0, r.err);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const render::Image img = render::read_png(out);
  CHECK(img.width == page_px(120, 150));
  CHECK(img.height >= page_px(90, 150));
  CHECK(img.height == j.at("height_px").get<int>());
  CHECK(j.at("triangles").get<int>() == 20 * (1 << (2 * 4)));  // the icosphere of level 4
}

TEST_CASE("plot agility, agility-ratio and render agility refuse a file that is not a model, naming it") {
  const std::string bad = write_config("agility_not_a_model.h5", "T_s,angle_deg\n1,2\n");
  const std::string out = kTmp + "/agility_figures/refused.png";
  for (const std::string& cmd : {"plot agility", "plot agility-ratio", "render agility"}) {
    CAPTURE(cmd);
    const auto r = run(cmd + " --model " + bad + " --out " + out);
    CHECK(r.status == 2);
    CHECK(r.err.find(bad) != std::string::npos);
    const auto missing = run(cmd + " --out " + out);
    CHECK(missing.status == 2);
    CHECK(missing.err.find("--model") != std::string::npos);
  }
  CHECK_FALSE(std::filesystem::exists(out));
  // A model without the eigen-axis table has no ratio map.
  const auto r = run("plot agility-ratio --model " + small_model() + " --out " + out);
  CHECK(r.status == 2);
  CHECK(r.err.find("--model: has no eigen-axis table") != std::string::npos);
}

TEST_CASE("plot agility-ratio: T / T_eigen-axis per cell, unverified cells blank, titles from eigen_axis_ratios") {
  const AgilityData d = model_with_eigen_axis();
  const size_t D = d.directions.size();
  const std::string& path = eigen_model();
  const std::vector<render::HeatmapPanel> panels = agility_ratio_panels(d, {90.0});
  REQUIRE(panels.size() == 1);
  const EigenAxisRatioRow stats = eigen_axis_ratios(d)[2];  // 90 deg: the rows start at 30
  REQUIRE(stats.angle_deg == 90.0);
  CHECK(stats.cells == static_cast<int>(D) - 2);
  CHECK(panels[0].title.find("mean " + fixed_text(stats.mean_ratio, 3)) != std::string::npos);
  int blank = 0;
  for (const auto& row : panels[0].values)
    for (double v : row) blank += std::isnan(v);
  CHECK(blank >= 2);
  CHECK(panels[0].range.lo == doctest::Approx(stats.min_ratio));
  CHECK(panels[0].range.hi == doctest::Approx(1.0 / 1.05));  // the equator at 90 deg
  const std::string out = kTmp + "/agility_figures/ratio.png";
  auto r = run("plot agility-ratio --model " + path + " --angles-deg 30,90,150 --width-mm 100 --height-mm 70 " +
               "--dpi 100 --out " + out);
  REQUIRE_MESSAGE(r.status == 0, r.err);
  CHECK(render::read_png(out).height == page_px(3 * 70, 100));
  r = run("plot agility-ratio --model " + path + " --angles-deg 45 --out " + out);
  CHECK(r.status == 2);
  CHECK(r.err.find("--angles-deg = 45: not an angle of the model") != std::string::npos);
}

TEST_CASE("report --agility: the table is agility_envelope() of the model written, its cache key the scenario's") {
  const std::string base = kTmp + "/agility_report";
  std::filesystem::remove_all(base);
  // One cache for both: a key without the scenario would give the second report the first one's model.
  const std::string cache = "--cache " + base + "/cache --no-history --quiet ";
  auto r = run("report --preset quick --agility " + cache + "--out " + base + "/paper");
  REQUIRE_MESSAGE(r.status == 0, r.err);
  check_report_table(base + "/paper");
  const std::string config = write_config("agility_other.toml", kOtherSpacecraft);
  r = run("report --preset quick --agility --config " + config + " " + cache + "--out " + base + "/other");
  REQUIRE_MESSAGE(r.status == 0, r.err);
  check_report_table(base + "/other");
  const AgilityData paper = read_agility_file(base + "/paper/data/agility.h5"),
                    other = read_agility_file(base + "/other/data/agility.h5");
  CHECK(other.scenario_toml.find("pyramid") != std::string::npos);
  CHECK(paper.scenario_toml.find("pyramid") == std::string::npos);
  CHECK(paper.T_approx_s != other.T_approx_s);
  CHECK(paper.directions.size() == 614);  // the quick preset's latlong:10
  // Again from the cache: the model decoded from it writes the same table and CSV twin.
  r = run("report --preset quick --agility " + cache + "--out " + base + "/again");
  REQUIRE_MESSAGE(r.status == 0, r.err);
  const nlohmann::json timings = [&] {
    std::ifstream in(base + "/again/timings.js");
    const std::string js((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    return nlohmann::json::parse(js.substr(js.find('{'), js.rfind('}') - js.find('{') + 1));
  }();
  bool hit = false;
  for (const nlohmann::json& s : timings.at("stages"))
    if (s.at("stage") == "agility model") hit = s.at("cache") == "hit";
  CHECK(hit);
  for (const char* f : {"/tables/agility_envelope.csv", "/data/agility.csv"}) {
    CAPTURE(f);
    std::ifstream a(base + "/paper" + f), b(base + "/again" + f);
    const std::string ta((std::istreambuf_iterator<char>(a)), std::istreambuf_iterator<char>()),
        tb((std::istreambuf_iterator<char>(b)), std::istreambuf_iterator<char>());
    CHECK(!ta.empty());
    CHECK(ta == tb);
  }
}

TEST_CASE("plot agility and agility-ratio as PDF: every word on the page and none over another, at three sizes") {
  if (shell_output("command -v pdftotext").empty()) {
    MESSAGE("pdftotext (poppler-utils) is not installed: skipped");
    return;
  }
  for (const std::string size : {"--column single", "--column double", "--column single --font-pt 6"}) {
    for (const std::string what : {"agility --model " + small_model(), "agility-ratio --model " + eigen_model()}) {
      const std::string pdf = kTmp + "/agility_figures/text.pdf";
      std::filesystem::remove(pdf);
      CAPTURE(what);
      CAPTURE(size);
      const auto r = run("plot " + what + " " + size + " --out " + pdf);
      REQUIRE_MESSAGE(r.status == 0, r.err);
      const std::vector<std::string> p = pdf_text_problems(pdf);
      CHECK_MESSAGE(p.empty(), (p.empty() ? "" : p.front()));
    }
  }
}
