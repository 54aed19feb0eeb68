#include "atlas/output_folder.h"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include "errors/input_error.h"

namespace cmgatlas::atlas {
namespace {

// Takes the lock on `path` (creating it); returns the fd, or -1 with the holder's pid in *holder.
int try_lock(const std::filesystem::path& path, pid_t* holder) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error(path.string() + ": cannot open the lock file: " + std::strerror(errno));
  struct flock fl {};
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  if (fcntl(fd, F_SETLK, &fl) == 0) {
    const std::string pid = std::to_string(getpid()) + "\n";
    if (ftruncate(fd, 0) != 0 || pwrite(fd, pid.data(), pid.size(), 0) < 0) {
      // The pid is only for the message of a second run; the lock itself holds.
    }
    return fd;
  }
  fl = {};
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  *holder = fcntl(fd, F_GETLK, &fl) == 0 && fl.l_type != F_UNLCK ? fl.l_pid : 0;
  ::close(fd);
  return -1;
}

// Temporary folders of earlier runs into the same OUT (OUT.tmp-PID, OUT.old-PID): under the lock, none is in use.
void remove_stale_temporaries(const std::filesystem::path& final_dir) {
  const std::filesystem::path parent = final_dir.parent_path().empty() ? "." : final_dir.parent_path();
  const std::string name = final_dir.filename().string();
  std::error_code ec;
  // A run killed between the two renames of the fallback in commit() left the previous folder aside: put it back.
  if (!std::filesystem::exists(final_dir, ec))
    for (const auto& e : std::filesystem::directory_iterator(parent, ec))
      if (e.path().filename().string().rfind(name + ".old-", 0) == 0) {
        std::filesystem::rename(e.path(), final_dir, ec);
        break;
      }
  for (const auto& e : std::filesystem::directory_iterator(parent, ec)) {
    const std::string f = e.path().filename().string();
    if (f.rfind(name + ".tmp-", 0) == 0 || f.rfind(name + ".old-", 0) == 0) std::filesystem::remove_all(e.path(), ec);
  }
}

}  // namespace

OutputFolder::OutputFolder(std::filesystem::path final_dir, std::vector<std::string> own_entries)
    : final_(final_dir.lexically_normal()) {
  if (!final_.empty() && final_.filename().empty() && final_ != final_.root_path())
    final_ = final_.parent_path();  // "out/report/" -> "out/report"
  const std::string name = final_.filename().string();
  if (final_.empty() || name == "." || name == ".." || final_ == final_.root_path())
    throw InputError("out = " + final_.string() + ": must name a folder of its own (e.g. out/report), not . or /");
  if (std::filesystem::exists(final_) && !std::filesystem::is_directory(final_))
    throw InputError("out = " + final_.string() + ": exists and is not a folder");
  std::error_code ec;
  if (!own_entries.empty() && std::filesystem::is_directory(final_))
    for (const auto& e : std::filesystem::directory_iterator(final_, ec)) {
      const std::string f = e.path().filename().string();
      if (std::find(own_entries.begin(), own_entries.end(), f) == own_entries.end())
        throw InputError("out = " + final_.string() + ": holds " + f +
                         ", which is not this command's; the folder is replaced as a whole, so choose a new one");
    }
  if (!final_.parent_path().empty()) std::filesystem::create_directories(final_.parent_path());
  pid_t holder = 0;
  lock_fd_ = try_lock(final_.string() + ".lock", &holder);
  if (lock_fd_ < 0)
    throw std::runtime_error("out = " + final_.string() + ": another cmgatlas run" +
                             (holder > 0 ? " (pid " + std::to_string(holder) + ")" : std::string()) +
                             " is writing it now; wait for it to finish or choose another --out");
  remove_stale_temporaries(final_);
  tmp_ = final_.string() + ".tmp-" + std::to_string(getpid());
  std::filesystem::create_directories(tmp_);
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  if (!committed_ && !tmp_.empty()) std::filesystem::remove_all(tmp_, ec);
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void OutputFolder::commit() {
  if (std::filesystem::exists(final_)) {
    if (renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) == 0) {
      std::filesystem::remove_all(tmp_);                                  // now the previous folder
    } else if (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP) {  // no exchange here (NFS): aside, then in
      const std::filesystem::path old = final_.string() + ".old-" + std::to_string(getpid());
      std::filesystem::rename(final_, old);
      try {
        std::filesystem::rename(tmp_, final_);
      } catch (...) {
        std::filesystem::rename(old, final_);  // the previous folder back in place
        throw;
      }
      std::filesystem::remove_all(old);
    } else {
      throw std::runtime_error("cannot put " + tmp_.string() + " in place of " + final_.string() + ": " +
                               std::strerror(errno));
    }
  } else {
    std::filesystem::rename(tmp_, final_);
  }
  committed_ = true;
}

}  // namespace cmgatlas::atlas
