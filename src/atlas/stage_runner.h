#pragma once

#include <functional>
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
};

/// Runs pipeline stages each in a child process, so that a stage that throws, exits or dies on a signal (a crash in a
/// third-party library included) is recorded as failed and the run goes on. The child dies with the parent.
/// For tests, the environment variable CMGATLAS_FAULT_STAGE = NAME makes stage NAME raise SIGSEGV.
class StageRunner {
 public:
  explicit StageRunner(bool quiet) : quiet_(quiet) {}

  /// Runs `body` (its output stream is captured into *captured when given) unless a stage named in `needs` failed.
  /// Returns whether it ran and returned 0.
  bool run(const std::string& name, const std::function<int(std::ostream&)>& body,
           const std::vector<std::string>& needs = {}, std::string* captured = nullptr);

  const std::vector<StageRecord>& records() const { return records_; }
  /// "stage NAME: message" for every failed or skipped stage.
  std::vector<std::string> failure_messages() const;
  int failed_count() const;

 private:
  bool has_failed(const std::string& name) const;
  bool quiet_;
  std::vector<StageRecord> records_;
};

}  // namespace cmgatlas::atlas
