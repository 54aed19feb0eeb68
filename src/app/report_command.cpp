#include <cstdlib>
#include <ctime>
#include <map>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/report_folder.h"
#include "atlas/report_pipeline.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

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

cxxopts::Options report_options() {
  cxxopts::Options options("cmgatlas report", "The whole paper reproduction as one self-contained HTML folder");
  options.add_options()("preset", "paper (default) | quick | full",
                        cxxopts::value<std::string>()->default_value("paper"))(
      "out", "output folder", cxxopts::value<std::string>()->default_value("out/report"))(
      "config", "scenario TOML for every stage (default: Table 2 for the maps, Table 5 for the control)",
      cxxopts::value<std::string>())("jobs", "worker processes for the optimal solves",
                                     cxxopts::value<int>()->default_value("2"))(
      "baseline", "an earlier report folder: list every number that moved beyond its tolerance, exit 1 if any did",
      cxxopts::value<std::string>())("quiet", "no progress output")("h,help", "this help");
  return options;
}

atlas::ReportRequest report_request(const cxxopts::ParseResult& r, ProgressBars& bars) {
  atlas::ReportRequest q;
  q.preset = with_flag("--preset", [&] { return atlas::report_preset(r["preset"].as<std::string>()); });
  q.jobs = r["jobs"].as<int>();
  if (q.jobs < 1 || q.jobs > 256) throw InputError("--jobs = " + std::to_string(q.jobs) + ": must be in [1, 256]");
  const std::optional<std::string> config =
      r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt;
  q.maps_scenario = load_scenario(config);
  q.control_scenario = config ? q.maps_scenario : load_scenario(std::nullopt, "table5");
  q.quiet = r.count("quiet") > 0;
  if (r.count("baseline")) {
    q.baseline_name = r["baseline"].as<std::string>();
    q.baseline = atlas::read_report_metrics(q.baseline_name, "--baseline");
  }
  q.date = report_time();
  if (!q.quiet) q.progress = bars.callback();
  return q;
}

}  // namespace

int report_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = report_options();
  const auto r = parse_options(options, "cmgatlas report", args);
  if (r.count("help")) return out << options.help(), 0;
  ProgressBars bars(false);
  const atlas::ReportRequest q = report_request(r, bars);
  // Everything is written to a temporary folder and swapped into place only when complete.
  atlas::ReportFolder folder = with_flag("--out", [&] { return atlas::ReportFolder(r["out"].as<std::string>()); });
  const atlas::ReportOutcome o = atlas::build_report(q, folder.dir());
  bars.finish();
  folder.commit();
  const std::string index = (folder.final_dir() / "index.html").string();
  out << "wrote " << index << " (" << o.failures.size() << " failures) in " << fixed_text(o.total_wall_time_s, 1)
      << " s\n";
  for (const std::string& f : o.failures) out << "failed: " << f << "\n";
  for (const std::string& g : o.regressions) out << "regression: " << g << "\n";
  // Exit codes: 3 a stage failed, 1 a number moved beyond its tolerance, 0 otherwise (2, bad input, comes from main).
  if (o.failed_stages > 0)
    return failure_status(
        "report: " + std::to_string(o.failed_stages) + " stages failed (listed above and in " + index + ")", 3);
  if (!o.regressions.empty())
    return failure_status("report: " + std::to_string(o.regressions.size()) + " numbers moved beyond their tolerance");
  return 0;
}

}  // namespace cmgatlas::app
