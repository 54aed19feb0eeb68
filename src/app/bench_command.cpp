#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <numbers>
#include <thread>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/maps.h"
#include "atlas/stages.h"
#include "errors/input_error.h"
#include "maneuver/approximate.h"
#include "maneuver/maneuver_map.h"
#include "mesh/surface_meshes.h"
#include "optimal/time_optimal.h"
#include "render/figure.h"

namespace cmgatlas::app {
namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

std::string key(double angle_deg) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", angle_deg);
  return b;
}

struct AngleTiming {
  double fast_ms = 0.0, base_ms = 0.0, max_rel = 0.0;
};

// One angle: the planner over every direction, repeated for at least `min_time` s, then the straightforward
// implementation once over the same directions (the same-run baseline and the accuracy check).
AngleTiming time_angle(const Spacecraft& sc, const ManeuverPlanner& planner, const DirectionSet& set, double angle_deg,
                       double min_time) {
  const size_t n = set.directions.size();
  const double angle = angle_deg * std::numbers::pi / 180.0;
  std::vector<double> T_fast(n);
  size_t calls = 0;
  const double t0 = now_s();
  double elapsed = 0.0;
  do {
    for (size_t d = 0; d < n; ++d) T_fast[d] = planner.estimate(set.directions[d], angle).T_s;
    calls += n;
    elapsed = now_s() - t0;
  } while (elapsed < min_time);
  AngleTiming t;
  t.fast_ms = 1e3 * elapsed / static_cast<double>(calls);
  const double b0 = now_s();
  for (size_t d = 0; d < n; ++d) {
    const double T_ref = approximate_minimum_time_reference(sc, set.directions[d], angle).T_s;
    if (T_ref > 0.0) t.max_rel = std::max(t.max_rel, std::abs(T_fast[d] - T_ref) / T_ref);
  }
  t.base_ms = 1e3 * (now_s() - b0) / static_cast<double>(n);
  return t;
}

void print_bench_approx(const nlohmann::json& j, const std::vector<double>& angles, std::ostream& out) {
  char line[200];
  out << "bench approx: paper mode, grid " << j["grid"].get<std::string>() << " (" << j["directions"]
      << " directions), CPU " << cpu_model() << "\n";
  std::snprintf(line, sizeof line, "%9s %12s %12s %10s %14s %10s %12s\n", "φ_f", "ours [ms]", "paper [ms]", "vs paper",
                "baseline [ms]", "vs base", "max rel dT");
  out << line;
  for (double angle_deg : angles) {
    const std::string k = key(angle_deg);
    const auto& paper = j["paper_ms_per_direction"][k];
    const auto& speedup = j["speedup_vs_paper"][k];
    std::snprintf(line, sizeof line, "%8s %12.5f %12s %9.0fx %14.4f %9.1fx %12.2e\n", k.c_str(),
                  j["single_thread_ms_per_direction"][k].get<double>(),
                  paper.is_null() ? "-" : shortest(paper.get<double>()).c_str(),  // as published
                  speedup.is_null() ? 0.0 : speedup.get<double>(), j["baseline_ms_per_direction"][k].get<double>(),
                  j["speedup_vs_baseline"][k].get<double>(), j["max_rel_diff_vs_baseline"][k].get<double>());
    out << line;
  }
  out << "map throughput: " << static_cast<long>(j["map_directions_per_s"].get<double>()) << " directions/s with "
      << count_text(j["threads"].get<int>(), "thread") << "\n"
      << "(paper: Table 4 on an i7-6700; baseline: the straightforward implementation timed in this run)\n";
}

int bench_approx(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas bench approx",
                           "Speed of the approximate method (paper mode) against the paper's Table 4 and a same-run "
                           "straightforward baseline");
  options.add_options()("grid", "direction set", cxxopts::value<std::string>()->default_value("latlong:10"))(
      "angles-deg", "angles", cxxopts::value<std::string>()->default_value("5,10,30,60"))(
      "threads", "threads for the map throughput, 0 for all cores (default: all cores)", cxxopts::value<int>())(
      "min-time-s", "least time spent timing each angle", cxxopts::value<double>()->default_value("0.5"))(
      "json", "print JSON")("h,help", "this help");
  const auto r = parse_options(options, "cmgatlas bench approx", args);
  if (r.count("help")) return out << options.help(), 0;
  const DirectionSet set = make_direction_set(r["grid"].as<std::string>(), "--grid");
  const std::vector<double> angles = parse_number_list(r["angles-deg"].as<std::string>(), "--angles-deg");
  for (double a : angles) validate_angle_deg(a, "--angles-deg");
  const double min_time = r["min-time-s"].as<double>();
  if (!(min_time > 0.0 && min_time < 600.0)) throw InputError("--min-time-s: must be in (0, 600)");

  const Scenario s = builtin_scenario("table2");
  const Spacecraft sc = to_spacecraft(s.spacecraft);
  const ManeuverPlanner planner(sc, ApproximateOptions{});
  nlohmann::json single, paper, speedup, baseline, speedup_base, accuracy;
  const size_t n = set.directions.size();
  for (double angle_deg : angles) {
    const AngleTiming t = time_angle(sc, planner, set, angle_deg, min_time);
    const std::string k = key(angle_deg);
    single[k] = t.fast_ms;
    baseline[k] = t.base_ms;
    speedup_base[k] = t.base_ms / t.fast_ms;
    accuracy[k] = t.max_rel;
    if (const auto p = paper_approx_time_s(angle_deg)) {
      paper[k] = *p * 1e3;
      speedup[k] = *p * 1e3 / t.fast_ms;
    } else {
      paper[k] = nullptr;
      speedup[k] = nullptr;
    }
  }

  MapOptions mo;
  mo.threads = r.count("threads") ? r["threads"].as<int>() : 0;  // 0: all cores
  mo.with_attitude_error = false;
  const double m0 = now_s();
  const ManeuverMap map = maneuver_time_map(sc, set, angles, mo);
  const double map_rate = static_cast<double>(map.entries.size()) / (now_s() - m0);

  const nlohmann::json j = {{"grid", set.spec},
                            {"directions", n},
                            {"single_thread_ms_per_direction", single},
                            {"paper_ms_per_direction", paper},
                            {"speedup_vs_paper", speedup},
                            {"baseline_ms_per_direction", baseline},
                            {"speedup_vs_baseline", speedup_base},
                            {"max_rel_diff_vs_baseline", accuracy},
                            {"threads", map.threads},
                            {"map_directions_per_s", map_rate},
                            {"cpu", cpu_model()}};
  if (r.count("json"))
    out << j.dump(2) << "\n";
  else
    print_bench_approx(j, angles, out);
  return 0;
}

// Median and p90 of a sample.
std::pair<double, double> median_p90(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  auto q = [&](double f) { return v[std::min(v.size() - 1, static_cast<size_t>(f * (v.size() - 1) + 0.5))]; };
  return {q(0.5), q(0.9)};
}

// One angle of the optimal benchmark: the solves' median and p90 wall time, and the limited-memory baseline's.
nlohmann::json optimal_row(const Spacecraft& sc, const DirectionSet& set, double angle_deg, const OptimalOptions& opt,
                           bool with_baseline) {
  std::vector<double> wall, base_wall, ratio;
  int failed = 0, base_failed = 0;
  for (const auto& d : set.directions) {
    const OptimalResult res = solve_time_optimal(sc, d, angle_deg * std::numbers::pi / 180.0, opt);
    wall.push_back(res.wall_time_s);
    if (res.status == OptimalStatus::kOk)
      ratio.push_back(res.ratio);
    else
      ++failed;
    if (with_baseline) {
      OptimalOptions b = opt;
      b.limited_memory_hessian = true;
      const OptimalResult br = solve_time_optimal(sc, d, angle_deg * std::numbers::pi / 180.0, b);
      base_wall.push_back(br.wall_time_s);
      base_failed += br.status != OptimalStatus::kOk;
    }
  }
  const auto [med, p90] = median_p90(wall);
  nlohmann::json row = {{"angle_deg", angle_deg},
                        {"solves", wall.size()},
                        {"failed", failed},
                        {"median_wall_s", med},
                        {"p90_wall_s", p90}};
  if (!ratio.empty()) row["ratio_median"] = median_p90(ratio).first;
  for (const auto& pr : published_values()["table4_computation_time_per_direction_s"]["rows"])
    if (std::abs(pr["angle_deg"].get<double>() - angle_deg) < 1e-9) {
      row["paper_s"] = pr["optimal_s"];
      row["speedup_vs_paper"] = pr["optimal_s"].get<double>() / med;
    }
  if (!base_wall.empty()) {
    const auto [bmed, bp90] = median_p90(base_wall);
    row["baseline_limited_memory_median_wall_s"] = bmed;
    row["baseline_failed"] = base_failed;
    row["speedup_vs_baseline"] = bmed / med;
  }
  return row;
}

void print_bench_optimal(const nlohmann::json& j, std::ostream& out) {
  out << "bench optimal: " << j["directions"].get<std::string>() << ", final gimbals "
      << j["final_gimbals"].get<std::string>() << ", path " << j["path"].get<std::string>() << ", " << j["starts"]
      << " starts, N = " << (j["nodes"].is_string() ? j["nodes"].get<std::string>() : j["nodes"].dump())
      << ", one process, CPU " << cpu_model() << "\n";
  char line[200];
  std::snprintf(line, sizeof line, "%8s %11s %9s %10s %9s %15s %9s %7s\n", "φ_f", "median [s]", "p90 [s]", "paper [s]",
                "vs paper", "L-BFGS med [s]", "vs base", "failed");
  out << line;
  for (const auto& row : j["rows"]) {
    std::snprintf(line, sizeof line, "%7g %11.3f %9.3f %10.2f %8.1fx %15s %9s %7d\n", row["angle_deg"].get<double>(),
                  row["median_wall_s"].get<double>(), row["p90_wall_s"].get<double>(), row.value("paper_s", 0.0),
                  row.value("speedup_vs_paper", 0.0),
                  row.contains("baseline_limited_memory_median_wall_s")
                      ? std::to_string(row["baseline_limited_memory_median_wall_s"].get<double>()).c_str()
                      : "-",
                  row.contains("speedup_vs_baseline")
                      ? (std::to_string(row["speedup_vs_baseline"].get<double>()).substr(0, 5) + "x").c_str()
                      : "-",
                  row["failed"].get<int>());
    out << line;
  }
}

int bench_optimal(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas bench optimal",
                           "Wall time per time-optimal solve (free/free, default multi-start) in this one process, "
                           "against the paper's Table 4 and a same-run limited-memory-Hessian baseline");
  options.add_options()("directions", "fixed direction set",
                        cxxopts::value<std::string>()->default_value("fibonacci:8"))(
      "angles-deg", "angles", cxxopts::value<std::string>()->default_value("5,10,30,60"))(
      "no-baseline", "skip the quasi-Newton baseline")("json", "print JSON")("h,help", "this help");
  add_optimal_options(options);
  const auto r = parse_options(options, "cmgatlas bench optimal", args);
  if (r.count("help")) return out << options.help(), 0;
  const DirectionSet set = make_direction_set(r["directions"].as<std::string>(), "--directions");
  const std::vector<double> angles = parse_number_list(r["angles-deg"].as<std::string>(), "--angles-deg");
  for (double a : angles) validate_angle_deg(a, "--angles-deg");
  const OptimalOptions opt = optimal_options_from(r);
  const Spacecraft sc = to_spacecraft(builtin_scenario("table2").spacecraft);
  nlohmann::json rows = nlohmann::json::array();
  for (double angle_deg : angles) rows.push_back(optimal_row(sc, set, angle_deg, opt, !r.count("no-baseline")));
  const nlohmann::json j = {{"directions", set.spec},
                            {"starts", opt.starts},
                            {"nodes", opt.segments > 0 ? nlohmann::json(opt.segments) : nlohmann::json("auto")},
                            {"final_gimbals", std::string(to_string(opt.final_gimbals))},
                            {"path", std::string(to_string(opt.path))},
                            {"rows", rows},
                            {"cpu", cpu_model()}};
  if (r.count("json"))
    out << j.dump(2) << "\n";
  else
    print_bench_optimal(j, out);
  return 0;
}

// Over 100k triangles: the envelope at level 6 (81 920) and the singular parts at 64 cells per part, with every
// overlay; returns the triangle count.
size_t bench_scene(render::FigureSpec& spec, std::vector<MeshData>& meshes) {
  const double hw = 0.05;
  meshes = singular_meshes(hw, 64);
  meshes.push_back(envelope_mesh(hw, 6));
  size_t triangles = 0;
  for (const MeshData& m : meshes) {
    spec.layers.push_back({&m, m.kind == "envelope" ? 0.3f : 1.0f});
    triangles += m.faces.size();
  }
  spec.position_scale = 1 / hw;
  spec.title = "bench: envelope over the singular surfaces";
  spec.caption = "overlays: title, caption, axes triad, colorbar";
  spec.colorbar = render::ColorbarSpec{Colormap::by_name("viridis"), ColorRange{0.0, 1.0}, "value [-]"};
  spec.axis_labels = {"hx/hw", "hy/hw", "hz/hw"};
  return triangles;
}

int bench_render(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options(
      "cmgatlas bench render",
      "Wall time of a full figure (meshes, overlays, MSAA resolve, read-back, PNG write), against a "
      "same-run baseline without MSAA");
  options.add_options()("size", "WIDTHxHEIGHT", cxxopts::value<std::string>()->default_value("1600x1200"))(
      "repeat", "renders to time (the median is reported)", cxxopts::value<int>()->default_value("5"))(
      "json", "print JSON")("h,help", "this help");
  const auto r = parse_options(options, "cmgatlas bench render", args);
  if (r.count("help")) return out << options.help(), 0;
  const int repeat = r["repeat"].as<int>();
  if (repeat < 1 || repeat > 100) throw InputError("--repeat: must be in [1, 100]");
  const std::string size = r["size"].as<std::string>();
  render::FigureSpec spec;
  try {
    spec.width_px = std::stoi(size.substr(0, size.find('x')));
    spec.height_px = std::stoi(size.substr(size.find('x') + 1));
  } catch (const std::logic_error&) {
    throw InputError("--size = " + size + ": expected WIDTHxHEIGHT");
  }
  std::vector<MeshData> meshes;
  const size_t triangles = bench_scene(spec, meshes);
  render::FigureRenderer renderer;
  const std::string path = (std::filesystem::temp_directory_path() / "cmgatlas_bench_render.png").string();
  auto time_renders = [&](int samples) {
    spec.msaa_samples = samples;
    std::vector<double> t;
    for (int i = 0; i < repeat; ++i) {
      const double t0 = now_s();
      render::write_png(path, renderer.render(spec), spec.dpi);
      t.push_back(now_s() - t0);
    }
    std::filesystem::remove(path);
    return median_p90(t);
  };
  const auto [msaa_med, msaa_p90] = time_renders(4);
  const auto [base_med, base_p90] = time_renders(0);
  const nlohmann::json j = {{"width_px", spec.width_px},
                            {"height_px", spec.height_px},
                            {"triangles", triangles},
                            {"median_s", msaa_med},
                            {"p90_s", msaa_p90},
                            {"no_msaa_median_s", base_med},
                            {"msaa_cost_ratio", msaa_med / base_med},
                            {"gl_renderer", renderer.gl_renderer()},
                            {"cpu", cpu_model()}};
  if (r.count("json")) {
    out << j.dump(2) << "\n";
    return 0;
  }
  out << "bench render: " << spec.width_px << "x" << spec.height_px << ", " << triangles
      << " triangles, overlays, 4x MSAA, "
      << "PNG write; " << renderer.gl_renderer() << ", CPU " << cpu_model() << "\n"
      << "  median " << msaa_med << " s, p90 " << msaa_p90 << " s over " << repeat << " renders (target: under 1 s)\n"
      << "  without MSAA (same run): median " << base_med << " s; MSAA costs " << msaa_med / base_med << "x\n";
  return 0;
}

// One level-L time-map figure of the approximate T, made as `render timemap --kind approx` makes it: the scenario's
// map at the angle (the slice whose range colours the figure), the approximate T computed on the icosphere's
// directions, and the drawing.
struct FigureTiming {
  double map_s = 0.0, surface_s = 0.0, draw_s = 0.0;
  int computed = 0;         // directions whose T was computed (the others interpolated)
  double max_rel_dT = 0.0;  // against the sampled inverse kinematics (another array only)
  size_t checked = 0;
  double total_s() const { return map_s + surface_s + draw_s; }
};

FigureTiming time_timemap_figure(const Scenario& s, double angle_deg, int level, int threads, size_t checks,
                                 render::FigureRenderer& renderer) {
  FigureTiming t;
  atlas::MapRequest q = atlas::map_request(s);
  q.angles_deg = {angle_deg};
  q.with_attitude = false;
  q.threads = threads;
  double t0 = now_s();
  const std::vector<atlas::TimemapSlice> slices = atlas::timemap_slices(atlas::compute_map(q));
  t.map_s = now_s() - t0;
  atlas::SurfaceSampling sampling{level, q, std::make_shared<std::map<double, std::vector<double>>>()};
  t0 = now_s();
  atlas::SurfaceFigure figure =
      atlas::timemap_figure(slices.front(), atlas::TimemapKind::kApprox, Colormap::by_name("viridis"), &sampling);
  t.surface_s = now_s() - t0;
  const std::string path = (std::filesystem::temp_directory_path() / "cmgatlas_bench_timemap.png").string();
  t0 = now_s();
  atlas::draw_surface_figure(renderer, std::move(figure), atlas::figure_style(render::PrintSize{}), path);
  t.draw_s = now_s() - t0;
  std::filesystem::remove(path);
  const std::vector<double>& T = sampling.memo->at(angle_deg);
  for (double v : T) t.computed += std::isfinite(v);
  const Spacecraft sc = to_spacecraft(s.spacecraft, s.array);
  if (!sc.array || checks == 0) return t;
  // The same maneuvers by the search before the exact roots: evenly spaced directions of the icosphere.
  const DirectionSet set = make_direction_set("icosphere:" + std::to_string(level), "--level");
  for (size_t d = 0; d < set.directions.size(); d += std::max<size_t>(1, set.directions.size() / checks)) {
    const ManeuverEstimate e =
        approximate_minimum_time_sampled(sc, set.directions[d], angle_deg * std::numbers::pi / 180.0);
    if (e.status != EstimateStatus::kOk || !std::isfinite(T[d])) continue;
    t.max_rel_dT = std::max(t.max_rel_dT, std::abs(T[d] - e.T_s) / e.T_s);
    ++t.checked;
  }
  return t;
}

// The standard pyramid (β = 54.74°) on the paper's spacecraft: another array than the roof, nothing else changed.
Scenario standard_pyramid() {
  Scenario s = builtin_scenario("table2");
  s.array.kind = "pyramid";
  s.array.skew_deg = 54.74;
  validate(s);
  return s;
}

void print_bench_timemap_figure(const nlohmann::json& j, std::ostream& out) {
  out << "bench timemap-figure: approximate T on icosphere " << j["level"] << " (" << j["directions"]
      << " directions), as `render timemap --kind approx`, " << count_text(j["threads"].get<int>(), "thread")
      << ", CPU " << cpu_model() << "\n";
  char line[200];
  std::snprintf(line, sizeof line, "%8s %-16s %8s %12s %9s %11s %12s\n", "φ_f", "array", "map [s]", "surface [s]",
                "draw [s]", "figure [s]", "max rel dT");
  out << line;
  for (const auto& row : j["rows"]) {
    for (const char* array : {"roof", "pyramid"}) {
      const auto& a = row[array];
      const std::string check = a.contains("max_rel_dT_vs_sampled") ? [&] {
        char b[32];
        std::snprintf(b, sizeof b, "%.1e", a["max_rel_dT_vs_sampled"].get<double>());
        return std::string(b);
      }() : std::string("-");
      std::snprintf(line, sizeof line, "%7g %-16s %8.2f %12.2f %9.2f %11.2f %12s\n", row["angle_deg"].get<double>(),
                    a["array"].get<std::string>().c_str(), a["map_s"].get<double>(), a["surface_s"].get<double>(),
                    a["draw_s"].get<double>(), a["figure_s"].get<double>(), check.c_str());
      out << line;
    }
    std::snprintf(line, sizeof line, "%7s pyramid / roof: %.1fx\n", "", row["pyramid_over_roof"].get<double>());
    out << line;
  }
  out << "slowest pyramid figure: " << fixed_text(j["slowest_pyramid_figure_s"].get<double>(), 2) << " s";
  if (j["meets_target"].is_boolean())
    out << "; target at level 5: " << fixed_text(j["target_s"].get<double>(), 0) << " s, "
        << (j["meets_target"].get<bool>() ? "met" : "NOT met");
  out << "\n(max rel dT: the pyramid's computed T against the search with sampled inverse kinematics, on "
      << j["checks"] << " directions an angle)\n";
}

nlohmann::json timing_json(const FigureTiming& t, const std::string& array) {
  nlohmann::json a = {{"array", array},     {"map_s", t.map_s},        {"surface_s", t.surface_s},
                      {"draw_s", t.draw_s}, {"figure_s", t.total_s()}, {"computed_directions", t.computed}};
  if (t.checked > 0) a["max_rel_dT_vs_sampled"] = t.max_rel_dT, a["checked_directions"] = t.checked;
  return a;
}

int bench_timemap_figure(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas bench timemap-figure",
                           "Wall time of a time-map figure of the approximate T (the map at the angle, the surface on "
                           "the icosphere, the drawing) for the roof and the standard pyramid, in the same run");
  options.add_options()("level", "icosphere level", cxxopts::value<int>()->default_value("5"))(
      "angles-deg", "angles, one figure each", cxxopts::value<std::string>()->default_value("5,10,30,60"))(
      "threads", "worker threads, 0 for all cores", cxxopts::value<int>()->default_value("0"))(
      "checks", "the pyramid's directions checked against the sampled inverse kinematics, per angle",
      cxxopts::value<int>()->default_value("16"))("json", "print JSON")("h,help", "this help");
  const auto r = parse_options(options, "cmgatlas bench timemap-figure", args);
  if (r.count("help")) return out << options.help(), 0;
  const int level = r["level"].as<int>(), threads = r["threads"].as<int>(), checks = r["checks"].as<int>();
  if (level < 1 || level > 7) throw InputError("--level = " + std::to_string(level) + ": must be in [1, 7]");
  if (threads < 0) throw InputError("--threads = " + std::to_string(threads) + ": must be >= 0");
  if (checks < 0) throw InputError("--checks = " + std::to_string(checks) + ": must be >= 0");
  const std::vector<double> angles = parse_number_list(r["angles-deg"].as<std::string>(), "--angles-deg");
  for (double a : angles) validate_angle_deg(a, "--angles-deg");
  constexpr double kTargetS = 10.0;  // issue 31: a level-5 figure of another array within 10 s on 2 cores
  const Scenario roof = builtin_scenario("table2"), pyramid = standard_pyramid();
  render::FigureRenderer renderer;
  nlohmann::json rows = nlohmann::json::array();
  double slowest = 0.0;
  for (double angle : angles) {
    const FigureTiming tr = time_timemap_figure(roof, angle, level, threads, 0, renderer);
    const FigureTiming tp = time_timemap_figure(pyramid, angle, level, threads, static_cast<size_t>(checks), renderer);
    slowest = std::max(slowest, tp.total_s());
    rows.push_back({{"angle_deg", angle},
                    {"roof", timing_json(tr, array_label(roof.array))},
                    {"pyramid", timing_json(tp, array_label(pyramid.array))},
                    {"pyramid_over_roof", tp.total_s() / tr.total_s()}});
  }
  const nlohmann::json j = {{"level", level},
                            {"directions", direction_count("icosphere:" + std::to_string(level))},
                            {"threads", threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency())},
                            {"checks", checks},
                            {"rows", rows},
                            {"slowest_pyramid_figure_s", slowest},
                            {"target_s", kTargetS},
                            {"meets_target", level == 5 ? nlohmann::json(slowest <= kTargetS) : nlohmann::json()},
                            {"cpu", cpu_model()}};
  if (r.count("json"))
    out << j.dump(2) << "\n";
  else
    print_bench_timemap_figure(j, out);
  return 0;
}
}  // namespace

int bench_command(const std::vector<std::string>& args, std::ostream& out) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    out << "usage: cmgatlas bench approx|optimal|robust|render|timemap-figure [options]\n";
    return args.empty() ? 2 : 0;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (args[0] == "approx") return bench_approx(rest, out);
  if (args[0] == "optimal") return bench_optimal(rest, out);
  if (args[0] == "render") return bench_render(rest, out);
  if (args[0] == "robust") return bench_robust(rest, out);
  if (args[0] == "timemap-figure") return bench_timemap_figure(rest, out);
  throw InputError("bench \"" + args[0] +
                   "\": unknown benchmark; expected approx, optimal, robust, render or timemap-figure");
}

}  // namespace cmgatlas::app
