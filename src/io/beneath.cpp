#include "io/beneath.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <vector>

#include "io/sha256.h"

namespace cmgatlas::io {
namespace {

namespace fs = std::filesystem;

// Closes an fd on scope exit.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

std::string reason() { return std::strerror(errno); }

// Writes all of [data, data + n) to fd; false with errno on a failure.
bool write_all(int fd, const char* data, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    data += w, n -= static_cast<size_t>(w);
  }
  return true;
}

}  // namespace

int open_beneath(const fs::path& root, const fs::path& relative, int flags) {
  if (relative.empty() || relative.is_absolute()) return errno = EINVAL, -1;
  int dir = ::open(root.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir < 0) return -1;
  std::vector<std::string> parts;
  for (const fs::path& p : relative)
    if (!p.empty() && p != ".") parts.push_back(p.string());
  for (size_t i = 0; i < parts.size(); ++i) {
    if (parts[i] == "..") {
      ::close(dir);
      return errno = EINVAL, -1;
    }
    const bool last = i + 1 == parts.size();
    const int next = ::openat(dir, parts[i].c_str(), (last ? flags : O_RDONLY | O_DIRECTORY) | O_NOFOLLOW | O_CLOEXEC);
    const int saved = errno;
    ::close(dir);
    if (next < 0) return errno = saved, -1;
    dir = next;
  }
  return dir;
}

std::string read_beneath(const fs::path& root, const fs::path& relative) {
  Fd in{open_beneath(root, relative, O_RDONLY)};
  if (in.fd < 0) throw BeneathReadError(relative.string() + ": cannot be opened (" + reason() + ")");
  struct stat st {};
  if (fstat(in.fd, &st) != 0 || !S_ISREG(st.st_mode)) throw BeneathReadError(relative.string() + ": not a file");
  std::string out;
  std::array<char, 1 << 16> buf{};
  for (;;) {
    const ssize_t n = ::read(in.fd, buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw BeneathReadError(relative.string() + ": read error (" + reason() + ")");
    if (n == 0) return out;
    out.append(buf.data(), static_cast<size_t>(n));
  }
}

BeneathDigest digest_beneath(const fs::path& root, const fs::path& relative,
                             const std::optional<fs::path>& destination) {
  Fd in{open_beneath(root, relative, O_RDONLY)};
  if (in.fd < 0) throw BeneathReadError(relative.string() + " is missing or not a file (" + reason() + ")");
  struct stat st {};
  if (fstat(in.fd, &st) != 0 || !S_ISREG(st.st_mode)) throw BeneathReadError(relative.string() + ": not a file");
  Fd out;
  if (destination) {
    out.fd = ::open(destination->c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (out.fd < 0) throw DestinationWriteError(destination->string() + ": cannot be created (" + reason() + ")");
  }
  Sha256 hash;
  BeneathDigest d;
  std::array<char, 1 << 16> buf{};
  for (;;) {
    const ssize_t n = ::read(in.fd, buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw BeneathReadError(relative.string() + ": read error (" + reason() + ")");
    if (n == 0) break;
    hash.add(buf.data(), static_cast<size_t>(n));
    d.size += static_cast<std::uintmax_t>(n);
    if (out.fd >= 0 && !write_all(out.fd, buf.data(), static_cast<size_t>(n)))
      throw DestinationWriteError(destination->string() + ": cannot be written (" + reason() + ")");
  }
  if (out.fd >= 0) {
    const int fd = out.fd;
    out.fd = -1;
    if (::close(fd) != 0) throw DestinationWriteError(destination->string() + ": cannot be written (" + reason() + ")");
  }
  d.sha256 = hash.hex();
  return d;
}

std::optional<std::string> first_symlink_below(const fs::path& dir) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    if (it->is_symlink(ec)) return it->path().lexically_relative(dir).generic_string();
  return std::nullopt;
}

}  // namespace cmgatlas::io
