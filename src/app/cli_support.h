#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include <cxxopts.hpp>

#include "atlas/common.h"
#include "atlas/maps.h"
#include "atlas/runner.h"
#include "atlas/stages.h"
#include "config/scenario.h"
#include "errors/input_error.h"
#include "render/print_size.h"

namespace cmgatlas::app {

// The CLI is a client of the atlas layer.
using namespace cmgatlas::atlas;

/// "X,Y,Z" -> vector; throws InputError naming `field`.
Eigen::Vector3d parse_vector3(const std::string& text, const std::string& field);

/// The parts of `text` between each `sep` (a trailing `sep` gives an empty last part).
std::vector<std::string> split(const std::string& text, char sep);

/// "5,10,30" -> numbers; throws InputError naming `field`.
std::vector<double> parse_number_list(const std::string& text, const std::string& field);

/// The scenario from --config (validated) or the built-in preset, with any CMG array.
Scenario load_scenario(const std::optional<std::string>& config_path, const std::string& preset = "table2");

/// The optimal-solve flags shared by `optimal` and `map --optimal`, and their parsed options.
void add_optimal_options(cxxopts::Options& options);
OptimalOptions optimal_options_from(const cxxopts::ParseResult& r);

/// The printed-size flags of figures (render, plot, report): --column single|double, --width-mm, --height-mm,
/// --font-pt and --dpi, each over `size` (the command's default, which `defaults` describes in the help).
void add_print_options(cxxopts::Options& options, const std::string& defaults);
render::PrintSize print_size_from(const cxxopts::ParseResult& r, render::PrintSize size = {});

/// Writes "cmgatlas: MESSAGE" to stderr and returns `status`: a command that finished without the result it was
/// asked for says why (README, exit statuses).
int failure_status(const std::string& message, int status = 1);

/// The message with a leading library name from `fields` replaced by its flag.
std::string flag_message(const std::string& message, const std::vector<std::pair<std::string, std::string>>& fields);

/// `f()`, with the library's name of a quantity in an InputError replaced by the CLI's flag for it: the atlas layer
/// says "map.grid = x: ...", the map command "--grid = x: ...". `fields` maps library names to flags.
template <class F>
auto with_flags(const std::vector<std::pair<std::string, std::string>>& fields, F f) -> decltype(f()) {
  try {
    return f();
  } catch (const InputError& e) {
    throw InputError(flag_message(e.what(), fields));
  }
}
template <class F>
auto with_flag(const std::string& flag, F f) -> decltype(f()) {
  return with_flags({{flag.substr(2), flag}}, f);
}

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

/// The time-map slices of --map DIR (a user's map folder), or of the scenario's approximate map computed now.
std::vector<atlas::TimemapSlice> timemap_slices_for(const cxxopts::ParseResult& r, const Scenario& scenario);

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

/// The stage cache folder of --cache, else the default (XDG_CACHE_HOME/cmgatlas or ~/.cache/cmgatlas).
std::filesystem::path cache_dir_flag(const cxxopts::ParseResult& r);

/// "M:SS" (or "H:MM:SS") of a number of seconds.
std::string clock_text(double seconds);

}  // namespace cmgatlas::app
