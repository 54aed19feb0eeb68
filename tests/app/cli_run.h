#pragma once

// Running the real cmgatlas binary from tests, as a user would.

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "test_support.h"

namespace cmgatlas::test {

struct Run {
  int status = -1;  ///< the exit status, or -1 when the process died on a signal
  int signal = 0;   ///< the signal that ended it, if any
  std::string out, err;
};

/// Runs `cmgatlas ARGS` through the shell with `env` (e.g. "A=1 B=2") before it, capturing stdout and stderr. The
/// report's stage cache and history go to a folder of this test process (XDG_CACHE_HOME) unless `env` sets one.
inline Run run(const std::string& args, const std::string& env = "") {
  const std::string tmp = CMGATLAS_TEST_TMP;
  std::filesystem::create_directories(tmp);
  // CTest runs test cases in parallel processes: name the capture files by process.
  const std::string tag = std::to_string(getpid());
  const std::string own_cache =
      env.find("XDG_CACHE_HOME=") == std::string::npos ? "XDG_CACHE_HOME=" + tmp + "/xdg." + tag + " " : "";
  const std::string out_file = tmp + "/stdout." + tag + ".txt", err_file = tmp + "/stderr." + tag + ".txt";
  const std::string cmd =
      own_cache + env + " " + std::string(CMGATLAS_BINARY) + " " + args + " >" + out_file + " 2>" + err_file;
  const int raw = std::system(cmd.c_str());
  Run r;
  // The shell reports a child killed by signal N as exit status 128 + N.
  const int code = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  if (code > 128 && code < 160) r.signal = code - 128;
  r.status = r.signal ? -1 : code;
  r.out = read_text(out_file);
  r.err = read_text(err_file);
  return r;
}

/// Writes `text` to CMGATLAS_TEST_TMP/name and returns the path.
inline std::string write_config(const std::string& name, const std::string& text) {
  const std::string path = std::string(CMGATLAS_TEST_TMP) + "/" + name;
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  std::ofstream(path) << text;
  return path;
}

/// A fresh empty folder CMGATLAS_TEST_TMP/name.
inline std::string fresh_dir(const std::string& name) {
  const std::string d = std::string(CMGATLAS_TEST_TMP) + "/" + name;
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace cmgatlas::test
