#pragma once

#include <cstddef>
#include <memory>
#include <string>

#include "atlas/common.h"
#include "atlas/runner.h"

namespace cmgatlas::app {

/// True when stderr is a terminal (progress bars) rather than a log.
bool stderr_is_terminal();

/// Progress for long loops: a redrawn bar on a terminal, a few plain lines otherwise, nothing when quiet.
class Progress {
 public:
  Progress(std::string label, bool quiet);
  void update(size_t done, size_t total);  ///< thread-safe
  void finish();

 private:
  std::string label_;
  bool quiet_, tty_;
  double last_s_ = -1.0;
  int last_decile_ = -1;
  bool finished_ = false;
};

/// Progress of the atlas layer's labelled stages: one Progress per label, the previous finished when the label
/// changes.
class ProgressBars {
 public:
  explicit ProgressBars(bool quiet) : quiet_(quiet) {}
  ~ProgressBars() { finish(); }  // a command that throws ends the bar's line before its error
  atlas::ProgressFn callback();
  void finish();

 private:
  bool quiet_;
  std::string label_;
  std::unique_ptr<Progress> current_;
};

/// Progress of a whole pipeline run (the report): which stage, k of n, the time elapsed and an estimate of the time
/// left, cache hits shown as such. On a terminal a redrawn status line and a line per finished stage; in a log a line
/// per stage started and finished; nothing when quiet.
class StageProgress {
 public:
  explicit StageProgress(bool quiet);
  atlas::StageEventFn callback();
  void finish();

 private:
  void draw(const atlas::StageEvent& e);
  bool work_drawn(const atlas::StageEvent& e);
  bool quiet_, tty_;
  double last_draw_s_ = -1.0;
  bool status_line_ = false;
};

/// "M:SS" (or "H:MM:SS") of a number of seconds.
std::string clock_text(double seconds);

}  // namespace cmgatlas::app
