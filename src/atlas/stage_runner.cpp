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

#include "cmg/input_error.h"

namespace cmgatlas::atlas {
namespace {

// The child: runs the body and sends "STATUS\nMESSAGE_LENGTH\nMESSAGE" then the captured output.
[[noreturn]] void run_child(int fd, const std::string& name, const std::function<int(std::ostream&)>& body) {
  die_with_parent();
  if (const char* fault = std::getenv("CMGATLAS_FAULT_STAGE"); fault && name == fault) raise(SIGSEGV);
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
  ::close(fd);
  std::fflush(stderr);
  _exit(0);
}

// What the parent makes of the child's report and exit.
void interpret(const std::string& data, int wait_status, StageRecord& rec, std::string* captured) {
  if (WIFSIGNALED(wait_status)) {
    const int sig = WTERMSIG(wait_status);
    rec.message = "crashed: killed by signal " + std::to_string(sig) + " (" + strsignal(sig) + ")";
    return;
  }
  if (!WIFEXITED(wait_status) || WEXITSTATUS(wait_status) != 0) {
    rec.message = "the stage process exited with status " + std::to_string(WEXITSTATUS(wait_status));
    return;
  }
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
  StageRecord rec;
  rec.name = name;
  for (const std::string& n : needs)
    if (has_failed(n)) {
      rec.skipped = true;
      rec.message = "skipped: it needs stage \"" + n + "\", which failed";
      records_.push_back(rec);
      return false;
    }
  if (!quiet_) std::fprintf(stderr, "report: %s ...\n", name.c_str());
  const auto t0 = std::chrono::steady_clock::now();
  int p[2];
  if (pipe(p) != 0) throw std::runtime_error("pipe failed: " + std::string(std::strerror(errno)));
  std::fflush(stderr);
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed: " + std::string(std::strerror(errno)));
  if (pid == 0) {
    ::close(p[0]);
    run_child(p[1], name, body);
  }
  ::close(p[1]);
  const std::string data = read_all(p[0]);
  ::close(p[0]);
  const int wait_status = wait_for(pid);
  interpret(data, wait_status, rec, captured);
  rec.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!rec.ok && !quiet_) std::fprintf(stderr, "report: %s failed: %s\n", name.c_str(), rec.message.c_str());
  records_.push_back(rec);
  return rec.ok;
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
