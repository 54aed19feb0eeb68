// A map's summary, provenance and printed table (atlas/maps/map_output.h): the statistics from the map's entries, the
// paper's values beside a roof map only, what a provenance holds, how two differ, and what its hash tells apart.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "atlas/maps/map_compute.h"
#include "atlas/maps/map_output.h"
#include "test_support.h"

using namespace cmgatlas;
using namespace cmgatlas::atlas;

namespace {

// latlong:60 (14 directions, 24 cells) at 20 and 30 deg: 30 is an angle of the paper's Table 3, 20 is not.
MapRun small_map(const std::string& array_kind) {
  MapRequest q;
  q.spacecraft.hw_Nms = 0.08;
  q.array.kind = parse_array_kind(array_kind, "test");
  q.grid = "latlong:60";
  q.angles_deg = {20.0, 30.0};
  q.with_attitude = false;
  q.threads = 1;
  return compute_map(q);
}

nlohmann::json paper_asset() {
  std::ifstream in(std::string(CMGATLAS_SOURCE_DIR) + "/assets/paper/published_values.json");
  return nlohmann::json::parse(in);
}

double paper_table3_approx(double angle_deg) {
  const nlohmann::json paper = paper_asset();
  for (const auto& row : paper["table3_maneuver_time"])
    if (row["angle_deg"].get<double>() == angle_deg) return row["approx_mean_s"].get<double>();
  FAIL("no Table 3 row at " << angle_deg);
  return 0.0;
}

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> w;
  for (std::string s; in >> s;) w.push_back(s);
  return w;
}

std::string printf_text(const char* format, double v) {
  char b[64];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

}  // namespace

TEST_CASE("A map's summary holds each angle's statistics as its entries give them, and the paper's beside a roof's") {
  const MapRun run = small_map("roof");
  const nlohmann::json j = map_summary_json(run.map);
  const DirectionSet& set = run.map.directions;
  REQUIRE(set.directions.size() == 14);  // (180/60 - 1) (360/60) + 2
  CHECK(j["grid"] == "latlong:60");
  CHECK(j["mode"] == "paper");
  CHECK(j["threads"] == 1);
  CHECK(j["shard"] == "0/1");
  CHECK(j["angles_deg"] == nlohmann::json({20.0, 30.0}));
  CHECK(j["mean_definition"].get<std::string>().find("latitude-longitude cells") != std::string::npos);
  CHECK_FALSE(j.contains("optimal"));
  REQUIRE(j["angles"].size() == 2);
  for (size_t a = 0; a < 2; ++a) {
    const nlohmann::json& s = j["angles"][a];
    CAPTURE(s["angle_deg"].get<double>());
    // The grid mean: a pole stands for the 360/60 = 6 cells of its row, every other direction for one.
    double cells = 0.0, sum = 0.0, w = 0.0, wsum = 0.0, lo = INFINITY, hi = -INFINITY;
    int failed = 0, all_cells = 0;
    for (size_t d = 0; d < set.directions.size(); ++d) {
      const int c = std::abs(set.latitude_deg[d]) == 90.0 ? 6 : 1;
      all_cells += c;
      const ManeuverEstimate& e = run.map.at(a, d).estimate;
      if (e.status != EstimateStatus::kOk) {
        ++failed;
        continue;
      }
      cells += c, sum += c * e.T_s, w += set.area_weights[d], wsum += set.area_weights[d] * e.T_s;
      lo = std::min(lo, e.T_s), hi = std::max(hi, e.T_s);
    }
    REQUIRE(cells > 0.0);
    CHECK(s["directions"] == 14);
    CHECK(s["cells"] == all_cells);
    CHECK(all_cells == 24);  // (180/60 + 1) (360/60)
    CHECK(s["failed"] == failed);
    CHECK(s["mean_T_s"].get<double>() == doctest::Approx(sum / cells).epsilon(1e-13));
    CHECK(s["area_weighted_mean_T_s"].get<double>() == doctest::Approx(wsum / w).epsilon(1e-13));
    CHECK(s["min_T_s"].get<double>() == lo);
    CHECK(s["max_T_s"].get<double>() == hi);
    CHECK(s["max_final_attitude_error_deg"].is_null());  // computed without attitude
  }
  // Table 3 lists 30 deg, not 20.
  CHECK(j["angles"][0]["paper_mean_T_s"].is_null());
  CHECK(j["angles"][0]["mean_rel_diff_vs_paper"].is_null());
  const double paper = paper_table3_approx(30.0);
  CHECK(j["angles"][1]["paper_mean_T_s"].get<double>() == paper);
  CHECK(j["angles"][1]["mean_rel_diff_vs_paper"].get<double>() ==
        doctest::Approx(j["angles"][1]["mean_T_s"].get<double>() / paper - 1.0).epsilon(1e-13));
}

TEST_CASE("Another array's summary and table have no paper values beside them, at the paper's angles too") {
  const MapRun run = small_map("pyramid");
  const nlohmann::json j = map_summary_json(run.map);
  for (const auto& s : j["angles"]) {
    CHECK(s["mean_T_s"].is_number());
    CHECK(s["paper_mean_T_s"].is_null());
    CHECK(s["mean_rel_diff_vs_paper"].is_null());
  }
  std::ostringstream out;
  print_map_table(run.map, nullptr, out);
  bool found = false;
  std::istringstream lines(out.str());
  for (std::string line; std::getline(lines, line);) {
    const std::vector<std::string> w = words(line);
    if (w.size() != 9 || w[0] != "30") continue;
    found = true;
    CHECK(w[2] == "-");  // paper
    CHECK(w[3] == "-");  // diff
  }
  CHECK(found);
}

TEST_CASE("The printed Table 3 names the grid's directions and cells, and sets the paper's mean beside ours") {
  const MapRun run = small_map("roof");
  std::ostringstream out;
  print_map_table(run.map, nullptr, out);
  const std::string text = out.str();
  CHECK(text.rfind("Table 3 (approximate method, paper mode), grid latlong:60: 14 directions, 24 cells, 1 thread\n",
                   0) == 0);
  const nlohmann::json j = map_summary_json(run.map);
  int rows = 0;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    const std::vector<std::string> w = words(line);
    if (w.size() != 9 || (w[0] != "20" && w[0] != "30")) continue;
    const nlohmann::json& s = j["angles"][rows++];
    CAPTURE(line);
    CHECK(w[1] == printf_text("%.3f", s["mean_T_s"].get<double>()));
    if (w[0] == "30") {
      const double paper = paper_table3_approx(30.0);
      CHECK(w[2] == printf_text("%.3g", paper));
      CHECK(w[3] == printf_text("%+.2f%%", 100.0 * (s["mean_T_s"].get<double>() / paper - 1.0)));
    } else {
      CHECK(w[2] == "-");
    }
    CHECK(w[5] == printf_text("%.3f", s["min_T_s"].get<double>()));
    CHECK(w[6] == printf_text("%.3f", s["max_T_s"].get<double>()));
    CHECK(w[7] == std::to_string(s["failed"].get<int>()));
  }
  CHECK(rows == 2);
}

TEST_CASE("A map's provenance holds what its numbers depend on, an array other than the roof's too") {
  SpacecraftConfig sc;
  sc.hw_Nms = 0.08;
  sc.J_kgm2(0, 1) = sc.J_kgm2(1, 0) = 0.1;
  sc.theta0_deg = {10.0, -20.0, 30.0, -40.0};
  const nlohmann::json p = map_provenance(sc, "fibonacci:20", Mode::kExact, {20.0, 50.0}, true, nullptr);
  CHECK(p["spacecraft"]["hw_Nms"] == 0.08);
  CHECK(p["spacecraft"]["J_kgm2"] == nlohmann::json::parse("[[1.0, 0.1, 0.0], [0.1, 1.2, 0.0], [0.0, 0.0, 1.5]]"));
  CHECK(p["spacecraft"]["gimbal_rate_max_rad_s"] == sc.gimbal_rate_max_rad_s);
  CHECK(p["spacecraft"]["gimbal_accel_max_rad_s2"] == sc.gimbal_accel_max_rad_s2);
  CHECK(p["spacecraft"]["theta0_deg"] == nlohmann::json({10.0, -20.0, 30.0, -40.0}));
  CHECK(p["grid"] == "fibonacci:20");
  CHECK(p["mode"] == "exact");
  CHECK(p["angles_deg"] == nlohmann::json({20.0, 50.0}));
  CHECK(p["attitude"] == true);
  CHECK(p["optimal"].is_null());
  CHECK_FALSE(p.contains("array"));  // a roof map's provenance has no array entry
  OptimalOptions o;
  o.starts = 2;
  o.segments = 40;
  o.max_segments = 128;
  const nlohmann::json po = map_provenance(sc, "fibonacci:20", Mode::kExact, {20.0}, false, &o);
  CHECK(po["optimal"]["starts"] == 2);
  CHECK(po["optimal"]["nodes"] == 40);
  CHECK(po["optimal"]["max_nodes"] == 128);
  CHECK(po["optimal"]["final_gimbals"] == std::string(to_string(o.final_gimbals)));
  CHECK(po["optimal"]["path"] == std::string(to_string(o.path)));
  ArrayConfig pyramid;
  pyramid.kind = ArrayKind::kPyramid;
  pyramid.skew_deg.deg = {61.5};
  const nlohmann::json pp = map_provenance(sc, "fibonacci:20", Mode::kExact, {20.0}, false, nullptr, &pyramid);
  CHECK(pp["array"] == nlohmann::json({{"kind", "pyramid"}, {"skew_deg", 61.5}}));
  ArrayConfig custom;
  custom.kind = ArrayKind::kCustom;
  custom.gimbal_axes = {Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ()};
  custom.reference_dirs = {Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX()};
  custom.theta0_deg = {0.0, 15.0, -15.0};
  const nlohmann::json pc = map_provenance(sc, "fibonacci:20", Mode::kExact, {20.0}, false, nullptr, &custom);
  CHECK(pc["array"]["kind"] == "custom");
  CHECK(pc["array"]["gimbal_axes"] == nlohmann::json::parse("[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]"));
  CHECK(pc["array"]["reference_dirs"][2] == nlohmann::json({1.0, 0.0, 0.0}));
  CHECK(pc["array"]["theta0_deg"] == nlohmann::json({0.0, 15.0, -15.0}));
}

TEST_CASE("provenance_differences names each entry that differs by its path, with both values, in key order") {
  SpacecraftConfig a_sc, b_sc;
  a_sc.hw_Nms = 0.1;
  b_sc.J_kgm2(0, 1) = b_sc.J_kgm2(1, 0) = 0.25;
  ArrayConfig pyramid;
  pyramid.kind = ArrayKind::kPyramid;
  pyramid.skew_deg.deg = {54.74};
  const nlohmann::json a = map_provenance(a_sc, "latlong:60", Mode::kPaper, {20.0, 50.0}, false, nullptr);
  const nlohmann::json b = map_provenance(b_sc, "fibonacci:20", Mode::kPaper, {20.0}, false, nullptr, &pyramid);
  CHECK(provenance_differences(a, a, "in A", "in B").empty());
  // Entries of A in JSON-pointer order (upper case before lower), then those only B has.
  CHECK(provenance_differences(a, b, "in A", "in B") ==
        "angles_deg[1] = 50.0 in A, absent in B; "
        "grid = \"latlong:60\" in A, \"fibonacci:20\" in B; "
        "spacecraft.J_kgm2[0][1] = 0.0 in A, 0.25 in B; "
        "spacecraft.J_kgm2[1][0] = 0.0 in A, 0.25 in B; "
        "spacecraft.hw_Nms = 0.1 in A, 0.05 in B; "
        "array.kind absent in A, \"pyramid\" in B; "
        "array.skew_deg absent in A, 54.74 in B");
}

TEST_CASE("provenance_hash: 16 hex digits, the same for the same content in any key order, another for any change") {
  const nlohmann::json p = map_provenance(SpacecraftConfig{}, "latlong:10", Mode::kPaper, {5.0, 10.0}, true, nullptr);
  const std::string h = provenance_hash(p);
  CHECK(h.size() == 16);
  CHECK(h.find_first_not_of("0123456789abcdef") == std::string::npos);
  // summary.json's copy, written indented and read back, hashes as the original (what a map's reader checks).
  CHECK(provenance_hash(nlohmann::json::parse(p.dump(2))) == h);
  const nlohmann::json x = nlohmann::json::parse(R"({"grid": "latlong:10", "mode": "paper"})");
  const nlohmann::json y = nlohmann::json::parse(R"({"mode": "paper", "grid": "latlong:10"})");
  CHECK(provenance_hash(x) == provenance_hash(y));
  nlohmann::json changed = p;
  changed["spacecraft"]["hw_Nms"] = std::nextafter(0.05, 1.0);
  CHECK(provenance_hash(changed) != h);
  // A hundred provenances that differ in one angle: a hundred hashes.
  std::set<std::string> hashes;
  for (int i = 1; i <= 100; ++i)
    hashes.insert(
        provenance_hash(map_provenance(SpacecraftConfig{}, "latlong:10", Mode::kPaper, {i * 0.5}, true, nullptr)));
  CHECK(hashes.size() == 100);
}
