#pragma once

// Running a program as a user would, from tests: in its own process group, stdout and stderr captured, killed with
// its children after a timeout, the status taken from waitpid (a signal seen as a signal). Used by the CLI tests
// (cli_run.h) and the property tests.

#include <doctest/doctest.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace cmgatlas::test {

namespace fs = std::filesystem;

struct Result {
  bool timed_out = false;
  bool signaled = false;
  int signal = 0;
  int exit_code = -1;
  double wall_s = 0.0;
  std::string out, err;

  std::string status_text() const {
    if (timed_out) return "timed out (killed after the timeout)";
    if (signaled) return "killed by signal " + std::to_string(signal) + " (" + strsignal(signal) + ")";
    return "exit " + std::to_string(exit_code);
  }
};

inline std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-+=./,:@%") ==
                        std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

inline std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// Runs `binary args...` in `cwd` in its own process group, stdout and stderr to files, killing the group after
/// `timeout` seconds. The status is taken from waitpid, so a signal is seen as a signal.
inline Result run_binary(const std::string& binary, const std::vector<std::string>& args,
                         const std::vector<std::string>& extra_env, const fs::path& cwd, double timeout) {
  static int serial = 0;
  const std::string tag = std::to_string(getpid()) + "." + std::to_string(++serial);
  const fs::path out_file = cwd / ("stdout." + tag), err_file = cwd / ("stderr." + tag);
  std::vector<std::string> envs;
  for (char** e = environ; *e; ++e) envs.emplace_back(*e);
  // The report's stage cache and history in the case's folder, never the user's (a later entry wins in execve).
  envs.push_back("XDG_CACHE_HOME=" + (cwd / ".xdg").string());
  envs.insert(envs.end(), extra_env.begin(), extra_env.end());
  std::vector<std::string> argv_s = {binary};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv, envp;
  for (auto& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  for (auto& e : envs) envp.push_back(e.data());
  envp.push_back(nullptr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid == 0) {
    setpgid(0, 0);
    if (chdir(cwd.c_str()) != 0) _exit(126);
    const int in = open("/dev/null", O_RDONLY);
    const int o = open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = open(err_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (in < 0 || o < 0 || e < 0) _exit(126);
    dup2(in, 0), dup2(o, 1), dup2(e, 2);
    execve(binary.c_str(), argv.data(), envp.data());
    _exit(127);
  }
  Result r;
  REQUIRE_MESSAGE(pid > 0, "fork failed");
  setpgid(pid, pid);
  int status = 0;
  auto sleep_us = std::chrono::microseconds(500);
  for (;;) {
    const pid_t w = waitpid(pid, &status, WNOHANG);
    if (w == pid) break;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (elapsed > timeout) {
      kill(-pid, SIGKILL);
      waitpid(pid, &status, 0);
      r.timed_out = true;
      break;
    }
    std::this_thread::sleep_for(sleep_us);
    sleep_us = std::min(sleep_us * 2, std::chrono::microseconds(20000));
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!r.timed_out) {
    r.signaled = WIFSIGNALED(status);
    r.signal = r.signaled ? WTERMSIG(status) : 0;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  r.out = read_file(out_file);
  r.err = read_file(err_file);
  fs::remove(out_file);
  fs::remove(err_file);
  return r;
}

}  // namespace cmgatlas::test
