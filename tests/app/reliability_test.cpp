// The CLI holds for the values a person types, contains crashes, names bad input, and never loses a report.
#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <thread>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "app/cli_run.h"
#include "atlas/runner/stage_runner.h"
#include "test_support.h"

using cmgatlas::test::fresh_dir;
using cmgatlas::test::read_text;
using cmgatlas::test::run;
using cmgatlas::test::Run;
using cmgatlas::test::write_config;
namespace fs = std::filesystem;

namespace {

// hw = 0.01 * 2^k: the first data byte of the singular PLY was 0x0A (the low byte of the float 2hw), which assimp
// 5.2.5's PLY reader skipped, reading the rest one byte off; its JoinIdenticalVertices then crashed.
const char* const kCrashHw[] = {"0.0025", "0.005", "0.01", "0.02", "0.04", "0.08", "0.16", "0.32", "0.64", "1.28"};

// Every file under `dir` (relative path -> content).
std::map<std::string, std::string> snapshot(const std::string& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) out[fs::relative(e.path(), dir).string()] = read_text(e.path().string());
  return out;
}

// Starts `cmgatlas ARGS` in the background and returns its pid.
pid_t start(const std::string& args) {
  const std::string pid_file = std::string(CMGATLAS_TEST_TMP) + "/bg." + std::to_string(getpid()) + ".pid";
  const std::string cmd = std::string(CMGATLAS_BINARY) + " " + args + " >/dev/null 2>&1 & echo $! > " + pid_file;
  REQUIRE(std::system(cmd.c_str()) == 0);
  return static_cast<pid_t>(std::stol(read_text(pid_file)));
}

bool is_running(pid_t pid) { return kill(pid, 0) == 0; }

std::vector<std::string> temporaries_beside(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(fs::path(dir).parent_path()))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) out.push_back(e.path().string());
  return out;
}

}  // namespace

TEST_CASE("mesh singular and mesh all hold for hw = 0.01 * 2^k, every format read back face by face") {
  const std::string base = fresh_dir("crash_hw");
  for (const char* hw : kCrashHw) {
    CAPTURE(hw);
    const std::string cfg =
        write_config("crash_hw/hw" + std::string(hw) + ".toml",
                     "[spacecraft]\nhw_Nms = " + std::string(hw) + "\n[map]\ngrid = \"latlong:45\"\n");
    for (const char* what : {"singular", "all"}) {
      CAPTURE(what);
      const std::string out = base + "/" + hw + "_" + what;
      const Run r = run(std::string("mesh ") + what + " --resolution 3 --json --config " + cfg + " --out " + out);
      REQUIRE(r.signal == 0);
      CHECK(r.status == 0);
      const auto j = nlohmann::json::parse(r.out);
      int files = 0;
      for (const auto& m : j["meshes"])
        for (const auto& f : m["files"]) {
          CHECK_MESSAGE(f["round_trip_ok"] == true, f.dump());
          ++files;
        }
      CHECK(files >= 4);
    }
  }
}

TEST_CASE("report --preset quick with hw = 0.02 completes, its meshes stage included") {
  const std::string base = fresh_dir("crash_report");
  const std::string cfg = write_config("crash_report/c.toml", "[spacecraft]\nhw_Nms = 0.02\n");
  const Run r = run("report --preset quick --quiet --config " + cfg + " --out " + base + "/r");
  REQUIRE(r.signal == 0);
  REQUIRE((r.status == 0 || r.status == 3));  // 3: a stage failed (named in the report), never a crash
  // --quiet prints its one line on stdout for 0, on stderr for 3 (after what libraries print there); the stages'
  // outcomes are in timings.js and the failures (a crash: "crashed: killed by signal N") in index.html.
  if (r.status == 0)
    CHECK(r.out.rfind("ok: ", 0) == 0);
  else
    CHECK(("\n" + r.err).find("\ncmgatlas: report: failed: ") != std::string::npos);
  const std::string timings = read_text(base + "/r/timings.js"), prefix = "window.cmgatlasTimings = ";
  REQUIRE(timings.rfind(prefix, 0) == 0);
  const nlohmann::json stages =
      nlohmann::json::parse(timings.substr(prefix.size(), timings.rfind(';') - prefix.size()))["stages"];
  std::map<std::string, std::string> status;
  for (const auto& st : stages) status[st["stage"].get<std::string>()] = st["status"].get<std::string>();
  CHECK(status.at("meshes") == "ok");
  const std::string html = read_text(base + "/r/index.html");
  REQUIRE_FALSE(html.empty());
  CHECK(html.find("crashed") == std::string::npos);
  CHECK(fs::exists(base + "/r/meshes/singular.glb"));
  CHECK(fs::exists(base + "/r/meshes/singular.ply"));
  CHECK(temporaries_beside(base + "/r").empty());
}

TEST_CASE("A stage that crashes is shown as failed, the stages that need it are skipped, and the report completes") {
  const std::string base = fresh_dir("fault");
  const Run r =
      run("report --preset quick --out " + base + "/r", "CMGATLAS_FAULT_STAGE='optimal map (final gimbals free)'");
  CHECK(r.status == 3);
  CHECK(r.out.find("failed: stage optimal map (final gimbals free): crashed: killed by signal 11") !=
        std::string::npos);
  const std::string html = read_text(base + "/r/index.html");
  REQUIRE_FALSE(html.empty());
  CHECK(html.find("killed by signal 11") != std::string::npos);
  CHECK(html.find("skipped: it needs stage") != std::string::npos);
  // What needs the free/free map is skipped; what does not still ran.
  CHECK_FALSE(fs::exists(base + "/r/figures/timemap_optimal_5deg.png"));
  CHECK_FALSE(fs::exists(base + "/r/meshes/singular.glb"));
  CHECK(fs::exists(base + "/r/figures/heatmap_approx_5deg.png"));
  CHECK(fs::exists(base + "/r/figures/timemap_optimal_initial_5deg.png"));
  CHECK(fs::exists(base + "/r/figures/fig9.png"));
  CHECK(fs::exists(base + "/r/figures/fig10_error.png"));
  const auto j = nlohmann::json::parse(read_text(base + "/r/report.json"));
  CHECK(j["metrics"]["report.failures"]["value"].get<double>() >= 2.0);
  CHECK(temporaries_beside(base + "/r").empty());
}

TEST_CASE("SIGKILL in the middle leaves the previous report as it was, and a second run at once is refused") {
  const std::string base = fresh_dir("kill");
  const std::string out = base + "/r";
  // Without the cache, so that the second run is still in its stages when it is killed.
  REQUIRE(run("report --preset quick --quiet --no-cache --out " + out).status == 0);
  const auto before = snapshot(out);
  REQUIRE(before.size() > 40);
  const pid_t pid = start("report --preset quick --quiet --no-cache --no-history --out " + out);
  // Its temporary folder, r.tmp-XXXXXX (a unique name): wait until it is well into its stages.
  std::string tmp;
  for (int i = 0; i < 200 && !fs::exists(tmp + "/data/map_optimal_free/map.csv"); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    const std::vector<std::string> t = temporaries_beside(out);
    if (t.size() == 1) tmp = t[0];
  }
  REQUIRE(fs::exists(tmp + "/data/map_approx/map.csv"));
  // A second run into the same folder stops at once and names the first.
  const auto t0 = std::chrono::steady_clock::now();
  const Run second = run("report --preset quick --quiet --out " + out);
  CHECK(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < 5.0);
  CHECK(second.status == 1);
  CHECK(second.err.find("another cmgatlas run (pid " + std::to_string(pid) + ")") != std::string::npos);
  REQUIRE(is_running(pid));
  kill(pid, SIGKILL);
  for (int i = 0; i < 50 && is_running(pid); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));  // its stage and worker processes die with it
  CHECK(snapshot(out) == before);
  // The next run cleans up what the killed one left, and replaces the report whole.
  REQUIRE(run("report --preset quick --quiet --out " + out).status == 0);
  CHECK(temporaries_beside(out).empty());
  // The same files but for the History section's trend figures, which a second recorded run adds.
  const auto files_but_trends = [](const std::map<std::string, std::string>& snap) {
    std::set<std::string> names;
    for (const auto& [name, bytes] : snap)
      if (name.rfind("history/", 0) != 0 && name.rfind("figures/history", 0) != 0) names.insert(name);
    return names;
  };
  CHECK(files_but_trends(snapshot(out)) == files_but_trends(before));
}

TEST_CASE("Bad input to report exits 2, names the field, and leaves nothing behind") {
  const std::string base = fresh_dir("report_bad");
  const Run sde = run("report --preset quick --quiet --out " + base + "/a", "SOURCE_DATE_EPOCH=yesterday");
  CHECK(sde.status == 2);
  CHECK(sde.err.find("SOURCE_DATE_EPOCH = \"yesterday\"") != std::string::npos);
  CHECK_FALSE(fs::exists(base + "/a"));
  CHECK(temporaries_beside(base + "/a").empty());
  fs::create_directories(base + "/old");
  write_config(
      "report_bad/old/report.json",
      R"({"metrics": {"table3.approx.mean_T_s.5deg": {"value": "fast", "tolerance": 0.1, "relative": true}}})");
  const Run bl = run("report --preset quick --quiet --out " + base + "/b --baseline " + base + "/old");
  CHECK(bl.status == 2);
  CHECK(bl.err.find("metrics.table3.approx.mean_T_s.5deg.value: must be a finite number") != std::string::npos);
  CHECK_FALSE(fs::exists(base + "/b"));
  write_config("report_bad/old/report.json",
               "{\"metrics\": {\"x\": {\"value\": 1, \"tolerance\": -1, \"relative\": false}}");
  CHECK(run("report --preset quick --quiet --out " + base + "/b --baseline " + base + "/old")
            .err.find("not valid JSON") != std::string::npos);
  const Run off_grid = run("report --preset quick --eigen-grid latlong:45 --quiet --out " + base + "/e");
  CHECK(off_grid.status == 2);
  CHECK(off_grid.err.find("--eigen-grid = latlong:45: direction") != std::string::npos);
  CHECK(off_grid.err.find("is not on the optimal maps' grid latlong:90") != std::string::npos);
  const Run bad_spec = run("report --preset quick --eigen-grid icosphere:x --quiet --out " + base + "/e");
  CHECK(bad_spec.status == 2);
  CHECK(bad_spec.err.find("--eigen-grid") != std::string::npos);
  CHECK_FALSE(fs::exists(base + "/e"));
  write_config("report_bad/file", "not a folder");
  const Run notdir = run("report --preset quick --quiet --out " + base + "/file");
  CHECK(notdir.status == 2);
  CHECK(notdir.err.find("exists and is not a folder") != std::string::npos);
  for (const char* out : {"/", ".", "..", "./"}) {
    CAPTURE(out);
    const Run r = run(std::string("report --preset quick --quiet --out ") + out);
    CHECK(r.status == 2);
    CHECK(r.err.find("must name a folder of its own") != std::string::npos);
  }
}

TEST_CASE("merge refuses malformed tables, other scenarios, other grids, duplicate and missing shards") {
  const std::string base = fresh_dir("merge_bad");
  const std::string common = " --angles-deg 10,30 --no-attitude --quiet";
  REQUIRE(run("map --grid latlong:90" + common + " --shard 0/2 --out " + base + "/s0").status == 0);
  REQUIRE(run("map --grid latlong:90" + common + " --shard 1/2 --out " + base + "/s1").status == 0);
  REQUIRE(run("merge --out " + base + "/ok " + base + "/s0 " + base + "/s1").status == 0);
  const std::string hw = write_config("merge_bad/hw.toml", "[spacecraft]\nhw_Nms = 0.08\n");
  REQUIRE(run("map --grid latlong:90" + common + " --config " + hw + " --shard 1/2 --out " + base + "/other").status ==
          0);
  REQUIRE(run("map --grid latlong:45" + common + " --shard 1/2 --out " + base + "/grid").status == 0);
  auto merge = [&](const std::string& shards) { return run("merge --out " + base + "/m " + shards); };
  const Run other = merge(base + "/s0 " + base + "/other");
  CHECK(other.status == 2);
  CHECK(other.err.find("spacecraft.hw_Nms = 0.08 here, 0.05 in the first") != std::string::npos);
  const Run grid = merge(base + "/s0 " + base + "/grid");
  CHECK(grid.status == 2);
  CHECK(grid.err.find("grid = \"latlong:45\" here, \"latlong:90\" in the first") != std::string::npos);
  CHECK(merge(base + "/s0 " + base + "/s0 " + base + "/s1").err.find("is given twice") != std::string::npos);
  CHECK(merge(base + "/s1").err.find("shard 0/2 is missing") != std::string::npos);
  // A non-numeric cell and a missing column are named by file, line and column.
  const std::string csv = read_text(base + "/s1/map.csv");
  const size_t row2 = csv.find('\n') + 1;
  std::string bad = csv;
  const size_t t_col = 11;  // T_s
  size_t pos = row2;
  for (size_t i = 0; i < t_col; ++i) pos = bad.find(',', pos) + 1;
  bad.replace(pos, bad.find(',', pos) - pos, "fast");
  write_config("merge_bad/s1/map.csv", bad);
  const Run cell = merge(base + "/s0 " + base + "/s1");
  CHECK(cell.status == 2);
  CHECK(cell.err.find("s1/map.csv:2:12 (T_s) = \"fast\": not a finite number") != std::string::npos);
  // The T_gimbal_s column (the 13th) dropped from the header and every row.
  write_config("merge_bad/s1/map.csv",
               std::regex_replace(csv, std::regex("^((?:[^,\n]*,){12})[^,\n]*,", std::regex::multiline), "$1"));
  const Run col = merge(base + "/s0 " + base + "/s1");
  CHECK(col.status == 2);
  CHECK(col.err.find("s1/map.csv:1:13: column \"T_c_s\", expected \"T_gimbal_s\"") != std::string::npos);
  CHECK_FALSE(fs::exists(base + "/m"));
}

TEST_CASE("plot and mesh read a map table with the same rules: an empty number is named, never read as 0") {
  const std::string base = fresh_dir("table_bad");
  REQUIRE(run("map --grid latlong:45 --angles-deg 30 --no-attitude --quiet --out " + base + "/map").status == 0);
  const std::string csv = read_text(base + "/map/map.csv");
  // Row 3's T_s (column 12) emptied: the row says "ok", so the value is required.
  size_t pos = 0;
  for (int line = 1; line < 3; ++line) pos = csv.find('\n', pos) + 1;
  for (int i = 0; i < 11; ++i) pos = csv.find(',', pos) + 1;
  std::string bad = csv;
  bad.erase(pos, csv.find(',', pos) - pos);
  write_config("table_bad/map/map.csv", bad);
  for (const std::string& cmd : {"plot heatmap --map " + base + "/map --out " + base + "/h.png",
                                 "mesh timemap --map " + base + "/map --out " + base + "/mesh",
                                 "render timemap --map " + base + "/map --size 64x48 --out " + base + "/t.png"}) {
    CAPTURE(cmd);
    const Run r = run(cmd);
    CHECK(r.status == 2);
    CHECK(r.err.find("map/map.csv:3:12 (T_s): empty, expected a number") != std::string::npos);
  }
  CHECK_FALSE(fs::exists(base + "/h.png"));
  CHECK_FALSE(fs::exists(base + "/t.png"));
}

TEST_CASE("map --out replaces a map folder whole, and refuses a folder that holds files of the user's") {
  const std::string base = fresh_dir("map_out_folder");
  const std::string args = "map --grid latlong:60 --angles-deg 10 --no-attitude --quiet --out " + base + "/m";
  REQUIRE(run(args).status == 0);
  REQUIRE(run(args).status == 0);  // a map folder of its own is replaced
  CHECK(std::filesystem::exists(base + "/m/map.csv"));
  write_config("map_out_folder/m/notes.txt", "mine");
  const Run refused = run(args);
  CHECK(refused.status == 2);
  CHECK_MESSAGE(refused.err.find("--out = " + base +
                                 "/m: is a cmgatlas map output, but holds notes.txt, which cmgatlas "
                                 "did not write there") != std::string::npos,
                refused.err);
  // A folder of the user's that merely holds files of a map's names is not taken for one.
  write_config("map_out_folder/u/map.csv", "mine");
  const Run user = run("map --grid latlong:60 --angles-deg 10 --no-attitude --quiet --out " + base + "/u");
  CHECK(user.status == 2);
  CHECK(user.err.find("was not written by cmgatlas") != std::string::npos);
  CHECK(read_text(base + "/u/map.csv") == "mine");
  CHECK(read_text(base + "/m/notes.txt") == "mine");
  for (const auto& e : std::filesystem::directory_iterator(base))  // no temporary folder left behind
    CHECK(e.path().filename().string().find(".tmp-") == std::string::npos);
}

TEST_CASE("A figure job that outlives its time limit is killed and failed, and the jobs after it still run") {
  const std::string base = fresh_dir("batch_time_limit");
  cmgatlas::atlas::RunnerOptions options;
  options.dir = base;
  options.batch_job_time_limit_s = 0.5;  // the test hook: the report's default is 300 s
  cmgatlas::atlas::StageRunner runner(options);
  auto writes = [&](const std::string& file) {
    return [&base, file] {
      cmgatlas::test::write_file(base + "/" + file, "drawn");
      return std::string("wrote ") + file;
    };
  };
  const auto hangs = [] {  // as a figure whose plot never ends
    std::this_thread::sleep_for(std::chrono::seconds(60));
    return std::string("never");
  };
  const auto t0 = std::chrono::steady_clock::now();
  runner.run_batch({{"before", {}, writes("before.txt"), {"before.txt"}, nullptr},
                    {"hangs", {}, hangs, {}, nullptr},
                    {"after", {}, writes("after.txt"), {"after.txt"}, nullptr},
                    {"hangs too", {}, hangs, {}, nullptr},
                    {"last", {}, writes("last.txt"), {"last.txt"}, nullptr}});
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(wall_s < 20.0);  // two limits of 0.5 s and three short jobs, not two minutes of sleep
  std::map<std::string, cmgatlas::atlas::StageRecord> by_name;
  for (const auto& r : runner.records()) by_name[r.name] = r;
  REQUIRE(by_name.size() == 5);
  for (const char* name : {"hangs", "hangs too"}) {
    CAPTURE(name);
    CHECK_FALSE(by_name[name].ok);
    CHECK(by_name[name].message == "timed out after 0.5 s");
  }
  for (const char* name : {"before", "after", "last"}) {
    CAPTURE(name);
    CHECK(by_name[name].ok);
    CHECK(by_name[name].output == std::string("wrote ") + name + ".txt");
    CHECK(read_text(base + "/" + name + ".txt") == "drawn");
  }
  CHECK(runner.failed_count() == 2);
}
