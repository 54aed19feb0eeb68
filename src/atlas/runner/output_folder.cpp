#include "atlas/runner/output_folder.h"

#include <fcntl.h>
#include <stdio.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>

#include "atlas/common.h"
#include "atlas/runner/interrupt.h"
#include "cmgatlas/version.h"
#include "errors/input_error.h"
#include "io/beneath.h"

namespace cmgatlas::atlas {
namespace {

namespace fs = std::filesystem;

// How many of a refused folder's names the message lists.
constexpr size_t kNamesListed = 5;

std::string marker_text(const std::string& kind, const std::string& state,
                        const std::vector<std::string>& entries = {}) {
  std::string t = std::string("cmgatlas output\nkind ") + kind + "\nversion " + kVersion + "\nstate " + state + "\n";
  for (const std::string& e : entries) t += "entry " + e + "\n";
  return t;
}

// What a marker says: the kind ("" when `dir` has no marker, or one that is not cmgatlas's), the state and every
// path the output wrote. Read without following a symlink: a marker that is a link is no marker.
struct Marker {
  std::string kind, state;
  std::set<std::string> entries;
};

Marker read_marker(const fs::path& dir) {
  Marker m;
  std::string text;
  try {
    text = io::read_beneath(dir, kOutputMarker);
  } catch (const io::BeneathReadError&) {
    return m;
  }
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line != "cmgatlas output") return m;
  while (std::getline(in, line)) {
    if (line.rfind("kind ", 0) == 0) m.kind = line.substr(5);
    if (line.rfind("state ", 0) == 0) m.state = line.substr(6);
    if (line.rfind("entry ", 0) == 0) m.entries.insert(line.substr(6));
  }
  return m;
}

std::string marker_kind(const fs::path& dir, std::string* state = nullptr) {
  Marker m = read_marker(dir);
  if (state) *state = m.state;
  return m.kind;
}

// Every path below `dir` (files, folders and links, not followed), relative and sorted, the marker left out.
std::vector<std::string> entries_below(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec)) {
    const std::string rel = it->path().lexically_relative(dir).generic_string();
    if (rel != kOutputMarker) out.push_back(rel);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The first few paths below `out` that its marker does not list (what the user put into cmgatlas's folder).
std::string foreign_entries(const fs::path& out, const Marker& m) {
  std::vector<std::string> extra;
  for (const std::string& e : entries_below(out))
    if (!m.entries.count(e)) extra.push_back(e);
  std::string list;
  for (size_t i = 0; i < extra.size() && i < kNamesListed; ++i) list += (i ? ", " : "") + extra[i];
  if (extra.size() > kNamesListed) list += " and " + std::to_string(extra.size() - kNamesListed) + " more";
  return list;
}

// The first names in `dir`, for a message: "a, b, c and 4 more".
std::string names_in(const fs::path& dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  std::string out;
  for (size_t i = 0; i < names.size() && i < kNamesListed; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > kNamesListed) out += " and " + std::to_string(names.size() - kNamesListed) + " more";
  return out;
}

// Takes an open-file-description lock on `fd` (F_OFD_SETLK: held per open file, so that two folders of one process
// and a close elsewhere do not mix their locks; released when the process dies); true when it was free.
bool lock_fd(int fd) {
  struct flock fl {};
  fl.l_type = F_WRLCK;
  fl.l_whence = SEEK_SET;
  return fcntl(fd, F_OFD_SETLK, &fl) == 0;
}

// Takes the lock on `path` (creating it); returns the fd, or -1 with the pid that the holder wrote in *holder.
int try_lock(const fs::path& path, pid_t* holder) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
  if (fd < 0) throw std::runtime_error(path.string() + ": cannot open the lock file: " + std::strerror(errno));
  if (lock_fd(fd)) {
    const std::string pid = std::to_string(getpid()) + "\n";
    if (ftruncate(fd, 0) != 0 || pwrite(fd, pid.data(), pid.size(), 0) < 0) {
      // The pid is only for the message of a second run; the lock itself holds.
    }
    return fd;
  }
  char buf[32] = {};
  if (pread(fd, buf, sizeof buf - 1, 0) > 0) *holder = static_cast<pid_t>(std::atoi(buf));
  ::close(fd);
  return -1;
}

// Whether `dir` is a temporary folder of a run that is gone: a real folder (not a link) whose marker says it is being
// written and whose marker's lock is free.
bool is_stale_temporary(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(fs::symlink_status(dir, ec))) return false;
  std::string state;
  if (marker_kind(dir, &state).empty()) return false;
  if (state == "complete") return true;  // a previous output swapped out, or put aside, and not yet removed
  const int fd = ::open((dir / kOutputMarker).c_str(), O_RDWR | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return false;
  const bool free = lock_fd(fd);
  ::close(fd);
  return free;
}

// Temporary folders of earlier runs into the same OUT that died (OUT.tmp-*, OUT.old-* with our marker and a free
// lock); under OUT's lock. A previous folder that a killed fallback left aside is put back first.
void remove_stale_temporaries(const fs::path& final_dir) {
  const fs::path parent = final_dir.parent_path().empty() ? "." : final_dir.parent_path();
  const std::string name = final_dir.filename().string();
  std::error_code ec;
  if (!fs::exists(fs::symlink_status(final_dir, ec)))
    for (const auto& e : fs::directory_iterator(parent, ec))
      if (e.path().filename().string().rfind(name + ".old-", 0) == 0 && is_stale_temporary(e.path())) {
        fs::rename(e.path(), final_dir, ec);
        break;
      }
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(parent, ec)) {
    const std::string f = e.path().filename().string();
    if ((f.rfind(name + ".tmp-", 0) == 0 || f.rfind(name + ".old-", 0) == 0) && is_stale_temporary(e.path()))
      stale.push_back(e.path());
  }
  for (const fs::path& p : stale) fs::remove_all(p, ec);
}

// A new folder PATTERN's XXXXXX made unique (mkdtemp).
fs::path make_unique_dir(const std::string& pattern) {
  std::string t = pattern + "XXXXXX";
  if (!::mkdtemp(t.data())) throw std::runtime_error("cannot create " + t + ": " + std::strerror(errno));
  // mkdtemp makes it 0700; the output is a folder like any other, as the umask says (a nightly report is shared).
  const mode_t mask = ::umask(0);
  ::umask(mask);
  ::chmod(t.c_str(), 0777 & ~mask);
  return t;
}

// Writes the marker `text` into `dir` (a new file); returns its fd, open, when `keep_open`.
int write_marker(const fs::path& dir, const std::string& text, bool keep_open) {
  const fs::path path = dir / kOutputMarker;
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0 || ::write(fd, text.data(), text.size()) != static_cast<ssize_t>(text.size())) {
    const std::string why = std::strerror(errno);
    if (fd >= 0) ::close(fd);
    throw std::runtime_error("cannot write " + path.string() + ": " + why);
  }
  if (keep_open) return fd;
  ::close(fd);
  return -1;
}

fs::path normalised_out(fs::path dir) {
  dir = dir.lexically_normal();
  if (!dir.empty() && dir.filename().empty() && dir != dir.root_path()) dir = dir.parent_path();  // "a/b/" -> "a/b"
  return dir;
}

}  // namespace

std::string replace_refusal(const fs::path& out, const std::string& kind) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(out, ec);
  if (!fs::exists(st)) return "";
  if (fs::is_symlink(st)) return "is a symbolic link; give the folder itself";
  if (!fs::is_directory(st)) return "exists and is not a folder";
  if (fs::directory_iterator(out, ec) == fs::directory_iterator()) return "";
  const Marker m = read_marker(out);
  const std::string& found = m.kind;
  if (found == kind && m.state == "complete") {
    const std::string extra = foreign_entries(out, m);
    if (extra.empty()) return "";
    return "is a cmgatlas " + kind + " output, but holds " + extra +
           ", which cmgatlas did not write there; the folder is replaced as a whole, so move those or choose a new one";
  }
  const std::string names = names_in(out);
  if (!found.empty() && found != kind)
    return "holds a cmgatlas " + found + " output, not a " + kind + " (" + names + "); choose another folder";
  return "is not empty and was not written by cmgatlas (no " + std::string(kOutputMarker) + " marker): it holds " +
         names + "; cmgatlas replaces only its own folders, so choose a new or empty one";
}

void check_disjoint(const fs::path& out, const std::string& out_field, const fs::path& other,
                    const std::string& other_field, bool may_lie_inside) {
  std::error_code ec;
  const fs::path a = normalised_out(fs::weakly_canonical(fs::absolute(out, ec), ec));
  const fs::path b = normalised_out(fs::weakly_canonical(fs::absolute(other, ec), ec));
  const auto is_within = [](const fs::path& inner, const fs::path& outer) {
    const fs::path rel = inner.lexically_relative(outer);
    return !rel.empty() && *rel.begin() != "..";
  };
  if (a.empty() || b.empty()) return;
  const char* how = a == b                               ? "is"
                    : !may_lie_inside && is_within(a, b) ? "is inside"
                    : is_within(b, a)                    ? "holds"
                                                         : nullptr;
  if (how)
    throw InputError(out_field + " = " + out.string() + ": " + how + " the " + other_field + " folder (" +
                     other.string() + "); the output replaces its folder as a whole, so give it a folder of its own");
}

void check_out_name(const fs::path& out) {
  const fs::path p = normalised_out(out);
  const std::string name = p.filename().string();
  if (p.empty() || name == "." || name == ".." || p == p.root_path())
    throw InputError("out = " + p.string() + ": must name a folder of its own (e.g. out/report), not . or /");
}

OutputFolder::OutputFolder(fs::path final_dir, std::string kind) : final_(normalised_out(final_dir)), kind_(kind) {
  check_out_name(final_);
  if (const std::string why = replace_refusal(final_, kind_); !why.empty())
    throw InputError("out = " + final_.string() + ": " + why);
  if (!final_.parent_path().empty()) fs::create_directories(final_.parent_path());
  pid_t holder = 0;
  lock_fd_ = try_lock(final_.string() + ".lock", &holder);
  if (lock_fd_ < 0)
    throw std::runtime_error("out = " + final_.string() + ": another cmgatlas run" +
                             (holder > 0 ? " (pid " + std::to_string(holder) + ")" : std::string()) +
                             " is writing it now; wait for it to finish or choose another --out");
  remove_stale_temporaries(final_);
  // Checked again under the lock: a run that finished meanwhile has put its own folder there.
  if (const std::string why = replace_refusal(final_, kind_); !why.empty()) {
    ::close(lock_fd_);
    throw InputError("out = " + final_.string() + ": " + why);
  }
  tmp_ = make_unique_dir(final_.string() + ".tmp-");
  register_temporary(tmp_);
  tmp_marker_fd_ = write_marker(tmp_, marker_text(kind_, "writing"), true);
  lock_fd(tmp_marker_fd_);
}

OutputFolder::~OutputFolder() {
  std::error_code ec;
  if (!committed_ && !tmp_.empty()) fs::remove_all(tmp_, ec);
  if (!committed_ && !tmp_.empty()) unregister_temporary(tmp_);
  if (tmp_marker_fd_ >= 0) ::close(tmp_marker_fd_);
  if (lock_fd_ >= 0) ::close(lock_fd_);
}

void OutputFolder::commit() {
  // The marker last: until it says "complete", the folder is one that a later run may remove as a dead run's.
  io::write_file_atomically((tmp_ / kOutputMarker).string(), marker_text(kind_, "complete", entries_below(tmp_)));
  std::error_code ec;
  if (fs::exists(fs::symlink_status(final_, ec))) {
    if (renameat2(AT_FDCWD, tmp_.c_str(), AT_FDCWD, final_.c_str(), RENAME_EXCHANGE) == 0) {
      fs::remove_all(tmp_, ec);                                           // now the previous folder, ours
    } else if (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP) {  // no exchange here (NFS): aside, then in
      const fs::path old = make_unique_dir(final_.string() + ".old-");
      fs::rename(final_, old);  // onto the new empty folder
      try {
        fs::rename(tmp_, final_);
      } catch (...) {
        fs::rename(old, final_);  // the previous folder back in place
        throw;
      }
      fs::remove_all(old, ec);
    } else {
      throw std::runtime_error("cannot put " + tmp_.string() + " in place of " + final_.string() + ": " +
                               std::strerror(errno));
    }
  } else {
    fs::rename(tmp_, final_);
  }
  committed_ = true;
  unregister_temporary(tmp_);
}

}  // namespace cmgatlas::atlas
