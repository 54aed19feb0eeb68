#pragma once

#include <cstdint>
#include <ctime>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "atlas/report/report_metrics.h"

struct sqlite3;

namespace cmgatlas::atlas {

/// The run history: one row per report run in an SQLite database (the only SQLite file of the project), for trends
/// and for `--baseline last|COMMIT`. A run is recorded in one transaction; concurrent runs wait for each other's
/// (SQLite's locking, with a busy timeout). The schema has a version (PRAGMA user_version) and a list of migrations
/// from each version to the next, applied in order when a database is opened; a database newer than this program is
/// refused, unchanged, and so is a database that is not a history (PRAGMA application_id).

/// One stage of a recorded run.
struct HistoryStage {
  std::string name;
  std::string status;                 ///< "ok", "cached", "failed" or "skipped"
  double wall_time_s = 0.0;           ///< [s] in that run
  double computed_wall_time_s = 0.0;  ///< [s] what computing it took (the cache entry's on a hit)
};

/// One recorded run.
struct HistoryRun {
  std::int64_t id = 0;  ///< set by the history, increasing
  std::string commit;   ///< the build's commit
  std::string version;
  std::time_t date = 0;  ///< [s] since 1970
  std::string preset, scenario_hash;
  double total_wall_time_s = 0.0;
  int failed_stages = 0, failures = 0, regressions = 0, cache_hits = 0;
  std::map<std::string, Metric> metrics;  ///< report.json's and timings.js's
  /// The metrics measured by a stage that computed in this run (the timings of a cached stage are the entry's).
  std::map<std::string, bool> measured;
  std::vector<HistoryStage> stages;
};

class History {
 public:
  /// The schema version this program writes.
  static constexpr int kSchemaVersion = 2;

  /// Opens (creating) the database and brings its schema to kSchemaVersion. Throws InputError naming `field` for a
  /// file that is not an SQLite database, a newer schema, or a database that cannot be written.
  explicit History(const std::filesystem::path& file, const std::string& field = "history");
  ~History();
  History(const History&) = delete;
  History& operator=(const History&) = delete;

  /// The default file: history.sqlite in the stage cache's default folder.
  static std::filesystem::path default_file();

  /// Records the run in one transaction; returns its id. After defer_until_publish(), the transaction stays open
  /// (the run's reads see the row, other connections do not) until publish().
  std::int64_t record(const HistoryRun& run);

  /// From now on, record() and amend_failures() are published only by publish(): a run whose report never comes to
  /// be (an error, a kill before the report is in place) leaves no row. Rolled back when the history is closed.
  void defer_until_publish();
  /// Commits what was recorded since defer_until_publish().
  void publish();

  /// The failure counts of run `id` (and its report.failures metric) set to what they came to after it was recorded.
  void amend_failures(std::int64_t id, int failed_stages, int failures);

  /// The last `n` runs of `preset` and `scenario_hash` (any when empty), up to run `up_to_id` (0: the newest),
  /// oldest first, with their metrics and stages.
  std::vector<HistoryRun> recent(size_t n, const std::string& preset = "", const std::string& scenario_hash = "",
                                 std::int64_t up_to_id = 0) const;

  /// "last": the newest run of `preset` and `scenario_hash`; otherwise the newest of them whose commit starts with
  /// `which` (at least 4 hex digits). Throws InputError naming `field` when there is none.
  HistoryRun find(const std::string& which, const std::string& preset, const std::string& scenario_hash,
                  const std::string& field) const;

  /// The schema version of the open file (kSchemaVersion once opened).
  int schema_version() const;
  const std::filesystem::path& file() const { return file_; }

 private:
  void load_details(HistoryRun& run) const;
  std::int64_t insert_run(const HistoryRun& run);
  void write(const std::function<void()>& body);
  std::filesystem::path file_;
  sqlite3* db_ = nullptr;
  bool deferred_ = false, pending_ = false;
};

/// One metric over runs (oldest first), and the first run where it moved beyond its tolerance against the run
/// before it.
struct MetricTrend {
  std::string name;
  std::vector<std::optional<double>> values;  ///< per run; absent where the run lacks it
  std::optional<size_t> first_move;           ///< index into the runs
};

/// The trend of every metric over `runs` (oldest first): a move is |value - previous| beyond the tolerance
/// (relative: times |previous|); timing metrics count only in runs that measured them.
std::vector<MetricTrend> metric_trends(const std::vector<HistoryRun>& runs);

}  // namespace cmgatlas::atlas
