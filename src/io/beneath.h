#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>

namespace cmgatlas::io {

/// Reading files of a shared store (the stage cache) so that nothing outside it is ever read: every component of a
/// path below `root` is opened with O_NOFOLLOW (openat, one component at a time), so a symbolic link anywhere below
/// the root, or a `..`, makes the open fail.

/// Raised when a file below the root cannot be read as itself: missing, a link, a read error.
struct BeneathReadError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
/// Raised when the destination of a copy cannot be written (a full, read-only or vanished output).
struct DestinationWriteError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// The fd of `relative` below `root`, opened with `flags` (O_RDONLY, O_DIRECTORY ...) and O_NOFOLLOW at every
/// component; -1 with errno set when it cannot be (ELOOP: a symbolic link).
int open_beneath(const std::filesystem::path& root, const std::filesystem::path& relative, int flags);

/// The whole file `relative` below `root`; throws BeneathReadError naming it.
std::string read_beneath(const std::filesystem::path& root, const std::filesystem::path& relative);

/// The SHA-256 and size of the file `relative` below `root`, read once; with `destination`, the bytes read are also
/// written there (a new file, replaced if present). Throws BeneathReadError for the source and
/// DestinationWriteError for the destination, each naming the file and the system's reason.
struct BeneathDigest {
  std::string sha256;
  std::uintmax_t size = 0;
};
BeneathDigest digest_beneath(const std::filesystem::path& root, const std::filesystem::path& relative,
                             const std::optional<std::filesystem::path>& destination = std::nullopt);

/// The first symbolic link in the tree below `dir` (its path relative to `dir`), or nullopt when there is none.
std::optional<std::string> first_symlink_below(const std::filesystem::path& dir);

}  // namespace cmgatlas::io
