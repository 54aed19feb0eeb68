// Nightly report builds: the stage cache, the run history with its trends, and a run a scheduler can own.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "app/cli_run.h"
#include "render/png_writer.h"
#include "test_support.h"

namespace fs = std::filesystem;
using cmgatlas::test::fresh_dir;
using cmgatlas::test::read_text;
using cmgatlas::test::run;
using cmgatlas::test::Run;
using cmgatlas::test::write_config;

namespace {

// Not the paper's spacecraft; %KP% and %J11% are replaced to change one value.
constexpr const char* kScenario = R"([spacecraft]
J_kgm2 = [[%J11%, 0.05, 0], [0.05, 1.1, 0], [0, 0, 1.6]]
hw_Nms = 0.08
gimbal_rate_max_rad_s = 1.2
gimbal_accel_max_rad_s2 = 2.5
theta0_deg = [40, -40, 40, -40]

[maneuver]
axis = [0, 1, 1]
angle_deg = 35

[map]
angles_deg = [15, 50]

[control]
kp_Nm = %KP%
kd_Nms_rad = 4
)";

std::string scenario(const std::string& kp, const std::string& j11) {
  std::string s = kScenario;
  s.replace(s.find("%KP%"), 4, kp);
  s.replace(s.find("%J11%"), 5, j11);
  return s;
}

nlohmann::json js_document(const std::string& path, const std::string& prefix) {
  const std::string t = read_text(path);
  REQUIRE(t.rfind(prefix, 0) == 0);
  return nlohmann::json::parse(t.substr(prefix.size(), t.rfind(';') - prefix.size()));
}

// The x centres [px] of a trend figure's markers, left to right: the columns holding at least 6 pixels one above the
// other in a colour (the channels more than 60 apart, as the plot palette's are and the axes', text's and grid's
// greys are not), grouped when at most 3 px apart. A marker is a filled circle about 9 px across; the series' lines,
// the legend's samples and the dashed mark of a move are thinner than that.
std::vector<double> marker_columns(const cmgatlas::render::Image& img) {
  std::vector<std::pair<int, int>> groups;
  for (int x = 0; x < img.width; ++x) {
    int run = 0, longest = 0;
    for (int y = 0; y < img.height; ++y) {
      const std::uint8_t* p = &img.rgba[(static_cast<size_t>(y) * img.width + x) * 4];
      run = std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}) > 60 ? run + 1 : 0;
      longest = std::max(longest, run);
    }
    if (longest < 6) continue;
    if (!groups.empty() && x - groups.back().second <= 3)
      groups.back().second = x;
    else
      groups.emplace_back(x, x);
  }
  std::vector<double> centres;
  for (const auto& [a, b] : groups) centres.push_back(0.5 * (a + b));
  return centres;
}

// Each stage's cache use ("hit", "miss", "refreshed", "none") from a report's timings.js.
std::map<std::string, std::string> cache_use(const std::string& report) {
  std::map<std::string, std::string> out;
  const nlohmann::json timings = js_document(report + "/timings.js", "window.cmgatlasTimings = ");
  for (const auto& s : timings["stages"]) out[s["stage"].get<std::string>()] = s["cache"].get<std::string>();
  return out;
}

// The stages with cache use `use`.
std::set<std::string> stages_with(const std::map<std::string, std::string>& uses, const std::string& use) {
  std::set<std::string> out;
  for (const auto& [stage, u] : uses)
    if (u == use) out.insert(stage);
  return out;
}

// Every file under `dir` but the record of the run (timings.js, history.js, history/).
std::set<std::string> result_files(const std::string& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    if (!e.is_regular_file()) continue;
    const std::string f = fs::relative(e.path(), dir).string();
    if (f != "timings.js" && f != "history.js" && f.rfind("history/", 0) != 0) out.insert(f);
  }
  return out;
}

// A result file's text; the output marker without its entries of the record of the run (history/ holds the trend
// figures from a history's second run on).
std::string result_text(const std::string& dir, const std::string& f) {
  const std::string t = read_text(dir + "/" + f);
  if (f != ".cmgatlas-output") return t;
  std::istringstream in(t);
  std::string out;
  for (std::string l; std::getline(in, l);)
    if (l.rfind("entry history", 0) != 0) out += l + "\n";
  return out;
}

// The files of `a` that differ from `b`'s (or are missing there).
std::vector<std::string> differing(const std::string& a, const std::string& b) {
  std::vector<std::string> out;
  const std::set<std::string> fa = result_files(a), fb = result_files(b);
  for (const std::string& f : fa)
    if (!fb.count(f) || result_text(a, f) != result_text(b, f)) out.push_back(f);
  for (const std::string& f : fb)
    if (!fa.count(f)) out.push_back(f + " (missing in the first)");
  return out;
}

std::string sqlite(const std::string& db, const std::string& sql) {
  const std::string out = std::string(CMGATLAS_TEST_TMP) + "/sqlite." + std::to_string(getpid()) + ".txt";
  const std::string cmd = "sqlite3 " + db + " \"" + sql + "\" > " + out + " 2>&1";
  CHECK(std::system(cmd.c_str()) == 0);
  std::string r = read_text(out);
  while (!r.empty() && r.back() == '\n') r.pop_back();
  return r;
}

std::string join(const std::set<std::string>& s) {
  std::string out;
  for (const std::string& x : s) out += x + "; ";
  return out;
}

}  // namespace

TEST_CASE(
    "A second run reads every stage from the cache with the same result files, a changed value recomputes only the "
    "stages that depend on it, and the result equals a run without the cache") {
  const std::string base = fresh_dir("nightly_cache");
  const std::string env = "SOURCE_DATE_EPOCH=1800000000 XDG_CACHE_HOME=" + base + "/xdg";
  const std::string cfg = write_config("nightly_cache/a.toml", scenario("3", "1.3"));
  const std::string flags = " --preset quick --quiet --out ";
  const Run r1 = run("report --config " + cfg + flags + base + "/r1", env);
  REQUIRE_MESSAGE(r1.status == 0, (r1.out + r1.err));
  // timings.js lists the stages of the report's results (the trend figures come after it): each computed and stored.
  const auto use1 = cache_use(base + "/r1");
  // 3 maps, meshes, modification, simulation; envelope, singular; 9 per angle; 2 overviews; 5 plots
  CHECK(use1.size() == 33);
  CHECK(stages_with(use1, "miss").size() == use1.size());

  // Unchanged inputs: every stage from the cache, the same bytes, and the quiet run says so in one line.
  const Run r2 = run("report --config " + cfg + flags + base + "/r2", env);
  REQUIRE(r2.status == 0);
  CHECK(r2.err.empty());
  CHECK(r2.out.find('\n') == r2.out.size() - 1);
  CHECK(r2.out.find("ok: " + base + "/r2/index.html, 40 stages (33 cached, 0 failed), 0 failures, 0 regressions") == 0);
  const auto use2 = cache_use(base + "/r2");
  CHECK(stages_with(use2, "hit").size() == use1.size());
  CHECK_MESSAGE(differing(base + "/r1", base + "/r2").empty(), differing(base + "/r1", base + "/r2").front());

  // A control gain: the simulation and the Fig. 10 panels only.
  const std::string cfg_kp = write_config("nightly_cache/kp.toml", scenario("2.5", "1.3"));
  REQUIRE(run("report --config " + cfg_kp + flags + base + "/r3", env).status == 0);
  const std::set<std::string> kp_missed = stages_with(cache_use(base + "/r3"), "miss");
  const std::set<std::string> simulation_stages = {"control simulation", "plot: Fig. 10 det", "plot: Fig. 10 error",
                                                   "plot: Fig. 10 omega", "plot: Fig. 10 rates"};
  CHECK_MESSAGE(kp_missed == simulation_stages, join(kp_missed));
  // An inertia: everything but the envelope and singular surfaces, which depend on hw only.
  const std::string cfg_j = write_config("nightly_cache/j.toml", scenario("3", "1.25"));
  REQUIRE(run("report --config " + cfg_j + flags + base + "/r4", env).status == 0);
  const auto use4 = cache_use(base + "/r4");
  const std::set<std::string> hw_only = {"figure: envelope", "figure: singular surfaces"};
  CHECK_MESSAGE(stages_with(use4, "hit") == hw_only, join(stages_with(use4, "hit")));
  CHECK(stages_with(use4, "miss").size() == use4.size() - 2);

  // The partly cached runs equal runs that computed every stage.
  for (const auto& cfg_dir : {std::pair<std::string, std::string>{cfg_kp, "/r3"}, {cfg_j, "/r4"}}) {
    const std::string fresh = base + cfg_dir.second + "_fresh";
    const std::string own = " --cache " + fresh + "_cache --history " + fresh + "_history/history.sqlite";
    REQUIRE(run("report" + own + " --config " + cfg_dir.first + flags + fresh, env).status == 0);
    const std::vector<std::string> d = differing(base + cfg_dir.second, fresh);
    CHECK_MESSAGE(d.empty(), cfg_dir.second, ": ", d.front());
  }
}

TEST_CASE("A truncated or altered cache entry is found, reported and recomputed, and never reaches the report") {
  const std::string base = fresh_dir("nightly_corrupt");
  const std::string env = "SOURCE_DATE_EPOCH=1800000000";
  const std::string cache = base + "/cache";
  const std::string flags = " --preset quick --no-history --cache " + cache + " --out ";
  REQUIRE(run("report --quiet" + flags + base + "/r1", env).status == 0);
  // Truncate the approximate map's result and flip one byte of the envelope figure (the same size).
  int damaged = 0;
  for (const auto& e : fs::directory_iterator(cache + "/entries")) {
    const nlohmann::json m = nlohmann::json::parse(read_text((e.path() / "manifest.json").string()))["entry"];
    const std::string stage = m["stage"];
    if (stage == "approximate map") {
      const fs::path f = e.path() / "result.bin";
      fs::resize_file(f, fs::file_size(f) / 2);
      ++damaged;
    } else if (stage == "figure: envelope") {
      const fs::path f = e.path() / "figures/envelope.png";
      std::string bytes = read_text(f.string());
      bytes[bytes.size() / 2] ^= 0x20;
      std::ofstream(f, std::ios::binary) << bytes;
      ++damaged;
    }
  }
  REQUIRE(damaged == 2);
  const Run r2 = run("report" + flags + base + "/r2", env);
  REQUIRE_MESSAGE(r2.status == 0, (r2.out + r2.err));
  CHECK(r2.out.find("cache: stage approximate map: cache entry ") != std::string::npos);
  CHECK(r2.out.find("(result.bin has ") != std::string::npos);
  CHECK(r2.out.find("(truncated?)); recomputed") != std::string::npos);
  CHECK(r2.out.find("cache: stage figure: envelope: cache entry ") != std::string::npos);
  CHECK(r2.out.find("figures/envelope.png does not match its checksum") != std::string::npos);
  CHECK(r2.out.find("2 corrupt cache entries recomputed") != std::string::npos);
  const auto use = cache_use(base + "/r2");
  CHECK(use.at("approximate map") == "refreshed");
  CHECK(use.at("figure: envelope") == "refreshed");
  CHECK(use.at("optimal map (final gimbals free)") == "hit");
  CHECK_MESSAGE(differing(base + "/r1", base + "/r2").empty(), differing(base + "/r1", base + "/r2").front());
  // Stored again: the next run reads both.
  REQUIRE(run("report --quiet" + flags + base + "/r3", env).status == 0);
  CHECK(cache_use(base + "/r3").at("approximate map") == "hit");
  CHECK(cache_use(base + "/r3").at("figure: envelope") == "hit");
  // cache --list shows the entries; --prune --all removes them.
  const Run list = run("cache --list --cache " + cache);
  REQUIRE(list.status == 0);
  CHECK(list.out.find("approximate map") != std::string::npos);
  CHECK(list.out.find(" entries, ") != std::string::npos);
  const Run prune = run("cache --prune --all --cache " + cache);
  REQUIRE(prune.status == 0);
  CHECK(prune.out.rfind("removed ", 0) == 0);
  CHECK(prune.out.find(", kept 0 (0.0 MB)") != std::string::npos);
  CHECK(fs::is_empty(cache + "/entries"));
}

TEST_CASE(
    "After three runs the history holds three rows, the report shows the trends and names the commit of an injected "
    "regression, and --baseline names runs of the history") {
  const std::string base = fresh_dir("nightly_history");
  const std::string db = base + "/h.sqlite";
  const std::string flags = " --preset quick --quiet --cache " + base + "/cache --history " + db + " --out ";
  const std::string metric = "table3.approx.mean_T_s.30deg";
  // The first run has no earlier one to compare with: not an error.
  const Run r1 = run("report --baseline last" + flags + base + "/r1", "CMGATLAS_COMMIT=aaaa00000001");
  REQUIRE(r1.status == 0);
  CHECK(read_text(base + "/r1/index.html")
            .find("Baseline: none (the first run of preset quick and this scenario in "
                  "the history). Nothing to compare with yet.") != std::string::npos);
  // The second run's approximate mean at 30 deg is 2% higher: beyond its tolerance (1e-6 relative).
  const Run r2 = run("report --baseline last" + flags + base + "/r2",
                     "CMGATLAS_COMMIT=bbbb00000002 CMGATLAS_PERTURB_METRIC='" + metric + "*1.02'");
  CHECK(r2.status == 1);  // a regression against the run before, said in one line
  CHECK(r2.out.empty());
  CHECK(r2.err.rfind("cmgatlas: report: regression: " + base + "/r2/index.html, ", 0) == 0);
  CHECK(r2.err.find(", 1 regression, ") != std::string::npos);
  CHECK(read_text(base + "/r2/index.html").find(metric) != std::string::npos);
  const Run r3 = run("report" + flags + base + "/r3", "CMGATLAS_COMMIT=cccc00000003");
  REQUIRE(r3.status == 0);

  CHECK(sqlite(db, "SELECT count(*) FROM runs") == "3");
  CHECK(sqlite(db, "SELECT group_concat(commit_id, ' ') FROM runs ORDER BY id") ==
        "aaaa00000001 bbbb00000002 cccc00000003");
  CHECK(sqlite(db, "PRAGMA user_version") == "2");
  CHECK(sqlite(db, "SELECT regressions FROM runs WHERE id = 2") == "1");
  CHECK(std::stoi(sqlite(db, "SELECT count(*) FROM metrics WHERE run_id = 3")) > 20);
  CHECK(std::stoi(sqlite(db, "SELECT count(*) FROM stages WHERE run_id = 3 AND status = 'cached'")) == 51);

  const nlohmann::json h = js_document(base + "/r3/history.js", "window.cmgatlasHistory = ");
  CHECK(h["table"]["rows"].size() == 3);
  CHECK(h["table"]["rows"][0][2] == "cccc00000003");
  bool named = false;
  for (const auto& p : h["paragraphs"])
    named = named || p.get<std::string>().rfind(metric +
                                                    " first moved beyond its tolerance (1e-06 relative) in run 2, "
                                                    "commit bbbb00000002",
                                                0) == 0;
  CHECK_MESSAGE(named, h["paragraphs"].dump());
  CHECK(h["figures"].size() == 6);
  // Each trend figure plots a point per run that recorded its metrics, read off its decoded pixels: three evenly
  // spaced columns of markers (runs 1, 2, 3), and one for the optimal time per solve, which only run 1 computed (runs
  // 2 and 3 took the maps from the cache).
  for (const auto& f : h["figures"]) {
    const std::string file = f["image"].get<std::string>();
    CAPTURE(file);
    const std::vector<double> runs = marker_columns(cmgatlas::render::read_png(base + "/r3/" + file));
    CAPTURE(runs.size());
    if (file == "history/trend_optimal_time.png") {
      CHECK(runs.size() == 1);
    } else {
      CHECK(runs.size() == 3);
      if (runs.size() != 3) continue;
      CHECK(std::abs((runs[2] - runs[1]) - (runs[1] - runs[0])) <= 2.0);
      CHECK(runs[1] - runs[0] > 50.0);
    }
  }
  const std::string html = read_text(base + "/r3/index.html");
  CHECK(html.find("<script src=\"history.js\"></script>") != std::string::npos);
  CHECK(html.find("<div id=\"history-content\"></div>") != std::string::npos);

  // --baseline COMMIT: the first run (no regression), a prefix of the second (the perturbed value is not now's).
  const Run b1 = run("report --baseline aaaa0000" + flags + base + "/r4", "CMGATLAS_COMMIT=dddd00000004");
  CHECK(b1.status == 0);
  const Run b2 = run("report --baseline bbbb" + flags + base + "/r5", "CMGATLAS_COMMIT=eeee00000005");
  CHECK(b2.status == 1);
  CHECK(read_text(base + "/r5/index.html").find("run 2 of the history (commit bbbb00000002") != std::string::npos);
  const Run bad = run("report --baseline ffff" + flags + base + "/r6");
  CHECK(bad.status == 2);
  CHECK(bad.err.find("--baseline = ffff: no run of preset quick and this scenario at that commit") !=
        std::string::npos);
  CHECK(!fs::exists(base + "/r6"));
}

TEST_CASE("Two runs started at once with the same cache and history both complete, and the history holds both") {
  const std::string base = fresh_dir("nightly_concurrent");
  const std::string flags =
      " --preset quick --quiet --cache " + base + "/cache --history " + base + "/h.sqlite --out " + base;
  const std::string env = "SOURCE_DATE_EPOCH=1800000000 ";
  // Both compute the same stages and store the same keys; both record their run.
  const std::string both = "( " + env + std::string(CMGATLAS_BINARY) + " report" + flags + "/a > " + base +
                           "/a.txt 2>&1; echo $? > " + base + "/a.status ) & ( " + env + CMGATLAS_BINARY + " report" +
                           flags + "/b > " + base + "/b.txt 2>&1; echo $? > " + base + "/b.status ) & wait";
  REQUIRE(std::system(("bash -c '" + both + "'").c_str()) == 0);
  CHECK_MESSAGE(read_text(base + "/a.status") == "0\n", read_text(base + "/a.txt"));
  CHECK_MESSAGE(read_text(base + "/b.status") == "0\n", read_text(base + "/b.txt"));
  CHECK(sqlite(base + "/h.sqlite", "SELECT count(*) FROM runs") == "2");
  CHECK(sqlite(base + "/h.sqlite", "PRAGMA integrity_check") == "ok");
  CHECK_MESSAGE(differing(base + "/a", base + "/b").empty(), differing(base + "/a", base + "/b").front());
  // The cache they shared is whole: a third run reads every stage from it.
  REQUIRE(run("report" + flags + "/c").status == 0);
  const auto use = cache_use(base + "/c");
  CHECK(stages_with(use, "hit").size() == use.size());
  CHECK(fs::is_empty(base + "/cache/tmp"));
}

TEST_CASE("A report on a log shows every stage with k of n, the time elapsed and, from the history, the time left") {
  const std::string base = fresh_dir("nightly_progress");
  const std::string flags = " --preset quick --cache " + base + "/cache --history " + base + "/h.sqlite --out ";
  const Run r1 = run("report" + flags + base + "/r1");
  REQUIRE(r1.status == 0);
  // The first run of the history draws no trend figure: 6 stages fewer than the second.
  CHECK(r1.err.find("report [1/52] approximate map ...\n") != std::string::npos);
  CHECK(r1.err.find("report [2/52] optimal map (final gimbals free): ok in ") != std::string::npos);
  CHECK(r1.err.find(" elapsed") != std::string::npos);
  CHECK(r1.out.find("ok: " + base + "/r1/index.html, 52 stages (0 cached, 0 failed)") != std::string::npos);
  // The second run knows what each stage took before, shows the hits as such, and draws the trends.
  const Run r2 = run("report" + flags + base + "/r2");
  REQUIRE(r2.status == 0);
  CHECK(r2.err.find("report [2/58] optimal map (final gimbals free): cached | ") != std::string::npos);
  CHECK(r2.err.find(" left\n") != std::string::npos);
  CHECK(r2.out.find("ok: " + base + "/r2/index.html, 58 stages (51 cached, 0 failed)") != std::string::npos);
}
