// The report runs the user's scenario through the same stages as the CLI commands, and its outputs reproduce.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "app/cli_run.h"
#include "render/png_writer.h"
#include "test_support.h"

namespace fs = std::filesystem;
using cmgatlas::render::read_png;
using cmgatlas::test::fresh_dir;
using cmgatlas::test::read_text;
using cmgatlas::test::run;
using cmgatlas::test::Run;
using cmgatlas::test::write_config;

namespace {

// Not the paper's: another inertia with products of inertia, another hw, rate and acceleration bound, another theta0,
// axis, angle, map angles and gains.
constexpr const char* kScenario = R"([spacecraft]
J_kgm2 = [[1.2, 0.1, 0], [0.1, 1, 0.05], [0, 0.05, 1.4]]
hw_Nms = 0.2
gimbal_rate_max_rad_s = 1.5
gimbal_accel_max_rad_s2 = 3
theta0_deg = [60, -60, 60, -60]

[maneuver]
axis = [1, 1, 0]
angle_deg = 40

[map]
angles_deg = [20, 45]

[control]
kp_Nm = 2
kd_Nms_rad = 3
)";

// The central half (in each direction) of panel (col, row) of a figure composed of cols x rows equal panels, where
// each panel's scene sits: the share of its pixels off the white background, the share that are coloured (the
// channels more than 40 apart: a colormap, not grey shading), the share that are orange (red over blue by more than
// 60: singular surfaces) and the mean luminance of the drawn ones.
struct PanelPixels {
  double drawn = 0, coloured = 0, orange = 0, luminance = 0;
};

PanelPixels panel_pixels(const cmgatlas::render::Image& img, int cols, int rows, int col, int row) {
  const int w = img.width / cols, h = img.height / rows;
  PanelPixels s;
  int pixels = 0, drawn = 0;
  for (int y = row * h + h / 4; y < row * h + 3 * h / 4; ++y)
    for (int x = col * w + w / 4; x < col * w + 3 * w / 4; ++x, ++pixels) {
      const std::uint8_t* p = &img.rgba[(static_cast<size_t>(y) * img.width + x) * 4];
      const int lo = std::min({p[0], p[1], p[2]}), hi = std::max({p[0], p[1], p[2]});
      if (lo >= 235) continue;
      ++drawn;
      s.coloured += hi - lo > 40;
      s.orange += p[0] - p[2] > 60;
      s.luminance += 0.2126 * p[0] + 0.7152 * p[1] + 0.0722 * p[2];
    }
  s.drawn = static_cast<double>(drawn) / pixels;
  s.coloured /= pixels, s.orange /= pixels;
  s.luminance = drawn ? s.luminance / drawn : 0.0;
  return s;
}

// map.csv as rows of fields by column name, without the wall-time columns (a report leaves them to timings.js).
std::vector<std::map<std::string, std::string>> map_rows(const std::string& path) {
  std::istringstream in(read_text(path));
  std::string line;
  std::getline(in, line);
  std::vector<std::string> header;
  {
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) header.push_back(c);
  }
  std::vector<std::map<std::string, std::string>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) f.push_back(c);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    REQUIRE(f.size() == header.size());
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < f.size(); ++i)
      if (header[i].find("wall_time") == std::string::npos) row[header[i]] = f[i];
    rows.push_back(row);
  }
  return rows;
}

// A JSON document without its wall times.
nlohmann::json without_times(nlohmann::json j) {
  if (j.is_object()) {
    nlohmann::json out = nlohmann::json::object();
    for (auto& [k, v] : j.items())
      if (k.find("wall_time") == std::string::npos) out[k] = without_times(v);
    return out;
  }
  if (j.is_array())
    for (auto& v : j) v = without_times(v);
  return j;
}

nlohmann::json json_of(const std::string& path) { return nlohmann::json::parse(read_text(path)); }

std::string fixed(double v, int decimals) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", decimals, v);
  return b;
}

// Every file under `dir`, by path relative to it.
std::set<std::string> files_under(const std::string& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out.insert(fs::relative(e.path(), dir).string());
  return out;
}

}  // namespace

TEST_CASE("The report runs a non-paper scenario in every stage, each the same as the stage run on its own") {
  const std::string base = fresh_dir("pipeline_scenario");
  const std::string cfg = write_config("pipeline_scenario/s.toml", kScenario);
  const std::string rep = base + "/report";
  const Run r = run("report --preset quick --quiet --config " + cfg + " --out " + rep, "SOURCE_DATE_EPOCH=86400");
  REQUIRE(r.status == 0);
  const std::string html = read_text(rep + "/index.html");

  // Parameters: the table shows what ran, for the maps and for the control.
  const std::string params = read_text(rep + "/tables/parameters.csv");
  CHECK(params.find("maps,[1.2 0.1 0; 0.1 1 0.05; 0 0.05 1.4],0.2,1.5,3,\"[60, -60, 60, -60]\"") != std::string::npos);
  CHECK(params.find("modification and control,[1.2 0.1 0; 0.1 1 0.05; 0 0.05 1.4],0.2,1.5,3") != std::string::npos);
  const std::string settings = read_text(rep + "/tables/settings.csv");
  CHECK(settings.find("\nmodification and control,\"axis [1, 1, 0], phi_f 40 deg; kp 2, kd 3") != std::string::npos);
  CHECK(settings.find("\nmaps,\"grids latlong:30 (approximate), latlong:90 (optimal); phi_f 20, 45 deg") !=
        std::string::npos);
  // Both tables one line per stage on the page.
  CHECK(html.find("<table id=\"tab-parameters\" class=\"compact\">") != std::string::npos);
  CHECK(html.find("<table id=\"tab-settings\" class=\"compact\">") != std::string::npos);
  CHECK(html.find("not the paper's Table 2") != std::string::npos);

  // Maps: the approximate and the free/free optimal map equal the map command's, row by row.
  REQUIRE(run("map --config " + cfg + " --grid latlong:30 --no-attitude --quiet --out " + base + "/approx").status ==
          0);
  CHECK(map_rows(base + "/approx/map.csv") == map_rows(rep + "/data/map_approx/map.csv"));
  REQUIRE(run("map --config " + cfg + " --grid latlong:90 --no-attitude --optimal --final-gimbals free --starts 1 " +
              "--jobs 2 --quiet --out " + base + "/free")
              .status == 0);
  const auto free_rows = map_rows(base + "/free/map.csv");
  CHECK(free_rows == map_rows(rep + "/data/map_optimal_free/map.csv"));
  CHECK(free_rows.size() == 12);  // 6 directions x 2 angles
  const nlohmann::json approx = json_of(base + "/approx/summary.json");
  CHECK(without_times(approx["provenance"]) == json_of(rep + "/data/map_approx/summary.json")["provenance"]);
  // Table 3's approximate means are that map's, and no paper column stands beside them (the note says why).
  const std::string table3 = read_text(rep + "/tables/table3.csv");
  for (int a = 0; a < 2; ++a) {
    const auto& row = approx["angles"][a];
    CHECK(
        table3.find("\n" + std::to_string(a == 0 ? 20 : 45) + "," + fixed(row["mean_T_s"].get<double>(), 3) + "," +
                    fixed(json_of(base + "/free/summary.json")["angles"][a]["optimal"]["ratio_mean"].get<double>(), 3) +
                    ",") != std::string::npos);
  }
  CHECK(table3.substr(0, table3.find('\n')).find("paper") == std::string::npos);
  CHECK(table3.find(",-") == std::string::npos);
  CHECK(html.find("No paper columns: the paper's values are for Table 2's spacecraft") != std::string::npos);

  // Meshes and figures: the time-map mesh and figure of the report are those of mesh and render on that map.
  REQUIRE(run("mesh all --config " + cfg + " --map " + base + "/free --resolution 3 --quiet --out " + base + "/mesh")
              .status == 0);
  for (const char* f : {"envelope.ply", "singular.ply", "timemap_ratio_20deg.ply", "timemap_approx_45deg.glb"})
    CHECK_MESSAGE(read_text(base + "/mesh/" + f) == read_text(rep + "/meshes/" + f), f);
  CHECK(without_times(json_of(base + "/mesh/meshes.json"))["meshes"] == json_of(rep + "/meshes/meshes.json")["meshes"]);
  REQUIRE(run("render timemap --config " + cfg + " --map " + base + "/free --angle-deg 20 --kind ratio --dpi 100 " +
              "--resolution 3 --out " + base + "/ratio.png")
              .status == 0);
  CHECK(read_text(base + "/ratio.png") == read_text(rep + "/figures/timemap_ratio_20deg.png"));

  // Modification: the same trajectories and numbers as modify on its own.
  REQUIRE(run("modify --config " + cfg + " --out " + base + "/modify").status == 0);
  for (const char* f : {"approximate.csv", "modified.csv"})
    CHECK_MESSAGE(read_text(base + "/modify/" + f) == read_text(rep + "/data/modify/" + f), f);
  const nlohmann::json mod = json_of(base + "/modify/modify.json");
  CHECK(without_times(mod) == json_of(rep + "/data/modify/modify.json"));
  CHECK(mod["axis"] == nlohmann::json::array({1.0, 1.0, 0.0}));
  CHECK(html.find("the modified one by " + fixed(mod["final_attitude_error_deg"].get<double>(), 6) + " deg") !=
        std::string::npos);
  REQUIRE(run("plot fig9 --dir " + base + "/modify --dpi 100 --out " + base + "/fig9.png").status == 0);
  CHECK(read_text(base + "/fig9.png") == read_text(rep + "/figures/fig9.png"));

  // Simulation: the same run as simulate on its own (which solves the modification itself).
  REQUIRE(run("simulate --config " + cfg + " --out " + base + "/simulate").status == 0);
  CHECK(read_text(base + "/simulate/simulation.csv") == read_text(rep + "/data/simulate/simulation.csv"));
  const nlohmann::json sim = json_of(base + "/simulate/simulation.json");
  CHECK(sim == json_of(rep + "/data/simulate/simulation.json"));
  CHECK(sim["kp_Nm"] == 2.0);
  CHECK(html.find("final attitude error " + fixed(sim["final_attitude_error_deg"].get<double>(), 4) + " deg") !=
        std::string::npos);
  const auto metrics = json_of(rep + "/report.json")["metrics"];
  CHECK(metrics["control.final_attitude_error_deg"]["value"] == sim["final_attitude_error_deg"]);
}

TEST_CASE(
    "Two identical reports computed without the cache are byte-identical but for timings.js, name no temporary or "
    "absolute path, and their tables compile with pdflatex and parse as CSV") {
  const std::string base = fresh_dir("pipeline_reproduce");
  const std::string a = base + "/a", b = base + "/b";
  const std::string flags = " --preset quick --quiet --no-cache --no-history --out ";
  REQUIRE(run("report" + flags + a, "SOURCE_DATE_EPOCH=1700000000").status == 0);
  REQUIRE(run("report" + flags + b, "SOURCE_DATE_EPOCH=1700000000").status == 0);
  const std::set<std::string> files = files_under(a);
  CHECK(files == files_under(b));
  CHECK(files.count("timings.js") == 1);
  CHECK(files.size() > 100);
  int differing = 0;
  for (const std::string& f : files) {
    const bool same = read_text(a + "/" + f) == read_text(b + "/" + f);
    if (f == "timings.js") continue;
    CHECK_MESSAGE(same, f);
    differing += !same;
  }
  CHECK(differing == 0);
  // The timings file holds what differs: the stages' and the total wall time, and Table 4.
  const std::string timings = read_text(a + "/timings.js");
  CHECK(timings.rfind("window.cmgatlasTimings = ", 0) == 0);
  const auto t = nlohmann::json::parse(timings.substr(25, timings.rfind(';') - 25));
  CHECK(t["total_wall_time_s"].get<double>() > 0.0);
  CHECK(t["stages"].size() >= 40);
  CHECK(t["table4"]["rows"].size() == 4);
  CHECK(read_text(a + "/index.html").find("<script src=\"timings.js\"></script>") != std::string::npos);
  // Without a history the History section says so in one line, and there is no history file.
  CHECK(read_text(a + "/index.html")
            .find("<h2>History</h2>\n<p class=\"note\">No run history: this run was made "
                  "with --no-history.</p>\n</section>") != std::string::npos);
  CHECK(files.count("history.js") == 0);

  // No output names the folder it was built in, the checkout, or any absolute path of this machine.
  for (const std::string& f : files) {
    if (f.rfind("assets/", 0) == 0) continue;  // the bundled model-viewer script, copied as published
    const std::string ext = fs::path(f).extension().string();
    if (ext != ".html" && ext != ".json" && ext != ".csv" && ext != ".tex" && ext != ".js" && ext != ".obj" &&
        ext != ".mtl")
      continue;  // images and binary meshes
    const std::string text = read_text(a + "/" + f);
    CHECK_MESSAGE(text.find(".tmp-") == std::string::npos, f);
    CHECK_MESSAGE(text.find(a) == std::string::npos, f);
    CHECK_MESSAGE(text.find(CMGATLAS_SOURCE_DIR) == std::string::npos, f);
    CHECK_MESSAGE(text.find("\"/") == std::string::npos, f);  // a JSON string or an HTML attribute that is a path
  }

  // Every LaTeX table compiles with pdflatex and booktabs; every CSV parses with Python's csv module, every row as
  // wide as its header.
  const std::string tex = "bash " + std::string(CMGATLAS_SOURCE_DIR) + "/tests/reports/compile_tex.sh " + a + " > " +
                          base + "/tex.txt 2>&1";
  CHECK_MESSAGE(std::system(tex.c_str()) == 0, read_text(base + "/tex.txt"));
  const std::string py =
      "python3 -c \"import csv, pathlib, sys\n"
      "bad = [str(p) for p in pathlib.Path(sys.argv[1]).rglob('*.csv')\n"
      "       if len({len(r) for r in csv.reader(open(p, newline=''), strict=True)}) != 1]\n"
      "print(len(list(pathlib.Path(sys.argv[1]).rglob('*.csv'))), bad)\n"
      "sys.exit(1 if bad else 0)\" " +
      a + " > " + base + "/csv.txt 2>&1";
  CHECK_MESSAGE(std::system(py.c_str()) == 0, read_text(base + "/csv.txt"));
}

TEST_CASE("report --maps takes the maps that `map` computed with the planned arguments, and refuses others by value") {
  const std::string base = fresh_dir("report_maps");
  const std::string cfg = write_config("report_maps/scenario.toml", kScenario);
  const Run plan = run("report --plan-maps --preset quick --config " + cfg);
  REQUIRE(plan.status == 0);
  std::map<std::string, std::string> args;  // folder name -> the `map` arguments
  std::istringstream lines(plan.out);
  for (std::string line; std::getline(lines, line);) args[line.substr(0, line.find(' '))] = line.substr(line.find(' '));
  REQUIRE(args.size() == 3);
  CHECK(args["map_approx"].find("--grid latlong:30 --angles-deg 20,45 ") != std::string::npos);
  CHECK(args["map_optimal_initial"].find("--optimal --final-gimbals initial") != std::string::npos);

  // The approximate map computed on its own (as a cluster task would), the optimal maps left to the report.
  REQUIRE(run("map" + args["map_approx"] + " --config " + cfg + " --quiet --out " + base + "/maps/map_approx").status ==
          0);
  const std::string date = "SOURCE_DATE_EPOCH=1800000000";
  const Run with = run("report --preset quick --config " + cfg + " --maps " + base +
                           "/maps --no-cache --no-history --quiet --out " + base + "/with",
                       date);
  REQUIRE_MESSAGE(with.status == 0, with.err);
  const Run without = run(
      "report --preset quick --config " + cfg + " --no-cache --no-history --quiet --out " + base + "/without", date);
  REQUIRE(without.status == 0);
  const std::string timings = read_text(base + "/with/timings.js");
  size_t imported = 0;
  for (size_t p = timings.find("\"imported\""); p != std::string::npos; p = timings.find("\"imported\"", p + 1))
    ++imported;
  CHECK(imported == 1);
  // Every file of the two reports, but the record of the run's times, is the same.
  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(base + "/without")) {
    if (!e.is_regular_file() || e.path().filename() == "timings.js") continue;
    const std::string rel = fs::relative(e.path(), base + "/without").string();
    ++files;
    CHECK_MESSAGE(read_text(base + "/with/" + rel) == read_text(e.path().string()), rel);
  }
  CHECK(files > 40);

  // The paper's spacecraft, not this scenario's: exit 2, naming each value that differs.
  REQUIRE(run("map" + args["map_approx"] + " --quiet --out " + base + "/paper/map_approx").status == 0);
  const Run other = run("report --preset quick --config " + cfg + " --maps " + base +
                        "/paper --no-cache --no-history "
                        "--out " +
                        base + "/other");
  CHECK(other.status == 2);
  CHECK(other.err.find("map_approx was computed for another scenario or options than this report's") !=
        std::string::npos);
  CHECK(other.err.find("spacecraft.hw_Nms = 0.05 there, 0.2 here") != std::string::npos);
  CHECK(other.err.find("spacecraft.J_kgm2[0][1] = 0.0 there, 0.1 here") != std::string::npos);
  CHECK(!fs::exists(base + "/other"));
  // Another grid, and a folder the report has no use for.
  REQUIRE(run("map --grid latlong:45 --angles-deg 20,45 --no-attitude --config " + cfg + " --quiet --out " + base +
              "/grid/map_approx")
              .status == 0);
  const Run grid = run("report --preset quick --config " + cfg + " --maps " + base + "/grid --out " + base + "/g");
  CHECK(grid.status == 2);
  CHECK(grid.err.find("grid = \"latlong:45\" there, \"latlong:30\" here") != std::string::npos);
  fs::rename(base + "/grid/map_approx", base + "/grid/approx");
  const Run unknown = run("report --preset quick --config " + cfg + " --maps " + base + "/grid --out " + base + "/g");
  CHECK(unknown.status == 2);
  CHECK(unknown.err.find("approx is not a map of the report") != std::string::npos);
}

TEST_CASE("report --eigen-grid adds the eigen-axis maps: Table 3's columns, each solve at or above the free path's") {
  const std::string base = fresh_dir("report_eigen");
  const std::string cfg = write_config("report_eigen/scenario.toml", kScenario);
  const Run plan = run("report --plan-maps --preset quick --eigen-grid latlong:90 --config " + cfg);
  REQUIRE(plan.status == 0);
  CHECK(plan.out.find("map_eigenaxis_free --grid latlong:90 ") != std::string::npos);
  CHECK(plan.out.find("map_eigenaxis_initial --grid latlong:90 ") != std::string::npos);
  CHECK(run("report --plan-maps --preset quick --config " + cfg).out.find("eigenaxis") == std::string::npos);

  const Run r = run("report --preset quick --eigen-grid latlong:90 --config " + cfg +
                        " --no-cache --no-history --quiet --out " + base + "/r",
                    "SOURCE_DATE_EPOCH=1800000000");
  REQUIRE_MESSAGE(r.status == 0, r.err);
  // Table 3 has the eigen-axis ratio columns, filled in every row with a number (an empty cell reads "-").
  std::istringstream csv(read_text(base + "/r/tables/table3.csv"));
  std::string line;
  std::getline(csv, line);
  const size_t col = line.find("eigen-axis free ratio mean");
  REQUIRE(col != std::string::npos);
  const size_t index = std::count(line.begin(), line.begin() + static_cast<long>(col), ',');
  int rows = 0;
  for (; std::getline(csv, line); ++rows) {
    std::vector<std::string> cells;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    REQUIRE(cells.size() > index + 3);
    for (size_t i = index; i < index + 6; ++i) CHECK(std::stod(cells[i]) > 0.0);
  }
  CHECK(rows == 2);
  // Cell by cell, both final-gimbal conditions: an eigen-axis trajectory is one of the free path's, so its T is at
  // or above the free path's T for the same direction and angle.
  for (const char* condition : {"free", "initial"}) {
    std::map<std::string, double> free_T;
    for (const auto& row : map_rows(base + "/r/data/map_optimal_" + condition + "/map.csv"))
      if (row.at("optimal_status") == "ok")
        free_T[row.at("axis_x") + " " + row.at("axis_y") + " " + row.at("axis_z") + " " + row.at("angle_deg")] =
            std::stod(row.at("optimal_T_s"));
    int matched = 0;
    for (const auto& row : map_rows(base + "/r/data/map_eigenaxis_" + condition + "/map.csv")) {
      CHECK(row.at("optimal_status") == "ok");
      const auto it =
          free_T.find(row.at("axis_x") + " " + row.at("axis_y") + " " + row.at("axis_z") + " " + row.at("angle_deg"));
      REQUIRE(it != free_T.end());
      CAPTURE(it->first);
      CHECK(std::stod(row.at("optimal_T_s")) >= it->second * (1.0 - 1e-6));
      ++matched;
    }
    CHECK(matched == 12);  // latlong:90's 6 directions × 2 angles, all on latlong:90's free-path maps
  }
  const std::string html = read_text(base + "/r/index.html");
  CHECK(html.find("Holding the rotation about its eigen axis costs") != std::string::npos);
  CHECK(html.find("No stage or solve failed.") != std::string::npos);
}

TEST_CASE(
    "report --config runs another array in every stage, and --arrays sets arrays side by side on their own maps") {
  // The non-paper spacecraft on a pyramid of skew 60°, compared with the roof under the same spacecraft.
  const std::string base = fresh_dir("report_arrays");
  const std::string cfg = write_config("report_arrays/scenario.toml", std::string(kScenario) +
                                                                          "\n[array]\nkind = \"pyramid\"\n"
                                                                          "skew_deg = 60\n");
  const Run plan = run("report --plan-maps --preset quick --config " + cfg + " --arrays config,roof");
  REQUIRE(plan.status == 0);
  std::map<std::string, std::string> args;
  std::istringstream lines(plan.out);
  for (std::string line; std::getline(lines, line);) args[line.substr(0, line.find(' '))] = line.substr(line.find(' '));
  REQUIRE(args.size() == 5);  // the report's three, and the roof's approximate and free-path maps
  CHECK(args["map_approx_roof"].find(" --array roof ") != std::string::npos);
  CHECK(args["map_optimal_free_roof"].find(" --array roof ") != std::string::npos);
  CHECK(args["map_approx"].find("--array") == std::string::npos);  // the config's own array

  const std::string date = "SOURCE_DATE_EPOCH=1800000000", cache = " --cache " + base + "/cache --no-history";
  const Run r =
      run("report --preset quick --quiet --config " + cfg + " --arrays config,roof" + cache + " --out " + base + "/r",
          date);
  REQUIRE_MESSAGE(r.status == 0, r.err);
  const std::string html = read_text(base + "/r/index.html");
  CHECK(html.find("maneuvers of a pyramid 60.0° CMG spacecraft") != std::string::npos);
  CHECK(html.find("The CMG array is the pyramid 60.0°, not the paper's roof") != std::string::npos);
  CHECK(html.find("No stage or solve failed.") != std::string::npos);

  // Every stage ran the pyramid: its singular surfaces by sign set with elliptic parts, and the modification the
  // same as `modify` of that config on its own.
  const nlohmann::json meshes = json_of(base + "/r/meshes/meshes.json");
  int elliptic = 0, singular = 0;
  for (const auto& m : meshes["meshes"])
    if (m["kind"] == "singular") ++singular, elliptic += m["elliptic_vertices"].get<int>();
  CHECK(singular == 8);  // 16 sign sets, each surface and its negative once
  CHECK(elliptic > 0);
  REQUIRE(run("modify --config " + cfg + " --out " + base + "/modify").status == 0);
  CHECK(without_times(json_of(base + "/modify/modify.json")) == json_of(base + "/r/data/modify/modify.json"));

  // The roof's maps are those of `map` with the planned arguments; its Table 3 row and its metrics are that map's.
  REQUIRE(run("map" + args["map_approx_roof"] + " --config " + cfg + " --quiet --out " + base + "/maps/map_approx_roof")
              .status == 0);
  CHECK(map_rows(base + "/maps/map_approx_roof/map.csv") == map_rows(base + "/r/data/map_approx_roof/map.csv"));
  const nlohmann::json roof = json_of(base + "/maps/map_approx_roof/summary.json");
  const auto metrics = json_of(base + "/r/report.json")["metrics"];
  CHECK(metrics["compare.roof.approx.mean_T_s.20deg"]["value"] == roof["angles"][0]["mean_T_s"]);
  CHECK(metrics["compare.pyramid_60.approx.mean_T_s.20deg"]["value"] ==
        metrics["table3.approx.mean_T_s.20deg"]["value"]);
  const std::string t3 = read_text(base + "/r/tables/arrays_table3.csv");
  CHECK(t3.find("\nroof,45," + fixed(roof["angles"][1]["mean_T_s"].get<double>(), 3) + ",") != std::string::npos);
  CHECK(t3.find(",-,") == std::string::npos);  // every array solved at every angle
  // Envelope radii: the roof's Table 1 (2 hw along x, 4 along z) and the pyramid's r(z) = 4 hw sin β.
  const std::string radii = read_text(base + "/r/tables/arrays_envelope_radii.csv");
  CHECK(radii.find("\nroof,2.000,2.000,4.000,") != std::string::npos);
  CHECK(radii.find("," + fixed(4.0 * std::sin(60.0 * 3.14159265358979323846 / 180.0), 3) + ",") != std::string::npos);
  // The figures side by side, one array to a column (the pyramid, then the roof), by their decoded pixels: each panel
  // holds its scene; the envelopes in grey shading, the singular surfaces orange inside them, the time maps in the
  // colormap. On their one colour range (viridis, darker for a shorter T) the optimal row is the darker: its T are
  // below the approximate ones.
  for (int col = 0; col < 2; ++col) {
    CAPTURE(col);
    const PanelPixels env = panel_pixels(read_png(base + "/r/figures/compare_envelope.png"), 2, 1, col, 0);
    CHECK(env.drawn > 0.5);
    CHECK(env.coloured < 0.05);
    const PanelPixels sing = panel_pixels(read_png(base + "/r/figures/compare_singular.png"), 2, 1, col, 0);
    CHECK(sing.drawn > 0.5);
    CHECK(sing.orange > 0.2);
    for (const char* a : {"20", "45"}) {
      CAPTURE(a);
      const cmgatlas::render::Image t = read_png(base + "/r/figures/compare_timemaps_" + a + "deg.png");
      const PanelPixels approx = panel_pixels(t, 2, 2, col, 0), optimal = panel_pixels(t, 2, 2, col, 1);
      CHECK(approx.coloured > 0.5);
      CHECK(optimal.coloured > 0.5);
      CHECK(optimal.luminance < 0.9 * approx.luminance);
    }
  }

  // The roof's approximate map taken from that folder (report --maps): the same report, but for the run's record.
  const Run with = run("report --preset quick --quiet --config " + cfg + " --arrays config,roof --maps " + base +
                           "/maps" + cache + " --out " + base + "/with",
                       date);
  REQUIRE_MESSAGE(with.status == 0, with.err);
  CHECK(read_text(base + "/with/index.html") == read_text(base + "/r/index.html"));
  CHECK(read_text(base + "/with/timings.js").find("\"imported\"") != std::string::npos);
}

TEST_CASE("report --arrays with a failed CMG and a 6-CMG pyramid: each from a rest state, with the growth computed") {
  // The non-paper spacecraft (θ0 = [60, -60, 60, -60], no rest state once CMG 1 is spun down).
  const std::string base = fresh_dir("report_arrays_failed");
  const std::string cfg = write_config("report_arrays_failed/scenario.toml", kScenario);
  const Run r = run("report --preset quick --quiet --no-cache --no-history --config " + cfg +
                    " --arrays pyramid:60,pyramid:60:failed=1,pyramid:60:count=6 --out " + base + "/r");
  REQUIRE_MESSAGE(r.status == 0, r.err);
  const std::string html = read_text(base + "/r/index.html");
  CHECK(html.find("No stage or solve failed.") != std::string::npos);
  // The failed array's θ0: the scenario's first angle kept, the other three a rest state of CMGs 2 to 4.
  const nlohmann::json pv = json_of(base + "/r/data/map_approx_pyramid_60_failed-1/summary.json")["provenance"];
  const std::vector<double> t0 = pv["spacecraft"]["theta0_deg"].get<std::vector<double>>();
  REQUIRE(t0.size() == 4);
  CHECK(t0[0] == 60.0);
  // CMG i of the pyramid at ψ_i: h_i = cos θ_i a_i + sin θ_i (sin β z - cos β r_i), r_i = (cos ψ_i, sin ψ_i, 0),
  // a_i = z × r_i; CMGs 2, 3, 4 at ψ = 90°, 180°, 270°.
  const double d = 3.14159265358979323846 / 180, sb = std::sin(60 * d), cb = std::cos(60 * d);
  double h[3] = {0, 0, 0};
  for (int i = 1; i < 4; ++i) {
    const double psi = 90.0 * i * d, c = std::cos(t0[static_cast<size_t>(i)] * d),
                 s = std::sin(t0[static_cast<size_t>(i)] * d);
    const double r[3] = {std::cos(psi), std::sin(psi), 0.0}, a[3] = {-r[1], r[0], 0.0};
    for (int k = 0; k < 3; ++k) h[k] += c * a[k] + s * ((k == 2 ? sb : 0.0) - cb * r[k]);
  }
  CHECK(std::sqrt(h[0] * h[0] + h[1] * h[1] + h[2] * h[2]) < 1e-9);
  CHECK(pv["array"]["failed"] == nlohmann::json::array({1}));
  // The growth sentences, each percentage from the compared maps' means (report.json's metrics).
  const auto metrics = json_of(base + "/r/report.json")["metrics"];
  auto mean = [&](const std::string& key, const char* angle) {
    return metrics["compare." + key + ".optimal.mean_T_s." + angle]["value"].get<double>();
  };
  auto pct = [](double d) { return std::string(d >= 0 ? "+" : "") + fixed(d, 1) + "%"; };
  const std::string grows =
      "without CMG 1 against the pyramid 60.0° (a CMG failed), the minimum time grows at 20, 45 "
      "deg: optimal mean " +
      pct(100 * (mean("pyramid_60_failed-1", "20deg") / mean("pyramid_60", "20deg") - 1)) + ", " +
      pct(100 * (mean("pyramid_60_failed-1", "45deg") / mean("pyramid_60", "45deg") - 1));
  CHECK_MESSAGE(html.find(grows) != std::string::npos, grows);
  const double per = 100 * (std::sqrt(mean("pyramid_60_count-6", "20deg") / mean("pyramid_60", "20deg")) - 1);
  const std::string extra = "per extra CMG (geometric mean over 2) at 20, 45 deg: optimal mean " + pct(per);
  CHECK_MESSAGE(html.find(extra) != std::string::npos, extra);
  CHECK(per < 0.0);  // two more CMGs of the same wheels: a larger envelope, shorter maneuvers
}

TEST_CASE(
    "The History section of a first run is one sentence, with no trend figure or stage, and from the second run on it "
    "plots the trends, and the progress counts the stages that run") {
  const std::string base = fresh_dir("pipeline_first_run");
  const std::string flags = " --preset quick --cache " + base + "/cache --history " + base + "/history.sqlite --out ";
  const std::string env = "SOURCE_DATE_EPOCH=1700000000 CMGATLAS_COMMIT=abcd00000001";
  auto history_of = [&](const std::string& rep) {
    const std::string t = read_text(base + "/" + rep + "/history.js");
    const std::string prefix = "window.cmgatlasHistory = ";
    REQUIRE(t.rfind(prefix, 0) == 0);
    return nlohmann::json::parse(t.substr(prefix.size(), t.rfind(';') - prefix.size()));
  };
  // From the progress lines "report [k/n] STAGE: ok ...": the history plots that ran, and that every line names the
  // same n and the last stage is the n-th (the plan is what runs).
  auto check_progress = [](const Run& r) {
    const std::string all = r.out + r.err;
    std::set<std::string> totals, plots;
    int last = 0;
    for (size_t p = all.find("report ["); p != std::string::npos; p = all.find("report [", p + 1)) {
      const size_t slash = all.find('/', p), close = all.find(']', p);
      totals.insert(all.substr(slash + 1, close - slash - 1));
      last = std::max(last, std::stoi(all.substr(p + 8, slash - p - 8)));
      const size_t name_end = all.find(':', close + 16);  // after "] plot: history NAME"
      if (all.compare(close + 2, 14, "plot: history ") == 0 && all.compare(name_end, 4, ": ok") == 0)
        plots.insert(all.substr(close + 2, name_end - close - 2));
    }
    REQUIRE(totals.size() == 1);
    CHECK(std::to_string(last) == *totals.begin());
    return plots.size();
  };
  const Run first = run("report" + flags + base + "/r1", env);
  REQUIRE_MESSAGE(first.status == 0, first.err);
  const nlohmann::json h1 = history_of("r1");
  CHECK(h1["figures"].empty());
  REQUIRE(h1["paragraphs"].size() == 1);
  CHECK(h1["paragraphs"][0] ==
        "This is the first recorded run of preset quick and this scenario in the history database (run 1); trends "
        "appear from the second run.");
  CHECK(h1["table"]["rows"].size() == 1);
  CHECK_FALSE(fs::exists(base + "/r1/history"));
  CHECK(check_progress(first) == 0);
  const Run second = run("report" + flags + base + "/r2", env);
  REQUIRE_MESSAGE(second.status == 0, second.err);
  const nlohmann::json h2 = history_of("r2");
  CHECK(h2["paragraphs"][0].get<std::string>().rfind("The last 2 runs of this preset and scenario", 0) == 0);
  CHECK(h2["figures"].size() == 6);
  for (const auto& f : h2["figures"]) CHECK(fs::exists(base + "/r2/" + f["image"].get<std::string>()));
  CHECK(check_progress(second) == 6);
  // The page itself does not change with the history: it draws history.js.
  CHECK(read_text(base + "/r1/index.html") == read_text(base + "/r2/index.html"));
}
