#include "app/progress.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <mutex>

namespace cmgatlas::app {
namespace {

// A status line is redrawn at most this often [s]: a terminal keeps up, and the line stays readable.
constexpr double kRedrawS = 0.1;

std::mutex g_progress_mutex;

}  // namespace

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

Progress::Progress(std::string label, bool quiet)
    : label_(std::move(label)), quiet_(quiet), tty_(stderr_is_terminal()) {}

void Progress::update(size_t done, size_t total) {
  if (quiet_ || total == 0) return;
  std::lock_guard<std::mutex> lock(g_progress_mutex);
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  const double frac = static_cast<double>(done) / static_cast<double>(total);
  if (tty_) {
    if (done != total && now - last_s_ < kRedrawS) return;
    last_s_ = now;
    const int width = 30, filled = static_cast<int>(frac * width);
    std::fprintf(stderr, "\r%s [%s%s] %zu/%zu", label_.c_str(), std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), done, total);
    std::fflush(stderr);
  } else {
    const int decile = static_cast<int>(frac * 10.0);
    if (decile == last_decile_ || (decile % 5 != 0 && done != total)) return;  // 0%, 50%, 100%
    last_decile_ = decile;
    std::fprintf(stderr, "%s: %zu/%zu\n", label_.c_str(), done, total);
  }
}

void Progress::finish() {
  if (quiet_ || finished_) return;
  finished_ = true;
  if (tty_) std::fprintf(stderr, "\n");
}

atlas::ProgressFn ProgressBars::callback() {
  return [this](const std::string& label, size_t done, size_t total) {
    static std::mutex m;
    std::lock_guard<std::mutex> lock(m);
    if (label != label_) {
      if (current_) current_->finish();
      current_ = std::make_unique<Progress>(label, quiet_);
      label_ = label;
    }
    current_->update(done, total);
  };
}

void ProgressBars::finish() {
  if (current_) current_->finish();
  current_.reset();
  label_.clear();
}

std::string clock_text(double seconds) {
  const long t = std::lround(std::max(0.0, seconds));
  char b[32];
  if (t >= 3600)
    std::snprintf(b, sizeof b, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
  else
    std::snprintf(b, sizeof b, "%ld:%02ld", t / 60, t % 60);
  return b;
}

StageProgress::StageProgress(bool quiet) : quiet_(quiet), tty_(stderr_is_terminal()) {}

atlas::StageEventFn StageProgress::callback() {
  if (quiet_) return {};
  return [this](const atlas::StageEvent& e) { draw(e); };
}

namespace {

// "12:03 elapsed, about 1:10 left" of a stage event.
std::string times_text(const atlas::StageEvent& e) {
  std::string times = clock_text(e.elapsed_s) + " elapsed";
  if (e.remaining_s)
    times +=
        std::string(e.remaining_is_lower_bound ? ", at least " : ", about ") + clock_text(*e.remaining_s) + " left";
  return times;
}

// A finished stage's line: its status, its time unless cached, its message when it failed, and its cache notes.
std::string end_text(const atlas::StageRecord& r) {
  std::string line = r.status();
  if (r.ok) line += r.cache == atlas::CacheUse::kHit ? "" : " in " + atlas::fixed_text(r.wall_time_s, 1) + " s";
  if (!r.ok) line += ": " + r.message;
  if (!r.cache_note.empty()) line += " (" + r.cache_note + ")";
  if (!r.store_note.empty()) line += " (" + r.store_note + ")";
  return line;
}

}  // namespace

// Whether a stage's work event is drawn: on a terminal at most every kRedrawS (and at the end), in a log the half-way
// mark and the end of the stage's own work.
bool StageProgress::work_drawn(const atlas::StageEvent& e) {
  const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  const bool milestone =
      e.total > 0 && e.done > 0 && (e.done == e.total || e.done * 2 / e.total != (e.done - 1) * 2 / e.total);
  if (tty_ ? now - last_draw_s_ < kRedrawS && e.done != e.total : !milestone) return false;
  last_draw_s_ = now;
  return true;
}

void StageProgress::draw(const atlas::StageEvent& e) {
  using Kind = atlas::StageEvent::Kind;
  std::lock_guard<std::mutex> lock(g_progress_mutex);
  const std::string where = "[" + std::to_string(e.index) + "/" + std::to_string(e.count) + "] " + e.stage;
  std::string line;
  if (e.kind == Kind::kEnd) {
    line = where + ": " + end_text(*e.record) + " | " + times_text(e);
  } else if (e.kind == Kind::kStart) {
    if (!tty_) {
      std::fprintf(stderr, "report %s ...\n", where.c_str());
      return;
    }
    line = where + " ... | " + times_text(e);
  } else {
    if (!work_drawn(e)) return;
    line = where + (e.work.empty() ? "" : ": " + e.work) + " " + std::to_string(e.done) + "/" +
           std::to_string(e.total) + " | " + times_text(e);
  }
  if (!tty_) {
    std::fprintf(stderr, "report %s\n", line.c_str());
    return;
  }
  // A finished stage stays as a line; the running one is the status line, redrawn.
  std::fprintf(stderr, "\r\033[K%s%s", line.c_str(), e.kind == Kind::kEnd ? "\n" : "");
  status_line_ = e.kind != Kind::kEnd;
  std::fflush(stderr);
}

void StageProgress::finish() {
  if (quiet_ || !tty_ || !status_line_) return;
  std::fprintf(stderr, "\r\033[K");
  status_line_ = false;
}

}  // namespace cmgatlas::app
