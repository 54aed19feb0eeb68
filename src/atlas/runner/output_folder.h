#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace cmgatlas::atlas {

/// The marker file that says a folder is cmgatlas's own output: "cmgatlas output", its kind, version and state, and
/// one line "entry PATH" per file or folder the output wrote. Only a folder that carries it (written last, just before
/// the folder is put in place) and holds nothing it does not list is ever replaced.
inline constexpr const char* kOutputMarker = ".cmgatlas-output";

/// The folder a command writes (a report, a map, a merged map, an optimal solve) and how it is put in place:
/// - OUT is replaced only when it is missing, empty, or carries the marker of a folder of the same kind that cmgatlas
///   wrote and holds nothing that the marker does not list (a file the user added to it); anything else is an
///   InputError naming the folder and what is in it, before any work;
/// - a lock (OUT.lock, an fcntl lock that dies with the process) so that a second run into the same --out stops at
///   once with a message naming the first;
/// - everything is written into a sibling temporary folder OUT.tmp-XXXXXX (mkdtemp), which holds a marker of its own,
///   locked while its run lives; a later run removes only folders of that name that carry the marker and whose lock is
///   free (a run that was killed), never a file or folder that merely shares the prefix;
/// - commit() writes OUT's marker, then swaps the temporary folder with the previous OUT in one atomic rename
///   (renameat2 RENAME_EXCHANGE) and removes the previous one, so OUT is always the whole old folder or the whole new
///   one, even after SIGKILL; where the file system has no exchange (NFS), the old folder is renamed aside first;
/// - the destructor removes the temporary folder when commit() was never reached (any error), and so does
///   remove_registered_temporaries() on SIGINT or SIGTERM.
class OutputFolder {
 public:
  /// `kind` names what the folder holds ("report", "map", "optimal"): a folder of another kind is not replaced.
  /// Throws InputError when OUT cannot be replaced; std::runtime_error when another run holds the lock.
  OutputFolder(std::filesystem::path final_dir, std::string kind);
  ~OutputFolder();
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::filesystem::path& dir() const { return tmp_; }
  const std::filesystem::path& final_dir() const { return final_; }
  void commit();

 private:
  std::filesystem::path final_, tmp_;
  std::string kind_;
  int lock_fd_ = -1, tmp_marker_fd_ = -1;
  bool committed_ = false;
};

/// Why OUT may not be replaced by an output of `kind` ("" when it may): not a folder, a folder of the user's (not
/// empty, no marker), or another kind's output. The names it holds are listed (the first few).
std::string replace_refusal(const std::filesystem::path& out, const std::string& kind);

/// Throws InputError when `out` names no folder of its own (".", "..", "/", empty).
void check_out_name(const std::filesystem::path& out);

/// Throws InputError (naming `out_field` and `other_field`) when the folder `out` is `other`, holds it, or (unless
/// `may_lie_inside`) lies inside it: a report written there would replace or hold the cache or the history.
void check_disjoint(const std::filesystem::path& out, const std::string& out_field, const std::filesystem::path& other,
                    const std::string& other_field, bool may_lie_inside = false);

}  // namespace cmgatlas::atlas
