#pragma once

#include <filesystem>

namespace cmgatlas::atlas {

/// The folder a report is built in and how it is put in place:
/// - a lock (OUT.lock, an fcntl lock that dies with the process) so that a second run into the same --out stops at
///   once with a message naming the first;
/// - a sibling temporary folder OUT.tmp-PID, where every stage writes; stale ones of earlier runs that died are
///   removed, under the lock;
/// - commit() swaps it with the previous report in one atomic rename (renameat2 RENAME_EXCHANGE), then removes the
///   previous one, so OUT is always either the whole old report or the whole new one, even after SIGKILL;
/// - the destructor removes the temporary folder when commit() was never reached (any error).
class ReportFolder {
 public:
  /// Throws InputError when OUT exists and is not a folder, std::runtime_error when another run holds the lock.
  explicit ReportFolder(std::filesystem::path final_dir);
  ~ReportFolder();
  ReportFolder(const ReportFolder&) = delete;
  ReportFolder& operator=(const ReportFolder&) = delete;

  const std::filesystem::path& dir() const { return tmp_; }
  const std::filesystem::path& final_dir() const { return final_; }
  void commit();

 private:
  std::filesystem::path final_, tmp_;
  int lock_fd_ = -1;
  bool committed_ = false;
};

}  // namespace cmgatlas::atlas
