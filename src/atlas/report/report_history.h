#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "atlas/history/run_history.h"
#include "atlas/runner/stage_runner.h"

namespace cmgatlas::atlas {

/// The report's History section: the trends of the key metrics over the last runs of the same preset and scenario,
/// the first run where each moved beyond its tolerance (with its commit), and a table of the last runs. It changes
/// with every run, so it lives in history.js and history/ beside index.html (as the wall times live in timings.js).

/// How many runs the trends show.
inline constexpr size_t kHistoryRuns = 30;
/// How many runs the trend figures need: with fewer (the first run of a preset and scenario), a sentence instead.
inline constexpr size_t kTrendMinRuns = 2;

/// The trend figures of `runs` (oldest first) as batch jobs that draw into dir/history/, and the history.js
/// document that index.html shows: {"paragraphs": [...], "figures": [{"image", "title"}], "table": {"title",
/// "header", "rows"}}. With fewer than kTrendMinRuns runs: no figure or job, and one sentence that trends come later.
struct HistoryView {
  std::vector<BatchJob> figures;
  nlohmann::json document;
};
HistoryView history_view(const std::vector<HistoryRun>& runs, const std::filesystem::path& dir);

/// The names of the trend figures' stages, in order (for the run's plan), when the History section shows `runs`
/// runs: none below kTrendMinRuns.
std::vector<std::string> history_stage_names(size_t runs);

/// The sentences on which metrics moved, computed from the trends: "NAME first moved beyond its tolerance in run ID
/// (commit C): A -> B." or that none did.
std::vector<std::string> history_sentences(const std::vector<HistoryRun>& runs, const std::vector<MetricTrend>& trends);

/// history.js: "window.cmgatlasHistory = JSON;".
std::string history_js(const nlohmann::json& document);

}  // namespace cmgatlas::atlas
