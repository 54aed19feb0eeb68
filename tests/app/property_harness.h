#pragma once

// The property tests' harness: a family of cases run against the real binary (process_runner.h, with a timeout), the
// exit-status property (exit 0, or 2 for a documented input error, or 1 only with a documented reason), and the
// checks every case makes of what a command left behind.

#include <doctest/doctest.h>
#include <unistd.h>

#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "app/property_generators.h"
#include "app/property_references.h"
#include "process_runner.h"

namespace cmgatlas::property {

namespace fs = std::filesystem;
using nlohmann::json;

using test::read_file;
using test::Result;
using test::run_binary;
using test::shell_quote;

// ---- Cases and the exit-status property -----------------------------------------------------------------------------

/// What a command may legitimately do besides exiting 0. A valid input must succeed, or fail only for a reason the
/// command documents: exit 1 counts only with one of `exit1_reasons` on stderr, never as "some error".
struct Expect {
  bool input_error_possible = false;    ///< exit 2 is legitimate here (e.g. a map too small for a surface)
  bool stage_failure_possible = false;  ///< exit 3 is documented (report: a stage failed)
  /// The command's documented run-time failures: the start of its stderr line after "cmgatlas: " (e.g. "optimal: no
  /// solution: "). Empty: exit 1 is a failure of the property.
  std::vector<std::string> exit1_reasons = {};
  std::optional<fs::path> out = std::nullopt;  ///< the command's --out: nothing there after exit 2, no *.tmp left
};

struct Run {
  std::vector<std::string> args, env;
  Result res;

  std::string command_line() const {
    std::string s;
    for (const auto& e : env) s += shell_quote(e) + " ";
    s += "cmgatlas";
    for (const auto& a : args) s += " " + shell_quote(a);
    return s;
  }
  bool ok() const { return !res.timed_out && !res.signaled && res.exit_code == 0; }
  /// The command's words that name it in the summary: "maneuver", "mesh singular", ...
  std::string name() const {
    std::string n = args.empty() ? "" : args[0];
    if (args.size() > 1 && (n == "mesh" || n == "render" || n == "plot")) n += " " + args[1];
    return n;
  }
};

inline std::string first_lines(const std::string& text, size_t n) {
  std::istringstream in(text);
  std::string line, out;
  for (size_t i = 0; i < n && std::getline(in, line); ++i) out += "    " + line + "\n";
  return out;
}

inline std::string last_lines(const std::string& text, size_t n) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  std::string out;
  for (size_t i = lines.size() > n ? lines.size() - n : 0; i < lines.size(); ++i) out += "    " + lines[i] + "\n";
  return out;
}

inline bool has_line_starting(const std::string& text, const std::string& prefix) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) return true;
  return false;
}

/// The first of `reasons` that a "cmgatlas: REASON..." line of `err` gives, if any.
inline std::optional<std::string> exit1_reason(const std::string& err, const std::vector<std::string>& reasons) {
  for (const auto& reason : reasons)
    if (has_line_starting(err, "cmgatlas: " + reason)) return reason;
  return std::nullopt;
}

inline std::string exit1_rule(const std::vector<std::string>& reasons) {
  if (reasons.empty()) return "no exit 1 (a run-time error) for a valid input: the command documents none here";
  std::string s = "exit 1 only for a documented reason: stderr has a line starting";
  for (size_t i = 0; i < reasons.size(); ++i) s += (i ? " or " : " ") + ("\"cmgatlas: " + reasons[i] + "\"");
  return s;
}

/// Every file under `dir` whose name ends in ".tmp" (a write_file_atomically that did not finish).
inline std::vector<std::string> leftover_tmp_files(const fs::path& dir) {
  std::vector<std::string> bad;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return bad;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    if (e.path().extension() == ".tmp") bad.push_back(e.path().string());
  return bad;
}

/// One family of property cases (one TEST_CASE): its folder, its counts, and a summary of what the commands did.
class Family {
 public:
  explicit Family(std::string name)
      : name_(std::move(name)),
        dir_(fs::path(CMGATLAS_TEST_TMP) / "property" / (name_ + "." + std::to_string(getpid()))) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~Family() {
    std::ostringstream o;
    o << "property " << name_ << ": " << cases_ << " cases, " << runs_ << " command runs, " << wall_s_
      << " s in commands (CMGATLAS_PROPERTY_SEED=" << seed() << ")\n";
    for (const auto& [k, n] : outcomes_) o << "  " << k << ": " << n << "\n";
    for (auto it = slowest_.rbegin(); it != slowest_.rend(); ++it)
      o << "  slow: " << it->first << " s, " << it->second << "\n";
    for (const auto& [m, where] : messages_) o << "  seen on stderr: " << m << "\n      (" << where << ")\n";
    if (failures_ == 0 && !env("CMGATLAS_PROPERTY_KEEP"))
      fs::remove_all(dir_);
    else
      o << "  kept the cases' folders under " << dir_.string() << "\n";
    MESSAGE(o.str());
  }
  Family(const Family&) = delete;
  Family& operator=(const Family&) = delete;

  const std::string& name() const { return name_; }
  const fs::path& dir() const { return dir_; }
  /// Counts a run of case `index`; the first of each distinct failure message is kept with its command line.
  void note(const Run& r, int index) {
    ++runs_;
    wall_s_ += r.res.wall_s;
    ++outcomes_[r.name() + " -> " + r.res.status_text()];
    slowest_.emplace(r.res.wall_s, "case " + std::to_string(index) + ": " + r.command_line());
    if (slowest_.size() > 3) slowest_.erase(slowest_.begin());
    if (r.ok() || messages_.size() >= 16) return;
    std::string first, line;
    std::istringstream in(r.res.err);
    while (first.empty() && std::getline(in, line))
      if (line.rfind("cmgatlas:", 0) == 0) first = line;
    if (first.empty()) first = "(no cmgatlas: line) " + r.res.status_text() + " from " + r.name();
    messages_.try_emplace(first.substr(0, 200), "case " + std::to_string(index) + ": " + r.command_line());
  }
  void count_case(int failures) { ++cases_, failures_ += failures; }

 private:
  std::string name_;
  fs::path dir_;
  int cases_ = 0, runs_ = 0, failures_ = 0;
  double wall_s_ = 0.0;
  std::map<std::string, int> outcomes_;
  std::map<std::string, std::string> messages_;  ///< first stderr line -> where it was first seen
  std::multimap<double, std::string> slowest_;   ///< the three slowest runs: wall time -> where
};

/// One random case: its generator, its scenario (written to case.toml in its own folder), and checks whose failure
/// messages carry everything needed to reproduce it.
class Case {
 public:
  Case(Family& family, int index)
      : rng(seed(), family.name(), index),
        dir(family.dir() / ("case-" + std::to_string(index))),
        family_(family),
        index_(index) {
    fs::create_directories(dir);
    scenario = random_scenario(rng);
    toml = scenario.toml();
    std::ofstream(dir / "case.toml") << toml;
  }
  ~Case() {
    family_.count_case(failures);
    if (failures == 0 && !env("CMGATLAS_PROPERTY_KEEP")) {
      fs::remove_all(dir);
      return;
    }
    // A kept case keeps its scenario and small outputs; a long maneuver's CSV can be hundreds of MB.
    std::error_code ec;
    std::vector<fs::path> big;
    for (const auto& e : fs::recursive_directory_iterator(dir, ec))
      if (e.is_regular_file(ec) && e.file_size(ec) > (16u << 20)) big.push_back(e.path());
    for (const auto& p : big) fs::remove(p, ec);
  }
  Case(const Case&) = delete;
  Case& operator=(const Case&) = delete;

  int index() const { return index_; }

  /// Replaces the random scenario (and case.toml) with `s`.
  void set_scenario(const Scenario& s) {
    scenario = s;
    toml = s.toml();
    std::ofstream(dir / "case.toml") << toml;
  }

  /// Runs the binary in the case's folder (paths in `args` are relative to it) and checks the exit-status property.
  Run run(std::vector<std::string> args, const Expect& expect = {}, std::vector<std::string> env_vars = {}) {
    Run r{std::move(args), std::move(env_vars), {}};
    r.res = run_binary(binary(), r.args, r.env, dir, timeout_s());
    family_.note(r, index_);
    check_status(r, expect);
    return r;
  }

  /// Records a failed property with the seed, the case, the command line, what it printed and the scenario.
  bool check(bool ok, const std::string& property, const Run& r) {
    if (ok) return true;
    ++failures;
    std::ostringstream o;
    o << "PROPERTY FAILED: " << property << "\n  family " << family_.name() << ", case " << index_
      << "; reproduce with CMGATLAS_PROPERTY_SEED=" << seed() << " CMGATLAS_PROPERTY_CASE=" << index_
      << "\n  command (in a folder holding case.toml below): " << r.command_line()
      << "\n  result: " << r.res.status_text() << " after " << r.res.wall_s << " s\n  stderr (last lines):\n"
      << last_lines(r.res.err, 12) << "  stdout (first lines):\n"
      << first_lines(r.res.out, 30) << "  case.toml:\n"
      << toml;
    FAIL_CHECK(o.str());
    return false;
  }

  /// stdout as JSON, checked: it parses, holds no NaN/Infinity token and no non-finite number.
  std::optional<json> json_out(const Run& r) { return parse_checked(r.res.out, "stdout of --json", r); }

  /// A JSON file the command wrote, checked like json_out.
  std::optional<json> json_file(const fs::path& p, const Run& r) {
    if (!check(fs::exists(dir / p), p.string() + " exists after exit 0", r)) return std::nullopt;
    return parse_checked(read_file(dir / p), p.string(), r);
  }

  /// A number field of a JSON object, with a failed check when it is missing or not a number.
  std::optional<double> number(const json& j, const std::string& key, const Run& r) {
    if (!check(j.is_object() && j.contains(key) && j[key].is_number(), "\"" + key + "\" is a number", r))
      return std::nullopt;
    return j[key].get<double>();
  }

  Rng rng;
  fs::path dir;  ///< the case's folder, the commands' working directory
  Scenario scenario;
  std::string toml;
  int failures = 0;

 private:
  Family& family_;
  int index_;

  std::optional<json> parse_checked(const std::string& text, const std::string& what, const Run& r) {
    if (!check(!has_non_finite_token(text), what + " has no NaN/Infinity token", r)) return std::nullopt;
    json j = json::parse(text, nullptr, false);
    if (!check(!j.is_discarded(), what + " parses as JSON", r)) return std::nullopt;
    std::vector<std::string> bad;
    non_finite_numbers(j, "", bad);
    check(bad.empty(), what + ": every number is finite (non-finite: " + (bad.empty() ? "" : bad[0]) + ")", r);
    return j;
  }

  void check_status(const Run& r, const Expect& e) {
    const Result& s = r.res;
    if (!check(!s.timed_out, "the command finishes within " + num(timeout_s()) + " s", r)) return;
    if (!check(!s.signaled, "the command never dies of a signal", r)) return;
    for (const char* t : {"terminate called", "Assertion", "AddressSanitizer", "runtime error:", "double free"})
      check(s.err.find(t) == std::string::npos, std::string("stderr has no \"") + t + "\"", r);
    const int c = s.exit_code;
    if (c == 1)
      check(exit1_reason(s.err, e.exit1_reasons).has_value(), exit1_rule(e.exit1_reasons), r);
    else if (c == 2)
      check(e.input_error_possible, "no exit 2 (bad input) for a scenario that config --check accepts and valid flags",
            r);
    else if (c == 3)
      check(e.stage_failure_possible, "exit 3 only where a stage failure is documented (report)", r);
    else
      check(c == 0, "exit status is 0, or 1 / 2 / 3 where documented", r);
    if (c != 0)
      check(has_line_starting(s.err, "cmgatlas:"), "a non-zero exit prints a \"cmgatlas: ...\" message on stderr", r);
    if (c == 0) check(!has_nan_word(s.out), "stdout prints no nan or inf", r);
    if (e.out) {
      if (c == 2) check(!fs::exists(dir / *e.out), "exit 2 writes nothing: " + e.out->string() + " does not exist", r);
      const auto tmp = leftover_tmp_files(dir / *e.out);
      check(tmp.empty(), "no half-written *.tmp file is left in --out" + (tmp.empty() ? "" : ": " + tmp[0]), r);
    }
  }
};

/// Runs `body(Case&)` for `count` cases of `family` (or only CMGATLAS_PROPERTY_CASE).
template <typename F>
void for_each_case(Family& family, int count, F&& body) {
  const int first = only_case().value_or(0), end = only_case() ? first + 1 : count;
  for (int i = first; i < end; ++i) {
    Case c(family, i);
    body(c);
  }
}

}  // namespace cmgatlas::property
