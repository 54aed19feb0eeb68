#include "atlas/stage_runner.h"

#include "atlas/child_process.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

#include "errors/input_error.h"

namespace cmgatlas::atlas {
namespace {

// The child: runs the body and sends "STATUS\nMESSAGE_LENGTH\nMESSAGE" then the captured output.
void run_child(int fd, const std::string& name, const std::function<int(std::ostream&)>& body) {
  if (StageRunner::fault_injected(name)) raise(SIGSEGV);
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

// A forked child running `body` with its write end `fd`; returns what it wrote and its wait status.
std::pair<std::string, int> in_child(const std::function<void(int fd)>& body) {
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
  std::string data = read_all(p[0]);
  ::close(p[0]);
  return {std::move(data), wait_for(pid)};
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
void run_batch_child(int fd, const std::vector<const BatchJob*>& jobs, size_t first, bool quiet) {
  for (size_t i = first; i < jobs.size(); ++i) {
    if (!quiet) std::fprintf(stderr, "report: %s ...\n", jobs[i]->name.c_str());
    if (StageRunner::fault_injected(jobs[i]->name)) raise(SIGSEGV);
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

}  // namespace

bool StageRunner::has_failed(const std::string& name) const {
  for (const StageRecord& r : records_)
    if (r.name == name) return !r.ok;
  return false;
}

bool StageRunner::run(const std::string& name, const std::function<int(std::ostream&)>& body,
                      const std::vector<std::string>& needs, std::string* captured) {
  StageRecord rec = StageRecord::named(name);
  if (!start(rec, needs)) return false;
  announce(name);
  const auto t0 = std::chrono::steady_clock::now();
  const auto [data, wait_status] = in_child([&](int fd) { run_child(fd, name, body); });
  interpret(data, wait_status, rec, captured);
  finish(rec, t0);
  return rec.ok;
}

void StageRunner::announce(const std::string& name) const {
  if (!quiet_) std::fprintf(stderr, "report: %s ...\n", name.c_str());
}

bool StageRunner::start(StageRecord& rec, const std::vector<std::string>& needs) {
  for (const std::string& n : needs)
    if (has_failed(n)) {
      rec.skipped = true;
      rec.message = "skipped: it needs stage \"" + n + "\", which failed";
      records_.push_back(rec);
      return false;
    }
  return true;
}

void StageRunner::finish(StageRecord& rec, std::chrono::steady_clock::time_point t0) {
  rec.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!rec.ok && !quiet_) std::fprintf(stderr, "report: %s failed: %s\n", rec.name.c_str(), rec.message.c_str());
  records_.push_back(rec);
}

void StageRunner::run_batch(const std::vector<BatchJob>& jobs) {
  std::vector<const BatchJob*> runnable;
  for (const BatchJob& j : jobs) {
    StageRecord rec = StageRecord::named(j.name);
    if (start(rec, j.needs)) runnable.push_back(&j);
  }
  for (size_t next = 0; next < runnable.size();) {
    const auto [data, wait_status] = in_child([&, next](int fd) { run_batch_child(fd, runnable, next, quiet_); });
    std::istringstream in(data);
    size_t index = 0, length = 0, out_length = 0;
    double wall = 0.0;
    while (in >> index >> wall >> length >> out_length && in.get() == '\n' && index == next) {
      StageRecord rec = StageRecord::named(runnable[index]->name);
      rec.message.resize(length);
      in.read(rec.message.data(), static_cast<std::streamsize>(length));
      rec.output.resize(out_length);
      in.read(rec.output.data(), static_cast<std::streamsize>(out_length));
      rec.ok = rec.message.empty();
      rec.wall_time_s = wall;
      if (!rec.ok && !quiet_) std::fprintf(stderr, "report: %s failed: %s\n", rec.name.c_str(), rec.message.c_str());
      records_.push_back(rec);
      ++next;
    }
    if (next < runnable.size()) {  // the child died in job `next`: it fails, a new child takes the rest
      StageRecord rec = StageRecord::named(runnable[next]->name);
      rec.message = crash_message(wait_status);
      if (rec.message.empty()) rec.message = "the stage process sent no result";
      finish(rec, std::chrono::steady_clock::now());
      ++next;
    }
  }
}

bool StageRunner::fault_injected(const std::string& name) {
  const char* fault = std::getenv("CMGATLAS_FAULT_STAGE");
  return fault && name == fault;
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

}  // namespace cmgatlas::atlas
