#include "atlas/runner/child_process.h"

#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>

namespace cmgatlas::atlas {

void die_with_parent() {
  prctl(PR_SET_PDEATHSIG, SIGKILL);
  // The parent's interrupt handler (install_interrupt_cleanup) is the parent's: a child interrupted just ends.
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
}

void write_all_or_exit(int fd, const std::string& s) {
  for (size_t off = 0; off < s.size();) {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) _exit(120);
    off += static_cast<size_t>(n);
  }
}

std::string read_all(int fd, const std::function<void(const std::string&)>& on_data) {
  std::string s;
  char buf[65536];
  for (ssize_t n; (n = ::read(fd, buf, sizeof buf)) != 0;) {
    if (n < 0) {
      if (errno == EINTR) continue;
      break;
    }
    s.append(buf, static_cast<size_t>(n));
    if (on_data) on_data(s);
  }
  return s;
}

int wait_for(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

}  // namespace cmgatlas::atlas
