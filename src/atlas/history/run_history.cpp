#include "atlas/history/run_history.h"

#include <sqlite3.h>

#include <functional>
#include <stdexcept>

#include "atlas/runner/stage_cache.h"
#include "errors/input_error.h"

namespace cmgatlas::atlas {
namespace {

// How long a run waits for another run's transaction before it gives up (a whole report records in milliseconds).
constexpr int kBusyTimeoutMs = 60000;

// Migration k takes a database from schema version k to k + 1 (0: an empty file).
//  1: the runs, their metrics and their stages.
//  2: which metrics a stage measured in that run and how each stage used the cache (cache hits do not re-measure
//     timings), the version beside the commit, and an index for --baseline COMMIT.
const char* const kMigrations[] = {
    R"sql(
CREATE TABLE runs (
  id INTEGER PRIMARY KEY AUTOINCREMENT,
  commit_id TEXT NOT NULL,
  date INTEGER NOT NULL,
  preset TEXT NOT NULL,
  scenario_hash TEXT NOT NULL,
  total_wall_time_s REAL NOT NULL,
  failed_stages INTEGER NOT NULL,
  failures INTEGER NOT NULL,
  regressions INTEGER NOT NULL
);
CREATE TABLE metrics (
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  name TEXT NOT NULL,
  value REAL NOT NULL,
  tolerance REAL NOT NULL,
  relative INTEGER NOT NULL,
  PRIMARY KEY (run_id, name)
);
CREATE TABLE stages (
  run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE,
  position INTEGER NOT NULL,
  name TEXT NOT NULL,
  status TEXT NOT NULL,
  wall_time_s REAL NOT NULL,
  PRIMARY KEY (run_id, position)
);
)sql",
    R"sql(
ALTER TABLE runs ADD COLUMN version TEXT NOT NULL DEFAULT '';
ALTER TABLE runs ADD COLUMN cache_hits INTEGER NOT NULL DEFAULT 0;
ALTER TABLE metrics ADD COLUMN measured INTEGER NOT NULL DEFAULT 1;
ALTER TABLE stages ADD COLUMN computed_wall_time_s REAL;
UPDATE stages SET computed_wall_time_s = wall_time_s;
CREATE INDEX runs_by_commit ON runs (commit_id);
)sql",
};
static_assert(sizeof kMigrations / sizeof kMigrations[0] == History::kSchemaVersion);

// An SQLite error: what() is "history: " and SQLite's message, sqlite_message() SQLite's message alone.
class SqliteError : public std::runtime_error {
 public:
  explicit SqliteError(const std::string& message) : std::runtime_error("history: " + message), message_(message) {}
  const std::string& sqlite_message() const { return message_; }

 private:
  std::string message_;
};

// A prepared statement, finalized on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) {
    if (sqlite3_prepare_v2(db, sql, -1, &s_, nullptr) != SQLITE_OK) throw SqliteError(sqlite3_errmsg(db));
  }
  ~Statement() { sqlite3_finalize(s_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  Statement& bind(int i, const std::string& v) {
    sqlite3_bind_text(s_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT);
    return *this;
  }
  Statement& bind(int i, double v) {
    sqlite3_bind_double(s_, i, v);
    return *this;
  }
  Statement& bind(int i, std::int64_t v) {
    sqlite3_bind_int64(s_, i, v);
    return *this;
  }
  Statement& bind(int i, int v) { return bind(i, static_cast<std::int64_t>(v)); }
  /// True while there is a row.
  bool step() {
    const int rc = sqlite3_step(s_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw SqliteError(sqlite3_errmsg(db_));
  }
  void run() {
    step();
    sqlite3_reset(s_);
  }
  std::string text(int c) const {
    const unsigned char* t = sqlite3_column_text(s_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }
  double real(int c) const { return sqlite3_column_double(s_, c); }
  std::int64_t integer(int c) const { return sqlite3_column_int64(s_, c); }

 private:
  sqlite3* db_;
  sqlite3_stmt* s_ = nullptr;
};

void exec(sqlite3* db, const char* sql) {
  char* err = nullptr;
  if (sqlite3_exec(db, sql, nullptr, nullptr, &err) != SQLITE_OK) {
    const std::string m = err ? err : sqlite3_errmsg(db);
    sqlite3_free(err);
    throw SqliteError(m);
  }
}

// BEGIN IMMEDIATE ... COMMIT, rolled back when the scope ends without commit().
class Transaction {
 public:
  explicit Transaction(sqlite3* db) : db_(db) { exec(db, "BEGIN IMMEDIATE"); }
  ~Transaction() {
    if (!done_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
  }
  void commit() {
    exec(db_, "COMMIT");
    done_ = true;
  }

 private:
  sqlite3* db_;
  bool done_ = false;
};

int user_version(sqlite3* db) {
  Statement s(db, "PRAGMA user_version");
  return s.step() ? static_cast<int>(s.integer(0)) : 0;
}

// PRAGMA application_id of a cmgatlas history: "CMGA". Set on every history this program creates or adopts.
constexpr std::int64_t kApplicationId = 0x434D4741;

std::int64_t application_id(sqlite3* db) {
  Statement s(db, "PRAGMA application_id");
  return s.step() ? s.integer(0) : 0;
}

// The names of the database's own tables, sorted.
std::vector<std::string> table_names(sqlite3* db) {
  Statement s(db, "SELECT name FROM sqlite_master WHERE type = 'table' AND name NOT LIKE 'sqlite_%' ORDER BY name");
  std::vector<std::string> out;
  while (s.step()) out.push_back(s.text(0));
  return out;
}

// Why the open database is not a cmgatlas history ("" when it is one, or empty): another program's application
// id, or tables that are not those of a history of schema version `v` (a history written before the id was set).
std::string foreign_database(sqlite3* db, int v) {
  const std::int64_t app = application_id(db);
  if (app == kApplicationId) return "";
  if (app != 0) return "application id " + std::to_string(app) + " is another program's, not cmgatlas's";
  const std::vector<std::string> tables = table_names(db);
  if (tables.empty() && v == 0) return "";
  if (tables == std::vector<std::string>{"metrics", "runs", "stages"} && v >= 1) return "";
  std::string names;
  for (const std::string& t : tables) names += (names.empty() ? "" : ", ") + t;
  return "is not a cmgatlas history (it holds " + (names.empty() ? std::string("no tables") : "tables " + names) +
         ", user_version " + std::to_string(v) + "); it is left unchanged, so give another --history";
}

constexpr const char* kRunColumns =
    "SELECT id, commit_id, version, date, preset, scenario_hash, total_wall_time_s, failed_stages, failures, "
    "regressions, cache_hits FROM runs";

HistoryRun run_row(const Statement& s) {
  HistoryRun r;
  r.id = s.integer(0), r.commit = s.text(1), r.version = s.text(2), r.date = static_cast<std::time_t>(s.integer(3));
  r.preset = s.text(4), r.scenario_hash = s.text(5), r.total_wall_time_s = s.real(6);
  r.failed_stages = static_cast<int>(s.integer(7)), r.failures = static_cast<int>(s.integer(8));
  r.regressions = static_cast<int>(s.integer(9)), r.cache_hits = static_cast<int>(s.integer(10));
  return r;
}

}  // namespace

History::History(const std::filesystem::path& file, const std::string& field) : file_(file) {
  std::error_code ec;
  if (file.has_parent_path()) std::filesystem::create_directories(file.parent_path(), ec);
  std::string why;
  if (sqlite3_open_v2(file.c_str(), &db_, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE, nullptr) != SQLITE_OK) {
    why = db_ ? sqlite3_errmsg(db_) : "cannot be opened";
  } else {
    sqlite3_busy_timeout(db_, kBusyTimeoutMs);
    try {
      exec(db_, "PRAGMA foreign_keys = ON");
      Transaction t(db_);  // the check and the migrations under one write lock: two new runs migrate once
      const int v = user_version(db_);
      const std::int64_t app = application_id(db_);
      if (v > kSchemaVersion && (app == kApplicationId || app == 0)) {
        why = "schema version " + std::to_string(v) + " is newer than this cmgatlas's (" +
              std::to_string(kSchemaVersion) + "); use a newer cmgatlas or another history file";
      } else if (why = foreign_database(db_, v); why.empty()) {
        for (int k = v; k < kSchemaVersion; ++k) exec(db_, kMigrations[k]);
        if (v < kSchemaVersion) exec(db_, ("PRAGMA user_version = " + std::to_string(kSchemaVersion)).c_str());
        if (application_id(db_) != kApplicationId)
          exec(db_, ("PRAGMA application_id = " + std::to_string(kApplicationId)).c_str());
        t.commit();
      }
    } catch (const SqliteError& e) {  // the transaction has rolled back
      why = e.sqlite_message() + " (is it a cmgatlas history?)";
    } catch (const std::exception& e) {
      why = std::string(e.what()) + " (is it a cmgatlas history?)";
    }
  }
  if (why.empty()) return;
  if (db_) sqlite3_close(db_), db_ = nullptr;
  throw InputError(field + " = " + file.string() + ": " + why);
}

History::~History() {
  if (!db_) return;
  if (pending_) sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);  // no report: no row
  sqlite3_close(db_);
}

std::filesystem::path History::default_file() { return StageCache::default_dir() / "history.sqlite"; }

int History::schema_version() const { return user_version(db_); }

void History::defer_until_publish() { deferred_ = true; }

void History::publish() {
  if (!pending_) return;
  exec(db_, "COMMIT");
  pending_ = false;
}

// A write in its own transaction, or, when deferred, in the one publish() ends.
void History::write(const std::function<void()>& body) {
  if (deferred_) {
    if (!pending_) exec(db_, "BEGIN IMMEDIATE"), pending_ = true;
    try {
      body();
    } catch (...) {  // nothing half-written is published
      sqlite3_exec(db_, "ROLLBACK", nullptr, nullptr, nullptr);
      pending_ = false;
      throw;
    }
    return;
  }
  Transaction t(db_);
  body();
  t.commit();
}

std::int64_t History::record(const HistoryRun& run) {
  std::int64_t id = 0;
  write([&] { id = insert_run(run); });
  return id;
}

std::int64_t History::insert_run(const HistoryRun& run) {
  Statement ins(db_,
                "INSERT INTO runs (commit_id, version, date, preset, scenario_hash, total_wall_time_s, failed_stages, "
                "failures, regressions, cache_hits) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?)");
  ins.bind(1, run.commit).bind(2, run.version).bind(3, static_cast<std::int64_t>(run.date)).bind(4, run.preset);
  ins.bind(5, run.scenario_hash).bind(6, run.total_wall_time_s).bind(7, run.failed_stages).bind(8, run.failures);
  ins.bind(9, run.regressions).bind(10, run.cache_hits).run();
  const std::int64_t id = sqlite3_last_insert_rowid(db_);
  Statement m(db_,
              "INSERT INTO metrics (run_id, name, value, tolerance, relative, measured) VALUES (?, ?, ?, ?, ?, ?)");
  for (const auto& [name, metric] : run.metrics) {
    const auto it = run.measured.find(name);
    m.bind(1, id).bind(2, name).bind(3, metric.value).bind(4, metric.tolerance).bind(5, metric.relative ? 1 : 0);
    m.bind(6, it == run.measured.end() || it->second ? 1 : 0).run();
  }
  Statement st(db_,
               "INSERT INTO stages (run_id, position, name, status, wall_time_s, computed_wall_time_s) VALUES (?, ?, "
               "?, ?, ?, ?)");
  for (size_t i = 0; i < run.stages.size(); ++i) {
    const HistoryStage& s = run.stages[i];
    st.bind(1, id).bind(2, static_cast<std::int64_t>(i)).bind(3, s.name).bind(4, s.status).bind(5, s.wall_time_s);
    st.bind(6, s.computed_wall_time_s).run();
  }
  return id;
}

void History::amend_failures(std::int64_t id, int failed_stages, int failures) {
  write([&] {
    Statement u(db_, "UPDATE runs SET failed_stages = ?, failures = ? WHERE id = ?");
    u.bind(1, failed_stages).bind(2, failures).bind(3, id).run();
    Statement m(db_, "UPDATE metrics SET value = ? WHERE run_id = ? AND name = 'report.failures'");
    m.bind(1, static_cast<double>(failures)).bind(2, id).run();
  });
}

void History::load_details(HistoryRun& r) const {
  Statement m(db_, "SELECT name, value, tolerance, relative, measured FROM metrics WHERE run_id = ?");
  m.bind(1, r.id);
  while (m.step()) {
    r.metrics[m.text(0)] = {m.real(1), m.real(2), m.integer(3) != 0};
    r.measured[m.text(0)] = m.integer(4) != 0;
  }
  Statement s(db_,
              "SELECT name, status, wall_time_s, computed_wall_time_s FROM stages WHERE run_id = ? ORDER BY position");
  s.bind(1, r.id);
  while (s.step()) r.stages.push_back({s.text(0), s.text(1), s.real(2), s.real(3)});
}

std::vector<HistoryRun> History::recent(size_t n, const std::string& preset, const std::string& scenario_hash,
                                        std::int64_t up_to_id) const {
  const std::string sql = std::string(kRunColumns) +
                          " WHERE (?1 = '' OR preset = ?1) AND (?3 = '' OR scenario_hash = ?3) AND (?4 = 0 OR id <= ?4)"
                          " ORDER BY id DESC LIMIT ?2";
  Statement s(db_, sql.c_str());
  s.bind(1, preset).bind(2, static_cast<std::int64_t>(n)).bind(3, scenario_hash).bind(4, up_to_id);
  std::vector<HistoryRun> out;
  while (s.step()) out.insert(out.begin(), run_row(s));
  for (HistoryRun& r : out) load_details(r);
  return out;
}

HistoryRun History::find(const std::string& which, const std::string& preset, const std::string& scenario_hash,
                         const std::string& field) const {
  const bool last = which == "last";
  if (!last && (which.size() < 4 || which.find_first_not_of("0123456789abcdef") != std::string::npos))
    throw InputError(field + " = " + which + ": a folder, \"last\" or a commit (at least 4 hex digits) expected");
  const std::string sql = std::string(kRunColumns) + " WHERE preset = ?1 AND scenario_hash = ?4" +
                          (last ? "" : " AND substr(commit_id, 1, ?3) = ?2") + " ORDER BY id DESC LIMIT 1";
  Statement s(db_, sql.c_str());
  s.bind(1, preset).bind(4, scenario_hash);
  if (!last) s.bind(2, which).bind(3, static_cast<std::int64_t>(which.size()));
  if (!s.step())
    throw InputError(field + " = " + which + ": " +
                     (last ? "no earlier run of preset " + preset + " and this scenario"
                           : "no run of preset " + preset + " and this scenario at that commit") +
                     " in " + file_.string());
  HistoryRun r = run_row(s);
  load_details(r);
  return r;
}

std::vector<MetricTrend> metric_trends(const std::vector<HistoryRun>& runs) {
  std::map<std::string, MetricTrend> by_name;
  for (size_t i = 0; i < runs.size(); ++i)
    for (const auto& [name, m] : runs[i].metrics) {
      MetricTrend& t = by_name[name];
      t.name = name;
      t.values.resize(runs.size());
      const auto measured = runs[i].measured.find(name);
      if (measured == runs[i].measured.end() || measured->second) t.values[i] = m.value;
    }
  std::vector<MetricTrend> out;
  for (auto& [name, t] : by_name) {
    t.values.resize(runs.size());
    std::optional<double> previous;
    for (size_t i = 0; i < runs.size() && !t.first_move; ++i) {
      if (!t.values[i]) continue;
      if (previous && beyond_tolerance(runs[i].metrics.at(name), *previous)) t.first_move = i;
      previous = t.values[i];
    }
    out.push_back(std::move(t));
  }
  return out;
}

}  // namespace cmgatlas::atlas
