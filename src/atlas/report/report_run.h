#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "atlas/report/report_pipeline.h"

namespace cmgatlas::atlas {

/// The names a report run's messages give its inputs: the library's own by default, a caller's flags instead (the CLI
/// passes "--out", "--cache", ...). The output folder's own checks name it "out" (OutputFolder).
struct ReportRunFields {
  std::string out = "out", cache = "cache", history = "history", maps = "maps", baseline = "baseline", jobs = "jobs";
};

/// A whole report run: what it computes, where it writes, and the stores it reads and records into.
struct ReportRun {
  ReportRequest request;  ///< its cache, history, baseline and imported maps are set by run_report from the fields
  std::filesystem::path out = "out/report";        ///< the report folder, replaced whole when the run completes
  std::optional<std::filesystem::path> cache_dir;  ///< the stage cache folder; none: no cache
  std::optional<std::filesystem::path> history;    ///< the run history database; none: no history
  std::optional<std::string> baseline;             ///< a report folder, "last" or a commit of the history
  std::optional<std::filesystem::path> maps;       ///< a folder of maps computed beforehand (report --maps)
  ReportRunFields fields;
};

/// Throws InputError naming the field when a run cannot start: jobs outside [1, 256], an output folder that names no
/// folder of its own, or that is, holds or lies in the cache, the maps or the history's folder (replacing it would
/// delete them). Touches no file.
void validate(const ReportRun& run);

/// Validates `run`, claims the output folder (a folder of the user's stops the run before any work), takes the maps
/// given, opens the cache and the history, sets the baseline, builds the report in the output's temporary folder and
/// puts it in place whole; only then is the run's row of the history published. ReportOutcome::index is set.
ReportOutcome run_report(ReportRun run);

}  // namespace cmgatlas::atlas
