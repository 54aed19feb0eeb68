#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <iterator>
#include <map>
#include <sstream>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/report_folder.h"
#include "atlas/report_metrics.h"
#include "atlas/stage_runner.h"
#include "cmg/input_error.h"
#include "reports/report_model.h"

#ifndef CMGATLAS_SOURCE_DIR
#define CMGATLAS_SOURCE_DIR "."
#endif
#ifndef CMGATLAS_GIT_COMMIT
#define CMGATLAS_GIT_COMMIT "unknown"
#endif
#ifndef CMGATLAS_LIBRARY_VERSIONS
#define CMGATLAS_LIBRARY_VERSIONS "unknown"
#endif

namespace cmgatlas::app {
namespace {

using reports::ReportFigure;
using reports::ReportModel;
using reports::ReportSection;
using reports::ReportTable;

struct Preset {
  std::string approx_grid, optimal_grid;
  int starts = 3, nodes = 32, mesh_level = 5;
  std::string figure_size = "1600x1200", figure_dpi = "200";
};

Preset preset_named(const std::string& name) {
  if (name == "paper") return {"latlong:10", "latlong:20", 3, 32, 5, "1600x1200", "200"};
  if (name == "quick") return {"latlong:30", "latlong:90", 1, 24, 3, "640x480", "100"};
  if (name == "full") return {"latlong:5", "latlong:10", 3, 32, 6, "2400x1800", "300"};
  throw InputError("--preset = " + name + ": must be paper, quick or full");
}

std::string fixed(double v, int decimals) {
  std::ostringstream o;
  o << std::fixed << std::setprecision(decimals) << v;
  return o.str();
}

std::string base64_of_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) return "";
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  for (size_t i = 0; i < bytes.size(); i += 3) {
    const unsigned b0 = static_cast<unsigned char>(bytes[i]);
    const unsigned b1 = i + 1 < bytes.size() ? static_cast<unsigned char>(bytes[i + 1]) : 0u;
    const unsigned b2 = i + 2 < bytes.size() ? static_cast<unsigned char>(bytes[i + 2]) : 0u;
    const unsigned v = (b0 << 16) | (b1 << 8) | b2;
    out += k[(v >> 18) & 63];
    out += k[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    out += i + 2 < bytes.size() ? k[v & 63] : '=';
  }
  return out;
}

// The model-viewer script (npm @google/model-viewer, installed by scripts/setup.sh), or "" when it is missing.
std::filesystem::path model_viewer_script() {
  if (const char* env = std::getenv("CMGATLAS_MODEL_VIEWER_JS")) return env;
  const std::filesystem::path p = std::filesystem::path(CMGATLAS_SOURCE_DIR) /
                                  "tools/js/node_modules/@google/model-viewer/dist/model-viewer-umd.min.js";
  return std::filesystem::exists(p) ? p : std::filesystem::path();
}

std::string num_or_dash(const nlohmann::json& j, int decimals) {
  return j.is_number() ? fixed(j.get<double>(), decimals) : "-";
}

nlohmann::json read_json(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) return nullptr;
  return nlohmann::json::parse(in, nullptr, false);
}

// The report's date: SOURCE_DATE_EPOCH when set (reproducible builds), else now.
std::time_t report_time() {
  const char* sde = std::getenv("SOURCE_DATE_EPOCH");
  if (!sde) return std::time(nullptr);
  const std::string v = sde;
  if (v.empty() || v.size() > 12 || v.find_first_not_of("0123456789") != std::string::npos)
    throw InputError("SOURCE_DATE_EPOCH = \"" + v +
                     "\": must be a whole number of seconds since 1970 (at most 12 digits)");
  return static_cast<std::time_t>(std::stoll(v));
}

}  // namespace

int report_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas report", "The whole paper reproduction as one self-contained HTML folder");
  options.add_options()("preset", "paper (default) | quick | full",
                        cxxopts::value<std::string>()->default_value("paper"))(
      "out", "output folder", cxxopts::value<std::string>()->default_value("out/report"))(
      "config", "scenario TOML (default: built-in Table 2; the simulation uses Table 5)",
      cxxopts::value<std::string>())("jobs", "worker processes for the optimal solves",
                                     cxxopts::value<int>()->default_value("2"))(
      "baseline", "an earlier report folder: list every number that moved beyond its tolerance, exit 1 if any did",
      cxxopts::value<std::string>())("quiet", "no progress output")("h,help", "this help");
  const auto r = parse_options(options, "cmgatlas report", args);
  if (r.count("help")) return out << options.help(), 0;
  const std::string preset_name = r["preset"].as<std::string>();
  const Preset p = preset_named(preset_name);
  const int jobs = r["jobs"].as<int>();
  if (jobs < 1 || jobs > 256) throw InputError("--jobs = " + std::to_string(jobs) + ": must be in [1, 256]");
  const std::optional<std::string> config =
      r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt;
  const Scenario scenario = load_scenario(config);
  const bool quiet = r.count("quiet") > 0;
  std::optional<std::map<std::string, Metric>> baseline;
  if (r.count("baseline")) baseline = read_report_metrics(r["baseline"].as<std::string>(), "--baseline");
  const std::time_t now = report_time();

  // Everything is written to a temporary folder and swapped into place only when complete.
  ReportFolder folder(r["out"].as<std::string>());
  const std::filesystem::path final_dir = folder.final_dir();
  const std::filesystem::path dir = folder.dir();
  for (const char* sub : {"data", "figures", "meshes", "tables"}) std::filesystem::create_directories(dir / sub);
  const auto t_start = std::chrono::steady_clock::now();
  ReportModel model;
  std::vector<std::string> cfg = config ? std::vector<std::string>{"--config", *config} : std::vector<std::string>{};
  auto with_cfg = [&](std::vector<std::string> a) {
    a.insert(a.end(), cfg.begin(), cfg.end());
    return a;
  };
  // One pipeline stage: a cmgatlas command in a child process. A failing or crashing stage is recorded and shown, the
  // stages that need it are skipped, and the report goes on.
  StageRunner runner(quiet);
  using Command = std::function<int(const std::vector<std::string>&, std::ostream&)>;
  auto stage = [&](const std::string& name, const Command& cmd, const std::vector<std::string>& a,
                   const std::vector<std::string>& needs = {}, std::string* captured = nullptr) {
    return runner.run(
        name, [&](std::ostream& o) { return cmd(a, o); }, needs, captured);
  };
  const std::string kApprox = "approximate map", kFree = "optimal map (final gimbals free)",
                    kInitial = "optimal map (final gimbals initial)";
  const std::string d = dir.string();
  // The long stages show their own progress (a bar on a terminal, plain lines otherwise) unless --quiet.
  auto maybe_quiet = [&](std::vector<std::string> a) {
    if (quiet) a.push_back("--quiet");
    return a;
  };
  stage(kApprox, map_command,
        with_cfg(maybe_quiet({"--grid", p.approx_grid, "--no-attitude", "--out", d + "/data/map_approx"})));
  for (const char* fg : {"free", "initial"})
    stage(std::string(fg) == "free" ? kFree : kInitial, map_command,
          with_cfg(maybe_quiet({"--grid", p.optimal_grid, "--optimal", "--final-gimbals", fg, "--starts",
                                std::to_string(p.starts), "--nodes", std::to_string(p.nodes), "--jobs",
                                std::to_string(jobs), "--no-attitude", "--out", d + "/data/map_optimal_" + fg})));
  stage("meshes", mesh_command,
        with_cfg({"all", "--map", d + "/data/map_optimal_free", "--resolution", std::to_string(p.mesh_level), "--out",
                  d + "/meshes"}),
        {kFree});
  const std::vector<std::string> fig = {"--size", p.figure_size, "--dpi", p.figure_dpi};
  auto render_args = [&](std::vector<std::string> a) {
    a.insert(a.end(), fig.begin(), fig.end());
    return with_cfg(a);
  };
  std::string envelope_json;
  stage("figure: envelope", render_command,
        render_args(
            {"envelope", "--json", "--resolution", std::to_string(p.mesh_level), "--out", d + "/figures/envelope.png"}),
        {}, &envelope_json);
  std::string gl_renderer = "unknown (the envelope figure failed)";
  if (const nlohmann::json j = nlohmann::json::parse(envelope_json, nullptr, false);
      j.is_object() && j.contains("gl_renderer"))
    gl_renderer = j["gl_renderer"].get<std::string>();
  stage("figure: singular surfaces", render_command,
        render_args({"singular", "--resolution", std::to_string(p.mesh_level), "--out", d + "/figures/singular.png"}));
  const std::vector<double>& angles = scenario.map.angles_deg;
  for (double a : angles) {
    const std::string as = shortest(a);
    for (const char* kind : {"approx", "optimal", "ratio"})
      stage("figure: time map " + std::string(kind) + " " + as + " deg", render_command,
            render_args({"timemap", "--map", d + "/data/map_optimal_free", "--angle-deg", as, "--kind", kind, "--out",
                         d + "/figures/timemap_" + kind + "_" + as + "deg.png"}),
            {kFree});
    for (const char* kind : {"optimal", "ratio"})  // the other formulation: free path, gimbals back to theta0
      stage("figure: time map " + std::string(kind) + " (initial) " + as + " deg", render_command,
            render_args({"timemap", "--map", d + "/data/map_optimal_initial", "--angle-deg", as, "--kind", kind,
                         "--out", d + "/figures/timemap_" + kind + "_initial_" + as + "deg.png"}),
            {kInitial});
    stage("plot: heat map " + as + " deg", plot_command,
          with_cfg({"heatmap", "--map", d + "/data/map_approx", "--angle-deg", as, "--out",
                    d + "/figures/heatmap_approx_" + as + "deg.png"}),
          {kApprox});
    stage("plot: ratio heat map " + as + " deg", plot_command,
          with_cfg({"heatmap", "--map", d + "/data/map_optimal_free", "--angle-deg", as, "--kind", "ratio", "--out",
                    d + "/figures/heatmap_ratio_" + as + "deg.png"}),
          {kFree});
  }
  stage("trajectory modification", modify_command, {"--out", d + "/data/modify"});
  stage("plot: Fig. 9", plot_command, {"fig9", "--dir", d + "/data/modify", "--out", d + "/figures/fig9.png"},
        {"trajectory modification"});
  stage("control simulation", simulate_command, {"--out", d + "/data/simulate"});
  for (const char* panel : {"error", "det", "rates", "omega"})
    stage(std::string("plot: Fig. 10 ") + panel, plot_command,
          {"fig10", "--panel", panel, "--dir", d + "/data/simulate", "--out", d + "/figures/fig10_" + panel + ".png"},
          {"control simulation"});
  for (const std::string& f : runner.failure_messages()) model.failures.push_back(f);

  // The model, from the stages' own outputs.
  model.title = "cmgatlas: time-optimal maneuvers of a roof-array CMG spacecraft (preset " + preset_name + ")";
  ReportSection params{"parameters", "Parameters (Tables 2 and 5)", {}, {}, {}};
  {
    const Scenario t5 = builtin_scenario("table5");
    auto row = [](const std::string& name, const SpacecraftConfig& c, const std::string& extra) {
      return std::vector<std::string>{
          name,
          "diag[" + shortest(c.J_kgm2(0, 0)) + " " + shortest(c.J_kgm2(1, 1)) + " " + shortest(c.J_kgm2(2, 2)) + "]",
          shortest(c.hw_Nms),
          shortest(c.gimbal_rate_max_rad_s),
          shortest(c.gimbal_accel_max_rad_s2),
          "[" + shortest(c.theta0_deg[0]) + ", " + shortest(c.theta0_deg[1]) + ", " + shortest(c.theta0_deg[2]) + ", " +
              shortest(c.theta0_deg[3]) + "]",
          extra};
    };
    params.tables.push_back(
        {"parameters",
         "Spacecraft parameters",
         "Table 5 adds J_r = J + Eq. 58 for the simulated plant.",
         {"scenario", "J [kg m^2]", "hw [Nms]", "rate max [rad/s]", "accel max [rad/s^2]", "theta0 [deg]", "control"},
         {row("Table 2 (maps)", scenario.spacecraft, "-"),
          row("Table 5 (simulation)", t5.spacecraft,
              "kp " + shortest(t5.control.kp_Nm) + ", kd " + shortest(t5.control.kd_Nms_rad) + ", epsilon " +
                  shortest(t5.control.epsilon))}});
  }
  model.sections.push_back(params);
  ReportSection fig2{"envelope", "Envelope and singular surfaces (Fig. 2)", {}, {}, {}};
  fig2.figures.push_back(
      {"fig-envelope",
       "Momentum envelope (Table 1)",
       "axes in hw",
       "figures/envelope.png",
       {},
       {"meshes/envelope.glb", "meshes/envelope.ply", "meshes/envelope.obj", "meshes/envelope.stl"}});
  fig2.figures.push_back({"fig-singular",
                          "Singular surfaces: external (the envelope) blue, internal orange",
                          "axes in hw",
                          "figures/singular.png",
                          {},
                          {"meshes/singular.glb", "meshes/singular.ply", "meshes/singular.obj"}});
  // Interactive views: model-viewer bundled into the folder, each GLB inlined as a data URI (works from file://).
  const std::filesystem::path mv = model_viewer_script();
  if (!mv.empty() && std::filesystem::exists(mv)) {
    std::filesystem::create_directories(dir / "assets");
    std::filesystem::copy_file(mv, dir / "assets/model-viewer-umd.min.js",
                               std::filesystem::copy_options::overwrite_existing);
    model.model_viewer_script = "assets/model-viewer-umd.min.js";
    fig2.figures[0].interactive_glb_base64 = base64_of_file(dir / "meshes/envelope.glb");
    fig2.figures[1].interactive_glb_base64 = base64_of_file(dir / "meshes/singular.glb");
  } else {
    model.failures.push_back(
        "interactive views: the model-viewer script is missing (scripts/setup.sh installs it into tools/js)");
  }
  model.sections.push_back(fig2);

  const nlohmann::json approx = read_json(dir / "data/map_approx/summary.json");
  const nlohmann::json opt_free = read_json(dir / "data/map_optimal_free/summary.json");
  const nlohmann::json opt_init = read_json(dir / "data/map_optimal_initial/summary.json");
  ReportSection maps{"timemaps", "Minimum time over all rotation axes (Figs. 6-7)", {}, {}, {}};
  for (double a : angles) {
    const std::string as = shortest(a);
    maps.figures.push_back({"fig-approx-" + as,
                            "Approximate minimum time, phi_f = " + as + " deg",
                            "",
                            "figures/timemap_approx_" + as + "deg.png",
                            {"data/map_optimal_free/map.csv"},
                            {"meshes/timemap_approx_" + as + "deg.glb", "meshes/timemap_approx_" + as + "deg.ply"}});
    maps.figures.push_back({"fig-optimal-" + as,
                            "Optimal (free/free) minimum time, phi_f = " + as + " deg",
                            "same colour range",
                            "figures/timemap_optimal_" + as + "deg.png",
                            {"data/map_optimal_free/map.csv"},
                            {"meshes/timemap_optimal_" + as + "deg.glb", "meshes/timemap_optimal_" + as + "deg.ply"}});
    maps.figures.push_back({"fig-ratio-" + as,
                            "Optimal / approximate, phi_f = " + as + " deg",
                            "",
                            "figures/timemap_ratio_" + as + "deg.png",
                            {"data/map_optimal_free/map.csv"},
                            {"meshes/timemap_ratio_" + as + "deg.glb"}});
    maps.figures.push_back({"fig-optimal-initial-" + as,
                            "Optimal with the gimbals back to theta0, phi_f = " + as + " deg",
                            "",
                            "figures/timemap_optimal_initial_" + as + "deg.png",
                            {"data/map_optimal_initial/map.csv"},
                            {}});
    maps.figures.push_back({"fig-ratio-initial-" + as,
                            "Ratio with the gimbals back to theta0, phi_f = " + as + " deg",
                            "",
                            "figures/timemap_ratio_initial_" + as + "deg.png",
                            {"data/map_optimal_initial/map.csv"},
                            {}});
    maps.figures.push_back({"fig-heat-" + as,
                            "Approximate T, latitude-longitude, phi_f = " + as + " deg",
                            p.approx_grid,
                            "figures/heatmap_approx_" + as + "deg.png",
                            {"data/map_approx/map.csv"},
                            {}});
    maps.figures.push_back({"fig-heatratio-" + as,
                            "Ratio, latitude-longitude, phi_f = " + as + " deg",
                            p.optimal_grid,
                            "figures/heatmap_ratio_" + as + "deg.png",
                            {"data/map_optimal_free/map.csv"},
                            {}});
  }
  model.sections.push_back(maps);

  ReportSection t3{"table3", "Table 3 and Table 4 beside the paper", {}, {}, {}};
  ReportTable table3{"table3",
                     "Table 3: approximate and optimal maneuver time, ours | paper",
                     "Approximate means: grid means over " + p.approx_grid +
                         " cells. Optimal columns: " + p.optimal_grid +
                         " cells, each solve verified (final error <= 0.01 deg, bound violation <= 1e-6).",
                     {"phi_f [deg]", "approx mean [s]", "paper", "free/free ratio mean", "max", "min",
                      "free/initial ratio mean", "max", "min", "paper ratio mean", "max", "min"},
                     {}};
  ReportTable table4{
      "table4",
      "Table 4: mean computation time per direction, ours | paper (i7-6700)",
      "Ours on this machine: approximate single estimate, optimal wall time per direction in a worker process.",
      {"phi_f [deg]", "approximate [s]", "paper [s]", "optimal [s]", "paper [s]"},
      {}};
  double lo_gap = 1e9, hi_gap = -1e9;
  for (size_t i = 0; i < angles.size(); ++i) {
    const std::string as = shortest(angles[i]);
    auto angle_row = [&](const nlohmann::json& s) -> nlohmann::json {
      if (!s.is_object()) return nullptr;
      for (const auto& a : s["angles"])
        if (a["angle_deg"].get<double>() == angles[i]) return a;
      return nullptr;
    };
    const nlohmann::json ap = angle_row(approx), fr = angle_row(opt_free), in = angle_row(opt_init);
    const nlohmann::json of = fr.is_object() ? fr["optimal"] : nlohmann::json(nullptr),
                         oi = in.is_object() ? in["optimal"] : nlohmann::json(nullptr);
    const nlohmann::json paper = of.is_object() ? of["paper"] : nlohmann::json(nullptr);
    auto g = [](const nlohmann::json& j, const char* k) {
      return j.is_object() && j.contains(k) ? j[k] : nlohmann::json(nullptr);
    };
    table3.rows.push_back({as, num_or_dash(g(ap, "mean_T_s"), 3), num_or_dash(g(ap, "paper_mean_T_s"), 2),
                           num_or_dash(g(of, "ratio_mean"), 3), num_or_dash(g(of, "ratio_max"), 3),
                           num_or_dash(g(of, "ratio_min"), 3), num_or_dash(g(oi, "ratio_mean"), 3),
                           num_or_dash(g(oi, "ratio_max"), 3), num_or_dash(g(oi, "ratio_min"), 3),
                           num_or_dash(g(paper, "ratio_mean"), 2), num_or_dash(g(paper, "ratio_max"), 2),
                           num_or_dash(g(paper, "ratio_min"), 2)});
    const nlohmann::json t4 = g(of, "paper_table4");
    table4.rows.push_back({as, num_or_dash(g(of, "approx_mean_wall_time_per_direction_s"), 6),
                           num_or_dash(g(t4, "approx_s"), 5), num_or_dash(g(of, "mean_wall_time_per_direction_s"), 3),
                           num_or_dash(g(t4, "optimal_s"), 2)});
    if (g(of, "ratio_mean").is_number()) {
      const double gap = 100.0 * (1.0 - of["ratio_mean"].get<double>());
      lo_gap = std::min(lo_gap, gap), hi_gap = std::max(hi_gap, gap);
    }
    for (const nlohmann::json* o : {&of, &oi})
      if (o->is_object() && (*o)["failed"].get<int>() > 0)
        model.failures.push_back("optimal map at " + as + " deg (" + (*o)["final_gimbals"].get<std::string>() +
                                 " final gimbals): " + std::to_string((*o)["failed"].get<int>()) +
                                 " solves failed verification");
  }
  if (hi_gap >= lo_gap)
    t3.paragraphs.push_back(
        "The true (free/free) minimum time lies " + fixed(lo_gap, 1) + "-" + fixed(hi_gap, 1) +
        "% below the approximate estimate on average over the rotation axes; the paper's ratios (1.01 / 1.01 / "
        "0.97 / 0.97) are closest to the free-path problem with the gimbals returning to theta0.");
  t3.tables = {table3, table4};
  model.sections.push_back(t3);

  // The numbers a nightly run compares, each with its tolerance (absolute, or relative for times).
  std::map<std::string, Metric> metrics;
  for (double a : angles) {
    const std::string as = shortest(a) + "deg";
    for (const auto& [label, summary] : {std::pair<std::string, const nlohmann::json*>{"approx", &approx},
                                         {"free", &opt_free},
                                         {"initial", &opt_init}}) {
      if (!summary->is_object()) continue;
      for (const auto& row : (*summary)["angles"]) {
        if (row["angle_deg"].get<double>() != a) continue;
        if (label == "approx") {
          if (row["mean_T_s"].is_number())
            metrics["table3.approx.mean_T_s." + as] = {row["mean_T_s"].get<double>(), 1e-6, true};
          continue;
        }
        const auto& o = row["optimal"];
        for (const char* k : {"ratio_mean", "ratio_max", "ratio_min"})
          if (o[k].is_number()) metrics["table3." + label + "." + k + "." + as] = {o[k].get<double>(), 0.01, false};
        metrics["table3." + label + ".failed." + as] = {static_cast<double>(o["failed"].get<int>()), 0.0, false};
        if (o["mean_wall_time_per_direction_s"].is_number())
          metrics["table4." + label + ".optimal_s." + as] = {o["mean_wall_time_per_direction_s"].get<double>(), 3.0,
                                                             true};  // 4x slower
      }
    }
  }
  if (const nlohmann::json m = read_json(dir / "data/modify/modify.json"); m.is_object())
    metrics["modify.final_attitude_error_deg"] = {m["final_attitude_error_deg"].get<double>(), 0.001, false};
  if (const nlohmann::json sim = read_json(dir / "data/simulate/simulation.json"); sim.is_object())
    metrics["control.final_attitude_error_deg"] = {sim["final_attitude_error_deg"].get<double>(), 0.002, false};
  metrics["report.failures"] = {static_cast<double>(model.failures.size()), 0.0, false};
  std::vector<std::string> regressions;
  if (baseline) {
    ReportSection cmp{"baseline", "Comparison with the baseline", {}, {}, {}};
    ReportTable moved{"baseline",
                      "Numbers beyond their tolerance against " + r["baseline"].as<std::string>(),
                      "Tolerances: absolute, or relative where marked; a metric missing now counts as a regression.",
                      {"metric", "now", "baseline", "tolerance"},
                      {}};
    for (const auto& [k, b] : *baseline) {
      const double bv = b.value;
      const auto it = metrics.find(k);
      if (it == metrics.end()) {
        regressions.push_back(k + ": missing in this run (baseline " + shortest(bv) + ")");
        moved.rows.push_back({k, "missing", shortest(bv), "-"});
        continue;
      }
      const Metric& m = it->second;
      const double allowed = m.relative ? m.tolerance * std::abs(bv) : m.tolerance;
      if (std::abs(m.value - bv) > allowed) {
        regressions.push_back(k + " = " + shortest(m.value) + ", baseline " + shortest(bv) + " (tolerance " +
                              shortest(m.tolerance) + (m.relative ? " relative)" : ")"));
        moved.rows.push_back({k, shortest(m.value), shortest(bv), shortest(m.tolerance) + (m.relative ? " rel" : "")});
      }
    }
    cmp.paragraphs.push_back(regressions.empty()
                                 ? "Every number is within its tolerance of the baseline."
                                 : std::to_string(regressions.size()) + " numbers moved beyond their tolerance.");
    cmp.tables.push_back(moved);
    model.sections.push_back(cmp);
  }

  ReportSection traj{"trajectories", "Approximate and modified trajectories (Fig. 9)", {}, {}, {}};
  if (const nlohmann::json m = read_json(dir / "data/modify/modify.json"); m.is_object())
    traj.paragraphs.push_back("Table 5 maneuver (30 deg about z): the approximate trajectory misses the target by " +
                              fixed(m["approx_final_attitude_error_deg"].get<double>(), 3) +
                              " deg; the modified one by " + fixed(m["final_attitude_error_deg"].get<double>(), 6) +
                              " deg (verified), T " + m["T_case"].get<std::string>() + " at " +
                              fixed(m["T_s"].get<double>(), 3) + " s.");
  traj.figures.push_back({"fig9",
                          "Gimbal rates, approximate (dashed) and modified",
                          "",
                          "figures/fig9.png",
                          {"data/modify/approximate.csv", "data/modify/modified.csv"},
                          {}});
  model.sections.push_back(traj);
  ReportSection ctl{"control", "Attitude control simulation (Fig. 10)", {}, {}, {}};
  if (const nlohmann::json s = read_json(dir / "data/simulate/simulation.json"); s.is_object())
    ctl.paragraphs.push_back(
        "Tracking the modified reference with J_r of Eq. 58 (epsilon " + shortest(s["epsilon"].get<double>()) +
        "): final attitude error " + fixed(s["final_attitude_error_deg"].get<double>(), 4) + " deg, " +
        "maximum tracking error " + fixed(s["max_tracking_error_deg"].get<double>(), 3) + " deg, minimum det(AAT) " +
        fixed(s["min_det_AAT"].get<double>(), 5) + " at t = " + fixed(s["t_min_det_s"].get<double>(), 3) + " s.");
  for (const char* panel : {"rates", "omega", "error", "det"})
    ctl.figures.push_back({std::string("fig10-") + panel,
                           std::string("Fig. 10 panel: ") + panel,
                           "",
                           std::string("figures/fig10_") + panel + ".png",
                           {"data/simulate/simulation.csv"},
                           {}});
  model.sections.push_back(ctl);

  // Metadata; the date honours SOURCE_DATE_EPOCH.
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  model.metadata = {
      {"cmgatlas version", "0.1.0"}, {"git commit", CMGATLAS_GIT_COMMIT},      {"date", date},
      {"preset", preset_name},       {"libraries", CMGATLAS_LIBRARY_VERSIONS}, {"GL_RENDERER", gl_renderer},
      {"CPU", cpu_model()},          {"total wall time [s]", fixed(total, 1)}};
  if (const nlohmann::json f = read_json(dir / "data/map_approx/summary.json"); f.is_object())
    model.metadata.push_back({"approximate grid", p.approx_grid});
  for (const StageRecord& st : runner.records())
    model.metadata.push_back({"stage: " + st.name + " [s]", st.skipped ? "skipped" : fixed(st.wall_time_s, 2)});
  model.metadata.push_back({"config (resolved)", scenario_to_toml(scenario)});

  for (const ReportSection& s : model.sections)
    for (const ReportTable& t : s.tables) {
      write_file_atomically((dir / "tables" / (t.id + ".csv")).string(), reports::table_csv(t));
      write_file_atomically((dir / "tables" / (t.id + ".tex")).string(), reports::table_latex(t));
    }
  write_file_atomically((dir / "index.html").string(), reports::report_html(model));
  write_file_atomically((dir / "report.json").string(), report_metrics_json(preset_name, metrics).dump(2) + "\n");
  folder.commit();
  out << "wrote " << (final_dir / "index.html").string() << " (" << model.failures.size() << " failures) in "
      << fixed(total, 1) << " s\n";
  for (const std::string& f : runner.failure_messages()) out << "failed: " << f << "\n";
  for (const std::string& g : regressions) out << "regression: " << g << "\n";
  // Exit codes: 3 a stage failed, 1 a number moved beyond its tolerance, 0 otherwise (2, bad input, comes from main).
  if (runner.failed_count() > 0) {
    std::fprintf(stderr, "cmgatlas: report: %d stages failed (listed above and in %s)\n", runner.failed_count(),
                 (final_dir / "index.html").c_str());
    return 3;
  }
  if (!regressions.empty())
    return failure_status("report: " + std::to_string(regressions.size()) + " numbers moved beyond their tolerance");
  return 0;
}

}  // namespace cmgatlas::app
