#pragma once

#include <cstdint>
#include <ctime>
#include <filesystem>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cmgatlas::atlas {

/// The stage cache: each stage result of a report, stored under a key made from everything that determines it (see
/// StageRunner). An entry is a folder, entries/KEY/, with the stage's files and manifest.json: the stage, the commit
/// that computed it, what computing it took, and every file's size and SHA-256; the manifest holds its own checksum.
/// An entry is staged in tmp/ and renamed into place, so that a reader sees a whole entry or none, and two runs that
/// store the same key keep the first. A lookup checks every file against the manifest; an entry that fails is
/// removed, and the caller recomputes it. Every file of an entry is read below the cache's root without following a
/// symbolic link (io/beneath.h): an entry that is a link or holds one is corrupt, and nothing outside the cache is
/// ever read. The folder carries CACHEDIR.TAG; a folder without it is never taken for a cache.

/// One file of an entry.
struct CachedFile {
  std::string path;  ///< relative to the entry (and, for a stage's output, to the report folder)
  std::uintmax_t size = 0;
  std::string sha256;
};

struct CacheEntry {
  std::string key, stage, commit;
  std::time_t created = 0;   ///< [s] since 1970
  double wall_time_s = 0.0;  ///< [s] what computing it took
  std::string output;        ///< what the stage returned besides its files (a figure job's GL renderer)
  std::string content;       ///< the hash of the stage's report outputs, which the keys of the stages after it hold
  std::vector<CachedFile> files;
  std::filesystem::path dir;  ///< where it is (set by the cache)
  std::time_t last_used = 0;  ///< the manifest's modification time, set again on every hit
  std::uintmax_t bytes = 0;   ///< the files' sizes, summed
};

/// What `prune` removes: entries not used for `older_than_days`, then the least recently used until the cache is at
/// most `max_bytes`; `all` removes every entry.
struct PruneOptions {
  double older_than_days = 30.0;
  std::optional<std::uintmax_t> max_bytes;
  bool all = false;
};

/// The prune options of a number of days and a size in MB (10^6 bytes), checked: throws InputError naming
/// "cache.older_than_days" (must be >= 0) or "cache.max_size_mb" (must be in [0, 1e9]).
PruneOptions prune_options(double older_than_days, std::optional<double> max_size_mb, bool all);

struct PruneResult {
  int removed = 0, kept = 0;
  std::uintmax_t removed_bytes = 0, kept_bytes = 0;
};

/// An entry whose files do not match its manifest, or are links: what copy_out() found (the entry is corrupt).
struct CorruptEntryError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

class StageCache {
 public:
  /// kCreate: the folder is created when missing, and an empty one is made a cache; kExisting: a missing folder is an
  /// empty cache and nothing is created (list, prune).
  enum class Open { kCreate, kExisting };

  /// Opens the cache at `dir`: a folder with cmgatlas's CACHEDIR.TAG (or laid out as an earlier cmgatlas's cache,
  /// which is then tagged). Throws InputError naming `field` when it cannot be created, or when the folder holds
  /// anything else: a folder that is not a cache is never used, pruned or written into.
  StageCache(std::filesystem::path dir, const std::string& field = "cache", Open open = Open::kCreate);

  /// The default folder: $XDG_CACHE_HOME/cmgatlas, else ~/.cache/cmgatlas.
  static std::filesystem::path default_dir();

  const std::filesystem::path& dir() const { return dir_; }

  /// The entry stored under `key`, every file checked; nullopt when there is none, or when it is corrupt (a file
  /// missing, of another size or checksum, a manifest that does not parse or match its checksum): then it is removed
  /// and `*problem` says what was wrong. With `bytes`, the entry must hold one file, and its checked bytes are put
  /// there (read once).
  std::optional<CacheEntry> find(const std::string& key, std::string* problem, std::string* bytes = nullptr);

  /// Copies the files of `entry` (found by find()) below `to_root`, each read once without following links and checked
  /// as it is copied. Throws CorruptEntryError when an entry file is not as its manifest says (the caller discards
  /// the entry), io::DestinationWriteError when the destination cannot be written (the entry stays).
  void copy_out(const CacheEntry& entry, const std::filesystem::path& to_root);

  /// Removes the entry under `key` (a reader found it unusable).
  void discard(const std::string& key);

  /// Stores `files` (paths relative to `root`) as `entry` under entry.key. Returns false when another run stored the
  /// key first (its entry is kept). Throws std::runtime_error when the files cannot be copied.
  bool store(CacheEntry entry, const std::filesystem::path& root, const std::vector<std::string>& files);
  /// Stores `bytes` as the entry's one file, named `file`; as the other store.
  bool store(CacheEntry entry, const std::string& file, const std::string& bytes);

  /// Every entry whose manifest parses, newest use first.
  std::vector<CacheEntry> list() const;

  /// Removes entries as `options` say (and unreadable entries, and staging folders a killed run left a day ago).
  PruneResult prune(const PruneOptions& options);

 private:
  std::filesystem::path entry_dir(const std::string& key) const;
  /// The bytes of file `f` of the entry folder `entry` (relative to the root), checked; throws what is wrong.
  std::string read_entry_file(const std::filesystem::path& entry, const CachedFile& f) const;
  /// File `f` checked, read once (and copied to `destination` when given); throws what is wrong.
  void check_entry_file(const std::filesystem::path& entry, const CachedFile& f,
                        const std::optional<std::filesystem::path>& destination) const;
  /// Fills a staging folder with `fill(folder)` (which lists the files in entry.files) and renames it into place.
  bool stage(CacheEntry entry, const std::function<void(const std::filesystem::path&, CacheEntry&)>& fill);
  std::filesystem::path dir_;
};

/// "cache entry KEY is corrupt (WHY); recomputed": what a run says of an entry it could not use.
std::string corrupt_entry_note(const std::string& key, const std::string& why);

/// The SHA-256 over the sorted (path, SHA-256 of its bytes) of every file under `paths` (files or folders, relative
/// to `root`): a stage's report outputs as one hash. Also returns the files, relative to root.
std::string content_hash(const std::filesystem::path& root, const std::vector<std::string>& paths,
                         std::vector<std::string>* files = nullptr);

}  // namespace cmgatlas::atlas
