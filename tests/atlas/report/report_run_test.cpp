#include <filesystem>
#include <string>

#include <doctest/doctest.h>

#include "atlas/report/report_run.h"
#include "errors/input_error.h"

using namespace cmgatlas;
using namespace cmgatlas::atlas;

namespace {

std::string message_of(const ReportRun& run) {
  try {
    validate(run);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("validate(ReportRun): the library checks a run's jobs and folders, naming the library's quantities") {
  const std::filesystem::path base = std::filesystem::path(CMGATLAS_TEST_TMP) / "report_run_validate";
  ReportRun run;
  run.out = base / "out";
  run.cache_dir = base / "cache";
  run.history = base / "history.sqlite";
  CHECK(message_of(run).empty());
  CHECK_FALSE(std::filesystem::exists(base / "out"));  // validation touches no file

  ReportRun jobs = run;
  jobs.request.jobs = 0;
  CHECK(message_of(jobs) == "jobs = 0: must be in [1, 256]");
  jobs.request.jobs = 257;
  CHECK(message_of(jobs).rfind("jobs = 257: must be in [1, 256]", 0) == 0);
  jobs.request.jobs = 256;
  CHECK(message_of(jobs).empty());

  ReportRun dot = run;
  dot.out = ".";
  CHECK(message_of(dot).rfind("out = ", 0) == 0);

  ReportRun in_cache = run;
  in_cache.out = base / "cache" / "report";
  const std::string m = message_of(in_cache);
  CHECK(m.rfind("out = ", 0) == 0);
  CHECK(m.find("cache") != std::string::npos);

  ReportRun holds_history = run;
  holds_history.out = base;  // the history's file lies inside the output folder
  holds_history.cache_dir.reset();
  CHECK(message_of(holds_history).find("history") != std::string::npos);

  ReportRun flags = in_cache;  // a caller's names instead of the library's
  flags.fields = {"--out", "--cache", "--history", "--maps", "--baseline", "--jobs"};
  CHECK(message_of(flags).rfind("--out = ", 0) == 0);
  CHECK(message_of(flags).find("--cache") != std::string::npos);

  ReportRun maps = run;
  maps.maps = base / "out" / "maps";  // the maps it reads inside the folder it replaces
  CHECK(message_of(maps).find("maps") != std::string::npos);
}
