// Data files carry their own length (summary.json records map.csv's rows and SHA-256), and no degenerate data hangs a
// figure or gives a mesh of NaN: the reproductions of issue 30, each exit 0 with a result or exit 2 with a message.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <string>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "app/cli_run.h"
#include "io/csv.h"
#include "io/sha256.h"
#include "test_support.h"

using cmgatlas::test::fresh_dir;
using cmgatlas::test::read_text;
using cmgatlas::test::run;
using cmgatlas::test::Run;
using cmgatlas::test::write_config;
using cmgatlas::test::write_file;
namespace fs = std::filesystem;

namespace {

// Each command in a shell time limit: 124 means it hung.
const std::string kLimit = "timeout 120";

// A copy of the map folder `from` at `to`.
std::string copy_map(const std::string& from, const std::string& to) {
  fs::remove_all(to);
  fs::create_directories(fs::path(to).parent_path());
  fs::copy(from, to, fs::copy_options::recursive);
  return to;
}

// DIR/map.csv replaced by `csv` and DIR/summary.json's record of it made to match, as if a map had computed it: the
// readers' own checks of the values are then what is tested.
void rewrite_map(const std::string& dir, const std::string& csv) {
  write_file(dir + "/map.csv", csv);
  nlohmann::json j = nlohmann::json::parse(read_text(dir + "/summary.json"));
  j["tables"]["map.csv"] = {{"rows", cmgatlas::io::parse_csv(csv, "map.csv").rows.size()},
                            {"sha256", cmgatlas::io::sha256_hex(csv)}};
  write_file(dir + "/summary.json", j.dump(2));
}

// The CSV with column `name` of data row r (0-based) set to value(r, old value); "" keeps it.
std::string with_column(const std::string& csv, const std::string& name,
                        const std::function<std::string(size_t, const std::string&)>& value) {
  const cmgatlas::io::CsvTable t = cmgatlas::io::parse_csv(csv, "map.csv");
  const size_t c = static_cast<size_t>(std::find(t.header.begin(), t.header.end(), name) - t.header.begin());
  REQUIRE(c < t.header.size());
  std::string out = cmgatlas::io::csv_line(t.header);
  for (size_t r = 0; r < t.rows.size(); ++r) {
    std::vector<std::string> f = t.rows[r];
    if (const std::string v = value(r, f[c]); !v.empty()) f[c] = v;
    out += cmgatlas::io::csv_line(f);
  }
  return out;
}

// The first `rows` data rows of a CSV without quoted line breaks.
std::string first_rows(const std::string& csv, size_t rows) {
  size_t end = 0;
  for (size_t i = 0; i <= rows; ++i) end = csv.find('\n', end) + 1;
  return csv.substr(0, end);
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The commands that read a map folder DIR (mesh, render, plot, merge), each writing under OUT.
std::vector<std::string> readers(const std::string& dir, const std::string& out) {
  return {"mesh timemap --map " + dir + " --out " + out + "/mesh",
          "render timemap --map " + dir + " --size 64x48 --out " + out + "/t.png",
          "plot heatmap --map " + dir + " --out " + out + "/h.png",
          "plot histogram --map " + dir + " --out " + out + "/hist.png", "merge --out " + out + "/merged " + dir};
}

}  // namespace

TEST_CASE("A map.csv cut short at a row boundary, edited, or without a record in summary.json is refused (exit 2)") {
  const std::string base = fresh_dir("data_files_cut");
  REQUIRE(run("map --grid latlong:90 --angles-deg 10,30 --no-attitude --quiet --out " + base + "/m").status == 0);
  const std::string csv = read_text(base + "/m/map.csv");
  const auto summary = nlohmann::json::parse(read_text(base + "/m/summary.json"));
  REQUIRE(summary["tables"]["map.csv"]["rows"] == 12);  // 6 directions at 2 angles
  CHECK(summary["tables"]["map.csv"]["sha256"] == cmgatlas::io::sha256_hex(csv));
  struct Case {
    std::string name;
    std::function<std::string(const std::string& dir)> expected;  // what a reader of the map folder DIR says
    std::function<void(const std::string& dir)> damage;
  };
  const std::vector<Case> cases = {
      {"cut", [](const std::string& d) { return d + "/map.csv: 5 rows, " + d + "/summary.json says 12"; },
       [&](const std::string& d) { write_file(d + "/map.csv", first_rows(csv, 5)); }},
      {"edited", [](const std::string& d) { return d + "/map.csv: checksum does not match " + d + "/summary.json"; },
       [&](const std::string& d) {  // one T_s a little longer: still a valid table
         write_file(d + "/map.csv", with_column(csv, "T_s", [](size_t r, const std::string& v) {
                      return r == 3 ? std::to_string(std::stod(v) * 1.001) : "";
                    }));
       }},
      {"older",
       [](const std::string& d) {
         return d + "/summary.json: tables.\"map.csv\": missing (written by an older cmgatlas";
       },
       [&](const std::string& d) {
         nlohmann::json j = summary;
         j.erase("tables");
         write_file(d + "/summary.json", j.dump(2));
       }},
      {"no_summary", [](const std::string& d) { return d; },  // and "summary.json", as every message here
       [](const std::string& d) { fs::remove(d + "/summary.json"); }}};
  for (const Case& c : cases) {
    CAPTURE(c.name);
    const std::string dir = copy_map(base + "/m", base + "/" + c.name);
    c.damage(dir);
    for (const std::string& cmd : readers(dir, base + "/out_" + c.name)) {
      CAPTURE(cmd);
      const Run r = run(cmd, kLimit);
      CHECK(r.status == 2);
      CHECK_MESSAGE(has(r.err, c.expected(dir)), r.err);
      CHECK(has(r.err, "summary.json"));
    }
    CHECK_FALSE(fs::exists(base + "/out_" + c.name));  // nothing written half-way
    // The report's --maps reads its folders with the same rule, before any work.
    const std::string maps = base + "/maps_" + c.name;
    copy_map(dir, maps + "/map_approx");
    const Run report = run(
        "report --preset quick --quiet --no-cache --no-history --maps " + maps + " --out " + base + "/report_" + c.name,
        kLimit);
    CHECK(report.status == 2);
    CHECK_MESSAGE(has(report.err, "--maps = " + maps + ": " + c.expected(maps + "/map_approx")), report.err);
    CHECK_FALSE(fs::exists(base + "/report_" + c.name));
  }
}

TEST_CASE("Ratios and times equal but for rounding (0.2 +- 4e-17): every figure and mesh of the map is drawn") {
  const std::string base = fresh_dir("data_files_flat");
  REQUIRE(run("map --grid latlong:90 --angles-deg 30 --optimal --no-attitude --quiet --out " + base + "/m").status ==
          0);
  const std::string csv = read_text(base + "/m/map.csv");
  const std::string near[] = {"0.19999999999999996", "0.2", "0.20000000000000004"};
  const std::string T[] = {"99.99999999999999", "100", "100.00000000000001"};
  std::string flat = with_column(csv, "optimal_ratio", [&](size_t r, const std::string&) { return near[r % 3]; });
  flat = with_column(flat, "T_s", [&](size_t r, const std::string&) { return T[r % 3]; });
  flat = with_column(flat, "optimal_T_s", [&](size_t r, const std::string&) { return T[(r + 1) % 3]; });
  rewrite_map(base + "/m", flat);
  const std::string m = base + "/m", out = base + "/out";
  for (const std::string& cmd : {"plot histogram --map " + m + " --out " + out + "/hist.png",
                                 "plot heatmap --kind ratio --map " + m + " --out " + out + "/ratio.svg",
                                 "plot heatmap --kind approx --map " + m + " --out " + out + "/approx.png",
                                 "render timemap --kind ratio --map " + m + " --size 96x72 --out " + out + "/r.png",
                                 "mesh timemap --json --map " + m + " --format ply --out " + out + "/mesh"}) {
    CAPTURE(cmd);
    const Run r = run(cmd, kLimit);
    CHECK_MESSAGE(r.status == 0, r.err);  // 124: it hung, as PLplot's tick loop did on a span of 2 to 4 ulps
    CHECK_FALSE(has(r.out + r.err, "nan"));
  }
  for (const char* f : {"hist.png", "ratio.svg", "approx.png", "r.png", "mesh/meshes.json"})
    CHECK(fs::exists(out + "/" + f));
  // The colour ranges around the values, 0.1% to each side.
  const auto meshes = nlohmann::json::parse(read_text(out + "/mesh/meshes.json"))["meshes"];
  REQUIRE(meshes.size() == 3);
  CHECK(meshes[2]["name"] == "timemap_ratio_30deg");
  CHECK(meshes[2]["color_range"][0].get<double>() == doctest::Approx(0.1998));
  CHECK(meshes[2]["color_range"][1].get<double>() == doctest::Approx(0.2002));
}

TEST_CASE("mesh refuses a time-map radius of 1e300 and a direction given twice, naming the rows (exit 2)") {
  const std::string base = fresh_dir("data_files_radius");
  REQUIRE(run("map --grid latlong:90 --angles-deg 30 --optimal --no-attitude --quiet --out " + base + "/m").status ==
          0);
  const std::string csv = read_text(base + "/m/map.csv");
  const std::string huge = copy_map(base + "/m", base + "/huge");
  rewrite_map(huge,
              with_column(csv, "optimal_ratio", [](size_t r, const std::string&) { return r == 2 ? "1e300" : ""; }));
  const std::string twice = copy_map(base + "/m", base + "/twice");
  rewrite_map(twice, csv + first_rows(csv, 2).substr(first_rows(csv, 1).size()));  // row 2 (line 3) again, line 8
  for (const auto& [dir, expected] :
       {std::pair{huge, "huge/map.csv:4 (optimal_ratio) = 1e+300: a time map's radius must be in (0, 1e+100]"},
        std::pair{twice, "twice/map.csv:3 and line 8: direction 1 (1, 0, 0) twice at 30 deg"}}) {
    for (const std::string& cmd : {"mesh timemap --map " + dir + " --out " + dir + "_mesh",
                                   "render timemap --map " + dir + " --size 64x48 --out " + dir + "_t.png",
                                   "plot heatmap --map " + dir + " --out " + dir + "_h.png"}) {
      CAPTURE(cmd);
      const Run r = run(cmd, kLimit);
      CHECK(r.status == 2);
      CHECK_MESSAGE(has(r.err, expected), r.err);
      CHECK_FALSE(has(r.out + r.err, "nan"));
      CHECK_FALSE(has(r.out, "inf"));
    }
    CHECK_FALSE(fs::exists(dir + "_mesh"));
  }
}

TEST_CASE("report --maps refuses a folder it has no use for, an empty one too (README), before any work") {
  const std::string base = fresh_dir("data_files_maps_extra");
  REQUIRE(run("map --grid latlong:30 --angles-deg 5,10,30,60 --mode paper --no-attitude --quiet --out " + base +
              "/maps/map_approx")
              .status == 0);
  fs::create_directories(base + "/maps/extra");
  fs::create_directories(base + "/maps/map_optimal_free.tmp-123");  // a killed merge's: not the user's mistake
  const Run r = run(
      "report --preset quick --quiet --no-cache --no-history --maps " + base + "/maps --out " + base + "/r", kLimit);
  CHECK(r.status == 2);
  CHECK_MESSAGE(has(r.err, "--maps = " + base +
                               "/maps: extra is not a map of the report (its maps are map_approx, "
                               "map_optimal_free, map_optimal_initial)"),
                r.err);
  CHECK_FALSE(fs::exists(base + "/r"));
}

TEST_CASE(
    "A quick report from a free-path map equal but for rounding draws every figure, and a baseline at a path with "
    "a check mark gives tables that pdflatex compiles") {
  const std::string base = fresh_dir("data_files_report");
  // The report's own free-path map (its planned arguments), its times and ratios then made equal but for rounding.
  const std::string free = base + "/maps/map_optimal_free";
  REQUIRE(run("map --grid latlong:90 --angles-deg 5,10,30,60 --mode paper --no-attitude --optimal --final-gimbals "
              "free --path free --starts 1 --nodes auto --max-nodes 256 --quiet --out " +
              free)
              .status == 0);
  const std::string near[] = {"0.19999999999999996", "0.2", "0.20000000000000004"};
  const std::string T[] = {"99.99999999999999", "100", "100.00000000000001"};
  std::string flat = with_column(read_text(free + "/map.csv"), "optimal_ratio",
                                 [&](size_t r, const std::string& v) { return v.empty() ? "" : near[r % 3]; });
  flat = with_column(flat, "T_s", [&](size_t r, const std::string&) { return T[r % 3]; });
  rewrite_map(free, flat);
  const std::string old = base + "/old\xE2\x9C\x93";  // U+2713 in the baseline's path (issue 30)
  fs::create_directories(old);
  write_file(old + "/report.json", "{\"metrics\": {}}");
  const Run r = run("report --preset quick --quiet --no-cache --no-history --maps " + base + "/maps --baseline '" +
                        old + "' --out " + base + "/r",
                    kLimit);
  REQUIRE_MESSAGE(r.status == 0, r.out << r.err);  // 124: a figure hung; 3: a figure failed
  for (const char* f : {"heatmaps_5deg.png", "heatmap_ratio_5deg.png", "heatmaps_overview.png"})
    CHECK(fs::exists(base + "/r/figures/" + f));
  const std::string tex = read_text(base + "/r/tables/baseline.tex");
  CHECK(has(tex, "old\\ensuremath{\\surd}"));
  const std::string compile = "bash " + std::string(CMGATLAS_SOURCE_DIR) + "/tests/reports/compile_tex.sh " + base +
                              "/r > " + base + "/tex.txt 2>&1";
  CHECK_MESSAGE(std::system(compile.c_str()) == 0, read_text(base + "/tex.txt"));
}
