// The CLI at the edges of the documented ranges (docs/ranges.md, issue 30): every value a person can type solves
// (exit 0 with finite outputs), fails with a reason (exit 1), or is refused naming its key (exit 2); never a signal,
// a hang or an exit 0 with a non-finite or empty output.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "app/cli_run.h"
#include "test_support.h"

using cmgatlas::test::fresh_dir;
using cmgatlas::test::read_text;
using cmgatlas::test::run;
using cmgatlas::test::Run;
using cmgatlas::test::write_config;
namespace fs = std::filesystem;

namespace {

// The shortest text that reads back to v (a TOML float or integer).
std::string number(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, r.ptr);
}

double below(double v) { return std::nextafter(v, -INFINITY); }
double above(double v) { return std::nextafter(v, INFINITY); }

std::string diagonal(double j) {
  const std::string J = number(j);
  return "[[" + J + ", 0, 0], [0, " + J + ", 0], [0, 0, " + J + "]]";
}

// A [spacecraft] section with J = diag(j, j, j); the offset of [control] scaled with J (the preset's is absolute).
std::string spacecraft(double j, double hw, double rate, double accel, const std::string& theta0 = "") {
  return "[spacecraft]\nJ_kgm2 = " + diagonal(j) + "\nhw_Nms = " + number(hw) +
         "\ngimbal_rate_max_rad_s = " + number(rate) + "\ngimbal_accel_max_rad_s2 = " + number(accel) + "\n" +
         (theta0.empty() ? "" : "theta0_deg = " + theta0 + "\n") +
         "[control]\nJ_actual_offset_kgm2 = " + diagonal(0.03 * j) + "\n";
}

struct Timed {
  Run r;
  double wall_s = 0.0;
};

// `cmgatlas ARGS` under a 90 s timeout (its exit 124 fails the 60 s check as well), timed.
Timed timed(const std::string& args) {
  const auto t0 = std::chrono::steady_clock::now();
  Timed t{run(args, "timeout 90"), 0.0};
  t.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return t;
}

// The numbers of `keys` in a JSON object: present and finite.
void check_finite_numbers(const nlohmann::json& j, const std::vector<std::string>& keys) {
  for (const std::string& k : keys) {
    CAPTURE(k);
    REQUIRE(j.contains(k));
    CHECK(j[k].is_number());
    if (j[k].is_number()) CHECK(std::isfinite(j[k].get<double>()));
  }
}

// A CSV with a header and at least one row, and no field that is a non-finite number.
void check_csv(const std::string& path) {
  CAPTURE(path);
  const std::string text = read_text(path);
  CHECK(std::count(text.begin(), text.end(), '\n') >= 2);
  std::string field;
  int non_finite = 0;
  for (const char c : text + "\n") {
    if (c != ',' && c != '\n') {
      field += c;
      continue;
    }
    for (const char* bad : {"nan", "-nan", "inf", "-inf", "NaN", "Inf", "-Inf"}) non_finite += field == bad;
    field.clear();
  }
  CHECK(non_finite == 0);
}

// Exit 0 with the command's numbers finite and its files non-empty, exit 1 with a reason, or exit 2 naming `key`.
void check_outcome(const Timed& t, const std::string& command, const std::string& key, const std::string& out) {
  CAPTURE(t.r.out.substr(0, 400));
  CAPTURE(t.r.err);
  CHECK(t.r.signal == 0);
  CHECK(t.wall_s < 60.0);
  if (t.r.status == 2) {
    CHECK(t.r.err.find(key) != std::string::npos);
    CHECK(t.r.err.find("must be") != std::string::npos);
    return;
  }
  if (t.r.status == 1) {
    CHECK(t.r.err.rfind("cmgatlas: ", 0) == 0);
    return;
  }
  REQUIRE(t.r.status == 0);
  if (command == "map") {
    check_csv(out + "/map.csv");
    return;
  }
  const nlohmann::json j = nlohmann::json::parse(t.r.out);
  if (command == "maneuver") check_finite_numbers(j, {"T_s", "T_gimbal_s", "h_env_Nms", "final_attitude_error_deg"});
  if (command == "optimal") check_finite_numbers(j, {"T_s", "ratio", "final_attitude_error_deg", "max_defect"});
  if (command == "simulate") {
    check_finite_numbers(j, {"simulated_s", "final_attitude_error_deg", "max_tracking_error_deg", "min_det_AAT"});
    CHECK(j["simulated_s"].get<double>() > 0.0);
    check_csv(out + "/simulation.csv");
  }
}

struct FuzzKey {
  std::string key;                          // what a refusal must name
  std::vector<std::string> commands;        // the commands that use the key, the cheapest first
  std::function<std::string(double)> toml;  // the scenario with the key at a value
  double min, max;
};

std::vector<FuzzKey> fuzz_keys() {
  auto control = [](const std::string& key) {
    return [=](double v) { return "preset = \"table5\"\n[control]\n" + key + " = " + number(v) + "\n"; };
  };
  auto theta0 = [](double v) {
    const std::string a = number(v), b = number(-v);
    return spacecraft(1, 0.05, 1, 2, "[" + a + ", " + b + ", " + a + ", " + b + "]");
  };
  return {
      {"spacecraft.hw_Nms",
       {"maneuver", "optimal"},
       [](double v) { return spacecraft(std::clamp(v, 1e-6, 1e4), v, 1, 1); },
       1e-6,
       1e4},
      {"spacecraft.J_kgm2",
       {"maneuver", "optimal"},
       [](double v) { return spacecraft(v, std::clamp(v, 1e-6, 1e4), 1, 1); },
       1e-6,
       1e9},
      {"spacecraft.gimbal_rate_max_rad_s",
       {"maneuver", "optimal"},
       [](double v) { return spacecraft(1, 0.05, v, std::clamp(v, 1e-3, 1e4)); },
       1e-3,
       1e2},
      {"spacecraft.gimbal_accel_max_rad_s2",
       {"maneuver", "optimal"},
       [](double v) { return spacecraft(1, 0.05, std::clamp(v, 1e-3, 1e2), v); },
       1e-3,
       1e4},
      {"spacecraft.theta0_deg", {"maneuver", "optimal"}, theta0, -1e6, 1e6},
      // The ratios at their edges with both terms in their own ranges: hw / J = 1 / 1e6 and 1e2 / 1; rate / accel =
      // 1 / 1e4 and 1e2 / 1 (each quotient the double nearest the edge as written), just outside by 1e-12 of a term.
      {"spacecraft.hw_Nms / J_kgm2",
       {"maneuver", "optimal"},
       [](double v) {
         return v < 1 ? spacecraft(v == 1e-6 ? 1e6 : 1e6 * (1 + 1e-12), 1, 1, 1) : spacecraft(1, v, 1, 1);
       },
       1e-6,
       1e2},
      {"spacecraft.gimbal_rate_max_rad_s / gimbal_accel_max_rad_s2",
       {"maneuver", "optimal"},
       [](double v) {
         return v < 1 ? spacecraft(1, 0.05, v == 1e-4 ? 1 : 1 - 1e-12, 1e4)
                      : spacecraft(1, 0.05, 1e2, v == 1e2 ? 1 : 1 - 1e-12);
       },
       1e-4,
       1e2},
      {"maneuver.angle_deg",
       {"maneuver", "optimal"},
       [](double v) { return "[maneuver]\nangle_deg = " + number(v) + "\n"; },
       0,
       180},
      {"map.angles_deg", {"map"}, [](double v) { return "[map]\nangles_deg = [" + number(v) + "]\n"; }, 1e-9, 180},
      {"array.skew_deg",
       {"maneuver", "optimal"},
       [](double v) { return "[array]\nkind = \"pyramid\"\nskew_deg = " + number(v) + "\n"; },
       1,
       90},
      {"control.kp_Nm", {"simulate", "simulate-modified"}, control("kp_Nm"), 0, 1e10},
      {"control.kd_Nms_rad", {"simulate", "simulate-modified"}, control("kd_Nms_rad"), 0, 1e10},
      {"control.epsilon", {"simulate", "simulate-modified"}, control("epsilon"), 1e-9, 1e2},
      {"control.singular_threshold", {"simulate", "simulate-modified"}, control("singular_threshold"), 1e-9, 1e2},
      {"control.settle_time_s", {"simulate", "simulate-modified"}, control("settle_time_s"), 0, 3600},
  };
}

// The command line of `command` on config `cfg`, its output folder `out`, its axis drawn from `rng`.
std::string command_line(const std::string& command, const std::string& cfg, const std::string& out,
                         std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const double x = n(rng), y = n(rng), z = n(rng);
  const std::string axis = number(x) + "," + number(y) + "," + number(z);
  if (command == "maneuver") return "maneuver --json --axis " + axis + " --config " + cfg;
  if (command == "optimal") return "optimal --json --starts 1 --axis " + axis + " --config " + cfg;
  if (command == "map") return "map --grid latlong:90 --no-attitude --quiet --config " + cfg + " --out " + out;
  if (command == "simulate-modified") return "simulate --json --config " + cfg + " --out " + out;
  return "simulate --json --reference approximate --config " + cfg + " --out " + out;
}

}  // namespace

TEST_CASE("ranges: every numeric key at its edges and just outside, through the commands that use it (fuzz)") {
  const std::string dir = fresh_dir("ranges_fuzz");
  std::mt19937_64 rng(30);  // issue 30
  double total_s = 0.0, slowest_s = 0.0;
  int runs = 0, exits[3] = {0, 0, 0};
  for (const FuzzKey& k : fuzz_keys()) {
    for (const double v : {k.min, k.max, below(k.min), above(k.max)}) {
      const bool inside = v == k.min || v == k.max;
      CAPTURE(k.key);
      CAPTURE(v);
      const std::string name = std::to_string(runs) + "_" + std::to_string(rng() % 100000);
      const std::string cfg = write_config("ranges_fuzz/" + name + ".toml", k.toml(v));
      // Just outside a range every command refuses alike: the cheapest one is run.
      for (size_t c = 0; c < (inside ? k.commands.size() : 1); ++c) {
        const std::string& command = k.commands[c];
        CAPTURE(command);
        const std::string out = dir + "/" + name + "_" + std::to_string(c);
        const Timed t = timed(command_line(command, cfg, out, rng));
        check_outcome(t, command == "simulate-modified" ? "simulate" : command, k.key, out);
        if (!inside) CHECK(t.r.status == 2);  // just outside: refused, naming the key
        total_s += t.wall_s;
        slowest_s = std::max(slowest_s, t.wall_s);
        ++runs;
        if (t.r.status >= 0 && t.r.status <= 2) ++exits[t.r.status];
      }
    }
  }
  MESSAGE("fuzz: " << runs << " runs (exit 0: " << exits[0] << ", 1: " << exits[1] << ", 2: " << exits[2] << ") in "
                   << total_s << " s, the slowest " << slowest_s << " s");
}

TEST_CASE("ranges: the issue's reproductions exit 2 naming the key, before any solve") {
  struct Case {
    std::string toml, key;
  };
  const Case cases[] = {
      {"[spacecraft]\nhw_Nms = 1e-200\n", "spacecraft.hw_Nms = 1e-200: must be in [1e-6, 1e4]"},
      {"[spacecraft]\ngimbal_accel_max_rad_s2 = 1e20\n", "spacecraft.gimbal_accel_max_rad_s2 = 1e+20: must be in"},
      {"[spacecraft]\ngimbal_rate_max_rad_s = 1e-6\ngimbal_accel_max_rad_s2 = 1e6\n",
       "spacecraft.gimbal_rate_max_rad_s = 1e-06: must be in"},
      {"[spacecraft]\nJ_kgm2 = [[5e-324, 0, 0], [0, 1.2, 0], [0, 0, 1.5]]\n", "spacecraft.J_kgm2"},
      {"[spacecraft]\nhw_Nms = 1e308\n", "spacecraft.hw_Nms = 1e+308"},
      {"[spacecraft]\ntheta0_deg = [1e20, -1e20, 1e20, -1e20]\n", "spacecraft.theta0_deg[0] = 1e+20: must be in"},
      {"[spacecraft]\ntheta0_deg = [1e308, -1e308, 1e308, -1e308]\n", "spacecraft.theta0_deg[0]"},
      {"[spacecraft]\nJ_kgm2 = [[1e308, 0, 0], [0, 1.2, 0], [0, 0, 1.5]]\n", "spacecraft.J_kgm2"},
  };
  const std::string dir = fresh_dir("ranges_repro");
  int k = 0;
  for (const Case& c : cases) {
    const std::string cfg = write_config("ranges_repro/" + std::to_string(k++) + ".toml", c.toml);
    for (const std::string command :
         {std::string("maneuver --json"), std::string("optimal --json"), "simulate --json --out " + dir + "/s",
          "map --grid latlong:90 --quiet --out " + dir + "/m"}) {
      CAPTURE(c.toml);
      CAPTURE(command);
      const Timed t = timed(command + " --config " + cfg);
      CHECK(t.r.status == 2);
      CHECK(t.r.err.find(c.key) != std::string::npos);
      CHECK(t.wall_s < 10.0);
    }
  }
}

TEST_CASE("ranges: theta0 of 1e6 deg rotates as its remainder does, and 1e20 is refused") {
  // 720030 = 2000 turns + 30: the same maneuver as the paper's θ0, to the last digit of T, and the map's Table 3 the
  // same (1e20 gave a Table 3 mean 27% off at 5 deg and a maneuver that rotated nothing).
  const std::string far =
      write_config("ranges_theta0/far.toml", "[spacecraft]\ntheta0_deg = [720030, -720030, 720030, -720030]\n");
  const Run a = run("maneuver --json --axis 1,2,3"), b = run("maneuver --json --axis 1,2,3 --config " + far);
  REQUIRE(a.status == 0);
  REQUIRE(b.status == 0);
  const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
  CHECK(ja["T_s"] == jb["T_s"]);
  CHECK(ja["final_attitude_error_deg"] == jb["final_attitude_error_deg"]);
  // It rotated: the approximate trajectory misses by degrees, never by the whole 30 deg that 1e20 missed by.
  CHECK(jb["final_attitude_error_deg"].get<double>() < 15.0);
  const std::string dir = fresh_dir("ranges_theta0_maps");
  const Run ma = run("map --grid latlong:45 --angles-deg 5 --quiet --json --out " + dir + "/a"),
            mb = run("map --grid latlong:45 --angles-deg 5 --quiet --json --out " + dir + "/b --config " + far);
  REQUIRE(ma.status == 0);
  REQUIRE(mb.status == 0);
  CHECK(nlohmann::json::parse(ma.out)["angles"][0]["mean_T_s"] ==
        nlohmann::json::parse(mb.out)["angles"][0]["mean_T_s"]);
}

TEST_CASE(
    "ranges: simulate bounds its length, decimates its output to --sample-s and refuses what it cannot simulate") {
  const std::string dir = fresh_dir("ranges_sim");
  // The settle times of the issue: 1e5 grew to 7.9 GB, the others exited 0 having simulated 0 s.
  for (const char* settle : {"1e5", "1e308", "1e12", "1e7"}) {
    const std::string cfg = write_config("ranges_sim/settle.toml", std::string("[control]\nsettle_time_s = ") + settle);
    const Timed t = timed("simulate --config " + cfg + " --out " + dir + "/x");
    CHECK(t.r.status == 2);
    CHECK(t.r.err.find("control.settle_time_s") != std::string::npos);
    CHECK(t.wall_s < 10.0);
  }
  CHECK(timed("simulate --settle-s 3601 --out " + dir + "/x").r.err.find("--settle-s = 3601") != std::string::npos);
  // An hour of settling under a 1 GB address-space limit: about 3.6 million steps, the default interval coarsened so
  // that the CSV keeps at most 20001 rows.
  const Timed hour = timed("simulate --json --reference approximate --settle-s 3600 --out " + dir + "/hour");
  REQUIRE(hour.r.status == 0);
  const auto j = nlohmann::json::parse(hour.r.out);
  CHECK(j["simulated_s"].get<double>() > 3600.0);
  const double every = j["sample_interval_s"].get<double>();
  CHECK(every > 0.01);
  const std::string csv = read_text(dir + "/hour/simulation.csv");
  const auto rows = std::count(csv.begin(), csv.end(), '\n') - 1;
  CHECK(rows <= 20001);
  CHECK(rows >= 19000);
  CHECK(csv.size() < 12'000'000);
  CHECK(std::abs(rows * every - j["simulated_s"].get<double>()) < 2 * every);
  // --sample-s: whole steps of 1 ms, 1e-3 to 1e4 s; outside refused naming the flag.
  const Timed fine = timed("simulate --json --reference approximate --settle-s 1 --sample-s 0.002 --out " + dir + "/f");
  REQUIRE(fine.r.status == 0);
  const auto jf = nlohmann::json::parse(fine.r.out);
  CHECK(jf["sample_interval_s"].get<double>() == doctest::Approx(0.002));
  const std::string fcsv = read_text(dir + "/f/simulation.csv");
  const double expected_rows = jf["simulated_s"].get<double>() / 0.002 + 1;
  CHECK(std::abs(std::count(fcsv.begin(), fcsv.end(), '\n') - 1 - expected_rows) <= 1.0);
  for (const char* bad : {"0", "1e-4", "-1", "1e5", "5e-324"}) {
    const Timed t = timed(std::string("simulate --sample-s=") + bad + " --out " + dir + "/x");
    CAPTURE(bad);
    CHECK(t.r.status == 2);
    CHECK(t.r.err.find("--sample-s") != std::string::npos);
  }
  // A maneuver whose reference alone is longer than the 1e4 s a simulation covers: refused naming the limit, before
  // the modification's solves (hw/J = 1e-6 rad/s: T ≈ 1.3e5 s).
  const std::string slow = write_config("ranges_sim/slow.toml", spacecraft(1, 1e-6, 1, 1));
  const Timed t = timed("simulate --config " + slow + " --out " + dir + "/x");
  CHECK(t.r.status == 2);
  CHECK(t.r.err.find("must be at most 10000 s") != std::string::npos);
  CHECK(t.wall_s < 10.0);
}

TEST_CASE("ranges: a map that does not fit the machine's memory is refused before it starts") {
  const std::string dir = fresh_dir("ranges_map");
  // Inside the grid's range (N <= 1e7) but about 26 GB: refused at once, naming the estimate and MemAvailable (this
  // machine) or what RLIMIT_AS leaves (below, with 3 GB).
  const Timed big = timed("map --grid fibonacci:10000000 --quiet --out " + dir + "/big");
  CHECK(big.r.status == 2);
  CHECK(big.r.err.find("--grid = \"fibonacci:10000000\": 10000000 directions x 4 angles need about") !=
        std::string::npos);
  CHECK(big.wall_s < 10.0);
  CHECK_FALSE(fs::exists(dir + "/big"));
  const Run r = run("map --grid fibonacci:3000000 --quiet --out " + dir + "/lim", "ulimit -v 3000000;");
  CHECK(r.status == 2);
  CHECK(r.err.find("RLIMIT_AS of 3.07 GB") != std::string::npos);
  // What fits runs under the same limit.
  const Run small = run("map --grid latlong:45 --quiet --out " + dir + "/small", "ulimit -v 3000000;");
  CHECK(small.status == 0);
  check_csv(dir + "/small/map.csv");
}

TEST_CASE("ranges: config --check of 1.5 million map angles is linear") {
  // The quadratic duplicate check took 2.8 s for 100 000 angles and 21 s for 300 000; 1.5 million ran for minutes.
  std::ostringstream toml;
  toml << "[map]\nangles_deg = [";
  const int n = 1'500'000;
  for (int i = 0; i < n; ++i) toml << (i ? ", " : "") << number(180.0 * (i + 1) / (n + 1.0));
  const std::string cfg = write_config("ranges_angles/many.toml", toml.str() + "]\n");
  const Timed ok = timed("config --check " + cfg);
  CHECK(ok.r.status == 0);
  CHECK(ok.wall_s < 30.0);
  // The first angle again at the end: the repeat is found whichever its place.
  toml << ", " << number(180.0 / (n + 1.0)) << "]\n";
  const std::string dup = write_config("ranges_angles/dup.toml", toml.str());
  const Timed t = timed("config --check " + dup);
  CHECK(t.r.status == 2);
  CHECK(t.r.err.find("map.angles_deg[1500000] = ") != std::string::npos);
  CHECK(t.r.err.find("given twice") != std::string::npos);
  CHECK(t.wall_s < 30.0);
}

TEST_CASE("ranges: a numeric flag out of its range, or not a number, is refused naming the flag") {
  const std::string dir = fresh_dir("ranges_flags");
  const struct {
    std::string args, message;
  } cases[] = {
      {"optimal --starts 1e20", "--starts = 1e20: must be a whole number in [1, 50]"},
      {"optimal --starts 2.5", "--starts = 2.5: must be a whole number in [1, 50]"},
      {"optimal --max-nodes 99999999999", "--max-nodes = 99999999999: must be a whole number in [4, 1024]"},
      {"optimal --angle-deg 1e308", "--angle-deg = 1e+308: must be in [0, 180]"},
      {"maneuver --angle-deg nan", "--angle-deg = nan"},
      {"optimal --axis 1e308,0,0", "--axis = [1e+308, 0.0, 0.0]"},
      {"simulate --epsilon nan --out " + dir + "/x", "--epsilon = nan"},
      {"simulate --epsilon 1e-10 --out " + dir + "/x", "--epsilon = 1e-10: must be in [1e-9, 1e2]"},
      {"simulate --settle-s 1e400 --out " + dir + "/x", "--settle-s = 1e400"},
      {"simulate --sample-s 1e400 --out " + dir + "/x", "--sample-s = 1e400"},
      {"map --grid fibonacci:10000001 --quiet --out " + dir + "/x", "--grid = \"fibonacci:10000001\""},
      {"map --angles-deg 5,5 --quiet --out " + dir + "/x", "--angles-deg[1] = 5.0: given twice"},
  };
  for (const auto& c : cases) {
    CAPTURE(c.args);
    const Run r = run(c.args);
    CHECK(r.status == 2);
    CHECK(r.err.find(c.message) != std::string::npos);
  }
}
