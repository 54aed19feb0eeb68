// The run history (SQLite): migrations, records, lookups and trends.

#include <sqlite3.h>

#include <filesystem>
#include <string>

#include <doctest/doctest.h>

#include "atlas/history/run_history.h"
#include "errors/input_error.h"
#include "test_support.h"

namespace fs = std::filesystem;
using cmgatlas::InputError;
using namespace cmgatlas::atlas;

namespace {

std::string fresh_file(const std::string& name) {
  const fs::path p = fs::path(CMGATLAS_TEST_TMP) / "history_unit" / name;
  fs::create_directories(p.parent_path());
  fs::remove(p);
  return p.string();
}

void exec(const std::string& file, const std::string& sql) {
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(file.c_str(), &db) == SQLITE_OK);
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  CHECK_MESSAGE(rc == SQLITE_OK, (err ? err : ""));
  sqlite3_free(err);
  sqlite3_close(db);
}

HistoryRun run_with(const std::string& commit, double mean, double per_solve, bool measured) {
  HistoryRun r;
  r.commit = commit, r.preset = "quick", r.scenario_hash = "s", r.date = 1800000000;
  r.metrics["table3.approx.mean_T_s.30deg"] = {mean, 1e-6, true};
  r.metrics["report.failures"] = {0.0, 0.0, false};
  r.metrics["table4.free.optimal_s.30deg"] = {per_solve, 3.0, true};
  r.measured["table4.free.optimal_s.30deg"] = measured;
  r.stages = {{"approximate map", "ok", 0.5, 0.5}, {"optimal map (final gimbals free)", "cached", 0.01, 90.0}};
  return r;
}

}  // namespace

TEST_CASE("A schema-1 history is migrated to schema 2 in place, its runs kept") {
  const std::string f = fresh_file("v1.sqlite");
  // A database as schema 1 wrote it (the first migration's tables, user_version 1), with one run.
  exec(f, R"sql(
CREATE TABLE runs (id INTEGER PRIMARY KEY AUTOINCREMENT, commit_id TEXT NOT NULL, date INTEGER NOT NULL,
  preset TEXT NOT NULL, scenario_hash TEXT NOT NULL, total_wall_time_s REAL NOT NULL, failed_stages INTEGER NOT NULL,
  failures INTEGER NOT NULL, regressions INTEGER NOT NULL);
CREATE TABLE metrics (run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE, name TEXT NOT NULL,
  value REAL NOT NULL, tolerance REAL NOT NULL, relative INTEGER NOT NULL, PRIMARY KEY (run_id, name));
CREATE TABLE stages (run_id INTEGER NOT NULL REFERENCES runs(id) ON DELETE CASCADE, position INTEGER NOT NULL,
  name TEXT NOT NULL, status TEXT NOT NULL, wall_time_s REAL NOT NULL, PRIMARY KEY (run_id, position));
INSERT INTO runs VALUES (1, 'abc123def456', 1790000000, 'paper', 'h', 201.5, 0, 0, 0);
INSERT INTO metrics VALUES (1, 'table3.approx.mean_T_s.30deg', 7.185, 1e-6, 1);
INSERT INTO stages VALUES (1, 0, 'approximate map', 'ok', 0.9);
PRAGMA user_version = 1;
)sql");
  History h(f);
  CHECK(h.schema_version() == 2);
  const std::vector<HistoryRun> runs = h.recent(10);
  REQUIRE(runs.size() == 1);
  CHECK(runs[0].commit == "abc123def456");
  CHECK(runs[0].metrics.at("table3.approx.mean_T_s.30deg").value == 7.185);
  CHECK(runs[0].measured.at("table3.approx.mean_T_s.30deg"));  // schema 1 had only measured metrics
  REQUIRE(runs[0].stages.size() == 1);
  CHECK(runs[0].stages[0].computed_wall_time_s == 0.9);  // schema 1's wall time is what computing took
  CHECK(runs[0].cache_hits == 0);
  // New runs go after it.
  CHECK(h.record(run_with("0123456789ab", 7.2, 0.1, true)) == 2);
  CHECK(h.find("abc1", "paper", "h", "--baseline").id == 1);
}

TEST_CASE("A newer schema, or a file that is not a database, is refused with the file named and left unchanged") {
  const std::string newer = fresh_file("v99.sqlite");
  exec(newer, "CREATE TABLE x (a); PRAGMA user_version = 99;");
  const std::string before = cmgatlas::test::read_text(newer);
  CHECK_THROWS_WITH_AS(History{newer}, doctest::Contains("schema version 99 is newer than this cmgatlas's (2)"),
                       InputError);
  CHECK(cmgatlas::test::read_text(newer) == before);
  const std::string text = fresh_file("text.sqlite");
  std::ofstream(text) << "this is not a database, it is a text file of some length to be sure of it\n";
  const std::string named = "--history = " + text + ": ";
  CHECK_THROWS_WITH_AS((History{text, "--history"}), doctest::Contains(named.c_str()), InputError);
  // SQLite's own message follows the file, without the "history: " of the error inside.
  const std::string message = cmgatlas::test::input_error_of([&] { History(text, "--history"); });
  CHECK(message == named + "file is not a database (is it a cmgatlas history?)");
}

TEST_CASE("Runs are recorded whole and found by last or by a commit prefix, and the wrong preset finds none") {
  const std::string f = fresh_file("runs.sqlite");
  History h(f);
  CHECK(h.schema_version() == 2);
  h.record(run_with("aaaa11112222", 7.0, 0.1, true));
  h.record(run_with("bbbb33334444", 7.0, 0.2, false));
  const HistoryRun last = h.find("last", "quick", "s", "--baseline");
  CHECK(last.commit == "bbbb33334444");
  CHECK_FALSE(last.measured.at("table4.free.optimal_s.30deg"));
  CHECK(last.stages.at(1).status == "cached");
  CHECK(last.stages.at(1).computed_wall_time_s == 90.0);
  CHECK(h.find("aaaa", "quick", "s", "--baseline").commit == "aaaa11112222");
  CHECK_THROWS_WITH_AS(h.find("cccc", "quick", "s", "--baseline"),
                       doctest::Contains("no run of preset quick and this scenario at that commit"), InputError);
  CHECK_THROWS_WITH_AS(h.find("last", "paper", "s", "--baseline"),
                       doctest::Contains("no earlier run of preset paper and this scenario"), InputError);
  CHECK_THROWS_WITH_AS(h.find("xyz!", "quick", "s", "--baseline"), doctest::Contains("a folder, \"last\" or a commit"),
                       InputError);
  CHECK(h.recent(10, "quick", "other scenario").empty());
  CHECK(h.recent(1, "quick").at(0).commit == "bbbb33334444");
}

TEST_CASE("A trend marks the first run where a metric moved beyond its tolerance from the run before") {
  std::vector<HistoryRun> runs = {run_with("c1", 7.0, 0.10, true), run_with("c2", 7.0000001, 0.11, true),
                                  run_with("c3", 7.1, 0.12, true), run_with("c4", 7.0, 5.0, false),
                                  run_with("c5", 7.0, 0.4, true)};
  for (size_t i = 0; i < runs.size(); ++i) runs[i].id = static_cast<std::int64_t>(i + 1);
  std::map<std::string, MetricTrend> t;
  for (const MetricTrend& m : metric_trends(runs)) t[m.name] = m;
  // 7.0000001 is within 1e-6 relative of 7.0; 7.1 is not: run 3 (index 2).
  CHECK(t.at("table3.approx.mean_T_s.30deg").first_move == size_t{2});
  CHECK_FALSE(t.at("report.failures").first_move);
  // The cached run's per-solve time (5.0) was not measured then: absent, and no move. 0.4 is within 3x of 0.12 (0.8
  // would not be).
  const MetricTrend& solve = t.at("table4.free.optimal_s.30deg");
  CHECK_FALSE(solve.values[3].has_value());
  CHECK(solve.values[4] == 0.4);
  CHECK_FALSE(solve.first_move);
}

TEST_CASE("Another program's SQLite database is refused as a history, unchanged") {
  // Tables of its own (a reference manager's, say): no cmgatlas table is added to it.
  const std::string f = fresh_file("foreign.sqlite");
  exec(f, "CREATE TABLE papers (id INTEGER PRIMARY KEY, title TEXT); INSERT INTO papers VALUES (1, 'CMGs');");
  const std::string before = cmgatlas::test::read_text(f);
  try {
    History h(f, "--history");
    FAIL("a foreign database was opened as a history");
  } catch (const InputError& e) {
    const std::string m = e.what();
    CHECK_MESSAGE(m.find("--history = " + f + ": is not a cmgatlas history (it holds tables papers") == 0, m);
  }
  CHECK(cmgatlas::test::read_text(f) == before);
  // Another program's application id, even with no tables.
  const std::string g = fresh_file("foreign_id.sqlite");
  exec(g, "PRAGMA application_id = 1234;");
  CHECK_THROWS_WITH_AS(History(g, "--history"), doctest::Contains("application id 1234 is another program's"),
                       InputError);
  // A history this program made carries its id, and opens again.
  const std::string ours = fresh_file("ours.sqlite");
  { History h(ours); }
  sqlite3* db = nullptr;
  REQUIRE(sqlite3_open(ours.c_str(), &db) == SQLITE_OK);
  sqlite3_stmt* s = nullptr;
  REQUIRE(sqlite3_prepare_v2(db, "PRAGMA application_id", -1, &s, nullptr) == SQLITE_OK);
  REQUIRE(sqlite3_step(s) == SQLITE_ROW);
  CHECK(sqlite3_column_int64(s, 0) == 0x434D4741);
  sqlite3_finalize(s);
  sqlite3_close(db);
  CHECK_NOTHROW(History{ours});
}

TEST_CASE("A deferred record is seen by its own run, and by others only once published") {
  const std::string f = fresh_file("deferred.sqlite");
  {
    History writer(f);
    writer.defer_until_publish();
    const std::int64_t id = writer.record(run_with("aaaa1111", 7.0, 1.0, true));
    writer.amend_failures(id, 1, 2);
    CHECK(writer.recent(10).size() == 1);  // the run's own view (the History section) holds it
    // Closed without publish(): the report was never put in place, so no row.
  }
  History reader(f);
  CHECK(reader.recent(10).empty());
  {
    History writer(f);
    writer.defer_until_publish();
    writer.record(run_with("bbbb2222", 7.0, 1.0, true));
    writer.publish();
  }
  const std::vector<HistoryRun> runs = History(f).recent(10);
  REQUIRE(runs.size() == 1);
  CHECK(runs[0].commit == "bbbb2222");
}
