#include "atlas/report/report_run.h"

#include <memory>
#include <string>
#include <system_error>

#include "atlas/history/run_history.h"
#include "atlas/runner/output_folder.h"
#include "atlas/runner/stage_cache.h"
#include "errors/input_error.h"

namespace cmgatlas::atlas {
namespace {

namespace fs = std::filesystem;

// Where the report keeps its cache and history, opened for this run.
struct Stores {
  std::unique_ptr<StageCache> cache;
  std::unique_ptr<History> history;
};

Stores open_stores(const ReportRun& run) {
  Stores s;
  if (run.cache_dir) s.cache = std::make_unique<StageCache>(*run.cache_dir, run.fields.cache);
  if (run.history) s.history = std::make_unique<History>(*run.history, run.fields.history);
  if (s.history) s.history->defer_until_publish();  // a row only for a report that is put in place
  return s;
}

// The baseline: a report folder when one is there (or the text names a path), else a run of the history.
void set_baseline(ReportRequest& q, const std::string& which, const std::string& field) {
  std::error_code ec;
  if (fs::is_directory(which, ec) || which.find('/') != std::string::npos) {
    q.baseline_name = which;
    q.baseline = read_report_metrics(which, field);
    return;
  }
  if (!q.history) throw InputError(field + " = " + which + ": no such folder, and no history leaves no runs to name");
  set_history_baseline(q, which, field);
}

}  // namespace

void validate(const ReportRun& run) {
  const ReportRunFields& f = run.fields;
  if (run.request.jobs < 1 || run.request.jobs > 256)
    throw InputError(f.jobs + " = " + std::to_string(run.request.jobs) + ": must be in [1, 256]");
  check_out_name(run.out);
  if (run.cache_dir) check_disjoint(run.out, f.out, *run.cache_dir, f.cache);
  if (run.history) {  // the history's folder may hold the output (a history beside out/ is common)
    check_disjoint(run.out, f.out, run.history->has_parent_path() ? run.history->parent_path() : ".", f.history, true);
    check_disjoint(run.out, f.out, *run.history, f.history, true);
  }
  if (run.maps) check_disjoint(run.out, f.out, *run.maps, f.maps);
}

ReportOutcome run_report(ReportRun run) {
  validate(run);
  OutputFolder folder(run.out, "report");
  ReportRequest& q = run.request;
  if (run.maps) import_maps(q, *run.maps, run.fields.maps);
  const Stores stores = open_stores(run);
  q.cache = stores.cache.get();
  q.history = stores.history.get();
  if (run.baseline) set_baseline(q, *run.baseline, run.fields.baseline);
  // Everything is written to the temporary folder and swapped into place only when complete.
  ReportOutcome outcome = build_report(q, folder.dir());
  folder.commit();
  outcome.index = folder.final_dir() / "index.html";
  if (stores.history) stores.history->publish();  // the run's row, only now that its report is in place
  return outcome;
}

}  // namespace cmgatlas::atlas
