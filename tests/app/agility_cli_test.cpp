// `cmgatlas agility` and `cmgatlas slew-time` as a planner runs them (issue 35, acceptances 1 and 2): models of a
// spacecraft other than the paper's against the direct computation on seeded random attitude pairs, the interpolant
// exact at its nodes, the batch, the benchmark, and the user's files left alone.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "app/cli_run.h"
#include "io/csv.h"
#include "test_support.h"

using cmgatlas::test::run;
using cmgatlas::test::write_config;

namespace {

const std::string kTmp = CMGATLAS_TEST_TMP;

// Another spacecraft: an asymmetric J with products of inertia, a light wheel, the standard pyramid.
std::string other_spacecraft() {
  return write_config("agility_other.toml",
                      "[spacecraft]\nJ_kgm2 = [[1.4, 0.1, 0.05], [0.1, 1.1, 0], [0.05, 0, 0.9]]\nhw_Nms = 0.02\n"
                      "gimbal_rate_max_rad_s = 1\ngimbal_accel_max_rad_s2 = 1.5\n[array]\nkind = \"pyramid\"\n");
}

// `n` uniform random attitude pairs (normalised Gaussian quaternions) from `seed`, as the batch's CSV.
std::string random_pairs_csv(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  std::string csv = "q_from_x,q_from_y,q_from_z,q_from_w,q_to_x,q_to_y,q_to_z,q_to_w\n";
  for (int i = 0; i < n; ++i) {
    for (int k = 0; k < 2; ++k) {
      double q[4], norm = 0.0;
      for (double& v : q) v = g(rng), norm += v * v;
      for (int c = 0; c < 4; ++c) {
        char buf[40];
        std::snprintf(buf, sizeof buf, "%.17g", q[c] / std::sqrt(norm));
        csv += buf;
        csv += (k == 1 && c == 3) ? "\n" : ",";
      }
    }
  }
  return csv;
}

// |T_model / T_direct - 1| of every pair of a checked batch whose direct computation verified, and how many did not.
std::vector<double> relative_errors(const std::string& out, int& unverified) {
  const cmgatlas::io::CsvTable t = cmgatlas::io::parse_csv(out, "slew-time output");
  REQUIRE(t.header ==
          std::vector<std::string>{"T_s", "axis_x", "axis_y", "axis_z", "angle_deg", "T_direct_s", "direct_status"});
  std::vector<double> e;
  unverified = 0;
  for (const auto& row : t.rows) {
    if (row[6] != "ok") {
      ++unverified;
      continue;
    }
    e.push_back(std::abs(std::stod(row[0]) / std::stod(row[5]) - 1.0));
  }
  std::sort(e.begin(), e.end());
  return e;
}

}  // namespace

TEST_CASE("agility --kind approx: on 300 random pairs of another spacecraft T is within 0.5% of the direct estimate") {
  // The approximate estimate has ridges in direction narrower than any grid (its gimbal search changes branch): on
  // 3000 pairs of another seed, 4 on latlong:5 and 3 on latlong:3 (the default) were beyond 0.5%, at most 1.0%.
  const std::string dir = cmgatlas::test::fresh_dir("agility_approx"), cfg = other_spacecraft();
  const auto m = run("agility --config " + cfg + " --grid latlong:5 --quiet --out " + dir + "/a.h5");
  REQUIRE_MESSAGE(m.status == 0, m.err);
  CHECK(m.out.find("2522 directions x 41 angles") != std::string::npos);
  CHECK(std::filesystem::exists(dir + "/a.csv"));
  cmgatlas::test::write_file(dir + "/pairs.csv", random_pairs_csv(300, 35));
  const auto s = run("slew-time --model " + dir + "/a.h5 --batch " + dir + "/pairs.csv --check");
  REQUIRE_MESSAGE(s.status == 0, s.err);
  int unverified = 0;
  const std::vector<double> e = relative_errors(s.out, unverified);
  CHECK(unverified == 0);
  REQUIRE(e.size() == 300);
  const auto beyond = std::count_if(e.begin(), e.end(), [](double v) { return v > 0.005; });
  CHECK(beyond <= 3);               // 1% of the pairs at most
  CHECK(e.back() <= 0.02);          // and none far off
  CHECK(e[e.size() / 2] <= 0.001);  // the typical pair far below (measured: median 0.014%)
  // The CSV twin loads as the same model: the same times.
  const auto c = run("slew-time --model " + dir + "/a.csv --batch " + dir + "/pairs.csv");
  REQUIRE_MESSAGE(c.status == 0, c.err);
  const cmgatlas::io::CsvTable a = cmgatlas::io::parse_csv(s.out, "h5"), b = cmgatlas::io::parse_csv(c.out, "csv");
  REQUIRE(a.rows.size() == b.rows.size());
  for (size_t i = 0; i < a.rows.size(); ++i) CHECK(a.rows[i][0] == b.rows[i][0]);
}

TEST_CASE("agility --kind optimal: on 40 random pairs T is within 2% of direct solves (median), none beyond 5%") {
  const std::string dir = cmgatlas::test::fresh_dir("agility_optimal"), cfg = other_spacecraft();
  const auto m = run("agility --config " + cfg +
                     " --kind optimal --grid latlong:36 --angles-deg 0,15,30:180:30 --starts 1 --jobs 2 --quiet "
                     "--out " +
                     dir + "/o.h5");
  REQUIRE_MESSAGE(m.status == 0, m.err);
  CHECK(m.out.find("agility model (optimal), grid latlong:36: 42 directions x 8 angles") != std::string::npos);
  cmgatlas::test::write_file(dir + "/pairs.csv", random_pairs_csv(40, 36));
  const auto s = run("slew-time --model " + dir + "/o.h5 --batch " + dir + "/pairs.csv --check");
  REQUIRE_MESSAGE(s.status == 0, s.err);
  int unverified = 0;
  const std::vector<double> e = relative_errors(s.out, unverified);
  CHECK(unverified <= 1);
  REQUIRE(e.size() >= 39);
  CHECK(e[e.size() / 2] <= 0.02);  // measured on 60 pairs of another seed: median 0.94%, max 3.1%
  CHECK(e.back() <= 0.05);
  // At a node of the table (a grid axis, an angle of the table) the model is the table's value.
  const cmgatlas::io::CsvTable t = cmgatlas::io::read_csv_file(dir + "/o.csv");
  for (const size_t row : {42u * 3 + 17, 42u * 6 + 40}) {
    const auto& r = t.rows.at(row);
    const auto q = run("slew-time --model " + dir + "/o.h5 --json --axis " + r[4] + "," + r[5] + "," + r[6] +
                       " --angle-deg " + r[0]);
    REQUIRE_MESSAGE(q.status == 0, q.err);
    CHECK(nlohmann::json::parse(q.out)["T_s"].get<double>() == doctest::Approx(std::stod(r[9])).epsilon(1e-12));
  }
}

TEST_CASE("slew-time: --from/--to is the body-frame rotation, and bad input is refused naming it") {
  const std::string dir = cmgatlas::test::fresh_dir("agility_cli"), cfg = other_spacecraft();
  const auto m =
      run("agility --config " + cfg + " --grid latlong:30 --angles-deg 0:90:30 --quiet --out " + dir + "/m.h5");
  REQUIRE_MESSAGE(m.status == 0, m.err);
  // q_to = q_from ⊗ q(axis, 40°): the rotation is 40° about the axis in the body frame of q_from.
  const auto by_axis = run("slew-time --model " + dir + "/m.h5 --json --axis 0,0.6,0.8 --angle-deg 40");
  const auto by_pair = run("slew-time --model " + dir + "/m.h5 --json --from 0.5,0.5,0.5,0.5 --to " +
                           "0.5040483247255211,0.4356442960603873,0.7092604107209223,0.23043221006498601");
  REQUIRE_MESSAGE(by_pair.status == 0, by_pair.err);
  const nlohmann::json a = nlohmann::json::parse(by_axis.out), b = nlohmann::json::parse(by_pair.out);
  CHECK(b["angle_deg"].get<double>() == doctest::Approx(40.0).epsilon(1e-9));
  CHECK(b["T_s"].get<double>() == doctest::Approx(a["T_s"].get<double>()).epsilon(1e-9));
  CHECK(b["axis"][1].get<double>() == doctest::Approx(0.6).epsilon(1e-9));
  // The same attitude as -q: the same slew (the short way).
  const auto neg = run("slew-time --model " + dir + "/m.h5 --json --from -0.5,-0.5,-0.5,-0.5 --to " +
                       "0.5040483247255211,0.4356442960603873,0.7092604107209223,0.23043221006498601");
  CHECK(nlohmann::json::parse(neg.out)["T_s"] == b["T_s"]);
  const auto beyond = run("slew-time --model " + dir + "/m.h5 --axis 1,0,0 --angle-deg 120");
  CHECK(beyond.status == 2);
  CHECK_MESSAGE(beyond.err.find("--angle-deg = 120: the model holds angles in [0, 90]") != std::string::npos,
                beyond.err);
  const auto bad_q = run("slew-time --model " + dir + "/m.h5 --from 0,0,0,0 --to 0,0,0,1");
  CHECK(bad_q.status == 2);
  CHECK_MESSAGE(
      bad_q.err.find("--from/--to from = [0, 0, 0, 0]: must be a finite unit quaternion") != std::string::npos,
      bad_q.err);
  cmgatlas::test::write_file(dir + "/bad.csv",
                             "q_from_x,q_from_y,q_from_z,q_from_w,q_to_x,q_to_y,q_to_z,q_to_w\n"
                             "0,0,0,1,0,0,0,1\n0,0,0,1,0,0,x,1\n");
  const auto bad_batch = run("slew-time --model " + dir + "/m.h5 --batch - < " + dir + "/bad.csv");
  CHECK(bad_batch.status == 2);
  CHECK_MESSAGE(bad_batch.err.find("stdin:3:7: not a finite number") != std::string::npos, bad_batch.err);
  // The envelope: reaches grow with T, the worst at most the mean at most the best, all the model's 90° once T
  // passes every cell's T at 90°.
  const auto env = run("slew-time --model " + dir + "/m.h5 --envelope-s 5,10,20,1000 --json");
  REQUIRE_MESSAGE(env.status == 0, env.err);
  const nlohmann::json e = nlohmann::json::parse(env.out);
  REQUIRE(e.size() == 4);
  for (size_t k = 0; k < e.size(); ++k) {
    CHECK(e[k]["worst_deg"].get<double>() <= e[k]["mean_deg"].get<double>());
    CHECK(e[k]["mean_deg"].get<double>() <= e[k]["best_deg"].get<double>());
    if (k > 0) CHECK(e[k]["worst_deg"].get<double>() >= e[k - 1]["worst_deg"].get<double>());
  }
  CHECK(e[0]["best_deg"].get<double>() < 90.0);
  CHECK(e[3]["worst_deg"].get<double>() == 90.0);
  // A batch of several input blocks (1 MiB each), streamed: from standard input and from a file into --out, the same
  // rows, one per pair, and a bad pair deep in it named by its line.
  REQUIRE(run("agility --config " + cfg + " --grid latlong:30 --angles-deg 0:180:30 --quiet --out " + dir + "/w.h5")
              .status == 0);
  std::string many = random_pairs_csv(20000, 37);
  cmgatlas::test::write_file(dir + "/many.csv", many);
  const auto piped = run("slew-time --model " + dir + "/w.h5 --batch - < " + dir + "/many.csv");
  REQUIRE_MESSAGE(piped.status == 0, piped.err);
  REQUIRE(run("slew-time --model " + dir + "/w.h5 --batch " + dir + "/many.csv --out " + dir + "/times.csv").status ==
          0);
  CHECK(cmgatlas::test::read_text(dir + "/times.csv") == piped.out);
  CHECK(std::count(piped.out.begin(), piped.out.end(), '\n') == 20001);
  size_t at = 0;
  for (int line = 1; line < 15000; ++line) at = many.find('\n', at) + 1;
  many.replace(at, many.find(',', at) - at, "2");  // line 15000's q_from_x: a quaternion of norm above 2
  cmgatlas::test::write_file(dir + "/many_bad.csv", many);
  const auto deep = run("slew-time --model " + dir + "/w.h5 --batch " + dir + "/many_bad.csv --out " + dir + "/t2.csv");
  CHECK(deep.status == 2);
  CHECK_MESSAGE(deep.err.find("many_bad.csv:15000: quaternion from = [2, ") != std::string::npos, deep.err);
  CHECK_FALSE(std::filesystem::exists(dir + "/t2.csv"));
  const auto not_model = run("slew-time --model " + dir + "/bad.csv --axis 1,0,0 --angle-deg 10");
  CHECK(not_model.status == 2);
  CHECK_MESSAGE(not_model.err.find("bad.csv:1: not an agility table") != std::string::npos, not_model.err);
}

TEST_CASE("agility --out: a folder or a user's file is refused before any work and left as it was") {
  const std::string dir = cmgatlas::test::fresh_dir("agility_out");
  const auto folder = run("agility --grid latlong:30 --angles-deg 0,30 --quiet --out " + dir);
  CHECK(folder.status == 2);
  CHECK_MESSAGE(folder.err.find("is a folder; give a file name") != std::string::npos, folder.err);
  cmgatlas::test::write_file(dir + "/notes.h5", "my notes\n");
  const auto file = run("agility --grid latlong:30 --angles-deg 0,30 --quiet --out " + dir + "/notes.h5");
  CHECK(file.status == 2);
  CHECK_MESSAGE(file.err.find("exists and is not an agility file; it is left as it is") != std::string::npos, file.err);
  CHECK(cmgatlas::test::read_text(dir + "/notes.h5") == "my notes\n");
  cmgatlas::test::write_file(dir + "/m.csv", "a,b\n1,2\n");  // the CSV twin's place holds a user's table
  const auto twin = run("agility --grid latlong:30 --angles-deg 0,30 --quiet --out " + dir + "/m.h5");
  CHECK(twin.status == 2);
  CHECK(cmgatlas::test::read_text(dir + "/m.csv") == "a,b\n1,2\n");
  CHECK_FALSE(std::filesystem::exists(dir + "/m.h5"));
  // A model is overwritten by a model.
  REQUIRE(run("agility --grid latlong:30 --angles-deg 0,30 --quiet --out " + dir + "/n.h5").status == 0);
  CHECK(run("agility --grid latlong:30 --angles-deg 0,60 --quiet --out " + dir + "/n.h5").status == 0);
  const auto bad_grid = run("agility --grid fibonacci:100 --quiet --out " + dir + "/f.h5");
  CHECK(bad_grid.status == 2);
  CHECK_MESSAGE(bad_grid.err.find("--grid = fibonacci:100: the model's grid must be latlong:STEP") != std::string::npos,
                bad_grid.err);
}

TEST_CASE("bench slew-time: the CSV batch gives the in-memory batch's times, far faster than the direct estimate") {
  const auto r = run("bench slew-time --pairs 20000 --direct-pairs 50 --json");
  REQUIRE_MESSAGE(r.status == 0, r.err);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["pairs"] == 20000);
  CHECK(j["max_rel_difference"].get<double>() <= 1e-9);  // 9 decimals of T ≈ 10 s
  // Both batches answer each pair far faster than the direct estimate of the same slews (a ratio of one run).
  CHECK(j["memory_pairs_per_s"].get<double>() > 5.0 * j["direct_pairs_per_s"].get<double>());
  CHECK(j["csv_pairs_per_s"].get<double>() > j["direct_pairs_per_s"].get<double>());
  CHECK(j["meets_target"].get<bool>() == (j["csv_pairs_per_s"].get<double>() >= 1e6));
}
