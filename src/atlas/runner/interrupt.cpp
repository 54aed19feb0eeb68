#include "atlas/runner/interrupt.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace cmgatlas::atlas {
namespace {

std::mutex& registry_mutex() {
  static std::mutex m;
  return m;
}

std::vector<std::filesystem::path>& registry() {
  static std::vector<std::filesystem::path> paths;
  return paths;
}

int signal_pipe[2] = {-1, -1};

// Async-signal-safe: the byte wakes the cleanup thread, which does the work outside the handler.
void on_signal(int sig) {
  const unsigned char b = static_cast<unsigned char>(sig);
  [[maybe_unused]] const ssize_t n = ::write(signal_pipe[1], &b, 1);
}

// A file being written into the folder while it is removed can make one pass fail: a few passes.
constexpr int kRemovePasses = 5;

[[noreturn]] void clean_up_and_exit(int sig) {
  std::vector<std::filesystem::path> paths;
  {
    std::lock_guard<std::mutex> lock(registry_mutex());
    paths = registry();
  }
  for (const std::filesystem::path& p : paths)
    for (int pass = 0; pass < kRemovePasses; ++pass) {
      std::error_code ec;
      std::filesystem::remove_all(p, ec);
      if (!std::filesystem::exists(std::filesystem::symlink_status(p, ec))) break;
    }
  ::_exit(128 + sig);
}

}  // namespace

void register_temporary(const std::filesystem::path& path) {
  std::lock_guard<std::mutex> lock(registry_mutex());
  registry().push_back(path);
}

void unregister_temporary(const std::filesystem::path& path) {
  std::lock_guard<std::mutex> lock(registry_mutex());
  auto& r = registry();
  const auto it = std::find(r.begin(), r.end(), path);
  if (it != r.end()) r.erase(it);
}

void install_interrupt_cleanup() {
  if (signal_pipe[0] >= 0) return;
  if (::pipe2(signal_pipe, O_CLOEXEC) != 0) return;  // no handler: the default action, as before
  std::thread([] {
    unsigned char b = 0;
    for (;;) {
      const ssize_t n = ::read(signal_pipe[0], &b, 1);
      if (n == 1) clean_up_and_exit(b);
      if (n == 0 || errno != EINTR) return;
    }
  }).detach();
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace cmgatlas::atlas
