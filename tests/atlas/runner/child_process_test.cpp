// What a forked child looks like to its parent (atlas/runner/child_process.h): its output through a pipe, whole and as
// it arrives; its exit status or the signal that ended it; its end when the parent dies or is interrupted; both ends
// holding across signals that interrupt the parent's reads and waits.
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <ctime>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "atlas/runner/child_process.h"

using namespace cmgatlas::atlas;

namespace {

struct Pipe {
  int read = -1, write = -1;
  Pipe() {
    int fd[2];
    REQUIRE(pipe(fd) == 0);
    read = fd[0], write = fd[1];
  }
};

// Forks a child that runs `body` and then ends with status 0 (it never returns into the test runner).
template <typename F>
pid_t fork_child(F&& body) {
  const pid_t pid = fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    body();
    _exit(0);
  }
  return pid;
}

// n bytes that differ from one position to the next, so that a lost or repeated chunk shows.
std::string pattern(size_t n) {
  std::string s(n, '\0');
  for (size_t i = 0; i < n; ++i) s[i] = static_cast<char>('a' + (i * 7 + i / 4096) % 26);
  return s;
}

void sleep_ms(int ms) {
  timespec t{0, ms * 1000000L};
  while (nanosleep(&t, &t) != 0) {
  }
}

volatile sig_atomic_t g_alarms = 0;
void count_alarm(int) { g_alarms = g_alarms + 1; }
void ignore_signal(int) {}

}  // namespace

TEST_CASE("read_all gives the parent all of a child's output, far beyond a pipe's buffer, and each read as it came") {
  const std::string sent = pattern(1 << 20);  // 1 MiB: the child blocks on a full pipe until the parent reads
  Pipe p;
  const pid_t pid = fork_child([&] {
    close(p.read);
    write_all_or_exit(p.write, sent);
  });
  close(p.write);
  std::vector<size_t> seen;
  bool prefixes = true;
  const std::string got = read_all(p.read, [&](const std::string& so_far) {
    seen.push_back(so_far.size());
    prefixes = prefixes && so_far == sent.substr(0, so_far.size());
  });
  close(p.read);
  const int status = wait_for(pid);
  CHECK(got == sent);
  CHECK(prefixes);
  REQUIRE(seen.size() >= 2);  // more than one read: a pipe holds at most 64 KiB
  for (size_t i = 1; i < seen.size(); ++i) CHECK(seen[i] > seen[i - 1]);
  CHECK(seen.back() == sent.size());
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
}

TEST_CASE("wait_for gives a child's exit status, or the signal that ended it, with what it wrote before") {
  const pid_t seven = fork_child([] { _exit(7); });
  const int s7 = wait_for(seven);
  CHECK(WIFEXITED(s7));
  CHECK(WEXITSTATUS(s7) == 7);

  Pipe p;
  const pid_t killed = fork_child([&] {
    close(p.read);
    write_all_or_exit(p.write, "partial result");
    kill(getpid(), SIGKILL);
  });
  close(p.write);
  const std::string got = read_all(p.read);
  close(p.read);
  const int sk = wait_for(killed);
  CHECK(got == "partial result");
  CHECK(WIFSIGNALED(sk));
  CHECK(WTERMSIG(sk) == SIGKILL);
}

TEST_CASE("write_all_or_exit ends the child with status 120 when the pipe's reader is gone") {
  Pipe p;
  close(p.read);
  const pid_t pid = fork_child([&] {
    signal(SIGPIPE, SIG_IGN);  // the write then fails with EPIPE instead of the signal ending the child
    write_all_or_exit(p.write, "nobody reads this");
  });
  close(p.write);
  const int status = wait_for(pid);
  CHECK(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 120);
}

TEST_CASE("A child that called die_with_parent ends on SIGTERM and SIGINT though its parent handles them") {
  for (int sig : {SIGTERM, SIGINT}) {
    CAPTURE(sig);
    Pipe ready;
    const pid_t pid = fork_child([&] {
      close(ready.read);
      // The parent's handlers, inherited through fork (as install_interrupt_cleanup's are): without die_with_parent
      // the signal would only end pause() and the child would exit 0.
      signal(SIGTERM, ignore_signal);
      signal(SIGINT, ignore_signal);
      die_with_parent();
      write_all_or_exit(ready.write, "r");
      close(ready.write);
      pause();
    });
    close(ready.write);
    CHECK(read_all(ready.read) == "r");  // the child is past die_with_parent
    close(ready.read);
    REQUIRE(kill(pid, sig) == 0);
    const int status = wait_for(pid);
    CHECK(WIFSIGNALED(status));
    if (WIFSIGNALED(status)) CHECK(WTERMSIG(status) == sig);
  }
}

TEST_CASE("A child that called die_with_parent is killed when its parent dies") {
  // middle forks child; child calls die_with_parent, says so, and waits forever; middle then exits. The test process
  // is a subreaper meanwhile, so that the orphaned child becomes its own to wait for (and nothing is left to init).
  REQUIRE(prctl(PR_SET_CHILD_SUBREAPER, 1) == 0);
  Pipe alive, ready;
  const pid_t middle = fork_child([&] {
    close(alive.read);
    const pid_t child = fork();
    if (child == 0) {
      close(ready.read);
      die_with_parent();
      const pid_t self = getpid();
      write_all_or_exit(alive.write, std::string(reinterpret_cast<const char*>(&self), sizeof self));
      write_all_or_exit(ready.write, "r");
      for (;;) pause();
    }
    close(alive.write);
    close(ready.write);
    char c = 0;
    _exit(child > 0 && read(ready.read, &c, 1) == 1 ? 0 : 1);
  });
  close(alive.write);
  close(ready.write);
  close(ready.read);
  const int middle_status = wait_for(middle);
  pid_t child = 0;
  const bool started = read(alive.read, &child, sizeof child) == static_cast<ssize_t>(sizeof child);
  // The child holds `alive`'s write end: its end of file says the child is gone (within 5 s, or the case fails).
  pollfd pf{alive.read, POLLIN, 0};
  char c = 0;
  const bool ended = started && poll(&pf, 1, 5000) == 1 && read(alive.read, &c, 1) == 0;
  close(alive.read);
  if (started && !ended) kill(child, SIGKILL);  // not to be left running
  const int child_status = started ? wait_for(child) : 0;
  prctl(PR_SET_CHILD_SUBREAPER, 0);
  CHECK(WIFEXITED(middle_status));
  CHECK(WEXITSTATUS(middle_status) == 0);
  REQUIRE(started);
  CHECK(ended);
  CHECK(WIFSIGNALED(child_status));
  CHECK(WTERMSIG(child_status) == SIGKILL);
}

TEST_CASE("read_all and wait_for hold across signals that interrupt them") {
  // In a child of its own (one thread, so that every alarm interrupts its read or wait): a 1 ms interval timer
  // whose handler does not restart system calls, while a grandchild writes slowly and exits 5. The child's status
  // tells which check failed (bit 0: the output, bit 1: the status, bit 2: no alarm came).
  const pid_t tester = fork_child([] {
    struct sigaction sa {};
    sa.sa_handler = count_alarm;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;  // no SA_RESTART: read and waitpid fail with EINTR
    sigaction(SIGALRM, &sa, nullptr);
    const std::string sent = pattern(200000);
    Pipe p;
    const pid_t writer = fork();
    if (writer == 0) {
      close(p.read);
      for (size_t off = 0; off < sent.size(); off += 20000) {
        sleep_ms(5);
        write_all_or_exit(p.write, sent.substr(off, 20000));
      }
      close(p.write);
      sleep_ms(30);  // the parent waits in waitpid meanwhile
      _exit(5);
    }
    close(p.write);
    itimerval every_ms{{0, 1000}, {0, 1000}};
    setitimer(ITIMER_REAL, &every_ms, nullptr);
    const std::string got = read_all(p.read);
    const int status = wait_for(writer);
    const itimerval off{};
    setitimer(ITIMER_REAL, &off, nullptr);
    _exit((got == sent ? 0 : 1) | (WIFEXITED(status) && WEXITSTATUS(status) == 5 ? 0 : 2) | (g_alarms > 0 ? 0 : 4));
  });
  const int status = wait_for(tester);
  REQUIRE(WIFEXITED(status));
  const int failed = WEXITSTATUS(status);
  CHECK_MESSAGE((failed & 1) == 0, "read_all lost output to an interrupted read");
  CHECK_MESSAGE((failed & 2) == 0, "wait_for lost the status to an interrupted wait");
  CHECK_MESSAGE((failed & 4) == 0, "no alarm interrupted the child: the case tested nothing");
}
