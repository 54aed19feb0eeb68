#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace cmgatlas::atlas {

/// The folder a command writes (a report, a map, a merged map) and how it is put in place:
/// - a lock (OUT.lock, an fcntl lock that dies with the process) so that a second run into the same --out stops at
///   once with a message naming the first;
/// - a sibling temporary folder OUT.tmp-PID, where everything is written; stale ones of earlier runs that died are
///   removed, under the lock (and a previous folder that a killed fallback left aside, OUT.old-PID, is put back);
/// - commit() swaps it with the previous folder in one atomic rename (renameat2 RENAME_EXCHANGE), then removes the
///   previous one, so OUT is always either the whole old folder or the whole new one, even after SIGKILL (a killed
///   Slurm task never leaves half a shard); where the file system has no exchange (NFS), the old folder is renamed
///   aside first, so OUT is briefly absent but never partial;
/// - the destructor removes the temporary folder when commit() was never reached (any error).
class OutputFolder {
 public:
  /// Throws InputError when OUT exists and is not a folder, or when `own_entries` is given and OUT holds anything
  /// else (a folder of the user's that the swap would remove); std::runtime_error when another run holds the lock.
  explicit OutputFolder(std::filesystem::path final_dir, std::vector<std::string> own_entries = {});
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& dir() const { return tmp_; }
  const std::filesystem::path& final_dir() const { return final_; }
  void commit();

 private:
  std::filesystem::path final_, tmp_;
  int lock_fd_ = -1;
  bool committed_ = false;
};

}  // namespace cmgatlas::atlas
