#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/bench.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

using FlagNames = std::vector<std::pair<std::string, std::string>>;

cxxopts::Options approx_options() {
  cxxopts::Options options("cmgatlas bench approx",
                           "Speed of the approximate method (paper mode) against the paper's Table 4 and a same-run "
                           "straightforward baseline");
  options.add_options()("grid", "direction set", cxxopts::value<std::string>()->default_value("latlong:10"))(
      "angles-deg", "angles", cxxopts::value<std::string>()->default_value("5,10,30,60"))(
      "threads", "threads for the map throughput, 0 for all cores (default: all cores)", cxxopts::value<int>())(
      "min-time-s", "least time spent timing each angle", cxxopts::value<double>()->default_value("0.5"))(
      "json", "print JSON")("h,help", "this help");
  return options;
}

int bench_approx(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = approx_options();
  const auto r = parse_options(options, "cmgatlas bench approx", args);
  if (r.count("help")) return out << options.help(), 0;
  ApproxBenchRequest q;
  q.grid = r["grid"].as<std::string>();
  q.angles_deg = parse_number_list(r["angles-deg"].as<std::string>(), "--angles-deg");
  q.min_time_s = r["min-time-s"].as<double>();
  if (r.count("threads")) q.threads = r["threads"].as<int>();
  const FlagNames flags = {{"approx_bench.grid", "--grid"},
                           {"approx_bench.angles_deg", "--angles-deg"},
                           {"approx_bench.min_time_s", "--min-time-s"},
                           {"approx_bench.threads", "--threads"}};
  const ApproxBenchResult result = with_flags(flags, [&] { return run_approx_bench(q); });
  out << (r.count("json") ? bench_json(result).dump(2) + "\n" : bench_text(result));
  return 0;
}

cxxopts::Options optimal_options() {
  cxxopts::Options options("cmgatlas bench optimal",
                           "Wall time per time-optimal solve (free/free, default multi-start) in this one process, "
                           "against the paper's Table 4 and a same-run limited-memory-Hessian baseline");
  options.add_options()("directions", "fixed direction set",
                        cxxopts::value<std::string>()->default_value("fibonacci:8"))(
      "angles-deg", "angles", cxxopts::value<std::string>()->default_value("5,10,30,60"))(
      "no-baseline", "skip the quasi-Newton baseline")("json", "print JSON")("h,help", "this help");
  add_optimal_options(options);
  return options;
}

int bench_optimal(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = optimal_options();
  const auto r = parse_options(options, "cmgatlas bench optimal", args);
  if (r.count("help")) return out << options.help(), 0;
  OptimalBenchRequest q;
  q.directions = r["directions"].as<std::string>();
  q.angles_deg = parse_number_list(r["angles-deg"].as<std::string>(), "--angles-deg");
  q.options = optimal_options_from(r);  // the optimal command's flags and checks
  q.with_baseline = !r.count("no-baseline");
  const FlagNames flags = {{"optimal_bench.directions", "--directions"}, {"optimal_bench.angles_deg", "--angles-deg"}};
  const OptimalBenchResult result = with_flags(flags, [&] { return run_optimal_bench(q); });
  out << (r.count("json") ? bench_json(result).dump(2) + "\n" : bench_text(result));
  return 0;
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
  const RenderBenchRequest q{r["size"].as<std::string>(), r["repeat"].as<int>()};
  const FlagNames flags = {{"render_bench.size", "--size"}, {"render_bench.repeat", "--repeat"}};
  const RenderBenchResult result = with_flags(flags, [&] { return run_render_bench(q); });
  out << (r.count("json") ? bench_json(result).dump(2) + "\n" : bench_text(result));
  return 0;
}

cxxopts::Options timemap_figure_options() {
  cxxopts::Options options("cmgatlas bench timemap-figure",
                           "Wall time of a time-map figure of the approximate T (the map at the angle, the surface on "
                           "the icosphere, the drawing) for the roof and the standard pyramid, in the same run");
  options.add_options()("level", "icosphere level", cxxopts::value<int>()->default_value("5"))(
      "angles-deg", "angles, one figure each", cxxopts::value<std::string>()->default_value("5,10,30,60"))(
      "threads", "worker threads, 0 for all cores", cxxopts::value<int>()->default_value("0"))(
      "checks", "the pyramid's directions checked against the sampled inverse kinematics, per angle",
      cxxopts::value<int>()->default_value("16"))("json", "print JSON")("h,help", "this help");
  return options;
}

int bench_timemap_figure(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = timemap_figure_options();
  const auto r = parse_options(options, "cmgatlas bench timemap-figure", args);
  if (r.count("help")) return out << options.help(), 0;
  TimemapFigureBenchRequest q;
  q.level = r["level"].as<int>();
  q.threads = r["threads"].as<int>();
  q.checks = r["checks"].as<int>();
  q.angles_deg = parse_number_list(r["angles-deg"].as<std::string>(), "--angles-deg");
  const FlagNames flags = {{"timemap_figure_bench.level", "--level"},
                           {"timemap_figure_bench.threads", "--threads"},
                           {"timemap_figure_bench.checks", "--checks"},
                           {"timemap_figure_bench.angles_deg", "--angles-deg"}};
  const TimemapFigureBenchResult result = with_flags(flags, [&] { return run_timemap_figure_bench(q); });
  out << (r.count("json") ? bench_json(result).dump(2) + "\n" : bench_text(result));
  return 0;
}

cxxopts::Options closed_loop_options() {
  cxxopts::Options options("cmgatlas bench closed-loop",
                           "Wall time of one steering law's closed-loop map of the paper's scenario, against 60 s "
                           "and one simulation timed in the same run");
  options.add_options()("grid", "direction set", cxxopts::value<std::string>()->default_value("latlong:10"))(
      "angles-deg", "angles", cxxopts::value<std::string>()->default_value("5,10,30,60"))(
      "law", "pinv | sr | gsr | null", cxxopts::value<std::string>()->default_value("sr"))(
      "slew", "planned | feedback", cxxopts::value<std::string>()->default_value("planned"))(
      "threads", "threads, 0 for all cores", cxxopts::value<int>()->default_value("0"))("json", "print JSON")(
      "h,help", "this help");
  return options;
}

int bench_closed_loop(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = closed_loop_options();
  const auto r = parse_options(options, "cmgatlas bench closed-loop", args);
  if (r.count("help")) return out << options.help(), 0;
  ClosedLoopBenchRequest q;
  q.grid = r["grid"].as<std::string>();
  q.angles_deg = parse_number_list(r["angles-deg"].as<std::string>(), "--angles-deg");
  q.law = parse_steering_law(r["law"].as<std::string>(), "--law");
  q.slew = parse_slew_kind(r["slew"].as<std::string>(), "--slew");
  q.threads = r["threads"].as<int>();
  const FlagNames flags = {{"closed_loop_bench.grid", "--grid"},
                           {"closed_loop_bench.angles_deg", "--angles-deg"},
                           {"closed_loop_bench.threads", "--threads"}};
  const ClosedLoopBenchResult result = with_flags(flags, [&] { return run_closed_loop_bench(q); });
  out << (r.count("json") ? bench_json(result).dump(2) + "\n" : bench_text(result));
  return 0;
}

cxxopts::Options slew_time_bench_options() {
  cxxopts::Options options("cmgatlas bench slew-time",
                           "The agility model's batch slew times on one core against 1e6 pairs/s and the direct "
                           "approximate estimate of the same slews");
  options.add_options()("model", "an agility file (default: the paper scenario's approximate model, latlong:5)",
                        cxxopts::value<std::string>())("pairs", "seeded random pairs in the batch",
                                                       cxxopts::value<long>()->default_value("1000000"))(
      "seed", "the pairs' seed", cxxopts::value<std::uint64_t>()->default_value("1"))(
      "direct-pairs", "pairs of the direct baseline", cxxopts::value<int>()->default_value("200"))(
      "json", "print JSON")("h,help", "this help");
  return options;
}

int bench_slew_time(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = slew_time_bench_options();
  const auto r = parse_options(options, "cmgatlas bench slew-time", args);
  if (r.count("help")) return out << options.help(), 0;
  SlewTimeBenchRequest q;
  if (r.count("model")) q.model = r["model"].as<std::string>();
  q.pairs = r["pairs"].as<long>();
  q.seed = r["seed"].as<std::uint64_t>();
  q.direct_pairs = r["direct-pairs"].as<int>();
  const FlagNames flags = {{"slew_time_bench.pairs", "--pairs"}, {"slew_time_bench.direct_pairs", "--direct-pairs"}};
  const SlewTimeBenchResult result = with_flags(flags, [&] { return run_slew_time_bench(q); });
  out << (r.count("json") ? bench_json(result).dump(2) + "\n" : bench_text(result));
  return 0;
}

}  // namespace

int bench_command(const std::vector<std::string>& args, std::ostream& out) {
  if (args.empty() || args[0] == "--help" || args[0] == "-h") {
    out << "usage: cmgatlas bench approx|closed-loop|optimal|robust|render|slew-time|timemap-figure [options]\n";
    return args.empty() ? 2 : 0;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  if (args[0] == "approx") return bench_approx(rest, out);
  if (args[0] == "closed-loop") return bench_closed_loop(rest, out);
  if (args[0] == "optimal") return bench_optimal(rest, out);
  if (args[0] == "render") return bench_render(rest, out);
  if (args[0] == "robust") return bench_robust(rest, out);
  if (args[0] == "slew-time") return bench_slew_time(rest, out);
  if (args[0] == "timemap-figure") return bench_timemap_figure(rest, out);
  throw InputError("bench \"" + args[0] +
                   "\": unknown benchmark; expected approx, closed-loop, optimal, robust, render, slew-time or "
                   "timemap-figure");
}

}  // namespace cmgatlas::app
