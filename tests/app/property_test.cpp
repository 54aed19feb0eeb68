// Property tests of the real cmgatlas binary over random valid scenarios (seeded, reproducible), one TEST_CASE per
// command family. Every run must exit 0, or fail only as the command documents: exit 1 with that command's own reason
// on stderr (and what it prints then agreeing with it), 2 / 3 where documented; never die of a signal or hang. On exit
// 0 the JSON must parse with finite numbers, and simple physical invariants must hold.
// tests/app/property_harness_test.sh checks the harness itself: every TEST_CASE here fails against a binary that always
// exits 1.
//
// CMGATLAS_PROPERTY_SEED=S      another seed (the default is fixed, so every run checks the same cases)
// CMGATLAS_PROPERTY_CASES=N     the base case count (default kDefaultCases; 2000 for a long run)
// CMGATLAS_PROPERTY_CASE=K      only case K of each family (every failure message names its case)
// CMGATLAS_PROPERTY_TIMEOUT_S=T seconds before a command counts as hung (default 300)
// CMGATLAS_PROPERTY_KEEP=1      keep the cases' folders (failed cases are always kept)

#include <doctest/doctest.h>

#include "app/property_harness.h"

namespace {

using namespace cmgatlas::property;

// ---- The documented run-time failures (exit 1), as the commands print them -----------------------------------------

const std::string kManeuverInfeasible =
    "maneuver: infeasible: no momentum along the axis gives a coast (T_c >= 0) within the envelope";
const std::string kOptimalFailed = "optimal: no solution: ",
                  kOptimalUnverified = "optimal: the best solution is not verified: ";
const std::string kModifyFailure = ": the modified trajectory was not verified (";  // after "modify: STATUS"
const std::string kSimulateDiverged = "simulate: diverged: the attitude error grew past 90 deg",
                  kSimulateNoModification = "error: the trajectory modification failed: ",
                  kSimulateNoApproximate = "error: no approximate maneuver for this axis and angle";

Expect maneuver_expect() { return {.exit1_reasons = {kManeuverInfeasible}}; }
Expect optimal_expect() { return {.exit1_reasons = {kOptimalFailed, kOptimalUnverified}}; }
Expect modify_expect(const fs::path& out) {
  return {.exit1_reasons = {"modify: unverified" + kModifyFailure, "modify: failed" + kModifyFailure}, .out = out};
}
Expect simulate_expect(const fs::path& out) {
  return {.exit1_reasons = {kSimulateDiverged, kSimulateNoModification, kSimulateNoApproximate}, .out = out};
}

/// The JSON a command printed with its documented exit 1: it parses, and its status is the one the reason names.
void check_failure_json(Case& c, const Run& r, const std::string& status) {
  const auto j = c.json_out(r);
  if (j) c.check(j->value("status", "") == status, "exit 1 with that reason prints status " + status, r);
}

/// The rest of the first line of `text` that starts with `prefix`.
std::string rest_of_line(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) return line.substr(prefix.size());
  return "";
}

/// optimal's documented exit 1: its JSON says failed (no solution) or unverified (the best solution not verified).
void check_optimal_failure(Case& c, const Run& r) {
  if (r.res.exit_code != 1) return;
  const auto reason = exit1_reason(r.res.err, optimal_expect().exit1_reasons);
  if (reason) check_failure_json(c, r, *reason == kOptimalFailed ? "failed" : "unverified");
}

/// modify's documented exit 1: the status its JSON (and modify.json) gives is the one on stderr, and not ok.
void check_modify_failure(Case& c, const Run& r, const fs::path& out) {
  if (r.res.exit_code != 1) return;
  const auto j = c.json_out(r);
  if (!j) return;
  const std::string status = j->value("status", "");
  c.check(status != "ok" && has_line_starting(r.res.err, "cmgatlas: modify: " + status + kModifyFailure),
          "exit 1 of modify names the status its JSON gives (\"" + status + "\"), which is not ok", r);
  const auto file = c.json_file(out / "modify.json", r);
  c.check(file && *file == *j, "a failed modify still writes modify.json as it prints it", r);
}

/// simulate's documented exit 1, each reason checked against what it says: a loop that diverged reports a tracking
/// error past 90 deg; a reference that could not be built fails the same way in modify or maneuver on their own.
void check_simulate_failure(Case& c, const Run& r) {
  if (r.res.exit_code != 1) return;
  const auto reason = exit1_reason(r.res.err, simulate_expect("").exit1_reasons);
  if (!reason) return;  // check_status has failed it
  if (*reason == kSimulateDiverged) {
    const auto j = c.json_out(r);
    if (!j) return;
    c.check(j->value("diverged", false), "a simulation that diverged says so in its JSON", r);
    const auto track = c.number(*j, "max_tracking_error_deg", r);
    if (track) c.check(*track > 90.0, "diverged: max_tracking_error_deg > 90 (got " + num(*track) + ")", r);
  } else if (*reason == kSimulateNoModification) {
    const std::string why = rest_of_line(r.res.err, "cmgatlas: " + kSimulateNoModification);
    const Run m =
        c.run({"modify", "--config", "case.toml", "--out", "mod-of-sim", "--json"}, modify_expect("mod-of-sim"));
    c.check(m.res.exit_code == 1 && has_line_starting(m.res.err, "cmgatlas: modify: " + why),
            "modify of the scenario fails as simulate said: modify: " + why, m);
  } else {
    const Run m = c.run({"maneuver", "--config", "case.toml", "--json"}, maneuver_expect());
    if (c.check(m.res.exit_code == 1, "maneuver of the scenario is infeasible, as simulate said", m))
      check_failure_json(c, m, "infeasible");
  }
}

// ---- envelope and config --------------------------------------------------------------------------------------------

void check_envelope(Case& c, const Run& r, const Eigen::Vector3d& dir, bool as_json) {
  if (!c.check(r.ok(), "envelope exits 0 for a valid direction", r)) return;
  const double hw = c.scenario.hw_Nms;
  std::optional<double> h_env;
  if (as_json) {
    const auto j = c.json_out(r);
    if (!j) return;
    h_env = c.number(*j, "h_env_Nms", r);
    c.check(j->contains("type") && (*j)["type"].is_string() && !(*j)["type"].get<std::string>().empty(),
            "\"type\" names the envelope part", r);
  } else {
    std::istringstream in(r.res.out);
    std::string key;
    double v = 0.0;
    if (c.check(static_cast<bool>(in >> key >> v) && key == "h_env_Nms", "the text output starts with h_env_Nms", r))
      h_env = v;
  }
  if (!h_env) return;
  // The momentum set lies between the ball of radius 2hw and that of 4hw (the 4H tip along z).
  c.check(*h_env >= 2 * hw * (1 - 1e-9) && *h_env <= 4 * hw * (1 + 1e-9),
          "2 hw <= h_env <= 4 hw (h_env = " + num(*h_env) + ", hw = " + num(hw) + ")", r);
  const double ref = envelope_radius_reference(dir, hw);
  c.check(std::abs(*h_env - ref) <= 1e-6 * ref,
          "h_env equals the Minkowski-sum radius of the two 2hw disks: expected " + num(ref) + ", got " + num(*h_env),
          r);
}

TEST_CASE("property: config --check accepts every random valid scenario and reads it back unchanged, envelope --dir") {
  Family family("config_envelope");
  for_each_case(family, cases_for(2), [&](Case& c) {
    const Run check = c.run({"config", "--check", "case.toml"});
    if (!c.check(check.ok(), "config --check accepts a valid scenario (J SPD, hw > 0, h_cmg(θ0) = 0, ...)", check))
      return;
    // The resolved TOML, then one line (a TOML comment) that says the file is valid.
    auto toml_of = [](const std::string& out) {
      const size_t last = out.size() < 2 ? std::string::npos : out.rfind('\n', out.size() - 2);
      return last == std::string::npos ? std::string() : out.substr(0, last + 1);
    };
    const std::string resolved = toml_of(check.res.out);
    c.check(check.res.out.substr(resolved.size()).rfind("# case.toml: valid scenario (", 0) == 0,
            "config --check ends in one line \"# case.toml: valid scenario (...)\"", check);
    std::ofstream(c.dir / "resolved.toml") << check.res.out;
    const Run again = c.run({"config", "--check", "resolved.toml"});
    c.check(again.ok() && toml_of(again.res.out) == resolved, "the resolved TOML reads back to the same text", again);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d dir = random_axis(c.rng);
      const bool as_json = c.rng.chance(0.8);
      std::vector<std::string> args = {"envelope", "--dir", csv3(dir), "--config", "case.toml"};
      if (as_json) args.push_back("--json");
      check_envelope(c, c.run(args), dir, as_json);
    }
  });
}

// ---- maneuver
// ---------------------------------------------------------------------------------------------------------

struct ManeuverRun {
  Run run;
  std::optional<json> j;  ///< set when it exited 0 with status ok
};

/// The approximate maneuver's times and momentum against independent relations: T = 2 T_gimbal + T_c with T_c >= 0,
/// h_env from the closed-form envelope along J α̂, ω_c = h_mag / |J α̂| (Eq. 52), Eq. 35 for T_gimbal.
void check_maneuver_times(Case& c, const Run& r, const std::map<std::string, double>& v, const Eigen::Vector3d& axis,
                          double angle_deg) {
  const Scenario& s = c.scenario;
  const double T = v.at("T_s"), Tg = v.at("T_gimbal_s"), hm = v.at("h_mag_Nms"), he = v.at("h_env_Nms");
  const bool turns = angle_deg > 0.0;  // a 0-degree maneuver takes no time and no momentum
  c.check(turns ? T > 0.0 : T == 0.0, turns ? "T_s > 0" : "T_s = 0 for a 0-degree maneuver", r);
  c.check(Tg >= 0.0 && T >= Tg, "T_s >= T_gimbal_s >= 0", r);
  c.check(v.at("T_c_s") >= -1e-9 * T, "T_c_s >= 0 (a maneuver with T_c < 0 is infeasible)", r);
  c.check((turns ? hm > 0.0 : hm >= 0.0) && hm <= he * (1 + 1e-9), "0 < h_mag <= h_env", r);
  const Eigen::Vector3d Ja = s.J_kgm2 * unit(axis);
  const double he_ref = envelope_radius_reference(Ja, s.hw_Nms);
  c.check(std::abs(he - he_ref) <= 1e-6 * he_ref,
          "h_env is the envelope radius along J α̂: expected " + num(he_ref) + ", got " + num(he), r);
  const std::string omega_rule = "omega_c = h_mag / |J α̂| (Eq. 52)";
  c.check(std::abs(v.at("omega_c_rad_s") - hm / Ja.norm()) <= 1e-6 * hm / Ja.norm(), omega_rule, r);
  c.check(T >= angle_deg * kDeg * Ja.norm() / he * (1 - 1e-9),
          "T_s >= φ |J α̂| / h_env: no eigen-axis turn is faster than the envelope allows", r);
  const double Tg_ref = drive_time_reference(v.at("gimbal_travel_rad"), s.rate_max_rad_s, s.accel_max_rad_s2);
  c.check(std::abs(Tg - Tg_ref) <= 1e-6 * std::max(Tg_ref, 1e-12),
          "T_gimbal_s is Eq. 35 of gimbal_travel_rad: expected " + num(Tg_ref) + ", got " + num(Tg), r);
  c.check(v.at("final_attitude_error_deg") >= 0.0 && v.at("final_attitude_error_deg") <= 180.0,
          "final_attitude_error_deg in [0, 180]", r);
}

/// θc against the inverse kinematics: h_cmg(θc) = −h_mag J α̂ / |J α̂| (Eq. 7 written out here), and the travel
/// is ||wrap(θc − θ0)||∞.
void check_maneuver_gimbals(Case& c, const Run& r, const json& j, const std::map<std::string, double>& v,
                            const Eigen::Vector3d& axis) {
  const Scenario& s = c.scenario;
  if (!c.check(j.contains("theta_c_rad") && j["theta_c_rad"].is_array() && j["theta_c_rad"].size() == 4 &&
                   std::all_of(j["theta_c_rad"].begin(), j["theta_c_rad"].end(),
                               [](const json& x) { return x.is_number(); }),
               "theta_c_rad holds 4 numbers", r))
    return;
  std::array<double, 4> th;
  double travel = 0.0;
  for (int i = 0; i < 4; ++i) {
    th[i] = j["theta_c_rad"][i].get<double>();
    travel = std::max(travel, std::abs(wrap(th[i] - s.theta0_deg[i] * kDeg)));
  }
  const std::string travel_rule = "gimbal_travel_rad = ||wrap(θc − θ0)||∞: expected " + num(travel);
  c.check(std::abs(travel - v.at("gimbal_travel_rad")) <= 1e-9, travel_rule + ", got " + num(v.at("gimbal_travel_rad")),
          r);
  const Eigen::Vector3d h = h_cmg(th, s.hw_Nms), expect = -v.at("h_mag_Nms") * unit(s.J_kgm2 * unit(axis));
  const std::string h_rule = "h_cmg(theta_c) = −h_mag J α̂/|J α̂| (inverse kinematics): off by ";
  c.check((h - expect).norm() <= 1e-6 * s.hw_Nms, h_rule + num((h - expect).norm() / s.hw_Nms) + " hw", r);
}

void check_maneuver_physics(Case& c, const Run& r, const json& j, const Eigen::Vector3d& axis, double angle_deg) {
  std::map<std::string, double> v;
  for (const char* k : {"T_s", "T_gimbal_s", "T_c_s", "omega_c_rad_s", "h_mag_Nms", "h_env_Nms", "gimbal_travel_rad",
                        "final_attitude_error_deg"}) {
    const auto x = c.number(j, k, r);
    if (!x) return;
    v[k] = *x;
  }
  check_maneuver_times(c, r, v, axis, angle_deg);
  check_maneuver_gimbals(c, r, j, v, axis);
}

ManeuverRun run_maneuver(Case& c, const std::optional<std::pair<Eigen::Vector3d, double>>& flags,
                         const std::string& mode) {
  std::vector<std::string> args = {"maneuver", "--config", "case.toml", "--mode", mode, "--json"};
  if (flags) args.insert(args.end(), {"--axis", csv3(flags->first), "--angle-deg", num(flags->second)});
  ManeuverRun m{c.run(args, maneuver_expect()), std::nullopt};
  if (m.run.res.exit_code == 1) check_failure_json(c, m.run, "infeasible");
  if (!m.run.ok()) return m;
  m.j = c.json_out(m.run);
  if (!m.j) return m;
  if (!c.check(m.j->value("status", "") == "ok", "exit 0 means status ok", m.run)) return {m.run, std::nullopt};
  const Eigen::Vector3d axis = flags ? flags->first : c.scenario.axis;
  check_maneuver_physics(c, m.run, *m.j, axis, flags ? flags->second : c.scenario.angle_deg);
  return m;
}

TEST_CASE("property: maneuver in paper and exact mode") {
  Family family("maneuver");
  for_each_case(family, cases_for(2), [&](Case& c) {
    for (int k = 0; k < 2; ++k) {
      std::optional<std::pair<Eigen::Vector3d, double>> flags;  // k = 0: the config's [maneuver]
      if (k == 1) flags = std::pair(random_axis(c.rng), nonzero_angle(random_angle_deg(c.rng)));
      const ManeuverRun paper = run_maneuver(c, flags, "paper"), exact = run_maneuver(c, flags, "exact");
      // Exact mode keeps paper mode's h_mag as a candidate: never infeasible where paper mode is, never slower.
      if (paper.j) {
        c.check(exact.j.has_value(), "exact mode succeeds where paper mode does", exact.run);
        if (exact.j && (*exact.j)["T_s"].is_number() && (*paper.j)["T_s"].is_number())
          c.check(
              (*exact.j)["T_s"].get<double>() <= (*paper.j)["T_s"].get<double>() * (1 + 1e-9),
              "exact mode is never slower than paper mode (paper T_s = " + num((*paper.j)["T_s"].get<double>()) + ")",
              exact.run);
      }
    }
    if (c.rng.chance(0.3)) {  // the text output too
      const Run r = c.run({"maneuver", "--config", "case.toml", "--axis", csv3(random_axis(c.rng)), "--angle-deg",
                           num(nonzero_angle(random_angle_deg(c.rng)))},
                          maneuver_expect());
      if (r.ok()) c.check(r.res.out.find("T_gimbal") != std::string::npos, "the text output lists T_gimbal", r);
      if (r.res.exit_code == 1)
        c.check(r.res.out.find(" mode: infeasible\n") != std::string::npos, "the text output says infeasible", r);
    }
  });
}

// ---- map
// ----------------------------------------------------------------------------------------------------------------

struct GridSize {
  int directions, cells;
  bool latlong;
};

GridSize grid_size(const std::string& grid) {
  const auto colon = grid.find(':');
  const std::string kind = grid.substr(0, colon);
  const int n = std::stoi(grid.substr(colon + 1));
  if (kind == "latlong") return {(180 / n - 1) * (360 / n) + 2, (180 / n + 1) * (360 / n), true};
  if (kind == "fibonacci") return {n, n, false};
  const int v = 10 * (1 << (2 * n)) + 2;  // icosphere: 10·4^L + 2 vertices
  return {v, v, false};
}

std::string random_small_grid(Rng& rng) {
  const int kind = rng.integer(0, 2);
  if (kind == 0) return "latlong:" + num(rng.pick(std::vector<double>{30, 45, 60, 90, 180}));
  if (kind == 1) return "fibonacci:" + std::to_string(rng.chance(0.3) ? rng.integer(1, 6) : rng.integer(7, 60));
  return "icosphere:" + std::to_string(rng.integer(0, 1));
}

std::vector<double> random_angles(Rng& rng) {
  std::vector<double> a;
  for (int i = rng.integer(1, 3); i > 0; --i) {  // distinct: the validator refuses an angle given twice
    const double v = nonzero_angle(random_angle_deg(rng));
    if (std::find(a.begin(), a.end(), v) == a.end()) a.push_back(v);
  }
  return a;
}

std::string csv_list(const std::vector<double>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + num(v[i]);
  return s;
}

std::string csv_list_str(const std::vector<std::string>& v) {
  std::string s;
  for (size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + v[i];
  return s;
}

/// A map the property checks: its grid, angles, summary (stdout) and the folder it wrote.
struct MapRun {
  Run run;
  std::string grid, dir;
  std::vector<double> angles;
  std::optional<json> summary;
};

/// One angle of summary.json: counts per grid, and min <= mean, area-weighted mean <= max.
void check_map_angle(Case& c, const Run& r, const json& a, const GridSize& g, bool with_attitude) {
  c.check(a.value("directions", -1) == g.directions && a.value("cells", -1) == g.cells,
          "directions and cells match the grid (" + std::to_string(g.directions) + ", " + std::to_string(g.cells) + ")",
          r);
  const int failed = a.value("failed", -1);
  c.check(failed >= 0 && failed <= g.directions, "0 <= failed <= directions", r);
  if (failed == g.directions) {
    c.check(a["mean_T_s"].is_null() && a["min_T_s"].is_null(), "with every direction failed the means are null", r);
    return;
  }
  const auto mean = c.number(a, "mean_T_s", r), area = c.number(a, "area_weighted_mean_T_s", r),
             lo = c.number(a, "min_T_s", r), hi = c.number(a, "max_T_s", r);
  if (!mean || !area || !lo || !hi) return;
  const double tol = 1e-12 * *hi;
  const bool turns = a.value("angle_deg", 0.0) > 0.0;
  c.check((turns ? *lo > 0 : *lo >= 0) && *lo <= *mean + tol && *mean <= *hi + tol,
          "0 < min_T_s <= mean_T_s <= max_T_s", r);
  c.check(*lo <= *area + tol && *area <= *hi + tol, "min_T_s <= area_weighted_mean_T_s <= max_T_s", r);
  if (a.contains("mean_change_vs_paper_mode") && a["mean_change_vs_paper_mode"].is_number())
    c.check(a["mean_change_vs_paper_mode"].get<double>() <= 1e-9, "exact mode never raises the mean over paper mode",
            r);
  if (with_attitude && a["max_final_attitude_error_deg"].is_number())
    c.check(a["max_final_attitude_error_deg"].get<double>() <= 180.0, "max_final_attitude_error_deg <= 180", r);
}

/// map.csv against summary.json: one row per direction and angle, T_s only on ok rows, the same min and max.
void check_map_csv(Case& c, const MapRun& m, const GridSize& g) {
  const fs::path csv = c.dir / m.dir / "map.csv";
  if (!c.check(fs::exists(csv), "map.csv exists", m.run)) return;
  c.check(!has_nan_word(read_file(csv)), "map.csv has no nan/inf", m.run);
  const auto rows = read_csv(csv);
  if (!c.check(rows.size() == m.angles.size() * g.directions, "map.csv has one row per direction and angle", m.run))
    return;
  std::map<double, std::pair<double, double>> range;
  for (const auto& row : rows) {
    if (!c.check(!row.count("<field count>"), "every map.csv row has the header's field count", m.run)) return;
    const bool ok = row.at("status") == "ok";
    if (!c.check(ok != row.at("T_s").empty(), "T_s is set exactly on the ok rows", m.run) || !ok) continue;
    const double T = std::stod(row.at("T_s")), angle = std::stod(row.at("angle_deg"));
    auto [it, fresh] = range.try_emplace(angle, T, T);
    it->second = {std::min(it->second.first, T), std::max(it->second.second, T)};
  }
  for (const auto& a : (*m.summary)["angles"]) {
    const auto it = range.find(a["angle_deg"].get<double>());
    if (it == range.end() || !a["min_T_s"].is_number()) continue;
    c.check(it->second.first == a["min_T_s"].get<double>() && it->second.second == a["max_T_s"].get<double>(),
            "the min and max T_s of map.csv are summary.json's", m.run);
  }
}

MapRun run_map(Case& c, const std::string& dir, bool quick) {
  MapRun m;
  m.dir = dir;
  const bool from_config = !quick && c.rng.chance(0.2);
  m.grid = from_config ? c.scenario.grid : random_small_grid(c.rng);
  m.angles = from_config ? c.scenario.map_angles_deg : random_angles(c.rng);
  std::vector<std::string> args = {"map", "--config", "case.toml", "--out", dir};
  if (!from_config) args.insert(args.end(), {"--grid", m.grid, "--angles-deg", csv_list(m.angles)});
  if (!quick && c.rng.chance(0.4)) args.insert(args.end(), {"--mode", c.rng.chance(0.5) ? "exact" : "paper"});
  if (!quick) args.insert(args.end(), {"--threads", std::to_string(c.rng.integer(0, 2))});
  const bool with_attitude = !quick && c.rng.chance(0.5), as_json = quick || c.rng.chance(0.8);
  if (!with_attitude) args.push_back("--no-attitude");
  if (as_json) args.push_back("--json");
  if (quick || c.rng.chance(0.8)) args.push_back("--quiet");
  m.run = c.run(args, {.out = fs::path(dir)});
  if (!c.check(m.run.ok(), "map exits 0 on a valid scenario", m.run)) return m;
  m.summary = c.json_file(fs::path(dir) / "summary.json", m.run);
  if (!m.summary) return m;
  if (as_json) {
    const auto j = c.json_out(m.run);
    c.check(j && *j == *m.summary, "map --json prints summary.json", m.run);
  }
  const GridSize g = grid_size(m.grid);
  const json& angles = (*m.summary)["angles"];
  if (!c.check(angles.is_array() && angles.size() == m.angles.size(), "one summary entry per angle", m.run)) return m;
  for (size_t k = 0; k < angles.size(); ++k) {
    c.check(angles[k]["angle_deg"] == m.angles[k], "the summary's angles are those asked for, in order", m.run);
    check_map_angle(c, m.run, angles[k], g, with_attitude);
  }
  check_map_csv(c, m, g);
  return m;
}

/// A map row's T is what `maneuver` gives for that axis and angle (the map and the command call the same function).
void check_map_row_against_maneuver(Case& c, const MapRun& m) {
  const auto rows = read_csv(c.dir / m.dir / "map.csv");
  std::vector<const std::map<std::string, std::string>*> ok;
  for (const auto& row : rows)
    if (row.at("status") == "ok") ok.push_back(&row);
  if (ok.empty()) return;
  const auto& row = *ok[static_cast<size_t>(c.rng.integer(0, static_cast<int>(ok.size()) - 1))];
  const Run r = c.run({"maneuver", "--config", "case.toml", "--axis",
                       row.at("axis_x") + "," + row.at("axis_y") + "," + row.at("axis_z"), "--angle-deg",
                       row.at("angle_deg"), "--mode", row.at("mode"), "--json"});
  if (!c.check(r.ok(), "maneuver succeeds on a map row that succeeded", r)) return;
  const auto j = c.json_out(r);
  if (!j || !(*j)["T_s"].is_number()) return;
  const double T = std::stod(row.at("T_s"));
  c.check(std::abs((*j)["T_s"].get<double>() - T) <= 1e-9 * T, "maneuver's T_s equals the map row's " + num(T), r);
}

/// A written figure: the file is there, non-empty, and of the format its extension names.
void check_figure(Case& c, const Run& r, const std::string& path) {
  const fs::path p = c.dir / path;
  if (!c.check(fs::exists(p) && fs::file_size(p) > 0, path + " was written", r)) return;
  const std::string b = read_file(p), ext = p.extension().string();
  if (ext == ".png") c.check(png_size(p).has_value(), path + " is a PNG", r);
  if (ext == ".svg") c.check(b.find("<svg") != std::string::npos, path + " is an SVG", r);
  if (ext == ".pdf") c.check(b.rfind("%PDF", 0) == 0, path + " is a PDF", r);
}

std::string random_plot_file(Rng& rng, const std::string& stem) {
  return stem + rng.pick(std::vector<std::string>{".png", ".svg", ".pdf"});
}

/// plot heatmap: a figure for a latlong map with a row of longitudes; an input error (exit 2) for any other map.
void plot_heatmap(Case& c, const MapRun& m) {
  const std::string out = random_plot_file(c.rng, "heat");
  const double angle = c.rng.pick(m.angles);
  const bool drawable = grid_size(m.grid).latlong && m.grid != "latlong:180";  // latlong:180 is the two poles only
  const Run r =
      c.run({"plot", "heatmap", "--map", m.dir, "--angle-deg", num(angle), "--out", out, "--config", "case.toml"},
            {.input_error_possible = !drawable, .out = fs::path(out)});
  if (r.ok()) check_figure(c, r, out);
  if (drawable)
    c.check(r.ok(), "plot heatmap of a latlong map exits 0", r);
  else
    c.check(r.ok() || r.res.exit_code == 2, "plot heatmap of a map it cannot draw is an input error (exit 2)", r);
}

/// Shards 0/2 and 1/2 merged give the unsharded map's statistics.
void check_merge(Case& c, const MapRun& full) {
  std::vector<std::string> common = {"--config",      "case.toml",
                                     "--grid",        full.grid,
                                     "--angles-deg",  csv_list(full.angles),
                                     "--mode",        full.summary->value("mode", "paper"),
                                     "--no-attitude", "--quiet"};
  for (const char* k : {"0", "1"}) {
    std::vector<std::string> args = {"map", "--shard", std::string(k) + "/2", "--out", std::string("shard") + k};
    args.insert(args.end(), common.begin(), common.end());
    const Run shard = c.run(args, {.out = fs::path(std::string("shard") + k)});
    if (!c.check(shard.ok(), "map --shard K/2 exits 0", shard)) return;
  }
  const Run r = c.run({"merge", "--out", "merged", "shard1", "shard0", "--json"}, {.out = fs::path("merged")});
  if (!c.check(r.ok(), "merge of both shards exits 0", r)) return;
  const auto merged = c.json_file("merged/summary.json", r);
  if (!merged || !full.summary) return;
  for (size_t k = 0; k < full.angles.size() && k < (*merged)["angles"].size(); ++k)
    c.check((*merged)["angles"][k]["mean_T_s"] == (*full.summary)["angles"][k]["mean_T_s"],
            "the merged map's mean_T_s equals the unsharded map's", r);
}

TEST_CASE("property: map over small grids, its heat map, shards and merge") {
  Family family("map");
  for_each_case(family, cases_for(1), [&](Case& c) {
    const MapRun m = run_map(c, "map", false);
    if (!m.summary) return;
    check_map_row_against_maneuver(c, m);
    plot_heatmap(c, m);
    if (c.rng.chance(0.3)) {
      const Run r = c.run({"plot", "histogram", "--map", "map", "--out", "hist.svg"},
                          {.input_error_possible = true, .out = fs::path("hist.svg")});
      c.check(r.res.exit_code == 2, "plot histogram of a map without optimal columns is an input error", r);
    }
    if (c.rng.chance(0.3)) check_merge(c, m);
  });
}

// ---- mesh -----------------------------------------------------------------------------------------------------------

/// The smallest number of successful directions over the map's angles (a time-map surface needs 4).
int fewest_ok_directions(const MapRun& m) {
  int fewest = 1 << 30;
  for (const auto& a : (*m.summary)["angles"])
    fewest = std::min(fewest, a.value("directions", 0) - a.value("failed", 0));
  return fewest;
}

std::vector<std::string> random_formats(Rng& rng) {
  std::vector<std::string> f;
  for (const char* x : {"glb", "obj", "stl", "ply"})
    if (rng.chance(0.5)) f.push_back(x);
  if (f.empty()) f.push_back(rng.pick(std::vector<std::string>{"glb", "obj", "stl", "ply"}));
  return f;
}

// `folder`: the mesh command's --out, which the file paths of meshes.json are relative to.
void check_mesh_entry(Case& c, const Run& r, const json& m, int level, const fs::path& folder) {
  const std::string name = m.value("name", std::string("?")), kind = m.value("kind", std::string("?"));
  c.check(m.value("vertices", 0) > 0 && m.value("faces", 0) > 0, name + ": vertices and faces > 0", r);
  const auto area = c.number(m, "area", r);
  c.check(area && *area > 0, name + ": area > 0", r);
  if (kind == "envelope" || kind == "timemap") c.check(m.value("is_closed", false), name + ": a closed surface", r);
  if (kind == "envelope") {
    c.check(m["is_outward"] == true && m["self_intersects"] == false, name + ": outward, no self-intersection", r);
    const auto err = c.number(m, "volume_rel_error", r);
    const double tol = level == 1 ? 0.35 : level == 2 ? 0.12 : 0.05;  // an inscribed icosphere-like mesh
    c.check(err && std::abs(*err) <= tol, name + ": volume within " + num(tol) + " of 32 π hw³", r);
  }
  for (const auto& f : m.value("files", json::array())) {
    const std::string path = f.value("path", std::string());
    c.check(fs::exists(c.dir / folder / path) && fs::file_size(c.dir / folder / path) > 0,
            name + ": " + path + " was written", r);
    c.check(f.value("round_trip_ok", false),
            name + ": " + path + " re-imports with the same counts (" + f.value("message", std::string()) + ")", r);
  }
}

TEST_CASE("property: mesh envelope, singular, timemap and all") {
  Family family("mesh");
  for_each_case(family, cases_for(1), [&](Case& c) {
    const std::string what = c.rng.pick(std::vector<std::string>{"envelope", "singular", "timemap", "all"});
    const int level = c.rng.integer(1, 3);
    const auto formats = random_formats(c.rng);
    std::vector<std::string> args = {"mesh",         what,
                                     "--config",     "case.toml",
                                     "--resolution", std::to_string(level),
                                     "--format",     csv_list_str(formats),
                                     "--out",        "mesh",
                                     "--json",       "--quiet"};
    if (c.rng.chance(0.3)) args.insert(args.end(), {"--colormap", "gray"});
    bool too_small = what == "timemap" || what == "all";  // from the config's own map: not known here
    if ((what == "timemap" || what == "all") && c.rng.chance(0.7)) {
      const MapRun m = run_map(c, "map", true);
      if (!m.summary) return;
      too_small = fewest_ok_directions(m) < 4;
      args.insert(args.end(), {"--map", "map"});
    }
    const Run r = c.run(args, {.input_error_possible = too_small, .out = fs::path("mesh")});
    if (!too_small) c.check(r.ok(), "mesh " + what + " of a valid scenario (and map) exits 0", r);
    if (!r.ok()) return;
    const auto j = c.json_out(r);
    const auto file = c.json_file("mesh/meshes.json", r);
    if (!j) return;
    c.check(file && *file == *j, "mesh --json prints meshes.json", r);
    if (!c.check((*j)["meshes"].is_array() && !(*j)["meshes"].empty(), "at least one mesh", r)) return;
    for (const auto& m : (*j)["meshes"]) check_mesh_entry(c, r, m, level, "mesh");
  });
}

// ---- render ---------------------------------------------------------------------------------------------------------

std::string random_view(Rng& rng) {
  if (rng.chance(0.2)) return num(round_to(rng.uniform(-180, 180), 0)) + "," + num(round_to(rng.uniform(-90, 90), 0));
  return rng.pick(std::vector<std::string>{"iso", "+x", "-x", "+y", "-y", "+z", "-z"});
}

TEST_CASE("property: render envelope, singular and timemap") {
  Family family("render");
  for_each_case(family, cases_for(0.7), [&](Case& c) {
    const std::string what = c.rng.pick(std::vector<std::string>{"envelope", "singular", "timemap"});
    const int w = c.rng.chance(0.5) ? 160 : c.rng.integer(16, 240),
              h = c.rng.chance(0.5) ? 120 : c.rng.integer(16, 180);
    std::vector<std::string> args = {"render",       what,
                                     "--config",     "case.toml",
                                     "--size",       std::to_string(w) + "x" + std::to_string(h),
                                     "--dpi",        c.rng.chance(0.8) ? "72" : "300",
                                     "--view",       random_view(c.rng),
                                     "--resolution", std::to_string(c.rng.integer(1, 3)),
                                     "--out",        "fig.png",
                                     "--json"};
    if (c.rng.chance(0.3)) args.push_back("--perspective");
    if (c.rng.chance(0.3))
      args.insert(args.end(),
                  {"--title", c.rng.pick(std::vector<std::string>{"", "φ_f = 30°, T ≥ 0 & <b>", "x"}), "--caption",
                   c.rng.pick(std::vector<std::string>{"", "caption: 100 % \"quoted\"", "é"})});
    bool too_small = what == "timemap";
    if (what == "timemap" && c.rng.chance(0.7)) {
      const MapRun m = run_map(c, "map", true);
      if (!m.summary) return;
      too_small = fewest_ok_directions(m) < 4;
      args.insert(args.end(), {"--map", "map", "--angle-deg", num(c.rng.pick(m.angles))});
    }
    const Run r = c.run(args, {.input_error_possible = too_small, .out = fs::path("fig.png")});
    if (!too_small) c.check(r.ok(), "render " + what + " of a valid scenario (and map) exits 0", r);
    if (!r.ok()) return;
    const auto j = c.json_out(r);
    const auto size = png_size(c.dir / "fig.png");
    if (!c.check(size.has_value(), "fig.png is a PNG", r) || !j) return;
    // The height is the asked one, or more where the text needed it (the layout grows rather than clip).
    const int drawn_h = j->value("height_px", 0);
    c.check(size->first == w && size->second == drawn_h && drawn_h >= h,
            "the PNG is " + std::to_string(w) + " px wide and at least " + std::to_string(h) + " px high", r);
    c.check(j->value("width_px", 0) == w, "--json names the size", r);
    c.check(j->value("triangles", 0) > 0, "something was drawn (triangles > 0)", r);
  });
}

// ---- optimal
// ------------------------------------------------------------------------------------------------------------

void check_optimal(Case& c, const Run& r, double angle_deg) {
  const auto j = c.json_out(r);
  if (!j) return;
  c.check(j->value("status", "") == "ok", "exit 0 means status ok", r);
  const auto T = c.number(*j, "T_s", r), err = c.number(*j, "final_attitude_error_deg", r),
             viol = c.number(*j, "max_bound_violation", r);
  if (!T || !err || !viol) return;
  c.check(*err <= 0.01 && *viol <= 1e-6, "an ok solution is verified (error <= 0.01 deg, violation <= 1e-6)", r);
  // |ω| = |J⁻¹ h_cmg| <= 4 hw / λmin(J), so turning through φ takes at least φ λmin(J) / (4 hw).
  const double lambda_min = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c.scenario.J_kgm2).eigenvalues().minCoeff();
  const double T_min = angle_deg * kDeg * lambda_min / (4 * c.scenario.hw_Nms);
  c.check(*T >= T_min * (1 - 1e-9), "T_s >= φ λmin(J) / (4 hw) = " + num(T_min), r);
  if (angle_deg > 0) {
    // The first solves use --nodes 16; a solution missing the attitude tolerance is refined by whole factors.
    const int n = j->value("segments", 0), refinements = j->value("refinements", -1);
    c.check(n % 16 == 0 && (n == 16) == (refinements == 0), "the solve used --nodes 16, or refined it", r);
    const auto& starts = (*j)["starts_tried"];
    c.check(starts.is_array() && !starts.empty() && starts[0].value("segments", 0) == 16,
            "the first start used --nodes 16", r);
  }
}

/// map --optimal on a tiny grid, then the figures and meshes that need optimal columns.
void check_optimal_map(Case& c, const std::string& final_gimbals) {
  const double angle = nonzero_angle(random_angle_deg(c.rng));
  const std::string grid =
      c.rng.pick(std::vector<std::string>{"latlong:90", "latlong:90", "latlong:180", "fibonacci:1", "fibonacci:5"});
  const int directions = grid_size(grid).directions;
  const Run m = c.run({"map",
                       "--config",
                       "case.toml",
                       "--grid",
                       grid,
                       "--angles-deg",
                       num(angle),
                       "--optimal",
                       "--final-gimbals",
                       final_gimbals,
                       "--starts",
                       "1",
                       "--nodes",
                       "16",
                       "--jobs",
                       std::to_string(c.rng.integer(1, 2)),
                       "--no-attitude",
                       "--quiet",
                       "--json",
                       "--out",
                       "omap"},
                      {.out = fs::path("omap")});
  if (!c.check(m.ok(), "map --optimal exits 0 on a valid scenario", m)) return;
  const auto s = c.json_out(m);
  if (!s || !c.check((*s)["angles"].size() == 1 && (*s)["angles"][0]["optimal"].is_object(), "optimal statistics", m))
    return;
  const json& o = (*s)["angles"][0]["optimal"];
  const int solved = o.value("solved", 0);
  c.check(solved + o.value("failed", 0) == directions, "solved + failed = the grid's directions", m);
  if (solved > 0 && o["ratio_min"].is_number() && o["ratio_max"].is_number() && o["ratio_mean"].is_number())
    c.check(o["ratio_min"].get<double>() <= o["ratio_mean"].get<double>() * (1 + 1e-12) &&
                o["ratio_mean"].get<double>() <= o["ratio_max"].get<double>() * (1 + 1e-12),
            "ratio_min <= ratio_mean <= ratio_max", m);
  const Run h = c.run({"plot", "histogram", "--map", "omap", "--out", "hist.svg"},
                      {.input_error_possible = solved == 0, .out = fs::path("hist.svg")});
  if (h.ok()) check_figure(c, h, "hist.svg");
  const std::string kind = c.rng.chance(0.5) ? "ratio" : "optimal";
  const Run f = c.run({"render", "timemap", "--map", "omap", "--kind", kind, "--size", "160x120", "--dpi", "72",
                       "--out", "ratio.png", "--json"},
                      {.input_error_possible = solved < 4, .out = fs::path("ratio.png")});
  if (f.ok()) c.check(png_size(c.dir / "ratio.png").has_value(), "ratio.png is a PNG", f);
  const json& a = (*s)["angles"][0];
  const bool approx_too_small = a.value("directions", 0) - a.value("failed", 0) < 4;
  const Run me = c.run({"mesh", "timemap", "--map", "omap", "--format", "ply", "--json", "--out", "omesh"},
                       {.input_error_possible = approx_too_small, .out = fs::path("omesh")});
  if (me.ok()) {
    const auto j = c.json_out(me);
    if (j)
      for (const auto& x : (*j)["meshes"]) check_mesh_entry(c, me, x, 1, "omesh");
  }
}

TEST_CASE("property: optimal (free and initial final gimbals), map --optimal and its figures") {
  Family family("optimal");
  for_each_case(family, cases_for(0.5), [&](Case& c) {
    const std::string fg = c.rng.chance(0.5) ? "free" : "initial";
    std::vector<std::string> args = {"optimal", "--config", "case.toml",       "--starts", "1",
                                     "--nodes", "16",       "--final-gimbals", fg,         "--json"};
    double angle = c.scenario.angle_deg;
    if (c.rng.chance(0.7)) {
      angle = nonzero_angle(random_angle_deg(c.rng));
      args.insert(args.end(), {"--axis", csv3(random_axis(c.rng)), "--angle-deg", num(angle)});
    }
    const Run r = c.run(args, optimal_expect());
    if (r.ok()) check_optimal(c, r, angle);
    check_optimal_failure(c, r);
    if (c.rng.chance(0.4)) check_optimal_map(c, fg);
  });
}

// ---- modify and simulate --------------------------------------------------------------------------------------------

/// A numeric CSV (a header, then numbers): every row has the header's field count and every field is a finite number
/// or empty. One pass over the characters, since a long maneuver's CSV has millions of rows.
void check_csv_finite(Case& c, const Run& r, const std::string& path) {
  const fs::path p = c.dir / path;
  std::ifstream in(p, std::ios::binary);
  std::string line;
  if (!c.check(in && std::getline(in, line), path + " was written, with a header", r)) return;
  const long fields = std::count(line.begin(), line.end(), ',') + 1;
  long rows = 0;
  while (std::getline(in, line)) {
    ++rows;
    const bool numeric = line.find_first_not_of("0123456789.eE+-,") == std::string::npos;
    if (!c.check(numeric, path + " row " + std::to_string(rows) + " holds only finite numbers: " + line.substr(0, 120),
                 r))
      return;
    if (!c.check(std::count(line.begin(), line.end(), ',') + 1 == fields,
                 path + " row " + std::to_string(rows) + " has the header's field count", r))
      return;
  }
  c.check(rows >= 2, path + " has at least two rows", r);
}

TEST_CASE("property: modify, and plot fig9 of its output") {
  Family family("modify");
  for_each_case(family, cases_for(0.5), [&](Case& c) {
    std::vector<std::string> args = {"modify", "--config", "case.toml", "--out", "mod", "--json"};
    if (c.rng.chance(0.7))
      args.insert(args.end(),
                  {"--axis", csv3(random_axis(c.rng)), "--angle-deg", num(nonzero_angle(random_angle_deg(c.rng)))});
    if (c.rng.chance(0.3)) args.insert(args.end(), {"--nodes", std::to_string(c.rng.integer(4, 48))});
    const Run r = c.run(args, modify_expect("mod"));
    check_modify_failure(c, r, "mod");
    if (!r.ok()) return;
    const auto j = c.json_out(r);
    const auto file = c.json_file("mod/modify.json", r);
    if (!j) return;
    c.check(file && *file == *j, "modify --json prints modify.json", r);
    c.check(j->value("status", "") == "ok", "exit 0 means status ok", r);
    const auto T = c.number(*j, "T_s", r), Ta = c.number(*j, "T_approx_s", r),
               err = c.number(*j, "final_attitude_error_deg", r), viol = c.number(*j, "max_bound_violation", r);
    if (T && Ta) c.check(*T >= *Ta * (1 - 1e-9), "the modified T is the approximate T or above (Section 5.1)", r);
    if (err && viol)
      c.check(*err <= 0.01 && *viol <= 1e-6, "the modified trajectory reaches the target within bounds", r);
    check_csv_finite(c, r, "mod/modified.csv");
    check_csv_finite(c, r, "mod/approximate.csv");
    const std::string out = random_plot_file(c.rng, "fig9");
    const Run p = c.run({"plot", "fig9", "--dir", "mod", "--out", out}, {.out = fs::path(out)});
    if (c.check(p.ok(), "plot fig9 of a modify folder exits 0", p)) check_figure(c, p, out);
  });
}

void check_simulation(Case& c, const Run& r, const json& j) {
  const double rate_max = c.scenario.rate_max_rad_s;
  c.check(j.value("diverged", true) == false, "exit 0 means the loop did not diverge", r);
  const auto err = c.number(j, "final_attitude_error_deg", r), det = c.number(j, "min_det_AAT", r),
             rate = c.number(j, "max_gimbal_rate_rad_s", r), sim = c.number(j, "simulated_s", r),
             ref = c.number(j, "reference_duration_s", r);
  if (err) c.check(*err >= 0 && *err <= 180, "final_attitude_error_deg in [0, 180]", r);
  if (det) c.check(*det >= -1e-12, "min det(AAᵀ) >= 0 (a sum of squares, Eq. 12; rounding aside)", r);
  if (rate) c.check(*rate <= rate_max * (1 + 1e-9), "gimbal rates saturate at θ̇max = " + num(rate_max), r);
  if (sim && ref) c.check(*sim >= *ref, "the simulation covers the reference", r);
  for (const auto& iv : j.value("singular_intervals_s", json::array()))
    c.check(iv.size() == 2 && iv[0].get<double>() <= iv[1].get<double>(), "singular intervals are [start <= end]", r);
  if (c.scenario.control)
    c.check(j["kp_Nm"] == c.scenario.control->kp_Nm && j["kd_Nms_rad"] == c.scenario.control->kd_Nms_rad,
            "the config's gains were used", r);
}

TEST_CASE("property: simulate, and plot fig10 of its output") {
  Family family("simulate");
  for_each_case(family, cases_for(0.5), [&](Case& c) {
    std::vector<std::string> args = {"simulate", "--config", "case.toml", "--out", "sim", "--json"};
    if (c.rng.chance(0.3)) args.insert(args.end(), {"--reference", c.rng.chance(0.5) ? "modified" : "approximate"});
    if (c.rng.chance(0.2))
      args.insert(args.end(), {"--epsilon", num(round_significant(c.rng.log_uniform(1e-3, 1), 2))});
    const Run r = c.run(args, simulate_expect("sim"));
    check_simulate_failure(c, r);
    if (!r.ok()) return;
    const auto j = c.json_out(r);
    const auto file = c.json_file("sim/simulation.json", r);
    if (!j) return;
    c.check(file && *file == *j, "simulate --json prints simulation.json", r);
    check_simulation(c, r, *j);
    check_csv_finite(c, r, "sim/simulation.csv");
    const std::string out = random_plot_file(c.rng, "fig10");
    const std::string panel = c.rng.pick(std::vector<std::string>{"error", "det", "rates", "omega"});
    const Run p = c.run({"plot", "fig10", "--panel", panel, "--dir", "sim", "--out", out}, {.out = fs::path(out)});
    if (c.check(p.ok(), "plot fig10 of a simulate folder exits 0", p)) check_figure(c, p, out);
  });
}

// ---- edge values the validator accepts
// ---------------------------------------------------------------------------------

/// A random scenario with one value at an edge of what config --check accepts: an angle of nearly 0 or 180 (a map,
/// modify and simulate take (0, 180]), an axis of extreme length (its largest component within [1e-100, 1e100]), a
/// singular θ0 with zero momentum, the ends of the hw and gimbal-limit ranges.
Scenario edge_scenario(Case& c, int index) {
  Scenario s = c.scenario;
  const size_t k = static_cast<size_t>(index / 4);  // cycle through each list, so the default run meets most values
  auto cycle = [&](const auto& list) { return list[k % list.size()]; };
  switch (index % 4) {
    case 0:
      s.angle_deg = cycle(std::vector<double>{1e-3, 1e-7, 180.0, 1e-9, 1e-5});
      break;
    case 1: {
      const Eigen::Vector3d a = random_axis(c.rng);  // scaled so that its largest component is the edge value
      s.axis = a / a.cwiseAbs().maxCoeff() * cycle(std::vector<double>{1e100, 1e-100, 1e50, 1e-50});
      break;
    }
    case 2:
      s.theta0_deg = cycle(std::vector<std::array<double, 4>>{{0, 0, 0, 0},
                                                              {90, 90, -90, -90},
                                                              {90, -90, 90, -90},
                                                              {180, 180, -180, -180},
                                                              {0, 180, 0, -180},
                                                              {180, -180, 180, -180}});
      break;
    default:
      s.hw_Nms = cycle(std::vector<double>{0.001, 10});
      s.rate_max_rad_s = cycle(std::vector<double>{0.1, 10, 10, 0.1});
      s.accel_max_rad_s2 = cycle(std::vector<double>{0.1, 0.1, 10, 10});
  }
  return s;
}

/// One edge case through the approximate and optimal commands: envelope, maneuver, optimal, map and mesh timemap.
void edge_through_maneuvers(Case& c) {
  const Scenario& s = c.scenario;
  const Run env = c.run({"envelope", "--dir", csv3(s.axis), "--config", "case.toml", "--json"});
  check_envelope(c, env, s.axis, true);
  for (const char* mode : {"paper", "exact"}) run_maneuver(c, std::nullopt, mode);
  const Run opt =
      c.run({"optimal", "--config", "case.toml", "--starts", "1", "--nodes", "16", "--json"}, optimal_expect());
  if (opt.ok()) check_optimal(c, opt, s.angle_deg);
  check_optimal_failure(c, opt);
  const Run map = c.run({"map", "--config", "case.toml", "--grid", "latlong:45", "--angles-deg", num(s.angle_deg),
                         "--no-attitude", "--quiet", "--json", "--out", "map"},
                        {.out = fs::path("map")});
  if (!c.check(map.ok(), "map exits 0 on a valid scenario", map)) return;
  const Run mesh = c.run({"mesh", "timemap", "--map", "map", "--format", "glb,ply", "--json", "--out", "mesh"},
                         {.input_error_possible = true, .out = fs::path("mesh")});
  if (mesh.ok()) {
    const auto j = c.json_out(mesh);
    if (j)
      for (const auto& m : (*j)["meshes"]) check_mesh_entry(c, mesh, m, 1, "mesh");
  }
}

/// One edge case through the Section 5 commands: modify and simulate.
void edge_through_control(Case& c) {
  const Run mod = c.run({"modify", "--config", "case.toml", "--out", "mod", "--json"}, modify_expect("mod"));
  if (mod.ok()) check_csv_finite(c, mod, "mod/modified.csv");
  check_modify_failure(c, mod, "mod");
  const Run sim = c.run({"simulate", "--config", "case.toml", "--out", "sim", "--json"}, simulate_expect("sim"));
  check_simulate_failure(c, sim);
  if (!sim.ok()) return;
  const auto j = c.json_out(sim);
  if (j) check_simulation(c, sim, *j);
}

TEST_CASE("property: edge values the validator accepts, through envelope, maneuver, optimal, map and mesh") {
  Family family("edge");
  for_each_case(family, cases_for(0.5), [&](Case& c) {
    c.set_scenario(edge_scenario(c, c.index()));
    const Run check = c.run({"config", "--check", "case.toml"});
    if (c.check(check.ok(), "config --check accepts the scenario", check)) edge_through_maneuvers(c);
  });
}

TEST_CASE("property: edge values the validator accepts, through modify and simulate") {
  Family family("edge_control");
  for_each_case(family, cases_for(0.5), [&](Case& c) {
    c.set_scenario(edge_scenario(c, c.index()));
    const Run check = c.run({"config", "--check", "case.toml"});
    if (c.check(check.ok(), "config --check accepts the scenario", check)) edge_through_control(c);
  });
}

// ---- report
// ---------------------------------------------------------------------------------------------------------------

TEST_CASE("property: report --preset quick with a random scenario") {
  Family family("report");
  for_each_case(family, cases_for(1.0 / 20), [&](Case& c) {
    const Run r =
        c.run({"report", "--preset", "quick", "--config", "case.toml", "--out", "rep", "--quiet", "--jobs", "2"},
              {.stage_failure_possible = true, .out = fs::path("rep")}, {"SOURCE_DATE_EPOCH=86400"});
    bool leftover = false;
    for (const auto& e : fs::directory_iterator(c.dir))
      leftover = leftover || e.path().filename().string().rfind("rep.tmp", 0) == 0;
    c.check(!leftover, "no rep.tmp-* folder is left behind", r);
    // Exit 1 is documented for a regression against --baseline and for an --out another run writes: neither here.
    if (!c.check(r.res.exit_code == 0 || r.res.exit_code == 3, "report exits 0, or 3 when a stage failed", r)) return;
    if (r.res.exit_code == 0)
      c.check(has_line_starting(r.res.out, "ok: ") && r.res.out.find(" 0 failed), ") != std::string::npos,
              "report --quiet prints its one line \"ok: ... (N cached, 0 failed) ...\" on stdout", r);
    else
      c.check(has_line_starting(r.res.err, "cmgatlas: report: failed: ") &&
                  r.res.err.find(" 0 failed), ") == std::string::npos,
              "exit 3 prints \"cmgatlas: report: failed: ...\" with the failed stages counted", r);
    c.check(fs::exists(c.dir / "rep/index.html") && fs::file_size(c.dir / "rep/index.html") > 0,
            "index.html was written", r);
    const auto j = c.json_file("rep/report.json", r);
    if (!j) return;
    const json failures = (*j)["metrics"]["report.failures"]["value"];
    c.check(failures.is_number(), "report.json counts the failures", r);
    if (failures.is_number())
      c.check(r.res.exit_code != 3 || failures.get<double>() > 0, "exit 3 only when the report lists a failure", r);
    // The report does not pass --config to its modify and simulate stages yet (the pipeline issue), so their values
    // are not compared with the scenario here.
  });
}

}  // namespace
