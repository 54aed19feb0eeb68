#include "atlas/runner/stage_runner.h"

#include "atlas/runner/child_process.h"

#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <sstream>

#include "atlas/build_info.h"
#include "cmgatlas/version.h"
#include "errors/input_error.h"
#include "io/beneath.h"
#include "io/sha256.h"

namespace cmgatlas::atlas {
namespace {

namespace fs = std::filesystem;

// The child: runs the body and sends "STATUS\nMESSAGE_LENGTH\nMESSAGE" then the captured output.
void run_child(int fd, bool fault, const std::function<int(std::ostream&)>& body) {
  if (fault) raise(SIGSEGV);
  std::ostringstream sink;
  int status = 1;
  std::string message;
  try {
    status = body(sink);
  } catch (const InputError& e) {
    status = 2, message = e.what();
  } catch (const std::exception& e) {
    status = 1, message = e.what();
  } catch (...) {
    status = 1, message = "an unknown exception";
  }
  write_all_or_exit(fd, std::to_string(status) + "\n" + std::to_string(message.size()) + "\n" + message + sink.str());
}

std::string crash_message(int wait_status) {
  if (WIFSIGNALED(wait_status)) {
    const int sig = WTERMSIG(wait_status);
    return "crashed: killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
  }
  if (!WIFEXITED(wait_status) || WEXITSTATUS(wait_status) != 0)
    return "the stage process exited with status " + std::to_string(WEXITSTATUS(wait_status));
  return "";
}

// A forked child running `body` with its write end; returns its pid and the read end.
std::pair<pid_t, int> start_child(const std::function<void(int fd)>& body) {
  int p[2];
  if (pipe(p) != 0) throw std::runtime_error("pipe failed: " + std::string(std::strerror(errno)));
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    ::close(p[0]);
    die_with_parent();
    try {
      body(p[1]);
    } catch (...) {
      _exit(121);
    }
    ::close(p[1]);
    std::fflush(stderr);
    _exit(0);
  }
  ::close(p[1]);
  return {pid, p[0]};
}

// A forked child running `body` with its write end `fd`; returns what it wrote and its wait status. `on_data` sees
// what has arrived so far after every read.
std::pair<std::string, int> in_child(const std::function<void(int fd)>& body,
                                     const std::function<void(const std::string&)>& on_data = {}) {
  const auto [pid, fd] = start_child(body);
  std::string data = read_all(fd, on_data);
  ::close(fd);
  return {std::move(data), wait_for(pid)};
}

// How a batch child ended: what it wrote, its wait status, and whether it was killed at its time limit.
struct BatchChildEnd {
  std::string data;
  int wait_status = 0;
  bool timed_out = false;
};

// As in_child, but the child is killed (SIGKILL) once `seconds_left()`, asked after every read and whenever nothing
// has come for that long, is at most 0 (nullopt: no limit).
BatchChildEnd in_batch_child(const std::function<void(int fd)>& body,
                             const std::function<void(const std::string&)>& on_data,
                             const std::function<std::optional<double>()>& seconds_left) {
  const auto [pid, fd] = start_child(body);
  BatchChildEnd end;
  char buf[65536];
  for (;;) {
    const std::optional<double> left = seconds_left();
    if (left && *left <= 0.0) {
      kill(pid, SIGKILL);
      end.timed_out = true;
      break;
    }
    pollfd ready{fd, POLLIN, 0};
    const int wait_ms = left ? static_cast<int>(std::min(std::ceil(*left * 1000.0), 3.6e6)) : -1;
    const int polled = poll(&ready, 1, wait_ms);
    if (polled < 0 && errno != EINTR) break;
    if (polled <= 0) continue;
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    end.data.append(buf, static_cast<size_t>(n));
    on_data(end.data);
  }
  ::close(fd);
  end.wait_status = wait_for(pid);
  return end;
}

std::string exception_text(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const std::exception& x) {
    return x.what();
  } catch (...) {
    return "an unknown exception";
  }
}

// The batch child: for each job from `first`, "INDEX WALL MESSAGE_LENGTH OUTPUT_LENGTH\nMESSAGE OUTPUT".
void run_batch_child(int fd, const std::vector<const BatchJob*>& jobs, size_t first, const std::string& fault_stage) {
  for (size_t i = first; i < jobs.size(); ++i) {
    if (!fault_stage.empty() && jobs[i]->name == fault_stage) raise(SIGSEGV);
    const auto t0 = std::chrono::steady_clock::now();
    std::string message, output;
    try {
      output = jobs[i]->body();
    } catch (...) {
      message = exception_text(std::current_exception());
      if (message.empty()) message = "failed";
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    write_all_or_exit(fd, std::to_string(i) + " " + std::to_string(wall) + " " + std::to_string(message.size()) + " " +
                              std::to_string(output.size()) + "\n" + message + output);
  }
}

// What the parent makes of the child's report and exit.
void interpret(const std::string& data, int wait_status, StageRecord& rec, std::string* captured) {
  rec.message = crash_message(wait_status);
  if (!rec.message.empty()) return;
  std::istringstream in(data);
  int status = 0;
  size_t length = 0;
  if (!(in >> status) || in.get() != '\n' || !(in >> length) || in.get() != '\n') {
    rec.message = "the stage process sent no result";
    return;
  }
  std::string message(length, '\0');
  in.read(message.data(), static_cast<std::streamsize>(length));
  if (captured) *captured = data.substr(static_cast<size_t>(in.tellg()));
  rec.ok = status == 0;
  if (!rec.ok) rec.message = message.empty() ? "finished with status " + std::to_string(status) : message;
}

// The key text's hash: everything a stage's result depends on.
std::string key_of(const std::string& name, const nlohmann::json& inputs, const std::string& needs) {
  return io::sha256_hex(std::string("cmgatlas stage cache 1\nsource ") + build_source_hash() + "\nconfiguration " +
                        build_configuration_hash() + "\nversion " + kVersion + "\nstage " + name + "\ninputs " +
                        inputs.dump() + "\nneeds " + needs + "\n");
}

constexpr const char* kResultFile = "result.bin";
// A stage's own progress gives its rate once it has run this long [s]; before, the earlier run's time is the better
// estimate (the first solves include the workers' start).
constexpr double kRateAfterS = 1.0;

}  // namespace

const char* to_string(CacheUse use) {
  switch (use) {
    case CacheUse::kNone:
      return "none";
    case CacheUse::kMiss:
      return "miss";
    case CacheUse::kHit:
      return "hit";
    case CacheUse::kRefreshed:
      return "refreshed";
    case CacheUse::kImported:
      return "imported";
  }
  return "none";
}

std::string StageRecord::status(bool tell_cached) const {
  if (skipped) return "skipped";
  if (!ok) return "failed";
  return tell_cached && cache == CacheUse::kHit ? "cached" : "ok";
}

StageRunner::StageRunner(RunnerOptions options)
    : options_(std::move(options)), run_start_(std::chrono::steady_clock::now()) {}

bool StageRunner::has_failed(const std::string& name) const {
  for (const StageRecord& r : records_)
    if (r.name == name) return !r.ok;
  return false;
}

std::string StageRunner::cache_key(const std::string& name, const std::vector<std::string>& needs,
                                   const nlohmann::json& inputs) const {
  if (!options_.cache || inputs.is_null() || fault_injected(name)) return "";
  std::string need_text;
  for (const std::string& n : needs) {
    const StageRecord* found = nullptr;
    for (const StageRecord& r : records_)
      if (r.name == n) found = &r;
    if (!found || found->content.empty()) return "";
    need_text += n + "=" + found->content + ";";
  }
  return key_of(name, inputs, need_text);
}

void StageRunner::refresh(StageRecord& rec, const std::string& key, const std::string& why) {
  options_.cache->discard(key);
  rec.cache = CacheUse::kRefreshed;
  rec.cache_note = corrupt_entry_note(key, why);
}

std::optional<CacheEntry> StageRunner::lookup(StageRecord& rec, const std::string& key, std::string* bytes) {
  if (key.empty()) return std::nullopt;
  rec.cache = CacheUse::kMiss;
  std::string problem;
  std::optional<CacheEntry> e = options_.cache->find(key, &problem, bytes);
  if (!problem.empty()) rec.cache = CacheUse::kRefreshed, rec.cache_note = problem;
  return e;
}

void StageRunner::take_hit(StageRecord& rec, const CacheEntry& e) {
  rec.cache = CacheUse::kHit;
  rec.computed_wall_time_s = e.wall_time_s;
  rec.output = e.output;
  rec.content = e.content;
}

std::optional<std::string> StageRunner::cached_result(StageRecord& rec, const std::string& key) {
  std::string bytes;
  const std::optional<CacheEntry> e = lookup(rec, key, &bytes);
  if (!e) return std::nullopt;
  take_hit(rec, *e);
  rec.content.clear();  // the emitted outputs' hash, computed again when they are written
  return bytes;
}

bool StageRunner::restore_files(StageRecord& rec, const std::string& key) {
  const std::optional<CacheEntry> e = lookup(rec, key);
  if (!e) return false;
  try {
    options_.cache->copy_out(*e, options_.dir);
  } catch (const CorruptEntryError& x) {
    refresh(rec, key, x.what());
    return false;
  } catch (const io::DestinationWriteError& x) {
    // The report's folder, not the entry, is at fault (a full, read-only or vanished disk): the run stops, and the
    // entry stays for the next.
    throw io::DestinationWriteError("the report folder cannot be written (" + std::string(x.what()) + "): stage " +
                                    rec.name + "'s cached files were not copied; its cache entry is kept");
  }
  take_hit(rec, *e);
  rec.ok = true;
  return true;
}

void StageRunner::store_entry(StageRecord& rec, const std::string& key, const std::function<bool(CacheEntry)>& store) {
  if (key.empty()) return;
  CacheEntry e;
  e.key = key, e.stage = rec.name, e.commit = build_git_commit(), e.created = std::time(nullptr);
  e.wall_time_s = rec.computed_wall_time_s, e.output = rec.output, e.content = rec.content;
  try {
    store(e);
  } catch (const std::exception& x) {  // a full or read-only cache: the stage stands, without its entry
    rec.store_note = "not stored in the cache: " + std::string(x.what());
  }
}

void StageRunner::store_result(StageRecord& rec, const std::string& key, const std::string& bytes,
                               std::chrono::steady_clock::time_point t0) {
  rec.computed_wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  store_entry(rec, key, [&](CacheEntry e) { return options_.cache->store(std::move(e), kResultFile, bytes); });
}

void StageRunner::store_files(StageRecord& rec, const std::string& key, const std::vector<std::string>& outputs) {
  rec.computed_wall_time_s = rec.wall_time_s;
  std::vector<std::string> files;
  try {
    rec.content = content_hash(options_.dir, outputs, &files);
  } catch (const std::exception& x) {  // an output that cannot be read back: nothing to hash or store
    rec.content.clear();
    if (rec.ok) rec.ok = false, rec.message = "its outputs cannot be read back: " + std::string(x.what());
    return;
  }
  if (!rec.ok) return;
  store_entry(rec, key, [&](CacheEntry e) { return options_.cache->store(std::move(e), options_.dir, files); });
}

bool StageRunner::run(const FileStage& s, std::string* captured) {
  StageRecord rec = StageRecord::named(s.name);
  if (!start(rec, s.needs)) return false;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string key = cache_key(s.name, s.needs, s.inputs);
  if (!restore_files(rec, key)) {
    const auto [data, wait_status] = in_child([&](int fd) { run_child(fd, fault_injected(s.name), s.body); });
    interpret(data, wait_status, rec, captured);
    rec.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    store_files(rec, key, s.outputs);
  }
  finish(rec, t0);
  return rec.ok;
}

void StageRunner::begin(const std::string& name) {
  current_ = name;
  current_start_ = std::chrono::steady_clock::now();
  emit(StageEvent::Kind::kStart, name, nullptr);
}

bool StageRunner::start(StageRecord& rec, const std::vector<std::string>& needs, bool announce) {
  for (const std::string& n : needs)
    if (has_failed(n)) {
      rec.skipped = true;
      rec.message = "skipped: it needs stage \"" + n + "\", which failed";
      records_.push_back(rec);
      emit(StageEvent::Kind::kEnd, rec.name, &records_.back());
      return false;
    }
  if (announce) begin(rec.name);
  return true;
}

void StageRunner::finish(StageRecord& rec, std::chrono::steady_clock::time_point t0) {
  rec.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (rec.cache != CacheUse::kHit && rec.computed_wall_time_s == 0.0) rec.computed_wall_time_s = rec.wall_time_s;
  records_.push_back(rec);
  current_.clear();
  emit(StageEvent::Kind::kEnd, rec.name, &records_.back());
}

ProgressFn StageRunner::work_progress(const std::string& name) {
  return [this, name](const std::string& label, size_t done, size_t total) {
    emit(StageEvent::Kind::kWork, name, nullptr, done, total, label);
  };
}

void StageRunner::emit(StageEvent::Kind kind, const std::string& stage, const StageRecord* rec, size_t done,
                       size_t total, const std::string& work) {
  if (!options_.events) return;
  std::lock_guard<std::mutex> lock(event_mutex_);
  const auto now = std::chrono::steady_clock::now();
  StageEvent ev;
  ev.kind = kind, ev.stage = stage, ev.record = rec, ev.done = done, ev.total = total, ev.work = work;
  ev.elapsed_s = std::chrono::duration<double>(now - run_start_).count();
  const std::vector<std::string>& plan = options_.plan;
  size_t at = plan.size();
  for (size_t i = 0; i < plan.size(); ++i)
    if (plan[i] == stage) at = i;
  ev.count = std::max(plan.size(), records_.size());
  ev.index = at < plan.size() ? at + 1 : records_.size() + (kind == StageEvent::Kind::kEnd ? 0 : 1);
  // The estimate: what is left of this stage (from its own progress, else from the earlier run), then the stages
  // after it as long as the earlier run took them.
  double left = 0.0;
  bool known = true, any = false;
  if (kind != StageEvent::Kind::kEnd) {
    const double in_stage = std::chrono::duration<double>(now - current_start_).count();
    const auto expected = options_.expected_s.find(stage);
    if (kind == StageEvent::Kind::kWork && done > 0 && total >= done && in_stage > kRateAfterS) {
      left += in_stage * static_cast<double>(total - done) / static_cast<double>(done), any = true;
    } else if (expected != options_.expected_s.end()) {
      left += std::max(0.0, expected->second - in_stage), any = true;
    } else {
      known = false;
    }
  }
  for (size_t i = at < plan.size() ? at + 1 : plan.size(); i < plan.size(); ++i) {
    const auto expected = options_.expected_s.find(plan[i]);
    if (expected == options_.expected_s.end())
      known = false;
    else
      left += expected->second, any = true;
  }
  if (any || (known && at < plan.size())) ev.remaining_s = left;
  ev.remaining_is_lower_bound = !known;
  options_.events(ev);
}

void StageRunner::run_batch(const std::vector<BatchJob>& jobs) {
  const size_t first_record = records_.size();
  std::vector<const BatchJob*> misses;
  std::vector<std::string> keys;
  for (const BatchJob& j : jobs) {
    StageRecord rec = StageRecord::named(j.name);
    if (!start(rec, j.needs, false)) continue;
    const std::string key = cache_key(j.name, j.needs, j.inputs);
    const auto t0 = std::chrono::steady_clock::now();
    if (restore_files(rec, key)) {
      finish(rec, t0);
      continue;
    }
    // Not in the cache: run with the others below, announced when its child begins it.
    misses.push_back(&j);
    keys.push_back(key);
    pending_.push_back(rec);
    current_.clear();
  }
  run_batch_misses(misses, keys);
  // The records in the jobs' order, however many came from the cache (the report lists them in this order).
  std::map<std::string, size_t> order;
  for (size_t i = 0; i < jobs.size(); ++i) order[jobs[i].name] = i;
  std::stable_sort(records_.begin() + static_cast<std::ptrdiff_t>(first_record), records_.end(),
                   [&](const StageRecord& a, const StageRecord& b) { return order[a.name] < order[b.name]; });
}

void StageRunner::run_batch_misses(const std::vector<const BatchJob*>& jobs, const std::vector<std::string>& keys) {
  size_t next = 0;
  auto take = [&](StageRecord rec) {
    rec.cache = pending_[next].cache, rec.cache_note = pending_[next].cache_note;
    store_files(rec, keys[next], jobs[next]->outputs);
    records_.push_back(rec);
    current_.clear();
    emit(StageEvent::Kind::kEnd, rec.name, &records_.back());
    ++next;
  };
  while (next < jobs.size()) {
    size_t parsed = 0;  // bytes of the child's data taken so far
    // Each finished job as it arrives: "INDEX WALL MESSAGE_LENGTH OUTPUT_LENGTH\nMESSAGE OUTPUT".
    auto parse = [&](const std::string& data) {
      while (next < jobs.size()) {
        const size_t nl = data.find('\n', parsed);
        if (nl == std::string::npos) return;
        std::istringstream head(data.substr(parsed, nl - parsed));
        size_t index = 0, length = 0, out_length = 0;
        double wall = 0.0;
        if (!(head >> index >> wall >> length >> out_length) || index != next) return;
        if (data.size() < nl + 1 + length + out_length) return;
        StageRecord rec = StageRecord::named(jobs[index]->name);
        rec.message = data.substr(nl + 1, length);
        rec.output = data.substr(nl + 1 + length, out_length);
        rec.ok = rec.message.empty();
        rec.wall_time_s = wall;
        parsed = nl + 1 + length + out_length;
        take(rec);
        if (next < jobs.size()) begin(jobs[next]->name);
      }
    };
    begin(jobs[next]->name);  // the first job of this child
    const size_t first = next;
    const double limit_s = options_.batch_job_time_limit_s;
    auto seconds_left = [&]() -> std::optional<double> {  // of the job running now, begun at current_start_
      if (!(limit_s > 0.0)) return std::nullopt;
      return limit_s - std::chrono::duration<double>(std::chrono::steady_clock::now() - current_start_).count();
    };
    const BatchChildEnd end = in_batch_child(
        [&, first](int fd) { run_batch_child(fd, jobs, first, options_.fault_stage); }, parse, seconds_left);
    parse(end.data);
    if (next < jobs.size()) {  // the child died or was killed in job `next`: it fails, a new child takes the rest
      StageRecord rec = StageRecord::named(jobs[next]->name);
      rec.message = end.timed_out ? "timed out after " + shortest(limit_s) + " s" : crash_message(end.wait_status);
      if (rec.message.empty()) rec.message = "the stage process sent no result";
      if (end.timed_out) rec.wall_time_s = limit_s;
      take(rec);
    }
  }
  pending_.clear();
}

bool StageRunner::fault_injected(const std::string& name) const {
  return !options_.fault_stage.empty() && name == options_.fault_stage;
}

bool StageRunner::succeeded(const std::string& name) const {
  for (const StageRecord& r : records_)
    if (r.name == name) return r.ok;
  return false;
}

std::vector<std::string> StageRunner::failure_messages() const {
  std::vector<std::string> out;
  for (const StageRecord& r : records_)
    if (!r.ok) out.push_back("stage " + r.name + ": " + r.message);
  return out;
}

int StageRunner::failed_count() const {
  int n = 0;
  for (const StageRecord& r : records_) n += !r.ok;
  return n;
}

std::vector<std::string> StageRunner::cache_notes() const {
  std::vector<std::string> out;
  for (const StageRecord& r : records_)
    if (!r.cache_note.empty()) out.push_back("stage " + r.name + ": " + r.cache_note);
  return out;
}

std::vector<std::string> StageRunner::store_notes() const {
  std::vector<std::string> out;
  for (const StageRecord& r : records_)
    if (!r.store_note.empty()) out.push_back("stage " + r.name + ": " + r.store_note);
  return out;
}

}  // namespace cmgatlas::atlas
