#pragma once

#include <sys/resource.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

namespace cmgatlas::atlas {

/// The CPU model name from /proc/cpuinfo, or "unknown".
std::string cpu_model();

/// [bytes] The memory a run may still take, and which limit that is: MemAvailable of /proc/meminfo and, when set, the
/// address-space limit RLIMIT_AS less the process's present virtual size (VmSize of /proc/self/status), whichever is
/// smaller. Infinity when neither can be read.
struct MemoryLimit {
  double bytes = std::numeric_limits<double>::infinity();
  std::string name = "no limit known";
};

namespace detail {
// The value of `key` (in kB) in a /proc file of "Key:   value kB" lines, in bytes; -1 when absent.
inline double proc_kb_field(const std::string& path, const std::string& key) {
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key + ":", 0) != 0) continue;
    std::istringstream fields(line.substr(key.size() + 1));
    double kb = -1;
    fields >> kb;
    return kb >= 0 ? kb * 1024.0 : -1.0;
  }
  return -1.0;
}
}  // namespace detail

inline MemoryLimit memory_limit() {
  MemoryLimit m;
  if (const double available = detail::proc_kb_field("/proc/meminfo", "MemAvailable"); available >= 0)
    m = {available, "MemAvailable"};
  rlimit rl{};
  if (getrlimit(RLIMIT_AS, &rl) == 0 && rl.rlim_cur != RLIM_INFINITY) {
    const double used = std::max(0.0, detail::proc_kb_field("/proc/self/status", "VmSize"));
    const double left = static_cast<double>(rl.rlim_cur) - used;
    if (left < m.bytes) {
      char b[96];
      std::snprintf(b, sizeof b, "RLIMIT_AS of %.3g GB, %.3g GB of it in use", static_cast<double>(rl.rlim_cur) / 1e9,
                    used / 1e9);
      m = {left, b};
    }
  }
  return m;
}

}  // namespace cmgatlas::atlas
