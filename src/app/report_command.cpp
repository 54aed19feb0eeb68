#include <cctype>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/history.h"
#include "atlas/report.h"
#include "atlas/runner.h"
#include "errors/input_error.h"
#include "io/environment.h"

namespace cmgatlas::app {
namespace {

namespace fs = std::filesystem;

// The report's date: SOURCE_DATE_EPOCH when set (reproducible builds), else now.
std::time_t report_time() {
  const std::optional<std::string>& sde = io::environment().source_date_epoch;
  if (!sde) return std::time(nullptr);
  const std::string& v = *sde;
  if (v.empty() || v.size() > 12 || v.find_first_not_of("0123456789") != std::string::npos)
    throw InputError("SOURCE_DATE_EPOCH = \"" + v +
                     "\": must be a whole number of seconds since 1970 (at most 12 digits)");
  return static_cast<std::time_t>(std::stoll(v));
}

// The sections a report adds on request: other arrays, the steering laws, the agility envelope.
void add_section_options(cxxopts::Options& options) {
  options.add_options()(
      "arrays",
      "CMG arrays to set side by side under the maps' spacecraft, e.g. roof,pyramid:54.74 or "
      "pyramid,pyramid:failed=1 (roof or pyramid, then :SKEW_DEG, :count=N, :failed=K[+K]; config: the config's "
      "own): envelopes, singular surfaces, time maps on one colour range, envelope radii, Table 3 for each, and "
      "what a failed CMG or each extra CMG changes",
      cxxopts::value<std::string>())(
      "laws",
      "steering laws to fly over the optimal map in closed loop, e.g. pinv,sr,gsr,null: the section \"Steering laws "
      "against the optimum\" (settle time over the optimal T per cell, trapped cells, each law's worst path)",
      cxxopts::value<std::string>())(
      "agility",
      "the section \"Agility envelope\": the scenario's approximate agility model (data/agility.h5 and .csv, on "
      "latlong:3, quick latlong:10), the largest angle reached in T per axis as heat maps and a surface, and the "
      "worst, mean and best per T");
}

cxxopts::Options report_options() {
  cxxopts::Options options("cmgatlas report", "The whole paper reproduction as one self-contained HTML folder");
  options.add_options()("preset", "paper | quick | full", cxxopts::value<std::string>()->default_value("paper"))(
      "out", "output folder", cxxopts::value<std::string>()->default_value("out/report"))(
      "eigen-grid",
      "the eigen-axis maps' grid, part of the optimal maps' grid (latlong:60 is part of the paper preset's "
      "latlong:20), or none (default: the preset's; only full has them, on latlong:20)",
      cxxopts::value<std::string>())(
      "config", "scenario TOML for every stage (default: Table 2 for the maps, Table 5 for the control)",
      cxxopts::value<std::string>())("jobs", "worker processes for the optimal solves",
                                     cxxopts::value<int>()->default_value("2"))(
      "baseline",
      "an earlier report folder, `last` (the newest run in the history) or a commit in the history: list every "
      "number that moved beyond its tolerance, exit 1 if any did",
      cxxopts::value<std::string>())("cache",
                                     "the stage cache folder (default: $XDG_CACHE_HOME/cmgatlas or "
                                     "~/.cache/cmgatlas)",
                                     cxxopts::value<std::string>())("no-cache", "compute every stage; store nothing")(
      "history", "the run history database (default: history.sqlite in the default cache folder)",
      cxxopts::value<std::string>())("no-history", "record nothing and show no trends")(
      "maps",
      "a folder of maps computed beforehand (map_approx, map_optimal_free, map_optimal_initial: `cmgatlas map` or "
      "`merge` outputs, e.g. from a Slurm run): each is checked to belong to this scenario and options, and what is "
      "not there is computed",
      cxxopts::value<std::string>())("plan-maps",
                                     "print the report's maps, one line each: the folder name --maps takes, then the "
                                     "`cmgatlas map` arguments that compute it (add the same --config); then exit")(
      "quiet", "no progress; one summary line")("h,help", "this help");
  add_section_options(options);
  add_print_options(options, "of every figure; default: the preset's, one column, 8 pt");
  return options;
}

// The commit the history records: CMGATLAS_COMMIT when set (a CI build outside a git checkout), else the build's.
std::string run_commit() {
  const std::string c = io::environment().commit.value_or("");
  if (c.empty()) return "";
  std::string v = c;
  for (char& ch : v) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  const std::string hex = v.size() > 6 && v.ends_with("-dirty") ? v.substr(0, v.size() - 6) : v;
  if (hex.size() < 4 || hex.size() > 64 || hex.find_first_not_of("0123456789abcdef") != std::string::npos)
    throw InputError("CMGATLAS_COMMIT = \"" + c +
                     "\": must be a commit id, 4 to 64 hex digits (optionally followed by -dirty)");
  return v;
}

// Everything from the flags that needs no file of the cache or history: the report's request.
atlas::ReportRequest report_request(const cxxopts::ParseResult& r) {
  if (r.count("cache") && r.count("no-cache")) throw InputError("--cache and --no-cache: give one of them");
  if (r.count("history") && r.count("no-history")) throw InputError("--history and --no-history: give one of them");
  atlas::ReportRequest q;
  q.preset = with_flag("--preset", [&] { return atlas::report_preset(r["preset"].as<std::string>()); });
  q.preset.print = print_size_from(r, q.preset.print);
  if (r.count("eigen-grid")) atlas::set_eigen_grid(q.preset, r["eigen-grid"].as<std::string>(), "--eigen-grid");
  q.jobs = r["jobs"].as<int>();
  const std::optional<std::string> config =
      r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt;
  q.maps_scenario = load_scenario(config);
  q.control_scenario = config ? q.maps_scenario : load_scenario(std::nullopt, "table5");
  with_flag("--config", [&] { to_spacecraft(q.maps_scenario); });  // an array every stage takes, before any work
  if (r.count("arrays")) atlas::set_arrays(q, split(r["arrays"].as<std::string>(), ','), "--arrays");
  if (r.count("laws")) q.laws = parse_steering_laws(r["laws"].as<std::string>(), "--laws");
  q.agility = r.count("agility") > 0;
  q.date = report_time();
  q.commit = run_commit();
  const io::Environment& env = io::environment();
  q.hooks = {env.fault_stage, env.perturb_metric, env.model_viewer_js};
  return q;
}

std::optional<std::string> flag_text(const cxxopts::ParseResult& r, const std::string& flag) {
  return r.count(flag) ? std::optional(r[flag].as<std::string>()) : std::nullopt;
}

// The whole run: the request, the folders it writes and reads, and the flags its messages name.
atlas::ReportRun report_run(const cxxopts::ParseResult& r) {
  atlas::ReportRun run;
  run.request = report_request(r);
  run.out = r["out"].as<std::string>();
  if (!r.count("no-cache")) run.cache_dir = cache_dir_flag(r);
  if (!r.count("no-history"))
    run.history = r.count("history") ? fs::path(r["history"].as<std::string>()) : atlas::History::default_file();
  run.baseline = flag_text(r, "baseline");
  if (const auto maps = flag_text(r, "maps")) run.maps = *maps;
  run.fields = {"--out", "--cache", "--history", "--maps", "--baseline", "--jobs"};
  return run;
}

// --plan-maps: each map's folder name, then the `cmgatlas map` arguments that compute it.
int print_map_plan(const atlas::ReportRequest& q, std::ostream& out) {
  for (const atlas::ReportMap& m : atlas::report_maps(q)) {
    out << m.name;
    for (const std::string& a : map_command_args(m.request, m.other_array)) out << " " << a;
    out << "\n";
  }
  return 0;
}

// Exit codes: 3 a stage failed, 1 a number moved beyond its tolerance, 0 otherwise (2, bad input, comes from main).
int report_status(const atlas::ReportOutcome& o) { return o.failed_stages > 0 ? 3 : !o.regressions.empty() ? 1 : 0; }

std::string count(size_t n, const char* one, const char* many = "") {
  return count_text(static_cast<long long>(n), one, many);
}

// "ok: out/report/index.html, 51 stages (0 cached, 0 failed), 0 failures, 0 regressions, 6.7 s", and what the cache
// could not hold.
std::string report_summary(const atlas::ReportOutcome& o) {
  const int status = report_status(o);
  return std::string(status == 3   ? "failed"
                     : status == 1 ? "regression"
                                   : "ok") +
         ": " + o.index.string() + ", " + count_text(o.stages, "stage") + " (" + std::to_string(o.cache_hits) +
         " cached, " + std::to_string(o.failed_stages) + " failed), " + count(o.failures.size(), "failure") + ", " +
         count(o.regressions.size(), "regression") + ", " + fixed_text(o.total_wall_time_s, 1) + " s" +
         (o.history_run ? ", history run " + std::to_string(o.history_run) : "") +
         (o.cache_notes.empty()
              ? ""
              : ", " + count(o.cache_notes.size(), "corrupt cache entry", "corrupt cache entries") + " recomputed") +
         (o.store_notes.empty() ? ""
                                : ", " + count(o.store_notes.size(), "result", "results") + " not stored in the cache");
}

int print_outcome(const atlas::ReportOutcome& o, bool quiet, std::ostream& out) {
  const int status = report_status(o);
  if (quiet) {  // one line: on stdout when all went well, else on stderr as every failing command says why
    if (status == 0) out << report_summary(o) << "\n";
    return status == 0 ? 0 : failure_status("report: " + report_summary(o), status);
  }
  for (const std::string& c : o.cache_notes) out << "cache: " << c << "\n";
  for (const std::string& c : o.store_notes) out << "cache: " << c << "\n";
  for (const std::string& f : o.failures) out << "failed: " << f << "\n";
  for (const std::string& g : o.regressions) out << "regression: " << g << "\n";
  out << report_summary(o) << "\n";
  if (status == 3)
    return failure_status(
        "report: " + count(o.failed_stages, "stage") + " failed (listed above and in " + o.index.string() + ")", 3);
  if (status == 1)
    return failure_status(
        "report: " + count(o.regressions.size(), "number") +
        (o.regressions.size() == 1 ? " moved beyond its tolerance" : " moved beyond their tolerance"));
  return 0;
}

}  // namespace

int report_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = report_options();
  const auto r = parse_options(options, "cmgatlas report", args);
  if (r.count("help")) return out << options.help(), 0;
  atlas::ReportRun run = report_run(r);
  if (r.count("plan-maps")) return print_map_plan(run.request, out);
  StageProgress progress(r.count("quiet") > 0);
  run.request.events = progress.callback();
  const atlas::ReportOutcome o = with_flags({{"out", "--out"}}, [&] { return atlas::run_report(run); });
  progress.finish();
  return print_outcome(o, r.count("quiet") > 0, out);
}

}  // namespace cmgatlas::app
