#pragma once

#include <chrono>
#include <exception>
#include <functional>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace cmgatlas::atlas {

/// How one pipeline stage went.
struct StageRecord {
  std::string name;
  bool ok = false;
  bool skipped = false;      ///< not run: a stage it needs failed
  std::string message;       ///< why it failed: the exception's text, the exit status or the signal
  double wall_time_s = 0.0;  ///< [s]
  std::string output;        ///< what a batch job returned

  static StageRecord named(std::string name) {
    StageRecord r;
    r.name = std::move(name);
    return r;
  }
};

/// One job of a batch: a leaf stage (a figure) that writes files and returns nothing.
struct BatchJob {
  std::string name;
  std::vector<std::string> needs;
  std::function<std::string()> body;  ///< writes its files; returns a short output for the record (or "")
};

/// Runs the pipeline's stages and keeps a record of each: whether it ran, how long, and why it failed. A stage whose
/// `needs` failed is skipped. Stages that compute typed results run in this process (an exception is their failure;
/// IPOPT's solves run in worker processes of their own); stages that only write files through third-party libraries
/// (CGAL, assimp, OSMesa, PLplot) run in child processes, so that a crash there is recorded and the run goes on.
/// For tests, the environment variable CMGATLAS_FAULT_STAGE = NAME injects a fault into stage NAME: SIGSEGV in a
/// child process (or in the solver workers of a stage that has them), an exception in this process.
class StageRunner {
 public:
  explicit StageRunner(bool quiet) : quiet_(quiet) {}

  /// In this process: `body()` unless a stage in `needs` failed. A throw, or a non-empty `failure(result)`, fails the
  /// stage. The result when it ran and did not fail. `body_takes_fault`: the body handles an injected fault itself.
  template <class T>
  std::optional<T> compute(const std::string& name, const std::vector<std::string>& needs,
                           const std::function<T()>& body, const std::function<std::string(const T&)>& failure = {},
                           bool body_takes_fault = false) {
    StageRecord rec = StageRecord::named(name);
    if (!start(rec, needs)) return std::nullopt;
    announce(name);
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<T> result;
    try {
      if (!body_takes_fault && fault_injected(name)) throw std::runtime_error("fault injected (CMGATLAS_FAULT_STAGE)");
      result = body();
      rec.message = failure ? failure(*result) : "";
    } catch (const std::exception& e) {
      rec.message = e.what();
    }
    rec.ok = result && rec.message.empty();
    finish(rec, t0);
    if (!rec.ok) result.reset();
    return result;
  }

  /// In a child process: runs `body` (its output stream is captured into *captured when given) unless a stage named
  /// in `needs` failed. Returns whether it ran and returned 0.
  bool run(const std::string& name, const std::function<int(std::ostream&)>& body,
           const std::vector<std::string>& needs = {}, std::string* captured = nullptr);

  /// The jobs, in order, in one child process (so that one context, a GL context for figures, serves them all); a
  /// job that throws is failed and the next goes on; a crash fails that job and a new child takes the rest.
  void run_batch(const std::vector<BatchJob>& jobs);

  /// Whether CMGATLAS_FAULT_STAGE names `name`.
  static bool fault_injected(const std::string& name);

  const std::vector<StageRecord>& records() const { return records_; }
  /// Whether stage `name` ran and succeeded.
  bool succeeded(const std::string& name) const;
  /// "stage NAME: message" for every failed or skipped stage.
  std::vector<std::string> failure_messages() const;
  int failed_count() const;

 private:
  bool start(StageRecord& rec, const std::vector<std::string>& needs);
  void announce(const std::string& name) const;  ///< "report: NAME ..." on stderr unless quiet
  void finish(StageRecord& rec, std::chrono::steady_clock::time_point t0);
  bool has_failed(const std::string& name) const;
  bool quiet_;
  std::vector<StageRecord> records_;
};

}  // namespace cmgatlas::atlas
