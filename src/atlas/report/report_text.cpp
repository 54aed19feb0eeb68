#include "atlas/report/report_text.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>

#include "atlas/common.h"
#include "cmg/envelope.h"

#ifndef CMGATLAS_SOURCE_DIR
#define CMGATLAS_SOURCE_DIR "."
#endif

namespace cmgatlas::atlas {
namespace {

using reports::ReportSection;
using reports::ReportTable;

nlohmann::json field(const nlohmann::json& j, const char* k) {
  return j.is_object() && j.contains(k) ? j[k] : nlohmann::json(nullptr);
}

std::string num_or_dash(const nlohmann::json& j, int decimals) {
  return j.is_number() ? fixed_text(j.get<double>(), decimals) : "-";
}

double num_or_nan(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : NAN; }

// The summary's row of one angle, or null.
nlohmann::json angle_row(const nlohmann::json& summary, double angle) {
  if (!summary.is_object()) return nullptr;
  for (const auto& a : summary["angles"])
    if (a["angle_deg"].get<double>() == angle) return a;
  return nullptr;
}

nlohmann::json summary_of(const std::optional<MapRun>& run) {
  return run ? map_summary(*run) : nlohmann::json(nullptr);
}

void add_map_metrics(const std::string& label, const nlohmann::json& row, const std::string& as, ReportNumbers& n) {
  if (label == "approx") {
    if (row["mean_T_s"].is_number())
      n.metrics["table3.approx.mean_T_s." + as] = {row["mean_T_s"].get<double>(), 1e-6, true};
    return;
  }
  const auto& o = row["optimal"];
  for (const char* k : {"ratio_mean", "ratio_max", "ratio_min"})
    if (o[k].is_number()) n.metrics["table3." + label + "." + k + "." + as] = {o[k].get<double>(), 0.01, false};
  n.metrics["table3." + label + ".failed." + as] = {static_cast<double>(o["failed"].get<int>()), 0.0, false};
  if (o["mean_wall_time_per_direction_s"].is_number())  // 4x slower
    n.timings["metrics"]["table4." + label + ".optimal_s." + as] = {
        {"value", o["mean_wall_time_per_direction_s"].get<double>()}, {"tolerance", 3.0}, {"relative", true}};
  if (o["failed"].get<int>() > 0)
    n.failures.push_back("optimal map at " + shortest(row["angle_deg"].get<double>()) + " deg (" +
                         (o.value("path", "free") == "eigenaxis" ? "eigen-axis path, " : "") +
                         o["final_gimbals"].get<std::string>() +
                         " final gimbals): " + count_text(o["failed"].get<int>(), "solve") + " failed verification");
}

// report --arrays: each compared array's radii, map summaries, metrics ("compare.KEY.*") and failed solves.
void add_compared_numbers(const ReportRequest& q, const ReportRuns& runs, ReportNumbers& n) {
  for (const ComparedArray& c : compared_arrays(q)) {
    const std::string& key = c.key;
    nlohmann::json radii = nlohmann::json::object();
    const CmgArray array = to_cmg_array(c.array);
    for (const NamedDirection& d : radius_directions()) {
      const Eigen::Vector3d u = d.direction.normalized();  // the roof by Table 1, another array by its support
      const double r = array.envelope(u, 1.0).h_env_Nms;
      radii[d.name] = r;
      n.metrics["compare." + key + ".envelope_r_over_hw." + d.name] = {r, 1e-6, true};
    }
    const nlohmann::json approx = summary_of(map_run_of(runs, c.approx_stage)),
                         free = summary_of(map_run_of(runs, c.free_stage));
    for (double a : q.maps_scenario.map.angles_deg) {
      const std::string as = shortest(a) + "deg";
      if (const nlohmann::json m = field(angle_row(approx, a), "mean_T_s"); m.is_number())
        n.metrics["compare." + key + ".approx.mean_T_s." + as] = {m.get<double>(), 1e-6, true};
      const nlohmann::json o = field(angle_row(free, a), "optimal");
      if (!o.is_object()) continue;
      if (o["mean_T_s"].is_number())
        n.metrics["compare." + key + ".optimal.mean_T_s." + as] = {o["mean_T_s"].get<double>(), 0.01, true};
      n.metrics["compare." + key + ".optimal.failed." + as] = {static_cast<double>(o["failed"].get<int>()), 0.0, false};
      if (!c.is_main && o["failed"].get<int>() > 0)  // the maps' own array's failures are Table 3's
        n.failures.push_back("optimal map of the " + c.label + " at " + shortest(a) + " deg (free final gimbals): " +
                             count_text(o["failed"].get<int>(), "solve") + " failed verification");
    }
    n.compared.push_back(
        {{"label", c.label}, {"key", key}, {"radii_over_hw", radii}, {"approx", approx}, {"free", free}});
  }
}

// Table 4, with the paper's columns only when the paper gives a value at one of the angles (its spacecraft).
nlohmann::json table4_json(const ReportRequest& q, const ReportNumbers& n) {
  bool paper = false;
  for (double a : q.maps_scenario.map.angles_deg)
    paper = paper || field(field(angle_row(n.free, a), "optimal"), "paper_table4").is_object();
  nlohmann::json rows = nlohmann::json::array();
  for (double a : q.maps_scenario.map.angles_deg) {
    const nlohmann::json of = field(angle_row(n.free, a), "optimal");
    const nlohmann::json t4 = field(of, "paper_table4");
    nlohmann::json row = {shortest(a), num_or_dash(field(of, "approx_mean_wall_time_per_direction_s"), 6)};
    if (paper) row.push_back(num_or_dash(field(t4, "approx_s"), 5));
    row.push_back(num_or_dash(field(of, "mean_wall_time_per_direction_s"), 3));
    if (paper) row.push_back(num_or_dash(field(t4, "optimal_s"), 2));
    rows.push_back(row);
  }
  const nlohmann::json header =
      paper ? nlohmann::json{"phi_f [deg]", "approximate [s]", "paper [s]", "optimal [s]", "paper [s]"}
            : nlohmann::json{"phi_f [deg]", "approximate [s]", "optimal [s]"};
  return {{"title", paper ? "Table 4: mean computation time per direction, ours | paper (i7-6700)"
                          : "Table 4: mean computation time per direction"},
          {"note",
           std::string("Ours on this machine: approximate single estimate, optimal wall time per direction in a worker "
                       "process.") +
               (paper ? "" : " No paper columns: the paper's times are for its Table 2 spacecraft at its angles.")},
          {"header", header},
          {"rows", rows}};
}

// "at 5 deg a to b% (mean c%, n directions)" for each angle of one condition's costs; a cost within the solver's
// tolerance of zero (either sign) reads 0.0.
std::string eigen_cost_text(const nlohmann::json& costs) {
  auto pct = [](const nlohmann::json& x) {
    return fixed_text(std::abs(x.get<double>()) < 0.05 ? 0.0 : x.get<double>(), 1);
  };
  std::string text;
  for (const auto& a : costs) {
    if (a["directions"].get<int>() == 0) continue;
    text += (text.empty() ? "" : "; ") + std::string("at ") + shortest(a["angle_deg"].get<double>()) + " deg " +
            pct(a["min_pct"]) + " to " + pct(a["max_pct"]) + "% (mean " + pct(a["mean_pct"]) + "%, " +
            count_text(a["directions"].get<int>(), "direction") + ")";
  }
  return text;
}

}  // namespace

nlohmann::json eigen_path_costs(const std::optional<MapRun>& free_path, const std::optional<MapRun>& eigen_path) {
  if (!free_path || !eigen_path || !free_path->optimal || !eigen_path->optimal) return nullptr;
  const ManeuverMap &f = free_path->map, &e = eigen_path->map;
  const size_t n_eigen = e.directions.directions.size(), n_free = f.directions.directions.size();
  const SharedCells shared = shared_cells(e, f);
  nlohmann::json out = nlohmann::json::array();
  for (const auto& [ae, af] : shared.angles) {
    double sum = 0.0, lo = INFINITY, hi = -INFINITY;
    int n = 0, shorter = 0, adopted = 0;
    for (const auto& [de, df] : shared.directions) {
      const auto& ce = eigen_path->optimal->cells[ae * n_eigen + de];
      const auto& cf = free_path->optimal->cells[af * n_free + df];
      if (cf && adopted_free_path(*cf)) ++adopted;
      if (!ce || !cf || ce->status != OptimalStatus::kOk || cf->status != OptimalStatus::kOk) continue;
      const double pct = 100.0 * (ce->T_s / cf->T_s - 1.0);
      sum += pct, lo = std::min(lo, pct), hi = std::max(hi, pct), ++n;
      shorter += ce->T_s < cf->T_s * (1.0 - kSameTRelative);
    }
    out.push_back({{"angle_deg", e.angles_deg[ae]},
                   {"directions", n},
                   {"mean_pct", n ? nlohmann::json(sum / n) : nlohmann::json(nullptr)},
                   {"min_pct", n ? nlohmann::json(lo) : nlohmann::json(nullptr)},
                   {"max_pct", n ? nlohmann::json(hi) : nlohmann::json(nullptr)},
                   {"shorter", shorter},
                   {"adopted", adopted}});
  }
  return out;
}

bool is_paper_map_scenario(const Scenario& s) {
  const SpacecraftConfig p = builtin_scenario("table2").spacecraft;
  const SpacecraftConfig& c = s.spacecraft;
  return to_cmg_array(s.array).has_paper_values() && c.J_kgm2 == p.J_kgm2 && c.hw_Nms == p.hw_Nms &&
         c.gimbal_rate_max_rad_s == p.gimbal_rate_max_rad_s && c.gimbal_accel_max_rad_s2 == p.gimbal_accel_max_rad_s2 &&
         c.theta0_deg == p.theta0_deg && s.maneuver.mode == Mode::kPaper;
}

bool is_paper_timemap(const Scenario& s, double angle_deg) {
  return is_paper_map_scenario(s) && paper_approx_mean_s(angle_deg).has_value();
}

ReportNumbers report_numbers(const ReportRequest& q, const ReportRuns& runs, const StageRunner& runner,
                             double total_wall_time_s) {
  ReportNumbers n;
  n.approx = summary_of(runs.approx), n.free = summary_of(runs.free), n.initial = summary_of(runs.initial);
  n.eigen_free = summary_of(runs.eigen_free), n.eigen_initial = summary_of(runs.eigen_initial);
  n.eigen_costs = {{"free", eigen_path_costs(runs.free, runs.eigen_free)},
                   {"initial", eigen_path_costs(runs.initial, runs.eigen_initial)}};
  for (const auto& [condition, costs] : n.eigen_costs.items()) {
    if (costs.is_null()) continue;
    for (const auto& a : costs) {
      const std::string as = shortest(a["angle_deg"].get<double>()) + "deg";
      if (a["mean_pct"].is_number())
        n.metrics["table3.eigen_" + condition + ".cost_mean_pct." + as] = {a["mean_pct"].get<double>(), 0.5, false};
      n.metrics["table3.eigen_" + condition + ".shorter_than_free." + as] = {a["shorter"].get<double>(), 0.0, false};
      if (a["shorter"].get<int>() > 0)
        n.failures.push_back("eigen-axis map at " + as + " (" + condition +
                             " final gimbals): " + count_text(a["shorter"].get<int>(), "solve") +
                             " shorter than the free path's, which the free path's solve should have found");
    }
  }
  n.timings = {{"total_wall_time_s", total_wall_time_s}, {"metrics", nlohmann::json::object()}};
  for (double a : q.maps_scenario.map.angles_deg) {
    const std::string as = shortest(a) + "deg";
    for (const auto& [label, summary] : {std::pair<std::string, const nlohmann::json*>{"approx", &n.approx},
                                         {"free", &n.free},
                                         {"initial", &n.initial},
                                         {"eigen_free", &n.eigen_free},
                                         {"eigen_initial", &n.eigen_initial}})
      if (const nlohmann::json row = angle_row(*summary, a); row.is_object()) add_map_metrics(label, row, as, n);
  }
  if (runs.modification)
    n.metrics["modify.final_attitude_error_deg"] = {
        runs.modification->result.verification.final_attitude_error_rad * kRadToDeg, 0.001, false};
  if (runs.simulation)
    n.metrics["control.final_attitude_error_deg"] = {runs.simulation->result.final_attitude_error_rad * kRadToDeg,
                                                     0.002, false};
  nlohmann::json stages = nlohmann::json::array();
  for (const StageRecord& st : runner.records())
    stages.push_back(
        {{"stage", st.name},
         {"status", st.status()},
         {"cache", to_string(st.cache)},
         {"wall_time_s", st.skipped ? nlohmann::json(nullptr) : nlohmann::json(st.wall_time_s)},
         {"computed_wall_time_s", st.skipped ? nlohmann::json(nullptr) : nlohmann::json(st.computed_wall_time_s)}});
  add_compared_numbers(q, runs, n);
  n.timings["stages"] = stages;
  n.timings["table4"] = table4_json(q, n);
  return n;
}

namespace {

// Whether the paper's Table 3 applies: Table 2's spacecraft on the roof array in paper mode, at one of its angles.
bool has_paper_values(const ReportRequest& q, const ReportNumbers& n) {
  if (!is_paper_map_scenario(q.maps_scenario)) return false;
  for (double a : q.maps_scenario.map.angles_deg)
    if (field(angle_row(n.approx, a), "paper_mean_T_s").is_number() ||
        field(field(angle_row(n.free, a), "optimal"), "paper").is_object())
      return true;
  return false;
}

// Table 3's caption: the grids and the verification, the eigen-axis maps or why there are none, and why there are
// no paper columns when there are none.
std::string table3_caption(const ReportRequest& q, bool paper, bool eigen) {
  const std::string no_paper =
      is_paper_map_scenario(q.maps_scenario)
          ? " No paper columns: the paper's Table 3 has none of this run's angles."
          : " No paper columns: the paper's values are for Table 2's spacecraft on the roof array in paper mode.";
  return "Approximate means: grid means over " + q.preset.approx_grid +
         " cells. Optimal columns: " + q.preset.optimal_grid +
         " cells, each solve verified (final error <= 0.01 deg, bound violation <= 1e-6)." +
         (eigen
              ? " Eigen-axis columns: the rotation held about its axis (the path constraint), " + q.preset.eigen_grid +
                    " cells."
              : " Preset " + q.preset.name + " has no eigen-axis maps (the full preset has; --eigen-grid adds them).") +
         " Ratios: T_opt / T_approx per direction." + (paper ? "" : no_paper);
}

// Table 3's header: the angle, the approximate mean (and the paper's), then the ratio's mean, max and min per map.
std::vector<std::string> table3_header(bool paper, bool eigen) {
  std::vector<std::string> header = {"phi_f [deg]", "approx mean [s]"};
  if (paper) header.push_back("paper");
  for (const char* h : {"free/free ratio mean", "max", "min", "free/initial ratio mean", "max", "min"})
    header.push_back(h);
  if (eigen)
    for (const char* h : {"eigen-axis free ratio mean", "max", "min", "eigen-axis initial ratio mean", "max", "min"})
      header.push_back(h);
  if (paper)
    for (const char* h : {"paper ratio mean", "max", "min"}) header.push_back(h);
  return header;
}

// Table 3's row of angle a, in the columns of table3_header().
std::vector<std::string> table3_row(const ReportNumbers& n, double a, bool paper, bool eigen) {
  const nlohmann::json ap = angle_row(n.approx, a), of = field(angle_row(n.free, a), "optimal");
  const nlohmann::json pp = paper ? field(of, "paper") : nlohmann::json(nullptr);
  std::vector<std::string> row = {shortest(a), num_or_dash(field(ap, "mean_T_s"), 3)};
  if (paper) row.push_back(num_or_dash(field(ap, "paper_mean_T_s"), 2));
  for (const nlohmann::json* summary : {&n.free, &n.initial, &n.eigen_free, &n.eigen_initial}) {
    if (!eigen && (summary == &n.eigen_free || summary == &n.eigen_initial)) continue;
    const nlohmann::json o = field(angle_row(*summary, a), "optimal");
    for (const char* k : {"ratio_mean", "ratio_max", "ratio_min"}) row.push_back(num_or_dash(field(o, k), 3));
  }
  if (paper)
    for (const char* k : {"ratio_mean", "ratio_max", "ratio_min"}) row.push_back(num_or_dash(field(pp, k), 2));
  return row;
}

// What holding the rotation about its eigen axis costs over the free path with `condition` final gimbals, from the
// per-angle costs, or "" when there are none.
std::string eigen_cost_paragraph(const nlohmann::json& costs, const char* condition) {
  int shorter = 0, adopted = 0;
  for (const auto& a : costs) shorter += a["shorter"].get<int>(), adopted += a["adopted"].get<int>();
  const std::string text = eigen_cost_text(costs);
  if (text.empty()) return "";
  return std::string("Holding the rotation about its eigen axis costs, over the free path with ") + condition +
         " final gimbals on the directions both maps solved: " + text + ". " +
         (shorter == 0 ? "No eigen-axis solve is shorter than the free path's."
                       : count_text(shorter, "eigen-axis solve") + (shorter == 1 ? " is" : " are") +
                             " shorter than the free path's: those free-path solves missed their optimum.") +
         (adopted == 0 ? ""
                       : " " + count_text(adopted, "free-path solve") +
                             " of the table come from the eigen-axis map's: solved again from the eigen-axis "
                             "solution, they are shorter than the free-path map's own, or verified where it did not.");
}

}  // namespace

ReportSection table3_section(const ReportRequest& q, const ReportNumbers& n) {
  const bool paper = has_paper_values(q, n), eigen = !q.preset.eigen_grid.empty();
  ReportTable t{"table3",
                std::string("Table 3: approximate and optimal maneuver time") + (paper ? ", ours | paper" : ""),
                table3_caption(q, paper, eigen),
                table3_header(paper, eigen),
                {}};
  std::vector<double> angles, free_means, initial_means, paper_means;
  for (double a : q.maps_scenario.map.angles_deg) {
    t.rows.push_back(table3_row(n, a, paper, eigen));
    const nlohmann::json of = field(angle_row(n.free, a), "optimal"), oi = field(angle_row(n.initial, a), "optimal");
    angles.push_back(a);
    free_means.push_back(num_or_nan(field(of, "ratio_mean")));
    initial_means.push_back(num_or_nan(field(oi, "ratio_mean")));
    paper_means.push_back(num_or_nan(field(paper ? field(of, "paper") : nlohmann::json(nullptr), "ratio_mean")));
  }
  ReportSection s{"table3", paper ? "Table 3 beside the paper" : "Table 3", {}, {t}, {}};
  if (const std::string r = ratio_sentence(angles, free_means, initial_means, paper_means); !r.empty())
    s.paragraphs.push_back(r);
  for (const char* condition : {"free", "initial"}) {
    const nlohmann::json& costs = n.eigen_costs.is_object() ? n.eigen_costs[condition] : nlohmann::json(nullptr);
    if (!costs.is_array()) continue;
    if (const std::string p = eigen_cost_paragraph(costs, condition); !p.empty()) s.paragraphs.push_back(p);
  }
  s.paragraphs.push_back(
      "Table 4 (computation time per direction) is in the timings below: wall times differ from "
      "run to run, and every other file of this folder is reproducible.");
  return s;
}

std::string ratio_sentence(const std::vector<double>& angles, const std::vector<double>& free_means,
                           const std::vector<double>& initial_means, const std::vector<double>& paper_means) {
  double lo = INFINITY, hi = -INFINITY;
  for (double r : free_means)
    if (std::isfinite(r)) lo = std::min(lo, 100.0 * (1.0 - r)), hi = std::max(hi, 100.0 * (1.0 - r));
  if (!(hi >= lo)) return "";
  auto side = [](double gap) { return fixed_text(std::abs(gap), 1) + "% " + (gap >= 0 ? "below" : "above"); };
  std::string range;
  if (lo == hi)
    range = side(lo);
  else if (lo >= 0 || hi <= 0)  // one side: "5.6-9.5% below"
    range = fixed_text(std::min(std::abs(lo), std::abs(hi)), 1) + "-" + side(std::abs(lo) > std::abs(hi) ? lo : hi);
  else
    range = "between " + side(hi) + " and " + side(lo);  // below first
  std::string s = "Averaged over the rotation axes at each angle, the true (free/free) minimum time lies " + range +
                  " the approximate estimate";
  double d_free = 0.0, d_initial = 0.0;
  int n = 0;
  std::string at;
  for (size_t i = 0; i < angles.size(); ++i)
    if (std::isfinite(paper_means[i]) && std::isfinite(free_means[i]) && std::isfinite(initial_means[i])) {
      d_free += std::abs(free_means[i] - paper_means[i]), d_initial += std::abs(initial_means[i] - paper_means[i]);
      at += (n++ ? ", " : "") + shortest(angles[i]);
    }
  if (n == 0) return s + ".";
  d_free /= n, d_initial /= n;
  const std::string closer = d_free < d_initial   ? "the free/free problem"
                             : d_initial < d_free ? "the problem with the gimbals returning to theta0"
                                                  : "both formulations alike";
  return s + ". The paper's ratio means at " + at + " deg differ from ours by " + fixed_text(d_free, 3) +
         " on average for free/free and " + fixed_text(d_initial, 3) +
         " with the gimbals returning to theta0: closest to " + closer + ".";
}

ReportSection baseline_section(const ReportRequest& q, const ReportNumbers& n, std::vector<std::string>& regressions) {
  ReportSection cmp{"baseline", "Comparison with the baseline", {}, {}, {}};
  if (!q.baseline) {
    cmp.paragraphs.push_back("Baseline: " + q.baseline_name + ". Nothing to compare with yet.");
    return cmp;
  }
  ReportTable moved{"baseline",
                    "Numbers beyond their tolerance against " + q.baseline_name,
                    "Tolerances: absolute, or relative where marked; a metric missing now counts as a regression.",
                    {"metric", "now", "baseline", "tolerance"},
                    {}};
  std::map<std::string, Metric> now = n.metrics;
  for (const auto& [k, m] : parse_report_metrics(n.timings.dump(), "timings")) now[k] = m;
  for (const auto& [k, b] : *q.baseline) {
    const auto it = now.find(k);
    if (it == now.end()) {
      regressions.push_back(k + ": missing in this run (baseline " + shortest(b.value) + ")");
      moved.rows.push_back({k, "missing", shortest(b.value), "-"});
      continue;
    }
    const Metric& m = it->second;
    if (!beyond_tolerance(m, b.value)) continue;
    regressions.push_back(k + " = " + shortest(m.value) + ", baseline " + shortest(b.value) + " (tolerance " +
                          shortest(m.tolerance) + (m.relative ? " relative)" : ")"));
    moved.rows.push_back({k, shortest(m.value), shortest(b.value), shortest(m.tolerance) + (m.relative ? " rel" : "")});
  }
  cmp.paragraphs.push_back(regressions.empty() ? "Every number is within its tolerance of the baseline."
                                               : count_text(static_cast<long long>(regressions.size()), "number") +
                                                     (regressions.size() == 1 ? " moved beyond its tolerance."
                                                                              : " moved beyond their tolerance."));
  cmp.tables.push_back(moved);
  return cmp;
}

std::string scenario_sentence(const ReportRequest& q) {
  const bool paper = is_paper_map_scenario(q.maps_scenario);
  return std::string("Every stage ran the scenario below. ") +
         (paper ? "The maps' spacecraft is the paper's Table 2, so Table 3 sets the paper's values beside ours at the "
                  "paper's angles."
          : to_cmg_array(q.maps_scenario.array).has_paper_values()
              ? "The maps' spacecraft is not the paper's Table 2, so the paper's values are not shown beside ours."
              : "The CMG array is the " + array_label(q.maps_scenario.array) +
                    ", not the paper's roof, so the paper's values are not shown beside ours.");
}

std::string modification_sentence(const ModificationRun& m) {
  const Eigen::Vector3d& ax = m.scenario.maneuver.axis;
  return "The maneuver of " + shortest(m.scenario.maneuver.angle_deg) + " deg about [" + shortest(ax[0]) + ", " +
         shortest(ax[1]) + ", " + shortest(ax[2]) + "]: the approximate trajectory misses the target by " +
         fixed_text(m.approx_final_attitude_error_deg, 3) + " deg; the modified one by " +
         fixed_text(m.result.verification.final_attitude_error_rad * kRadToDeg, 6) + " deg (verified), T " +
         m.result.T_case + " at " + fixed_text(m.result.T_s, 3) + " s (approximate " +
         fixed_text(m.result.T_approx_s, 3) + " s).";
}

std::string simulation_sentence(const SimulationRun& s) {
  const ControlResult& r = s.result;
  return "Tracking the " + s.reference_note + " reference with J_r of Eq. 58 (epsilon " + shortest(s.options.epsilon) +
         "): final attitude error " + fixed_text(r.final_attitude_error_rad * kRadToDeg, 4) + " deg, " +
         "maximum tracking error " + fixed_text(r.max_tracking_error_rad * kRadToDeg, 3) + " deg, minimum det(AAT) " +
         fixed_text(r.min_det_AAT, 5) + " at t = " + fixed_text(r.t_min_det_s, 3) + " s.";
}

const std::vector<NamedDirection>& radius_directions() {
  static const std::vector<NamedDirection> d = {{"x", {1, 0, 0}},       {"y", {0, 1, 0}},       {"z", {0, 0, 1}},
                                                {"(1,1,0)", {1, 1, 0}}, {"(1,0,1)", {1, 0, 1}}, {"(0,1,1)", {0, 1, 1}},
                                                {"(1,1,1)", {1, 1, 1}}};
  return d;
}

namespace {

ReportTable compared_radii_table(const ReportNumbers& n) {
  ReportTable t{"arrays_envelope_radii",
                "Envelope radius along each direction [hw]",
                "The roof by Table 1, any other array by the minimum of its support function, "
                "r(d) = min over u with u.d = 1 of hw sum_i |P_i u|.",
                {"array"},
                {}};
  for (const NamedDirection& d : radius_directions()) t.header.push_back(d.name);
  for (const auto& c : n.compared) {
    std::vector<std::string> row = {c["label"].get<std::string>()};
    for (const NamedDirection& d : radius_directions()) row.push_back(fixed_text(c["radii_over_hw"][d.name], 3));
    t.rows.push_back(row);
  }
  return t;
}

// Table 3 for each array; `against` gets, per array after the first, its optimal means against the first's.
ReportTable compared_table3(const ReportRequest& q, const ReportNumbers& n, std::string& against) {
  ReportTable t{
      "arrays_table3",
      "Table 3 for each array: approximate and optimal maneuver time",
      "Approximate means over " + q.preset.approx_grid + " cells; optimal columns over " + q.preset.optimal_grid +
          " cells, free final gimbals, each solve verified. Ratios: T_opt / T_approx per direction.",
      {"array", "phi_f [deg]", "approx mean [s]", "optimal mean [s]", "ratio mean", "max", "min", "solved", "failed"},
      {}};
  for (const auto& c : n.compared) {
    std::string pct, at;
    for (double a : q.maps_scenario.map.angles_deg) {
      const nlohmann::json o = field(angle_row(c["free"], a), "optimal");
      t.rows.push_back({c["label"].get<std::string>(), shortest(a),
                        num_or_dash(field(angle_row(c["approx"], a), "mean_T_s"), 3),
                        num_or_dash(field(o, "mean_T_s"), 3), num_or_dash(field(o, "ratio_mean"), 3),
                        num_or_dash(field(o, "ratio_max"), 3), num_or_dash(field(o, "ratio_min"), 3),
                        num_or_dash(field(o, "solved"), 0), num_or_dash(field(o, "failed"), 0)});
      const nlohmann::json first = field(field(angle_row(n.compared[0]["free"], a), "optimal"), "mean_T_s");
      const nlohmann::json own = field(o, "mean_T_s");
      if (&c == &n.compared[0] || !first.is_number() || !own.is_number()) continue;
      const double d = 100.0 * (own.get<double>() / first.get<double>() - 1.0);
      pct += (pct.empty() ? "" : ", ") + std::string(d >= 0.0 ? "+" : "") + fixed_text(d, 1) + "%";
      at += (at.empty() ? "" : ", ") + shortest(a);
    }
    if (!pct.empty())
      against += std::string(against.empty() ? "" : "; ") + "the " + c["label"].get<std::string>() + " " + pct +
                 " at " + at + " deg";
  }
  return t;
}

// Each array's θ0: the maps' own, or for an array of which it is no rest state, the rest state nearest it.
std::string theta0_sentence(const ReportRequest& q, const std::vector<ComparedArray>& arrays) {
  std::string own, others;
  for (const ComparedArray& a : arrays) {
    if (a.theta0_deg == q.maps_scenario.spacecraft.theta0_deg) continue;
    std::string t;
    for (double v : a.theta0_deg) t += (t.empty() ? "[" : ", ") + fixed_text(std::abs(v) < 0.005 ? 0.0 : v, 2);
    others += (others.empty() ? "" : "; ") + ("the " + a.label + " from theta0 = " + t + "] deg");
  }
  for (double v : q.maps_scenario.spacecraft.theta0_deg) own += (own.empty() ? "[" : ", ") + shortest(v);
  if (others.empty()) return "Every array starts from the maps' theta0 = " + own + "] deg.";
  return "Each array starts from a rest state (h_cmg = 0): the maps' theta0 = " + own +
         "] deg where it is one, else the rest state nearest it: " + others + ".";
}

// The largest optimal T [s] of the verified cells of `stage`'s map at `angle`, or none.
std::optional<double> worst_optimal_T(const ReportRuns& runs, const std::string& stage, double angle) {
  const std::optional<MapRun>& run = map_run_of(runs, stage);
  if (!run || !run->optimal) return std::nullopt;
  std::optional<double> worst;
  const ManeuverMap& m = run->map;
  const size_t n = m.directions.directions.size();
  const auto at = std::find(m.angles_deg.begin(), m.angles_deg.end(), angle);
  if (at == m.angles_deg.end()) return std::nullopt;
  const size_t a = static_cast<size_t>(at - m.angles_deg.begin());
  for (size_t d = 0; d < n; ++d)
    if (const std::optional<OptimalCell>& c = run->optimal->cells[a * n + d]; c && c->status == OptimalStatus::kOk)
      worst = std::max(worst.value_or(0.0), c->T_s);
  return worst;
}

// "+12.3%" of new/old - 1, or for `per` > 1 CMGs the change per CMG, (new/old)^(1/per) - 1.
std::string growth_text(double old_value, double new_value, int per) {
  const double d = 100.0 * (std::pow(new_value / old_value, 1.0 / per) - 1.0);
  return std::string(d >= 0.0 ? "+" : "") + fixed_text(d, 1) + "%";
}

// For each array that is an earlier one with a CMG failed, or with another count of CMGs, how much its mean and worst
// minimum times (optimal, approximate) grow against that one, per angle; per extra CMG for a count.
std::vector<std::string> growth_sentences(const ReportRequest& q, const ReportRuns& runs,
                                          const std::vector<ComparedArray>& arrays) {
  std::vector<std::string> out;
  for (size_t i = 0; i < arrays.size(); ++i)
    for (size_t b = 0; b < i; ++b) {
      const ComparedArray &base = arrays[b], &other = arrays[i];
      const ArrayChange change = array_change(base.array, other.array);
      if (change == ArrayChange::kOther) continue;
      const int per = change == ArrayChange::kCount ? other.array.count - base.array.count : 1;
      const nlohmann::json ab = summary_of(map_run_of(runs, base.approx_stage)),
                           ao = summary_of(map_run_of(runs, other.approx_stage)),
                           fb = summary_of(map_run_of(runs, base.free_stage)),
                           fo = summary_of(map_run_of(runs, other.free_stage));
      std::string mean, worst, amean, aworst, at;
      for (double a : q.maps_scenario.map.angles_deg) {
        const nlohmann::json mb = field(field(angle_row(fb, a), "optimal"), "mean_T_s"),
                             mo = field(field(angle_row(fo, a), "optimal"), "mean_T_s");
        const std::optional<double> wb = worst_optimal_T(runs, base.free_stage, a),
                                    wo = worst_optimal_T(runs, other.free_stage, a);
        const nlohmann::json xb = field(angle_row(ab, a), "mean_T_s"), xo = field(angle_row(ao, a), "mean_T_s"),
                             yb = field(angle_row(ab, a), "max_T_s"), yo = field(angle_row(ao, a), "max_T_s");
        if (!mb.is_number() || !mo.is_number() || !wb || !wo || !xb.is_number() || !xo.is_number()) continue;
        const std::string sep = at.empty() ? "" : ", ";
        mean += sep + growth_text(mb.get<double>(), mo.get<double>(), per);
        worst += sep + growth_text(*wb, *wo, per);
        amean += sep + growth_text(xb.get<double>(), xo.get<double>(), per);
        aworst += sep + growth_text(yb.get<double>(), yo.get<double>(), per);
        at += sep + shortest(a);
      }
      if (at.empty()) continue;
      const std::string what =
          change == ArrayChange::kFailed
              ? "With the " + other.label + " against the " + base.label + " (a CMG failed), the minimum time grows"
              : "From the " + base.label + " to the " + other.label +
                    ", the minimum time changes per extra CMG (geometric mean over " + std::to_string(per) + ")";
      out.push_back(what + " at " + at + " deg: optimal mean " + mean + ", optimal worst " + worst +
                    "; approximate mean " + amean + ", approximate worst " + aworst + ".");
    }
  return out;
}

void add_compared_figures(const ReportRequest& q, const ReportRuns& runs, const std::vector<ComparedArray>& arrays,
                          const std::string& names, ReportSection& s) {
  s.figures.push_back({"compare-envelope",
                       "Momentum envelopes: " + names,
                       "axes in hw, one array to a column",
                       "figures/compare_envelope.png",
                       {},
                       {}});
  s.figures.push_back({"compare-singular",
                       "Singular surfaces: " + names,
                       "The roof's external parts blue and internal orange (Fig. 2); another array's elliptic states "
                       "orange and hyperbolic blue (translucent).",
                       "figures/compare_singular.png",
                       {},
                       {}});
  for (double a : q.maps_scenario.map.angles_deg) {
    const ColorRange r = compared_range(runs, arrays, a);
    s.figures.push_back({"compare-timemaps-" + shortest(a),
                         "Approximate (top) and optimal (bottom) minimum time, phi_f = " + shortest(a) + " deg",
                         "One colour range over every panel, " + fixed_text(r.lo, 3) + " to " + fixed_text(r.hi, 3) +
                             " s; each surface interpolated through its array's " + q.preset.optimal_grid + " solves.",
                         "figures/compare_timemaps_" + shortest(a) + "deg.png",
                         {},
                         {}});
  }
}

}  // namespace

ReportSection comparison_section(const ReportRequest& q, const ReportRuns& runs, const ReportNumbers& n) {
  const std::vector<ComparedArray> arrays = compared_arrays(q);
  std::string names;
  for (size_t i = 0; i < arrays.size(); ++i)
    names += (i == 0 ? "" : i + 1 == arrays.size() ? " and the " : ", the ") + arrays[i].label;
  ReportSection s{"arrays", "CMG arrays side by side", {}, {}, {}};
  s.paragraphs.push_back("The " + names + " under the maps' spacecraft, each with its own maps on the " +
                         "report's grids and options: approximate on " + q.preset.approx_grid +
                         ", optimal (free final gimbals) on " + q.preset.optimal_grid + ". " +
                         theta0_sentence(q, arrays));
  s.tables.push_back(compared_radii_table(n));
  std::string against;
  s.tables.push_back(compared_table3(q, n, against));
  if (!against.empty())
    s.paragraphs.push_back("Optimal mean time against the " + arrays[0].label + "'s (+: slower): " + against + ".");
  for (const std::string& g : growth_sentences(q, runs, arrays)) s.paragraphs.push_back(g);
  add_compared_figures(q, runs, arrays, names, s);
  return s;
}

std::filesystem::path model_viewer_script(const std::optional<std::string>& override) {
  if (override) return std::filesystem::exists(*override) ? std::filesystem::path(*override) : std::filesystem::path();
  const std::filesystem::path p = std::filesystem::path(CMGATLAS_SOURCE_DIR) /
                                  "tools/js/node_modules/@google/model-viewer/dist/model-viewer-umd.min.js";
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}

}  // namespace cmgatlas::atlas
