#pragma once

// Running the real cmgatlas binary from tests, as a user would.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "process_runner.h"
#include "test_support.h"

namespace cmgatlas::test {

struct Run {
  int status = -1;  ///< the exit status, or -1 when the process died on a signal
  int signal = 0;   ///< the signal that ended it, if any (SIGKILL after the timeout)
  bool timed_out = false;
  std::string out, err;
};

/// Runs `cmgatlas ARGS` through the shell with `env` (e.g. "A=1 B=2") before it, capturing stdout and stderr, in its
/// own process group, killed with its children after `timeout_s` (a hung command fails its test rather than hang the
/// suite). The report's stage cache and history go to a folder of this test process (XDG_CACHE_HOME) unless `env`
/// sets one.
inline Run run(const std::string& args, const std::string& env = "", double timeout_s = 900.0) {
  const std::string tmp = CMGATLAS_TEST_TMP;
  std::filesystem::create_directories(tmp);
  const std::string own_cache = env.find("XDG_CACHE_HOME=") == std::string::npos
                                    ? "XDG_CACHE_HOME=" + tmp + "/xdg." + std::to_string(getpid()) + " "
                                    : "";
  const std::string cmd = own_cache + env + " " + std::string(CMGATLAS_BINARY) + " " + args;
  const Result p = run_binary("/bin/sh", {"-c", cmd}, {}, std::filesystem::current_path(), timeout_s);
  Run r;
  r.timed_out = p.timed_out;
  if (p.timed_out) {
    r.signal = SIGKILL;
  } else if (p.signaled) {
    r.signal = p.signal;
  } else if (p.exit_code > 128 && p.exit_code < 160) {  // the shell reports a child killed by signal N as 128 + N
    r.signal = p.exit_code - 128;
  } else {
    r.status = p.exit_code;
  }
  r.out = p.out;
  r.err = p.err;
  return r;
}

/// Writes `text` to CMGATLAS_TEST_TMP/name and returns the path.
inline std::string write_config(const std::string& name, const std::string& text) {
  return write_file(std::string(CMGATLAS_TEST_TMP) + "/" + name, text);
}

}  // namespace cmgatlas::test
