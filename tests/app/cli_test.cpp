#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <optional>
#include <regex>
#include <sstream>
#include <string>
#include <tuple>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "app/cli_run.h"
#include "mesh/ply_reader.h"
#include "render/png_writer.h"
#include "test_support.h"

using cmgatlas::test::Run;
using cmgatlas::test::run;
using cmgatlas::test::write_config;

TEST_CASE("Bad input exits with status 2, names the field, and writes no output") {
  const std::string out_dir = std::string(CMGATLAS_TEST_TMP) + "/should_not_exist";
  struct Case {
    std::string args, field;
  };
  const std::string custom5 =
      write_config("custom5.toml",
                   "[array]\nkind = \"custom\"\ngimbal_axes = [[0,0,1],[0,0,1],[0,0,1],[1,0,0],[1,0,0]]\n"
                   "reference_dirs = [[1,0,0],[1,0,0],[1,0,0],[0,1,0],[0,1,0]]\ntheta0_deg = [0,120,240,0,180]\n");
  const Case cases[] = {
      {"maneuver --axis 0,0,0 --angle-deg 30", "--axis"},
      {"maneuver --axis 1,0,0 --angle-deg 270", "--angle-deg = 270"},
      {"maneuver --axis 1,0,0 --angle-deg -5", "--angle-deg"},
      {"maneuver --axis 1,x,0 --angle-deg 5", "--axis"},
      {"maneuver --axis 1,0,0 --mode fastest", "--mode"},
      {"envelope --dir 0,0,0", "--dir"},
      {"map --grid hex:3 --out " + out_dir, "--grid"},
      {"map --grid latlong:7 --out " + out_dir, "--grid"},
      {"map --angles-deg 5,181 --out " + out_dir, "--angles-deg"},
      {"map --config " + write_config("bad_j.toml", "[spacecraft]\nJ_kgm2 = [[1,0,0],[0,1,0],[0,0,-1]]\n") + " --out " +
           out_dir,
       "spacecraft.J_kgm2"},
      {"map --config " + write_config("bad_hw.toml", "[spacecraft]\nhw_Nms = -1\n") + " --out " + out_dir,
       "spacecraft.hw_Nms"},
      {"map --config " + write_config("bad_rate.toml", "[spacecraft]\ngimbal_rate_max_rad_s = 0\n") + " --out " +
           out_dir,
       "spacecraft.gimbal_rate_max_rad_s"},
      {"map --config " + write_config("bad_acc.toml", "[spacecraft]\ngimbal_accel_max_rad_s2 = 0\n") + " --out " +
           out_dir,
       "spacecraft.gimbal_accel_max_rad_s2"},
      {"map --config " + write_config("bad_theta0.toml", "[spacecraft]\ntheta0_deg = [10, 20, 30, 40]\n") + " --out " +
           out_dir,
       "spacecraft.theta0_deg"},
      {"map --config " + write_config("bad_key.toml", "[map]\ngrids = \"latlong:10\"\n") + " --out " + out_dir,
       "map.grids: unknown key"},
      {"map --config " + write_config("bad_toml.toml", "[map\n") + " --out " + out_dir, "malformed TOML"},
      {"map --config /nonexistent/file.toml --out " + out_dir, "--config"},
      {"map --no-such-flag", "no-such-flag"},
      {"frobnicate", "frobnicate"},
      {"render envelope --column triple --out " + out_dir + "/e.png", "--column = triple"},
      {"render envelope --width-mm 5 --out " + out_dir + "/e.png", "--width-mm = 5"},
      {"render envelope --font-pt 0 --out " + out_dir + "/e.png", "--font-pt = 0"},
      {"render envelope --dpi 5000 --out " + out_dir + "/e.png", "--dpi = 5000"},
      {"render envelope --width-mm 400 --dpi 2000 --out " + out_dir + "/e.png", "--dpi: the figure would be"},
      {"render envelope --out " + out_dir + "/e.jpg", "--out"},
      {"render timemap --surface bumpy --out " + out_dir + "/t.png", "--surface = bumpy"},
      {"render fig7 --out " + out_dir + "/f.svg", "must end in .png or .pdf"},
      {"report --arrays roof,foo --out " + out_dir + "/r", ":failed=K[+K], or config (the array of --config)"},
      {"render fig7 --kind ratio --out " + out_dir + "/f.png", "--kind: not for fig7"},
      {"render fig7 --column single --dpi 2400 --out " + out_dir + "/f.png", "--dpi: the figure would be"},
      {"plot fig9 --size-in 40x40 --dpi 2400 --out " + out_dir + "/f.png", "--dpi: the figure would be"},
      {"plot fig9 --font-pt 50 --out " + out_dir + "/f.png", "--font-pt = 50"},
      // Exact mode is the roof's alone; an array needs 3 working CMGs and a rest θ0: refused by name, before any work.
      {"maneuver --mode exact --config " + write_config("pyramid_exact.toml", "[array]\nkind = \"pyramid\"\n"),
       "mode = exact: the roof array only so far"},
      {"maneuver --mode exact --config " + custom5, "mode = exact: the roof array only so far"},
      {"simulate --config " + write_config("failed2.toml", "[array]\nfailed = [1, 3]\n") + " --out " + out_dir,
       "array.failed: 2 of 4 CMGs failed; an array needs at least 3 working CMGs"},
      {"report --preset quick --no-cache --no-history --config " +
           write_config("failed1.toml", "[array]\nkind = \"pyramid\"\nfailed = [1]\n") + " --out " + out_dir,
       "with CMG 1 failed, the CMG momentum h_cmg(θ0) must be zero"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.args);
    const Run r = run(c.args);
    CHECK(r.status == 2);
    CHECK(r.err.find(c.field) != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(out_dir));
  }
}

TEST_CASE("maneuver --json carries the documented fields, and T matches its parts") {
  const Run r = run("maneuver --axis 0,0,1 --angle-deg 30 --json");
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"T_s", "T_gimbal_s", "T_c_s", "omega_c_rad_s", "h_mag_Nms", "h_env_Nms", "theta_c_rad",
                        "gimbal_travel_rad", "final_attitude_error_deg"})
    CHECK_MESSAGE(j.contains(k), k);
  CHECK(j["theta_c_rad"].size() == 4);
  CHECK(j["T_s"].get<double>() == doctest::Approx(2 * j["T_gimbal_s"].get<double>() + j["T_c_s"].get<double>()));
  CHECK(j["h_env_Nms"].get<double>() == doctest::Approx(0.2));  // 4 hw along z
  const Run exact = run("maneuver --axis 0,0,1 --angle-deg 30 --json --mode exact");
  CHECK(nlohmann::json::parse(exact.out)["T_s"].get<double>() <= j["T_s"].get<double>() * (1 + 1e-5));
}

TEST_CASE("envelope --json gives h_env and the type") {
  const Run r = run("envelope --dir 1,0.2,0.1 --json");
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["type"] == "2H-x");
  CHECK(j["h_env_Nms"].get<double>() == doctest::Approx(0.1 * std::sqrt(1 + 0.04 + 0.01)));
}

TEST_CASE("envelope takes any array of --config: the standard pyramid's radii, and a custom array's") {
  // The standard pyramid (β = 54.74°): r(z) = 4 hw sin β and r(x) = 3.155 hw, the known values.
  const std::string pyramid = write_config("pyramid.toml", "[array]\nkind = \"pyramid\"\nskew_deg = 54.74\n");
  const Run z = run("envelope --dir 0,0,2 --json --config " + pyramid);
  REQUIRE(z.status == 0);
  const auto jz = nlohmann::json::parse(z.out);
  CHECK(jz["array"] == "pyramid");
  CHECK(jz["type"].is_null());  // Table 1's envelope types are the roof's
  CHECK(jz["h_env_over_hw"].get<double>() == doctest::Approx(4.0 * std::sin(54.74 * std::numbers::pi / 180.0)));
  CHECK(jz["h_env_Nms"].get<double>() == doctest::Approx(0.05 * jz["h_env_over_hw"].get<double>()));
  const Run x = run("envelope --dir 1,0,0 --json --config " + pyramid);
  REQUIRE(x.status == 0);
  CHECK(nlohmann::json::parse(x.out)["h_env_over_hw"].get<double>() == doctest::Approx(3.155).epsilon(1e-3));
  // A custom array of two CMGs gimballed about z and one about x: along z only the one about x reaches, hw.
  const std::string custom =
      write_config("custom3.toml",
                   "[array]\nkind = \"custom\"\ngimbal_axes = [[0, 0, 1], [0, 0, 1], [1, 0, 0]]\n"
                   "reference_dirs = [[1, 0, 0], [1, 0, 0], [0, 1, 0]]\ntheta0_deg = [0, 180, 0]\n");
  const Run c = run("envelope --dir 0,0,1 --json --config " + custom);
  CAPTURE(c.err);
  REQUIRE(c.status == 2);  // θ0 = (0, 180, 0)° leaves CMG 3's hw along y: not a rest state
  CHECK(c.err.find("array.theta0_deg") != std::string::npos);
  const std::string custom4 =
      write_config("custom4.toml",
                   "[array]\nkind = \"custom\"\ngimbal_axes = [[0, 0, 1], [0, 0, 1], [1, 0, 0], [1, 0, 0]]\n"
                   "reference_dirs = [[1, 0, 0], [1, 0, 0], [0, 1, 0], [0, 1, 0]]\ntheta0_deg = [0, 180, 0, 180]\n");
  const Run c4 = run("envelope --dir 0,0,1 --json --config " + custom4);
  REQUIRE(c4.status == 0);
  CHECK(nlohmann::json::parse(c4.out)["h_env_over_hw"].get<double>() == doctest::Approx(2.0));
}

TEST_CASE("mesh envelope takes any array: the pyramid's envelope is closed and outward, its vertices at its radii") {
  const std::string pyramid = write_config("pyramid_mesh.toml", "[array]\nkind = \"pyramid\"\nskew_deg = 54.74\n");
  const std::string dir = std::string(CMGATLAS_TEST_TMP) + "/pyramid_mesh";
  std::filesystem::remove_all(dir);
  const Run r = run("mesh envelope --resolution 3 --format ply --json --config " + pyramid + " --out " + dir);
  REQUIRE(r.status == 0);
  const auto m = nlohmann::json::parse(r.out)["meshes"][0];
  CHECK(m["kind"] == "envelope");
  CHECK(m["is_closed"] == true);
  CHECK(m["is_outward"] == true);
  CHECK(m["self_intersects"] == false);
  CHECK(m["volume_rel_error"].is_null());  // the roof's closed-form volume does not apply
  CHECK(m["max_radial_rel_error"].get<double>() < 0.02);
  // A few vertices against `envelope` along the same directions, and within (2, 4) hw (the standard pyramid's radius
  // is 3.155 hw along x and 3.266 hw along z).
  const auto ply = cmgatlas::test::read_binary_ply(dir + "/envelope.ply");
  REQUIRE(ply.vertices.size() > 100);
  for (size_t i = 0; i < ply.vertices.size(); i += ply.vertices.size() / 5) {
    const Eigen::Vector3d p(ply.vertices[i].at("x"), ply.vertices[i].at("y"), ply.vertices[i].at("z"));
    CHECK(p.norm() / 0.05 > 2.0);
    CHECK(p.norm() / 0.05 < 4.0);
    char dir_arg[128];
    std::snprintf(dir_arg, sizeof dir_arg, "%.17g,%.17g,%.17g", p[0], p[1], p[2]);
    const Run e = run(std::string("envelope --json --dir ") + dir_arg + " --config " + pyramid);
    REQUIRE(e.status == 0);
    CHECK(p.norm() == doctest::Approx(nlohmann::json::parse(e.out)["h_env_Nms"].get<double>()).epsilon(1e-6));
  }
  // Time maps of any 4-CMG array: the pyramid at 90° meshes the roof's map. The standard pyramid's differs as its
  // envelope does: along ±z its radius is 4 hw sin β = 3.27 hw against the roof's 4 hw, so it is slower at the poles;
  // in the x–y plane it is above 3.1 hw against the roof's 2 to 2.83
  // hw, so it is faster on the equator. Table 2's J is
  // diagonal: J α̂ stays on the pole or in the plane.
  const std::string map = "[map]\ngrid = \"latlong:45\"\nangles_deg = [30]\n";
  struct TimeMap {
    nlohmann::json range;
    std::vector<std::pair<Eigen::Vector3d, double>> vertices;  // direction, T_s
  };
  const auto time_map = [&](const std::string& array) {
    const std::string d = dir + "_t";
    std::filesystem::remove_all(d);
    const Run t = run("mesh timemap --resolution 2 --format ply --json --config " +
                      write_config("tm.toml", map + array) + " --out " + d);
    REQUIRE(t.status == 0);
    TimeMap tm{nlohmann::json::parse(t.out)["meshes"][0]["color_range"], {}};
    for (const auto& v : cmgatlas::test::read_binary_ply(d + "/timemap_approx_30deg.ply").vertices)
      tm.vertices.emplace_back(Eigen::Vector3d(v.at("x"), v.at("y"), v.at("z")).normalized(), v.at("T_s"));
    return tm;
  };
  const TimeMap roof = time_map(""), p90 = time_map("[array]\nkind = \"pyramid\"\nskew_deg = 90\n");
  const TimeMap p54 = time_map("[array]\nkind = \"pyramid\"\n");
  for (int k = 0; k < 2; ++k)
    CHECK(p90.range[k].get<double>() == doctest::Approx(roof.range[k].get<double>()).epsilon(1e-9));
  REQUIRE(p54.vertices.size() == 162);  // icosphere 2, with the poles and 16 directions on the equator
  REQUIRE(roof.vertices.size() == p54.vertices.size());
  int poles = 0, equator = 0;
  for (size_t i = 0; i < roof.vertices.size(); ++i) {
    const Eigen::Vector3d& d = roof.vertices[i].first;
    CAPTURE(d.transpose());
    REQUIRE((d - p54.vertices[i].first).norm() < 1e-6);  // the same direction in both files
    const double T_roof = roof.vertices[i].second, T_p54 = p54.vertices[i].second;
    if (std::abs(d.z()) > 0.999) {
      ++poles;
      CHECK(T_p54 > 1.1 * T_roof);
    } else if (std::abs(d.z()) < 1e-6) {
      ++equator;
      CHECK(T_p54 < 0.98 * T_roof);
    }
  }
  CHECK(poles == 2);
  CHECK(equator == 16);
}

TEST_CASE("maneuver, optimal and map take a 4-CMG array: at 90° it is the roof, and the standard pyramid solves") {
  // Another spacecraft than the paper's, through the CLI: the pyramid at β = 90° gives the roof's T, and a map of the
  // standard pyramid with optimal solves verifies every cell, names its array in the provenance and sets no paper
  // values (the paper's tables are the roof's) beside its means.
  const std::string sc = "[spacecraft]\nhw_Nms = 0.04\nJ_kgm2 = [[1.3,0.05,0],[0.05,1.0,0],[0,0,0.8]]\n";
  const std::string p90 = write_config("p90.toml", sc + "[array]\nkind = \"pyramid\"\nskew_deg = 90\n");
  const std::string roof = write_config("roof_sc.toml", sc);
  for (const char* axis : {"0,0,1", "1,2,-1"}) {
    const std::string args = std::string(" --axis ") + axis + " --angle-deg 40 --json --config ";
    const Run a = run("maneuver" + args + roof), b = run("maneuver" + args + p90);
    REQUIRE(a.status == 0);
    REQUIRE(b.status == 0);
    const auto ja = nlohmann::json::parse(a.out), jb = nlohmann::json::parse(b.out);
    CHECK(jb["T_s"].get<double>() == doctest::Approx(ja["T_s"].get<double>()).epsilon(1e-9));
    CHECK(jb["array"] == "pyramid 90.0°");
    const Run oa = run("optimal" + args + roof), ob = run("optimal" + args + p90);
    REQUIRE(oa.status == 0);
    REQUIRE(ob.status == 0);
    CHECK(nlohmann::json::parse(ob.out)["T_s"].get<double>() ==
          doctest::Approx(nlohmann::json::parse(oa.out)["T_s"].get<double>()).epsilon(1e-6));
  }
  const std::string pyr = write_config("p5474.toml", sc + "[array]\nkind = \"pyramid\"\nskew_deg = 54.74\n");
  const std::string dir = std::string(CMGATLAS_TEST_TMP) + "/pyramid_map";
  std::filesystem::remove_all(dir);
  const Run m =
      run("map --grid latlong:60 --angles-deg 30 --optimal --jobs 2 --quiet --json --config " + pyr + " --out " + dir);
  REQUIRE(m.status == 0);
  const auto j = nlohmann::json::parse(m.out);
  CHECK(j["provenance"]["array"]["kind"] == "pyramid");
  const auto& a = j["angles"][0];
  CHECK(a["paper_mean_T_s"].is_null());
  CHECK(a["failed"] == 0);
  CHECK(a["optimal"]["failed"] == 0);
  CHECK(a["optimal"]["solved"] == 14);
  CHECK(a["optimal"]["paper"].is_null());
}

TEST_CASE("map --json prints the summary schema and writes the CSV and summary") {
  const std::string dir = std::string(CMGATLAS_TEST_TMP) + "/map_out";
  std::filesystem::remove_all(dir);
  const Run r = run("map --angles-deg 10,60 --grid latlong:30 --threads 2 --json --quiet --out " + dir);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  CHECK(j["grid"] == "latlong:30");
  CHECK(j["mode"] == "paper");
  CHECK(j["threads"] == 2);
  REQUIRE(j["angles"].size() == 2);
  for (const auto& a : j["angles"]) {
    for (const char* k : {"angle_deg", "directions", "cells", "failed", "mean_T_s", "area_weighted_mean_T_s", "min_T_s",
                          "max_T_s", "wall_time_s"})
      CHECK_MESSAGE(a.contains(k), k);
    CHECK(a["directions"] == 5 * 12 + 2);
    CHECK(a["cells"] == 7 * 12);
    CHECK(a["min_T_s"].get<double>() <= a["mean_T_s"].get<double>());
  }
  CHECK(nlohmann::json::parse(cmgatlas::test::read_text(dir + "/summary.json")) == j);
  // One CSV row per direction and angle, plus the header.
  const std::string csv = cmgatlas::test::read_text(dir + "/map.csv");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 2 * 62);
  CHECK(csv.find("nan") == std::string::npos);
}

// The number of lines "KEY = VALUE" of a TOML text (a scenario's TOML has one key a line).
int toml_key_lines(const std::string& toml) {
  int n = 0;
  std::istringstream in(toml);
  for (std::string l; std::getline(in, l);) n += l.find(" = ") != std::string::npos && l[0] != '#';
  return n;
}

TEST_CASE("config --print gives a TOML that config --check reads back unchanged, then one line that it is valid") {
  const Run p = run("config --print --preset table5");
  REQUIRE(p.status == 0);
  CHECK(p.out.find("hw_Nms = 0.0576") != std::string::npos);
  const std::string printed = write_config("printed.toml", p.out);
  const Run c = run("config --check " + printed);
  CHECK(c.status == 0);
  // The resolved TOML as printed, then one more line: a TOML comment, so that the output still reads as a scenario.
  REQUIRE(c.out.rfind(p.out, 0) == 0);
  const std::string last = c.out.substr(p.out.size());
  CHECK(std::count(last.begin(), last.end(), '\n') == 1);
  const int keys = toml_key_lines(p.out);
  CHECK(keys > 15);
  CHECK(last == "# " + printed + ": valid scenario (" + std::to_string(keys) +
                    " keys, 0 of them differing from preset table5; roof array, 4 map angles)\n");
  // A partial file: the same keys resolved, the ones it changes counted, its array and angles named.
  const std::string partial =
      write_config("partial.toml",
                   "preset = \"table5\"\n[spacecraft]\nhw_Nms = 0.12\n[map]\nangles_deg = [20, 40]\n"
                   "[array]\nkind = \"pyramid\"\n");
  const Run q = run("config --check " + partial);
  REQUIRE_MESSAGE(q.status == 0, q.err);
  const std::string q_last = q.out.substr(q.out.rfind('\n', q.out.size() - 2) + 1);
  CHECK(q_last.rfind("# " + partial + ": valid scenario (", 0) == 0);
  // hw_Nms, angles_deg, and the pyramid's array.kind and array.skew_deg, which the roof preset does not print.
  CHECK(q_last.find(" keys, 4 of them differing from preset table5; pyramid ") != std::string::npos);
  CHECK(q_last.find(" array, 2 map angles)\n") != std::string::npos);
  CHECK(q_last.find("(" + std::to_string(toml_key_lines(q.out)) + " keys,") != std::string::npos);
  // What the line says it checked holds: the output, the comment included, is a valid scenario of the same values.
  const Run again = run("config --check " + write_config("partial_resolved.toml", q.out));
  CHECK(again.status == 0);
  CHECK(again.out.substr(0, again.out.rfind("# ")) == q.out.substr(0, q.out.rfind("# ")));
}

TEST_CASE("A time map from cmgatlas map becomes a mesh on the icosphere whose radii are the map's T there") {
  const std::string map_dir = std::string(CMGATLAS_TEST_TMP) + "/tm_map",
                    mesh_dir = std::string(CMGATLAS_TEST_TMP) + "/tm_mesh",
                    ico_dir = std::string(CMGATLAS_TEST_TMP) + "/tm_ico";
  for (const std::string& d : {map_dir, mesh_dir, ico_dir}) std::filesystem::remove_all(d);
  REQUIRE(run("map --angles-deg 30 --grid fibonacci:200 --quiet --no-attitude --out " + map_dir).status == 0);
  const Run r = run("mesh timemap --map " + map_dir + " --format ply,glb --json --out " + mesh_dir);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["meshes"].size() == 1);
  const auto& m = j["meshes"][0];
  for (const char* k : {"name", "kind", "vertices", "faces", "is_closed", "is_outward", "self_intersects", "area",
                        "volume", "volume_rel_error", "max_radial_rel_error", "files"})
    CHECK_MESSAGE(m.contains(k), k);
  CHECK(m["kind"] == "timemap");
  CHECK(m["vertices"] == 10242);  // icosphere 5, the figures' surface at the default --resolution
  CHECK(m["is_closed"] == true);
  CHECK(m["volume_rel_error"].is_null());  // applies to the envelope only
  // T computed at the icosphere's own directions, in row order, against the radii an independent PLY reader finds:
  // the mesh is the same scenario's map computed afresh there.
  REQUIRE(run("map --angles-deg 30 --grid icosphere:5 --quiet --no-attitude --out " + ico_dir).status == 0);
  std::istringstream csv(cmgatlas::test::read_text(ico_dir + "/map.csv"));
  std::string line;
  std::getline(csv, line);
  std::vector<double> T;
  std::vector<Eigen::Vector3d> axes;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::istringstream ls(line);
    for (std::string x; std::getline(ls, x, ',');) f.push_back(x);
    axes.emplace_back(std::stod(f[1]), std::stod(f[2]), std::stod(f[3]));
    T.push_back(std::stod(f[11]));  // T_s
  }
  const auto ply = cmgatlas::test::read_binary_ply(mesh_dir + "/timemap_approx_30deg.ply");
  REQUIRE(ply.vertices.size() == T.size());
  for (size_t i = 0; i < T.size(); ++i) {
    const auto& v = ply.vertices[i];
    const Eigen::Vector3d p(v.at("x"), v.at("y"), v.at("z"));
    REQUIRE(p.normalized().dot(axes[i]) == doctest::Approx(1.0).epsilon(1e-6));
    REQUIRE(p.norm() == doctest::Approx(T[i]).epsilon(1e-6));
    REQUIRE(v.at("T_s") == doctest::Approx(T[i]).epsilon(1e-6));
    REQUIRE(v.at("T_approx_s") == doctest::Approx(T[i]).epsilon(1e-6));
  }
}

namespace {

// What VTK (python3-vtk9, tests/mesh/vtk_arrays.py) reads from mesh files: per file, points and arrays by name.
nlohmann::json read_with_vtk(const std::vector<std::string>& files, const std::string& out) {
  const std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  std::string cmd = python + " " + std::string(CMGATLAS_SOURCE_DIR) + "/tests/mesh/vtk_arrays.py";
  for (const std::string& f : files) cmd += " '" + f + "'";
  const int status = std::system((cmd + " > '" + out + "' 2> '" + out + ".err'").c_str());
  INFO(cmgatlas::test::read_text(out + ".err"));
  REQUIRE_MESSAGE(status == 0, "VTK could not read the meshes (scripts/setup.sh installs python3-vtk9)");
  return nlohmann::json::parse(cmgatlas::test::read_text(out));
}

}  // namespace

TEST_CASE("mesh singular for the pyramid at 70°: VTK reads every vertex's gimbal angles, and each is singular") {
  // The exported file, read by VTK: each vertex's angles give its position (Eq. 7's momentum for the pyramid's
  // axes, computed here) and det(AAᵀ) ≤ 1e-9 hw⁶; the class array holds both classes inside the envelope.
  const double hw = 0.08, beta = 70 * std::numbers::pi / 180;
  const std::string cfg =
      write_config("pyramid70.toml", "[spacecraft]\nhw_Nms = 0.08\n[array]\nkind = \"pyramid\"\nskew_deg = 70\n");
  const std::string dir = std::string(CMGATLAS_TEST_TMP) + "/pyramid70_singular";
  std::filesystem::remove_all(dir);
  // Every format reads back as written: OBJ too, whose surfaces share their seams' vertices (counted per part).
  const Run r =
      run("mesh singular --resolution 3 --format vtp,glb,obj,ply,stl --json --config " + cfg + " --out " + dir);
  REQUIRE_MESSAGE(r.status == 0, r.err);
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j["meshes"].size() == 8);  // 2^3 sign sets with ε_1 = +1
  for (const auto& f : j["meshes"][0]["files"]) CHECK_MESSAGE(f["round_trip_ok"] == true, f.dump());
  size_t vertices = 0;
  for (const auto& m : j["meshes"]) {
    CHECK(m["elliptic_vertices"].get<size_t>() + m["hyperbolic_vertices"].get<size_t>() <= m["vertices"]);
    vertices += m["vertices"].get<size_t>();
  }
  const std::string vtp = dir + "/singular.vtp";
  const nlohmann::json v = read_with_vtk({vtp}, dir + "/vtk.json")[vtp];
  REQUIRE(v["points"] == vertices);
  const auto& pa = v["point_arrays"];
  for (const char* name : {"theta1_deg", "theta2_deg", "theta3_deg", "theta4_deg", "det_AAT", "singular_class"})
    REQUIRE(pa.contains(name));
  // The pyramid (the definition): a = (y, -x, -y, x), g_i = sin β (x, y, -x, -y)_i + cos β z.
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d g[4] = {std::sin(beta) * x + std::cos(beta) * z, std::sin(beta) * y + std::cos(beta) * z,
                                -std::sin(beta) * x + std::cos(beta) * z, -std::sin(beta) * y + std::cos(beta) * z};
  const Eigen::Vector3d a[4] = {y, -x, -y, x};
  double worst_det = 0.0, worst_pos = 0.0;
  int elliptic = 0, hyperbolic = 0;
  for (size_t k = 0; k < vertices; ++k) {
    Eigen::Matrix<double, 3, 4> A;
    Eigen::Vector3d h = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) {
      const double th = pa["theta" + std::to_string(i + 1) + "_deg"][k].get<double>() * std::numbers::pi / 180;
      const Eigen::Vector3d hi = hw * (std::cos(th) * a[i] + std::sin(th) * g[i].cross(a[i]));
      h += hi;
      A.col(i) = g[i].cross(hi);
    }
    const Eigen::Vector3d p(v["xyz"][k][0].get<double>(), v["xyz"][k][1].get<double>(), v["xyz"][k][2].get<double>());
    worst_pos = std::max(worst_pos, (h - p).norm());
    worst_det = std::max(worst_det, (A * A.transpose()).determinant());
    elliptic += pa["singular_class"][k].get<double>() == 1.0;
    hyperbolic += pa["singular_class"][k].get<double>() == -1.0;
  }
  MESSAGE(vertices << " vertices: largest det(AAᵀ) / hw⁶ " << worst_det / std::pow(hw, 6) << ", |h(θ) - p| / hw "
                   << worst_pos / hw << ", " << elliptic << " elliptic, " << hyperbolic << " hyperbolic");
  CHECK(worst_det <= 1e-9 * std::pow(hw, 6));
  CHECK(worst_pos < 1e-6 * hw);
  CHECK(elliptic > 0);
  CHECK(hyperbolic > 0);
}

TEST_CASE("VTK reads a time map's T and ratio, and the singular states' gimbal angles and det(AAᵀ), as arrays") {
  const std::string base = std::string(CMGATLAS_TEST_TMP) + "/vtk_arrays";
  std::filesystem::remove_all(base);
  const std::string cfg =
      write_config("vtk_arrays.toml", "[spacecraft]\nhw_Nms = 0.08\nJ_kgm2 = [[1.4,0.1,0],[0.1,1.1,0],[0,0,0.9]]\n");
  REQUIRE(run("map --config " + cfg + " --angles-deg 45 --grid latlong:60 --optimal --quiet --no-attitude --out " +
              base + "/map")
              .status == 0);
  REQUIRE(run("mesh all --config " + cfg + " --map " + base + "/map --resolution 3 --format vtp,ply --out " + base +
              "/mesh --quiet")
              .status == 0);
  // The map's own T, optimal T and ratio per direction, in row order.
  std::istringstream csv(cmgatlas::test::read_text(base + "/map/map.csv"));
  std::string line;
  std::getline(csv, line);
  std::vector<std::string> head;
  for (std::istringstream hs(line); std::getline(hs, line, ',');) head.push_back(line);
  auto col = [&](const std::string& name) {
    return static_cast<size_t>(std::find(head.begin(), head.end(), name) - head.begin());
  };
  std::vector<double> T, T_opt;
  std::vector<std::optional<double>> T_opt_of_row;
  for (std::string row; std::getline(csv, row);) {
    std::vector<std::string> f;
    for (std::istringstream ls(row); std::getline(ls, line, ',');) f.push_back(line);
    T.push_back(std::stod(f.at(col("T_s"))));
    T_opt_of_row.emplace_back();
    if (f.at(col("optimal_T_s")) != "") T_opt_of_row.back() = std::stod(f.at(col("optimal_T_s")));
    if (T_opt_of_row.back()) T_opt.push_back(*T_opt_of_row.back());
  }
  REQUIRE(T.size() == 14);
  REQUIRE(T_opt.size() >= 4);
  const std::string approx = base + "/mesh/timemap_approx_45deg.vtp",
                    optimal = base + "/mesh/timemap_optimal_45deg.vtp", ratio = base + "/mesh/timemap_ratio_45deg.vtp",
                    singular = base + "/mesh/singular.vtp";
  const nlohmann::json v = read_with_vtk({approx, optimal, ratio, singular}, base + "/vtk.json");

  // The time maps are on the figures' icosphere (level 3: 642 vertices), each vertex carrying T_s (or the ratio), the
  // approximate and optimal T and their ratio, at radius its own value.
  const auto& a = v[approx];
  REQUIRE(a["point_arrays"].contains("T_s"));
  REQUIRE(a["point_arrays"]["T_s"].size() == 642);
  const auto radius = [](const nlohmann::json& p) {
    return std::hypot(p[0].get<double>(), p[1].get<double>(), p[2].get<double>());
  };
  for (const std::string& file : {approx, optimal, ratio}) {
    CAPTURE(file);
    const auto& m = v[file];
    const auto& pa = m["point_arrays"];
    const std::string value = file == ratio ? "ratio" : "T_s";
    for (size_t i = 0; i < m["xyz"].size(); ++i) {
      CHECK(radius(m["xyz"][i]) == doctest::Approx(pa[value][i].get<double>()));
      CHECK(pa["ratio"][i].get<double>() ==
            doctest::Approx(pa["T_optimal_s"][i].get<double>() / pa["T_approx_s"][i].get<double>()).epsilon(1e-12));
    }
  }
  // The approximate T at a vertex is the approximate maneuver's T about that direction (the maneuver command, run on
  // its own); the optimal T between the smallest and largest solve's, give or take a spline's overshoot.
  for (size_t i : {size_t(0), size_t(321), size_t(641)}) {
    CAPTURE(i);
    const auto& p = a["xyz"][i];
    const double r = radius(p);
    const std::string axis = std::to_string(p[0].get<double>() / r) + "," + std::to_string(p[1].get<double>() / r) +
                             "," + std::to_string(p[2].get<double>() / r);
    const Run m = run("maneuver --config " + cfg + " --axis " + axis + " --angle-deg 45 --json");
    REQUIRE(m.status == 0);
    CHECK(a["point_arrays"]["T_s"][i].get<double>() ==
          doctest::Approx(nlohmann::json::parse(m.out)["T_s"].get<double>()).epsilon(1e-4));
  }
  const auto [lo, hi] = std::minmax_element(T_opt.begin(), T_opt.end());
  for (const auto& t : v[optimal]["point_arrays"]["T_s"]) {
    CHECK(t.get<double>() > 0.8 * *lo);
    CHECK(t.get<double>() < 1.2 * *hi);
  }

  // Singular surfaces: every vertex's gimbal angles give back its momentum (Eq. 7) and a zero det(AAᵀ).
  const auto& s = v[singular];
  for (const char* k : {"theta1_deg", "theta2_deg", "theta3_deg", "theta4_deg", "det_AAT"})
    REQUIRE_MESSAGE(s["point_arrays"].contains(k), k);
  REQUIRE(s["cell_arrays"].contains("part"));
  const double hw = 0.08, deg = M_PI / 180.0;
  double worst_h = 0.0, worst_det = 0.0;
  for (size_t i = 0; i < s["xyz"].size(); ++i) {
    double th[4];
    for (int k = 0; k < 4; ++k)
      th[k] = s["point_arrays"]["theta" + std::to_string(k + 1) + "_deg"][i].get<double>() * deg;
    const double h[3] = {hw * (-std::cos(th[1]) + std::cos(th[3])), hw * (std::cos(th[0]) - std::cos(th[2])),
                         hw * (std::sin(th[0]) + std::sin(th[1]) + std::sin(th[2]) + std::sin(th[3]))};
    for (int k = 0; k < 3; ++k) worst_h = std::max(worst_h, std::abs(h[k] - s["xyz"][i][k].get<double>()));
    worst_det = std::max(worst_det, std::abs(s["point_arrays"]["det_AAT"][i].get<double>()));
  }
  CHECK(worst_h < 1e-9);
  CHECK(worst_det < 1e-9);
  // VTK 9.1's PLY reader keeps colours and normals only; the PLY still carries the arrays for readers that take them.
  const auto ply = cmgatlas::test::read_binary_ply(base + "/mesh/singular.ply");
  CHECK(ply.vertices.at(0).count("det_AAT") == 1);
}

TEST_CASE("mesh rejects bad input with status 2") {
  CHECK(run("mesh envelope --resolution 9 --out " + std::string(CMGATLAS_TEST_TMP) + "/bad_mesh").status == 2);
  CHECK(run("mesh envelope --format glb,vrml").err.find("--format") != std::string::npos);
  CHECK(run("mesh timemap --map /nonexistent").status == 2);
  CHECK(run("mesh teapot").status == 2);
  CHECK_FALSE(std::filesystem::exists(std::string(CMGATLAS_TEST_TMP) + "/bad_mesh"));
}

TEST_CASE("A sharded optimal map (0/2 and 1/2, then merge) matches the unsharded map exactly") {
  const std::string base = std::string(CMGATLAS_TEST_TMP) + "/shards";
  std::filesystem::remove_all(base);
  const std::string common = " --grid latlong:90 --angles-deg 10 --optimal --starts 1 --nodes 16 --quiet --no-attitude";
  REQUIRE(run("map" + common + " --out " + base + "/full").status == 0);
  REQUIRE(run("map" + common + " --shard 0/2 --out " + base + "/s0").status == 0);
  REQUIRE(run("map" + common + " --shard 1/2 --jobs 2 --out " + base + "/s1").status == 0);
  CHECK(run("merge --out " + base + "/merged " + base + "/s0").status == 2);  // a shard missing
  REQUIRE(run("merge --out " + base + "/merged " + base + "/s1 " + base + "/s0").status == 0);
  // Every column but the measured wall times is identical, digit for digit.
  auto rows = [](const std::string& path) {
    std::istringstream in(cmgatlas::test::read_text(path));
    std::string line;
    std::getline(in, line);
    std::vector<std::string> header;
    {
      std::istringstream h(line);
      for (std::string x; std::getline(h, x, ',');) header.push_back(x);
    }
    std::vector<std::string> out;
    while (std::getline(in, line)) {
      std::istringstream ls(line);
      std::string kept;
      size_t i = 0;
      for (std::string x; std::getline(ls, x, ','); ++i)
        if (header[i].find("wall_time_s") == std::string::npos) kept += x + ",";
      out.push_back(kept);
    }
    return out;
  };
  const auto full = rows(base + "/full/map.csv"), merged = rows(base + "/merged/map.csv");
  REQUIRE(full.size() == 6);
  CHECK(full == merged);
  const auto a = nlohmann::json::parse(cmgatlas::test::read_text(base + "/full/summary.json"));
  const auto b = nlohmann::json::parse(cmgatlas::test::read_text(base + "/merged/summary.json"));
  CHECK(a["angles"][0]["optimal"]["ratio_mean"] == b["angles"][0]["optimal"]["ratio_mean"]);
  CHECK(a["angles"][0]["mean_T_s"] == b["angles"][0]["mean_T_s"]);
  CHECK(a["angles"][0]["optimal"]["solved"] == 6);
  CHECK(a["angles"][0]["optimal"]["max_final_attitude_error_deg"].get<double>() <= 0.01);
}

TEST_CASE("optimal --json carries the documented fields and a verified solution") {
  const Run r = run("optimal --axis 1,0,0 --angle-deg 10 --starts 1 --json");
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"final_gimbals", "path", "T_s", "T_approx_s", "ratio", "status", "iterations", "starts",
                        "wall_time_s", "final_attitude_error_deg", "max_bound_violation", "max_defect"})
    CHECK_MESSAGE(j.contains(k), k);
  CHECK(j["final_attitude_error_deg"].get<double>() <= 0.01);
  CHECK(j["max_bound_violation"].get<double>() <= 1e-6);
  CHECK(run("optimal --axis 1,0,0 --angle-deg 10 --path straight").status == 2);
  CHECK(run("optimal --axis 1,0,0 --angle-deg 10 --final-gimbals loose").status == 2);
}

TEST_CASE("A map with optimal columns gives approximate, optimal and ratio time maps") {
  const std::string base = std::string(CMGATLAS_TEST_TMP) + "/opt_mesh";
  std::filesystem::remove_all(base);
  REQUIRE(run("map --grid latlong:90 --angles-deg 30 --optimal --starts 1 --nodes 16 --quiet --no-attitude --out " +
              base + "/map")
              .status == 0);
  const Run r = run("mesh timemap --map " + base + "/map --format ply --json --out " + base + "/mesh");
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(r.out);
  std::vector<std::string> names;
  for (const auto& m : j["meshes"]) names.push_back(m["name"]);
  CHECK(names == std::vector<std::string>{"timemap_approx_30deg", "timemap_optimal_30deg", "timemap_ratio_30deg"});
  CHECK(j["meshes"][0]["color_range"] == j["meshes"][1]["color_range"]);  // one range for the pair
  const auto summary = nlohmann::json::parse(cmgatlas::test::read_text(base + "/map/summary.json"));
  const auto ratio = cmgatlas::test::read_binary_ply(base + "/mesh/timemap_ratio_30deg.ply");
  double lo = 1e9, hi = 0;
  for (const auto& v : ratio.vertices) lo = std::min(lo, v.at("ratio")), hi = std::max(hi, v.at("ratio"));
  CHECK(lo == doctest::Approx(summary["angles"][0]["optimal"]["ratio_min"].get<double>()).epsilon(1e-6));
  CHECK(hi == doctest::Approx(summary["angles"][0]["optimal"]["ratio_max"].get<double>()).epsilon(1e-6));
  // Fig. 7 of the map as PDF at two columns: one page 170 mm wide (to a pixel at 300 dpi), its panels' titles text.
  const Run f7 = run("render fig7 --map " + base + "/map --column double --resolution 2 --out " + base + "/fig7.pdf");
  REQUIRE(f7.status == 0);
  const std::string info = cmgatlas::test::shell_output("pdfinfo " + base + "/fig7.pdf");
  std::smatch m;
  REQUIRE(std::regex_search(info, m, std::regex("Page size: +([0-9.]+) x ([0-9.]+) pts")));
  CHECK(std::stod(m[1].str()) / 72.0 * 25.4 == doctest::Approx(170.0).epsilon(0.001));
  const std::string text = cmgatlas::test::shell_output("pdftotext " + base + "/fig7.pdf -");
  for (const char* title : {"Approximate minimum time", "Optimal minimum time", "Optimal / approximate time"})
    CHECK(text.find(title) != std::string::npos);
}

TEST_CASE("Without OSMesa at run time, render fails with a clear message and writes nothing") {
  const std::string png = std::string(CMGATLAS_TEST_TMP) + "/no_osmesa.png";
  std::filesystem::remove(png);
  const Run r = run("render envelope --size 64x64 --out " + png, "CMGATLAS_OSMESA_LIBRARY=/nonexistent/libOSMesa.so");
  CHECK(r.status == 1);
  CHECK(r.err.find("needs OSMesa") != std::string::npos);
  CHECK(r.err.find("apt-get install libosmesa6") != std::string::npos);
  CHECK_FALSE(std::filesystem::exists(png));
  CHECK(run("render envelope --size 10x10").status == 2);
  CHECK(run("render envelope --view sideways").status == 2);
}

TEST_CASE("report --preset quick: valid self-contained HTML whose Table 3 equals its CSV and the maps' data") {
  const std::string dir = std::string(CMGATLAS_TEST_TMP) + "/report";
  std::filesystem::remove_all(dir);
  const Run r = run("report --preset quick --quiet --out " + dir, "SOURCE_DATE_EPOCH=86400");
  REQUIRE(r.status == 0);
  const std::string html = cmgatlas::test::read_text(dir + "/index.html");
  REQUIRE_FALSE(html.empty());
  // Nothing but the report and its lock beside it: no temporary folder left.
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(dir).parent_path()))
    CHECK_MESSAGE(e.path().filename().string().find("report.tmp-") == std::string::npos, e.path().string());
  CHECK(html.find("http://") == std::string::npos);
  CHECK(html.find("https://") == std::string::npos);
  CHECK(html.find("1970-01-02 00:00:00 UTC") != std::string::npos);  // SOURCE_DATE_EPOCH
  CHECK(html.find("No stage or solve failed.") != std::string::npos);
  // html-validate (npm, installed by scripts/setup.sh) reports no error.
  const std::string validator = std::string(CMGATLAS_SOURCE_DIR) + "/tools/js/node_modules/.bin/html-validate";
  REQUIRE(std::filesystem::exists(validator));
  CHECK(std::system((validator + " " + dir + "/index.html > " + dir + "/validate.txt 2>&1").c_str()) == 0);
  // The Khronos glTF-Validator finds no error in any of the report's GLB files.
  std::string glbs;
  int n_glb = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/meshes"))
    if (e.path().extension() == ".glb") glbs += " '" + e.path().string() + "'", ++n_glb;
  CHECK(n_glb >= 8);
  const std::string gltf_report = dir + "/gltf_validation.jsonl";
  CHECK(std::system(("node " + std::string(CMGATLAS_SOURCE_DIR) + "/tools/js/validate_gltf.cjs" + glbs + " > " +
                     gltf_report + " 2>&1")
                        .c_str()) == 0);
  {
    std::istringstream lines(cmgatlas::test::read_text(gltf_report));
    int validated = 0;
    for (std::string l; std::getline(lines, l); ++validated) CHECK(nlohmann::json::parse(l)["errors"] == 0);
    CHECK(validated == n_glb);
  }
  // Every image and linked file exists.
  for (size_t pos = 0; (pos = html.find("src=\"", pos)) != std::string::npos; pos += 5) {
    const std::string f = html.substr(pos + 5, html.find('"', pos + 5) - pos - 5);
    if (f.rfind("data:", 0) == 0) continue;  // inlined models of the interactive views
    CHECK_MESSAGE(std::filesystem::exists(dir + "/" + f), f);
  }
  // Table 3's cells in the page are those of its CSV, and its approximate means are the map's own.
  std::istringstream csv(cmgatlas::test::read_text(dir + "/tables/table3.csv"));
  std::string line;
  std::getline(csv, line);
  const auto summary = nlohmann::json::parse(cmgatlas::test::read_text(dir + "/data/map_approx/summary.json"));
  int rows = 0;
  while (std::getline(csv, line)) {
    std::vector<std::string> cells;
    std::istringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    for (const std::string& c : cells) CHECK(html.find("<td>" + c + "</td>") != std::string::npos);
    char expect[32];
    std::snprintf(expect, sizeof expect, "%.3f", summary["angles"][rows]["mean_T_s"].get<double>());
    CHECK(cells[1] == expect);
    ++rows;
  }
  CHECK(rows == 4);
  // In headless Chromium (Debian's, installed by scripts/setup.sh) every image loads and every interactive view draws.
  REQUIRE(std::filesystem::exists("/usr/bin/chromium"));
  const std::string profile = dir + "/chromium-profile", dom = dir + "/dom.html";
  const std::string chromium =
      "timeout 120 chromium --headless --no-sandbox --use-gl=swiftshader --enable-unsafe-swiftshader "
      "--no-first-run --disable-background-networking --disable-component-update --disable-sync "
      "--user-data-dir=" +
      profile + " --virtual-time-budget=8000 --dump-dom file://" + dir + "/index.html > " + dom + " 2>/dev/null";
  CHECK(std::system(chromium.c_str()) == 0);
  const std::string body = cmgatlas::test::read_text(dom);
  CHECK(body.find("data-images-ok=\"true\"") != std::string::npos);
  CHECK(body.find("data-views=\"3\"") != std::string::npos);
  CHECK(body.find("data-views-loaded=\"3\"") != std::string::npos);
  // The singular figure's interactive view, as the page has it, drawn by headless Chromium: the internal surfaces'
  // orange shows through the translucent envelope. The envelope's view, blue, is the control: none but its thin red x
  // axis and letter (210 pixels measured).
  auto orange_pixels = [&](const std::string& figure) {
    const size_t at = html.find("<figure id=\"" + figure + "\">");
    REQUIRE(at != std::string::npos);
    const size_t b = html.find("<model-viewer", at), e = html.find("</model-viewer>", b);
    REQUIRE(e != std::string::npos);
    const std::string page = dir + "/view_" + figure + ".html", shot = dir + "/view_" + figure + ".png";
    std::ofstream(page) << "<!DOCTYPE html><html><head><style>body{margin:0;background:#fff}model-viewer{width:800px;"
                           "height:600px;display:block}</style></head><body>"
                        << html.substr(b, e + 15 - b) << "<script src=\"assets/model-viewer-umd.min.js\"></script>"
                        << "</body></html>";
    const std::string cmd =
        "timeout 120 chromium --headless --no-sandbox --use-gl=swiftshader --enable-unsafe-swiftshader --no-first-run "
        "--disable-background-networking --disable-component-update --disable-sync --hide-scrollbars "
        "--user-data-dir=" +
        profile + " --window-size=800,600 --virtual-time-budget=10000 --screenshot=" + shot + " file://" + page +
        " > /dev/null 2>&1";
    REQUIRE(std::system(cmd.c_str()) == 0);
    const cmgatlas::render::Image img = cmgatlas::render::read_png(shot);
    int n = 0;
    for (size_t i = 0; i + 3 < img.rgba.size(); i += 4)
      n += img.rgba[i] > 120 && img.rgba[i] >= img.rgba[i + 2] + 40 && img.rgba[i] > img.rgba[i + 1];
    return n;
  };
  CHECK(orange_pixels("fig-singular") > 20000);  // of 480,000
  CHECK(orange_pixels("fig-envelope") < 2000);
  CHECK(std::filesystem::exists(dir + "/tables/table3.tex"));
  CHECK(cmgatlas::test::read_text(dir + "/tables/table3.tex").find("\\toprule") != std::string::npos);
}

TEST_CASE("report --baseline: an identical rerun passes, a perturbed value fails and is named") {
  const std::string base = std::string(CMGATLAS_TEST_TMP) + "/baseline";
  std::filesystem::remove_all(base);
  REQUIRE(run("report --preset quick --quiet --out " + base + "/a").status == 0);
  const Run same = run("report --preset quick --quiet --out " + base + "/b --baseline " + base + "/a");
  CHECK(same.status == 0);
  CHECK(same.out.rfind("ok: ", 0) == 0);
  CHECK(same.out.find(", 0 regressions, ") != std::string::npos);
  auto j = nlohmann::json::parse(cmgatlas::test::read_text(base + "/a/report.json"));
  j["metrics"]["control.final_attitude_error_deg"]["value"] =
      j["metrics"]["control.final_attitude_error_deg"]["value"].get<double>() + 0.5;
  std::ofstream(base + "/a/report.json") << j.dump(2);
  const Run moved = run("report --preset quick --out " + base + "/c --baseline " + base + "/a");
  CHECK(moved.status == 1);
  CHECK(moved.out.find("regression: control.final_attitude_error_deg") != std::string::npos);
  // --quiet: the one summary line, which says regression.
  const Run quiet = run("report --preset quick --quiet --out " + base + "/d --baseline " + base + "/a");
  CHECK(quiet.status == 1);
  CHECK(quiet.out.empty());
  CHECK(quiet.err.rfind("cmgatlas: report: regression: " + base + "/d/index.html, ", 0) == 0);
  CHECK(quiet.err.find(", 1 regression, ") != std::string::npos);
  CHECK(quiet.err.find('\n') == quiet.err.size() - 1);
  CHECK(cmgatlas::test::read_text(base + "/c/index.html").find("control.final_attitude_error_deg") !=
        std::string::npos);
  CHECK(run("report --preset quick --baseline /nonexistent").status == 2);
}

TEST_CASE("A failed stage is shown and counted, and the report still completes") {
  const std::string dir = std::string(CMGATLAS_TEST_TMP) + "/report_failure";
  std::filesystem::remove_all(dir);
  // Without the model-viewer script the interactive views cannot be built: that part fails, the rest is written.
  const Run r =
      run("report --preset quick --quiet --out " + dir, "CMGATLAS_MODEL_VIEWER_JS=/nonexistent/model-viewer.js");
  REQUIRE(r.status == 0);
  CHECK(r.out.find(" 0 failed), 1 failure, ") != std::string::npos);
  const std::string html = cmgatlas::test::read_text(dir + "/index.html");
  CHECK(html.find("1 failed:") != std::string::npos);
  CHECK(html.find("the model-viewer script is missing") != std::string::npos);
  CHECK(html.find("<model-viewer") == std::string::npos);
  CHECK(html.find("Table 3: approximate and optimal") != std::string::npos);
  const auto j = nlohmann::json::parse(cmgatlas::test::read_text(dir + "/report.json"));
  CHECK(j["metrics"]["report.failures"]["value"] == 1.0);
}

TEST_CASE("An ipopt.opt in the working folder does not change a solve (IPOPT's options file is not read)") {
  const std::string dir = cmgatlas::test::fresh_dir("ipopt_opt");
  std::ofstream(dir + "/ipopt.opt") << "max_iter 1\n";  // read, it would stop every start after one iteration
  const std::filesystem::path back = std::filesystem::current_path();
  std::filesystem::current_path(dir);
  const Run r = run("optimal --angle-deg 30 --starts 1 --json");
  std::filesystem::current_path(back);
  REQUIRE(r.status == 0);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["status"] == "ok");
  CHECK(j["iterations"].get<int>() > 1);
}

TEST_CASE("optimal --out writes the solved trajectory: nodes that others can integrate and check against the JSON") {
  // A non-paper spacecraft and axis. The check is independent of the solver: the CSV's piecewise-constant
  // accelerations integrate exactly to its next node's angles and rates, the bounds hold, the ends are at rest with
  // θ(0) = θ0, and the last quaternion is the commanded rotation.
  const std::string base = cmgatlas::test::fresh_dir("optimal_out");
  const std::string cfg = write_config("optimal_out/scenario.toml",
                                       "[spacecraft]\nhw_Nms = 0.05\nJ_kgm2 = [[1.3,0.1,0],[0.1,1,0.05],[0,0.05,1.2]]\n"
                                       "gimbal_rate_max_rad_s = 1.2\ngimbal_accel_max_rad_s2 = 2.5\n"
                                       "theta0_deg = [40, -40, 40, -40]\n");
  const Run r = run("optimal --config " + cfg + " --axis 1,-0.5,0.3 --angle-deg 25 --out " + base + "/o");
  REQUIRE_MESSAGE(r.status == 0, r.err);
  CHECK(r.out.find("wrote " + base + "/o/optimal.json and " + base + "/o/trajectory.csv") != std::string::npos);
  const auto j = nlohmann::json::parse(cmgatlas::test::read_text(base + "/o/optimal.json"));
  REQUIRE(j["status"] == "ok");
  const double T = j["T_s"].get<double>();
  const int segments = j["segments"].get<int>();

  std::istringstream csv(cmgatlas::test::read_text(base + "/o/trajectory.csv"));
  std::string line;
  std::getline(csv, line);
  CHECK(line.rfind("t_s,theta1_rad,theta2_rad,theta3_rad,theta4_rad,rate1_rad_s,", 0) == 0);
  CHECK(line.find(",q1,q2,q3,q4,") != std::string::npos);
  std::vector<std::vector<double>> rows;  // t, θ1..4, θ̇1..4, θ̈1..4, q1..4, ω1..3
  for (std::string row; std::getline(csv, row);) {
    std::vector<double> f;
    for (std::istringstream ls(row); std::getline(ls, line, ',');) f.push_back(std::stod(line));
    REQUIRE(f.size() == 20);
    rows.push_back(f);
  }
  REQUIRE(rows.size() == static_cast<size_t>(segments + 1));
  CHECK(rows.front()[0] == 0.0);
  CHECK(rows.back()[0] == doctest::Approx(T).epsilon(1e-12));
  const double deg = 3.141592653589793 / 180.0, theta0[4] = {40 * deg, -40 * deg, 40 * deg, -40 * deg};
  for (int i = 0; i < 4; ++i) {
    CHECK(rows.front()[1 + i] == doctest::Approx(theta0[i]).epsilon(1e-9));
    CHECK(std::abs(rows.front()[5 + i]) < 1e-9);
    CHECK(std::abs(rows.back()[5 + i]) < 1e-6);
  }
  for (size_t k = 0; k + 1 < rows.size(); ++k) {
    const double h = rows[k + 1][0] - rows[k][0];
    CHECK(h == doctest::Approx(T / segments).epsilon(1e-9));
    for (int i = 0; i < 4; ++i) {
      const double a = rows[k][9 + i];
      CHECK(std::abs(a) <= 2.5 + 1e-6);
      CHECK(std::abs(rows[k][5 + i]) <= 1.2 + 1e-6);
      CHECK(rows[k + 1][5 + i] == doctest::Approx(rows[k][5 + i] + a * h).epsilon(1e-7).scale(1.0));
      CHECK(rows[k + 1][1 + i] ==
            doctest::Approx(rows[k][1 + i] + rows[k][5 + i] * h + 0.5 * a * h * h).epsilon(1e-7).scale(1.0));
    }
    const double qn = std::hypot(std::hypot(rows[k][13], rows[k][14]), std::hypot(rows[k][15], rows[k][16]));
    CHECK(qn == doctest::Approx(1.0).epsilon(1e-6));
  }
  // The last quaternion against q_f = [α̂ sin(φ/2), cos(φ/2)] (scalar last): within the verification's 0.01°.
  const double n = std::sqrt(1.0 + 0.25 + 0.09), half = 12.5 * deg;
  const double qf[4] = {std::sin(half) / n, -0.5 * std::sin(half) / n, 0.3 * std::sin(half) / n, std::cos(half)};
  double dot = 0.0;
  for (int i = 0; i < 4; ++i) dot += qf[i] * rows.back()[13 + i];
  CHECK(2.0 * std::acos(std::min(1.0, std::abs(dot))) / deg <= 0.01);

  // A bad --out stops before the solve: exit 2, naming the flag.
  write_config("optimal_out/file", "not a folder");
  const Run bad = run("optimal --config " + cfg + " --axis 1,0,0 --angle-deg 25 --out " + base + "/file");
  CHECK(bad.status == 2);
  CHECK(bad.err.find("--out") != std::string::npos);
}

TEST_CASE(
    "simulate and modify take a 4-CMG array: at 90° the pyramid's run is the roof's, the standard pyramid's differs") {
  // The plant and the steering law with the array's h(θ) and A(θ): the pyramid at β = 90° is the roof's Eq. 7, so
  // its run is the roof's to rounding; the standard pyramid's is its own.
  const std::string sc =
      "[spacecraft]\nhw_Nms = 0.06\nJ_kgm2 = [[1.1,0,0.04],[0,0.9,0],[0.04,0,1.3]]\n"
      "[maneuver]\naxis = [1, -1, 2]\nangle_deg = 25\n";
  const auto sim = [&](const std::string& name, const std::string& array) {
    const std::string dir = std::string(CMGATLAS_TEST_TMP) + "/sim_" + name;
    const Run r = run("simulate --json --config " + write_config(name + ".toml", sc + array) + " --out " + dir);
    REQUIRE_MESSAGE(r.status == 0, r.err);
    return nlohmann::json::parse(r.out);
  };
  const auto roof = sim("roof", ""), p90 = sim("p90", "[array]\nkind = \"pyramid\"\nskew_deg = 90\n");
  const auto p54 = sim("p54", "[array]\nkind = \"pyramid\"\n");
  for (const char* k : {"final_attitude_error_deg", "max_tracking_error_deg", "min_det_AAT", "max_gimbal_rate_rad_s"})
    CHECK_MESSAGE(p90[k].get<double>() == doctest::Approx(roof[k].get<double>()).epsilon(1e-6), k);
  // The standard pyramid starts next to a singular state (det(AAᵀ) ~ 1e-11 at t = 0.1 s, where the roof's stays
  // above 5e-3) and still ends within a degree, without diverging.
  CHECK(p54["diverged"] == false);
  CHECK(p54["final_attitude_error_deg"].get<double>() < 1.0);
  CHECK(p54["min_det_AAT"].get<double>() < 0.01 * roof["min_det_AAT"].get<double>());
  // Each reference is its own array's modified trajectory (Section 5.1): as long as `modify` of that config gives, and
  // no shorter than that array's approximate T from `maneuver`. J α̂ points nearly along z, where the pyramid's
  // envelope (4 hw sin β = 3.27 hw) is below the roof's 4 hw: its approximate maneuver is the slower.
  const auto own = [&](const std::string& name, const std::string& command) {
    const std::string cfg = std::string(CMGATLAS_TEST_TMP) + "/" + name + ".toml";
    const std::string out = std::string(CMGATLAS_TEST_TMP) + "/modify_" + name;
    std::filesystem::remove_all(out);
    const Run r = run(command + " --json --config " + cfg + (command == "modify" ? " --out " + out : ""));
    REQUIRE_MESSAGE(r.status == 0, r.err);
    return nlohmann::json::parse(r.out);
  };
  const auto approx_roof = own("roof", "maneuver"), approx_p54 = own("p54", "maneuver");
  CHECK(approx_p54["h_env_Nms"].get<double>() < 0.9 * approx_roof["h_env_Nms"].get<double>());
  CHECK(approx_p54["T_s"].get<double>() > approx_roof["T_s"].get<double>());
  for (const auto& [name, sim_run, approx] :
       {std::tuple(std::string("roof"), roof, approx_roof), std::tuple(std::string("p54"), p54, approx_p54)}) {
    const std::string array_name = name;  // clang 14 cannot capture a structured binding (CAPTURE's lambda)
    CAPTURE(array_name);
    const auto mod = own(name, "modify");
    CHECK(sim_run["reference_duration_s"].get<double>() == doctest::Approx(mod["T_s"].get<double>()).epsilon(1e-12));
    CHECK(sim_run["reference_note"] == "modified (" + mod["T_case"].get<std::string>() + ")");
    CHECK(sim_run["reference_duration_s"].get<double>() >= approx["T_s"].get<double>() * (1 - 1e-12));
  }
}

// ---- The CLI's text (issue 31, item 9)

namespace {

// The options of a command's help, each as one line of text (its wrapped lines joined, spaces collapsed).
std::vector<std::string> help_options(const std::string& help) {
  std::vector<std::string> options;
  std::istringstream in(help);
  for (std::string line; std::getline(in, line);) {
    const size_t first = line.find_first_not_of(' ');
    if (first == std::string::npos) continue;
    const bool starts = first >= 2 && line[first] == '-';
    if (starts) options.emplace_back();
    if (options.empty()) continue;  // the description and usage above the options
    std::istringstream words(line);
    for (std::string w; words >> w;) options.back() += (options.back().empty() ? "" : " ") + w;
  }
  return options;
}

int occurrences(const std::string& text, const std::string& part) {
  int n = 0;
  for (size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) ++n;
  return n;
}

// The token after `label` in `text` ("T" in "  T 5.700 s, ..."), up to the next space or comma.
std::string token_after(const std::string& text, const std::string& label) {
  const size_t at = text.find(label);
  if (at == std::string::npos) return "";
  const size_t from = text.find_first_not_of(' ', at + label.size());
  return text.substr(from, text.find_first_of(" ,\n", from) - from);
}

// Digits after the decimal point of a number's text ("5.700": 3), -1 without one.
int decimals(const std::string& number) {
  const size_t dot = number.find('.');
  return dot == std::string::npos ? -1 : static_cast<int>(number.size() - dot - 1);
}

// Significant digits of a number's text ("0.9082": 4, "1.000": 4, "12.34": 4).
int significant_digits(const std::string& number) {
  const std::string digits = number.substr(0, number.find_first_of("eE"));
  const size_t first = digits.find_first_of("123456789");
  if (first == std::string::npos) return 0;
  int n = 0;
  for (size_t i = first; i < digits.size(); ++i) n += std::isdigit(static_cast<unsigned char>(digits[i])) != 0;
  return n;
}

}  // namespace

TEST_CASE("Every command's help states each option's default once") {
  int defaults = 0;
  for (const std::string command :
       {"report", "cache", "envelope", "maneuver", "map", "optimal", "modify", "simulate", "merge", "mesh", "render",
        "plot", "bench approx", "bench optimal", "bench robust", "bench render", "bench timemap-figure", "config"}) {
    CAPTURE(command);
    const Run r = run(command + " --help");
    REQUIRE(r.status == 0);
    const std::vector<std::string> options = help_options(r.out);
    CHECK(options.size() >= 2);
    for (const std::string& o : options) {
      CAPTURE(o);
      // cxxopts appends "(default: X)" to an option with a default value: the description must not say it again.
      CHECK(occurrences(o, "(default") <= 1);
      defaults += occurrences(o, "(default:");
    }
  }
  CHECK(defaults > 20);  // the help texts do state their defaults
  const std::vector<std::string> map = help_options(run("map --help").out);
  const auto threads =
      std::find_if(map.begin(), map.end(), [](const std::string& o) { return o.find("--threads") == 0; });
  REQUIRE(threads != map.end());
  CHECK(threads->find("(default: all cores)") != std::string::npos);
}

TEST_CASE("Counts read in their number: 1 thread, 2 threads, 1 start") {
  const std::string dir = cmgatlas::test::fresh_dir("plural");
  for (const int threads : {1, 2}) {
    CAPTURE(threads);
    const Run r = run("map --grid latlong:90 --angles-deg 30 --no-attitude --quiet --threads " +
                      std::to_string(threads) + " --out " + dir + "/t" + std::to_string(threads));
    REQUIRE_MESSAGE(r.status == 0, r.err);
    const std::string first = r.out.substr(0, r.out.find('\n'));
    CHECK(first.rfind("Table 3 (approximate method, paper mode), grid latlong:90: ", 0) == 0);
    CHECK(first.ends_with(threads == 1 ? ", 1 thread" : ", 2 threads"));
  }
  const Run o = run("optimal --angle-deg 20 --starts 1");
  REQUIRE_MESSAGE(o.status == 0, o.err);
  CHECK(o.out.find(" over 1 start)") != std::string::npos);
  CHECK(o.out.find("1 starts") == std::string::npos);
}

TEST_CASE("optimal and maneuver print T to 1 ms and the ratio to 4 digits, the eigen-axis line only for that path") {
  const std::string args = "optimal --axis 1,0.5,0.2 --angle-deg 40 --starts 2";
  for (const std::string path : {"free", "eigenaxis"}) {
    CAPTURE(path);
    const Run text = run(args + " --path " + path), json = run(args + " --path " + path + " --json");
    REQUIRE_MESSAGE(text.status == 0, text.err);
    REQUIRE(json.status == 0);
    const nlohmann::json j = nlohmann::json::parse(json.out);
    // "  T 5.700 s, approximate 6.276 s, ratio 0.9082": the numbers of the JSON, rounded.
    const std::string T = token_after(text.out, "\n  T "), approx = token_after(text.out, " s, approximate ");
    const std::string ratio = token_after(text.out, " s, ratio ");
    CHECK(decimals(T) == 3);
    CHECK(std::abs(std::stod(T) - j["T_s"].get<double>()) <= 0.0005);
    CHECK(decimals(approx) == 3);
    CHECK(std::abs(std::stod(approx) - j["T_approx_s"].get<double>()) <= 0.0005);
    CHECK(significant_digits(ratio) == 4);
    const double r = j["ratio"].get<double>(), half_unit = 0.5 * std::pow(10.0, std::floor(std::log10(r)) - 3);
    CHECK(std::abs(std::stod(ratio) - r) <= half_unit * (1 + 1e-9));
    // The JSON keeps every digit.
    CHECK(j["T_s"].get<double>() != std::stod(T));
    // The momentum off the eigen axis measures the eigen-axis path's constraint: printed for that path alone.
    CHECK((text.out.find("momentum off the eigen axis") != std::string::npos) == (path == "eigenaxis"));
  }
  const std::string maneuver = "maneuver --axis 1,0.5,0.2 --angle-deg 40";
  const Run m = run(maneuver), mj = run(maneuver + " --json");
  REQUIRE(m.status == 0);
  const nlohmann::json j = nlohmann::json::parse(mj.out);
  struct Line {
    std::string label, key;
  };
  for (const Line& l : {Line{"\n  T ", "T_s"}, Line{"\n  T_gimbal ", "T_gimbal_s"}, Line{"\n  T_c ", "T_c_s"}}) {
    const std::string v = token_after(m.out, l.label);
    CAPTURE(l.label);
    CHECK(decimals(v) == 3);
    CHECK(std::abs(std::stod(v) - j[l.key].get<double>()) <= 0.0005);
  }
}

TEST_CASE("An angle the map does not have is refused with the angles it has") {
  const std::string dir = cmgatlas::test::fresh_dir("angle_choices");
  REQUIRE(run("map --grid latlong:30 --angles-deg 30,60 --no-attitude --quiet --out " + dir + "/map").status == 0);
  const Run r = run("plot heatmap --map " + dir + "/map --angle-deg 45 --out " + dir + "/h.svg");
  CHECK(r.status == 2);
  CHECK_MESSAGE(r.err.find("--angle-deg = 45: the map has no such angle; it has 30, 60\n") != std::string::npos, r.err);
  CHECK_FALSE(std::filesystem::exists(dir + "/h.svg"));
}

TEST_CASE("bench timemap-figure times the roof's and the pyramid's figure in one run, the pyramid checked") {
  // bench timemap-figure: a small level so that the test is quick; the pyramid's computed T against the sampled
  // inverse kinematics on a few of its directions.
  const Run r = run("bench timemap-figure --level 2 --angles-deg 40 --checks 4 --threads 1 --json");
  REQUIRE_MESSAGE(r.status == 0, r.err);
  const nlohmann::json j = nlohmann::json::parse(r.out);
  CHECK(j["directions"] == 162);
  CHECK(j["meets_target"].is_null());  // the 10 s target is the level-5 figure's
  REQUIRE(j["rows"].size() == 1);
  const nlohmann::json& row = j["rows"][0];
  for (const char* array : {"roof", "pyramid"}) {
    CAPTURE(array);
    CHECK(row[array]["computed_directions"] == 162);
    CHECK(row[array]["surface_s"].get<double>() > 0.0);
    CHECK(row[array]["figure_s"].get<double>() >= row[array]["surface_s"].get<double>());
  }
  CHECK(row["pyramid"]["array"] == "pyramid 54.74°");
  CHECK(row["pyramid"]["checked_directions"].get<int>() >= 4);
  CHECK(row["pyramid"]["max_rel_dT_vs_sampled"].get<double>() <= 1e-6);
  CHECK_FALSE(row["roof"].contains("max_rel_dT_vs_sampled"));
  CHECK(row["pyramid_over_roof"].get<double>() ==
        doctest::Approx(row["pyramid"]["figure_s"].get<double>() / row["roof"]["figure_s"].get<double>()));
  const Run text = run("bench timemap-figure --level 5 --angles-deg 40 --checks 0 --help");
  CHECK(text.out.find("--checks") != std::string::npos);
  CHECK(run("bench timemap-figure --level 9").status == 2);
}

TEST_CASE("The CLI tests' runner kills a command that outlives its timeout, with every process it started") {
  // cmgatlas, then a shell child that would sleep for a minute: the process group goes at the timeout.
  const auto t0 = std::chrono::steady_clock::now();
  const Run r = run("--help >/dev/null; sleep 61.25", "", 1.0);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(r.timed_out);
  CHECK(r.signal == SIGKILL);
  CHECK(r.status == -1);
  CHECK(wall < 10.0);
  CHECK(cmgatlas::test::shell_output("pgrep -f 'slee[p] 61.25' || true").empty());  // [p]: not pgrep's own line
  const Run ok = run("--help");
  CHECK_FALSE(ok.timed_out);
  CHECK(ok.status == 0);
}

namespace {

// Issue 33's arrays on a spacecraft other than the paper's: the scenario file of each, with a rest θ0 (the 6-CMG and
// mixed-skew pyramids at θ = 0, Σ a_i = 0; CMGs 2-4 of the standard pyramid at θ4 = -θ2 = asin(1 / (2 cos β)),
// θ3 = 0) and the inertia error of the simulation scaled to this J.
std::string flown_array_config(const std::string& name) {
  const std::string sc =
      "[spacecraft]\nJ_kgm2 = [[1.4, 0.1, 0.05], [0.1, 1.1, 0], [0.05, 0, 0.9]]\nhw_Nms = 0.02\n"
      "gimbal_rate_max_rad_s = 1\ngimbal_accel_max_rad_s2 = 1.5\n"
      "[control]\nJ_actual_offset_kgm2 = [[0.014, 0.001, 0.0005], [0.001, 0.011, 0], [0.0005, 0, 0.009]]\n"
      "[maneuver]\naxis = [0.3, -0.5, 0.8]\nangle_deg = 25\n";
  const double t =
      std::asin(1.0 / (2.0 * std::cos(54.74 * 3.14159265358979323846 / 180))) * 180 / 3.14159265358979323846;
  const std::string arrays = name == "six"      ? "[array]\nkind = \"pyramid\"\ncount = 6\n"
                             : name == "failed" ? "[array]\nkind = \"pyramid\"\nfailed = [1]\n"
                                                : "[array]\nkind = \"pyramid\"\nskew_deg = [50, 55, 60, 65]\n";
  const std::string theta0 = name == "six"      ? "[0, 0, 0, 0, 0, 0]"
                             : name == "failed" ? "[0, " + std::to_string(-t) + ", 0, " + std::to_string(t) + "]"
                                                : "[0, 0, 0, 0]";
  std::string text = sc + arrays;
  text.insert(text.find("[control]"), "theta0_deg = " + theta0 + "\n");
  return write_config("flown_" + name + ".toml", text);
}

// The optimal map on latlong:30 at `angles` (one start each: the acceptance of issue 33 at four angles, which the
// 6-CMG pyramid keeps; the other two arrays at two of them, to keep the suite's time), then the modification and the
// simulation along it.
void check_flown_array(const std::string& name, int cmgs, const std::string& angles = "10,30,60,120") {
  const std::string cfg = flown_array_config(name), dir = std::string(CMGATLAS_TEST_TMP) + "/flown_" + name;
  const Run m = run("map --config " + cfg +
                    " --grid latlong:30 --angles-deg " + angles + " --optimal --jobs 2 --starts 1 "
                    "--quiet --out " +
                    dir + "/map");
  REQUIRE_MESSAGE(m.status == 0, m.err);
  const nlohmann::json s = nlohmann::json::parse(cmgatlas::test::read_text(dir + "/map/summary.json"));
  REQUIRE(s["angles"].size() == static_cast<size_t>(std::count(angles.begin(), angles.end(), ',') + 1));
  for (const auto& a : s["angles"]) {
    const nlohmann::json& o = a["optimal"];
    CAPTURE(a["angle_deg"].get<double>());
    const int solves = o["solved"].get<int>() + o["failed"].get<int>() + o["unverified"].get<int>();
    CHECK(solves == 62);
    CHECK(o["failed"].get<int>() + o["unverified"].get<int>() <= 0.02 * solves);  // at most 2% fail verification
  }
  const std::string header = cmgatlas::test::read_text(dir + "/map/map.csv").substr(0, 400);
  CHECK(header.find(name == "failed" ? "theta_c2_rad,theta_c3_rad,theta_c4_rad,gimbal"
                                     : "theta_c" + std::to_string(cmgs) + "_rad,gimbal") != std::string::npos);
  const Run mod = run("modify --config " + cfg + " --json --out " + dir + "/modify");
  REQUIRE_MESSAGE(mod.status == 0, mod.err);
  CHECK(nlohmann::json::parse(mod.out)["status"] == "ok");  // the modified trajectory verified
  const Run sim = run("simulate --config " + cfg + " --json --out " + dir + "/simulate");
  REQUIRE_MESSAGE(sim.status == 0, sim.err);
  const nlohmann::json j = nlohmann::json::parse(sim.out);
  CHECK(j["final_attitude_error_deg"].get<double>() < 0.01);  // within the settling tolerance of the target
}

}  // namespace

TEST_CASE(
    "A 6-CMG pyramid: optimal solves verify on latlong:30 at four angles, the modification and simulation reach the "
    "target") {
  check_flown_array("six", 6);
}

TEST_CASE(
    "The standard pyramid with CMG 1 failed: optimal solves verify on latlong:30, modification and simulation reach "
    "the target") {
  check_flown_array("failed", 4, "30,120");
}

TEST_CASE(
    "A mixed-skew pyramid: optimal solves verify on latlong:30 at two angles, modification and simulation reach the "
    "target") {
  check_flown_array("mixed", 4, "30,120");
}
