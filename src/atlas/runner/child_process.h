#pragma once

#include <sys/types.h>

#include <functional>
#include <string>

namespace cmgatlas::atlas {

/// What the report's stage processes and the optimal map's worker processes share.

/// In a forked child: be killed when the parent dies (a SIGKILLed report leaves no stage or worker running), and take
/// SIGINT and SIGTERM's default action.
void die_with_parent();

/// In a forked child: writes all of `s` to `fd`, or ends the child with status 120 when the pipe is gone.
void write_all_or_exit(int fd, const std::string& s);

/// Everything readable from `fd` until end of file (retrying after signals); `on_data`, when given, sees what has
/// arrived so far after every read.
std::string read_all(int fd, const std::function<void(const std::string&)>& on_data = {});

/// waitpid(pid) retried after signals; the raw wait status.
int wait_for(pid_t pid);

}  // namespace cmgatlas::atlas
