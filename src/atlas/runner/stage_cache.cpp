#include "atlas/runner/stage_cache.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cassert>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <system_error>

#include <nlohmann/json.hpp>

#include "atlas/common.h"
#include "atlas/runner/interrupt.h"
#include "errors/input_error.h"
#include "io/beneath.h"
#include "io/environment.h"
#include "io/sha256.h"
#include "io/text_file.h"

namespace cmgatlas::atlas {
namespace {

namespace fs = std::filesystem;
constexpr int kManifestFormat = 1;

nlohmann::json manifest_json(const CacheEntry& e) {
  nlohmann::json files = nlohmann::json::array();
  for (const CachedFile& f : e.files) files.push_back({{"path", f.path}, {"size", f.size}, {"sha256", f.sha256}});
  nlohmann::json body = {{"format", kManifestFormat},
                         {"key", e.key},
                         {"stage", e.stage},
                         {"commit", e.commit},
                         {"created", static_cast<std::int64_t>(e.created)},
                         {"wall_time_s", e.wall_time_s},
                         {"output", e.output},
                         {"content", e.content},
                         {"files", files}};
  return {{"entry", body}, {"sha256", io::sha256_hex(body.dump())}};
}

// The manifest of the entry folder `entry` (relative to the cache's root `root`, read without following a link);
// throws std::runtime_error saying what is wrong with it.
CacheEntry read_manifest(const fs::path& root, const fs::path& entry) {
  std::string text;
  try {
    text = io::read_beneath(root, entry / "manifest.json");
  } catch (const io::BeneathReadError&) {
    throw std::runtime_error("manifest.json is missing or not a file of the entry");
  }
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("entry") || !j.contains("sha256"))
    throw std::runtime_error("manifest.json does not parse (truncated?)");
  const nlohmann::json& b = j["entry"];
  if (!j["sha256"].is_string() || j["sha256"].get<std::string>() != io::sha256_hex(b.dump()))
    throw std::runtime_error("manifest.json does not match its checksum");
  try {
    if (b.at("format").get<int>() != kManifestFormat) throw std::runtime_error("manifest.json: another format");
    CacheEntry e;
    e.key = b.at("key").get<std::string>();
    e.stage = b.at("stage").get<std::string>();
    e.commit = b.at("commit").get<std::string>();
    e.created = static_cast<std::time_t>(b.at("created").get<std::int64_t>());
    e.wall_time_s = b.at("wall_time_s").get<double>();
    e.output = b.at("output").get<std::string>();
    e.content = b.at("content").get<std::string>();
    for (const auto& f : b.at("files")) {
      const fs::path file = f.at("path").get<std::string>();
      // Only relative paths inside the entry: a shared cache must not make a run write elsewhere.
      if (file.empty() || file.is_absolute() ||
          std::any_of(file.begin(), file.end(), [](const fs::path& part) { return part == ".."; }))
        throw std::runtime_error("manifest.json names a file outside the entry: " + file.string());
      e.files.push_back({file.generic_string(), f.at("size").get<std::uintmax_t>(), f.at("sha256").get<std::string>()});
      e.bytes += e.files.back().size;
    }
    e.dir = root / entry;
    std::error_code ec;
    const auto t = fs::last_write_time(e.dir / "manifest.json", ec);
    if (!ec)
      e.last_used = std::chrono::system_clock::to_time_t(
          std::chrono::time_point_cast<std::chrono::system_clock::duration>(std::chrono::file_clock::to_sys(t)));
    return e;
  } catch (const nlohmann::json::exception& x) {
    throw std::runtime_error(std::string("manifest.json: ") + x.what());
  }
}

// A name no other process or call uses: pid, a counter and the time.
std::string unique_name(const std::string& stem) {
  static std::atomic<int> counter{0};
  return stem + "." + std::to_string(::getpid()) + "." + std::to_string(counter++) + "." +
         std::to_string(std::chrono::steady_clock::now().time_since_epoch().count());
}

// Removes a folder that other runs may be reading: renamed away first (atomic), then deleted.
void remove_entry_dir(const fs::path& dir, const fs::path& tmp) {
  std::error_code ec;
  const fs::path away = tmp / unique_name("removed");
  fs::rename(dir, away, ec);
  fs::remove_all(ec ? dir : away, ec);
}

[[maybe_unused]] bool valid_key(const std::string& key) {
  return key.size() == 64 && key.find_first_not_of("0123456789abcdef") == std::string::npos;
}

// CACHEDIR.TAG (the cache directory tagging convention, which backup tools honour), with cmgatlas's line: the
// marker without which no folder is taken for a cache, pruned or written into.
constexpr const char* kCacheTagFile = "CACHEDIR.TAG";
constexpr const char* kCacheTag =
    "Signature: 8a477f597d28d172789f06886806bc55\n"
    "# This file is a cache directory tag created by cmgatlas: its stage cache (entries/, tmp/).\n";

bool has_cache_tag(const fs::path& dir) {
  try {
    const std::string t = io::read_beneath(dir, kCacheTagFile);
    return t.rfind("Signature: 8a477f597d28d172789f06886806bc55", 0) == 0 &&
           t.find("created by cmgatlas") != std::string::npos;
  } catch (const io::BeneathReadError&) {
    return false;
  }
}

// The history's file beside the cache (history.sqlite and SQLite's journals), which a cache folder may hold.
bool is_history_file(const std::string& name) { return name.rfind("history.sqlite", 0) == 0; }

// Whether `name` is a staging folder's of tmp/ (unique_name: a key's first 12 hex digits or "removed", then pid,
// counter and time).
bool is_staging_name(const std::string& name) {
  const size_t dot = name.find('.');
  if (dot == std::string::npos) return false;
  const std::string stem = name.substr(0, dot), rest = name.substr(dot + 1);
  const bool stem_ok =
      stem == "removed" || (stem.size() == 12 && stem.find_first_not_of("0123456789abcdef") == std::string::npos);
  return stem_ok && !rest.empty() && rest.find_first_not_of("0123456789.") == std::string::npos &&
         std::count(rest.begin(), rest.end(), '.') == 2;
}

// Whether every name in `dir` is a cache's: entries/ of 64-hex-digit folders, tmp/ of staging folders, the tag (or
// its temporary, while another run creates the cache) and the history: an earlier cmgatlas's cache, or one that
// another run is creating now. A user's folder named tmp/ or entries/ holds other names, and is not taken.
bool is_cache_layout(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string f = e.path().filename().string();
    if (is_history_file(f)) continue;
    if (e.is_symlink(ec)) return false;
    if (f == kCacheTagFile || f == std::string(kCacheTagFile) + ".tmp") {
      if (!e.is_regular_file(ec)) return false;
      continue;
    }
    if ((f != "entries" && f != "tmp") || !e.is_directory(ec)) return false;
    for (const auto& c : fs::directory_iterator(e.path(), ec)) {
      const std::string n = c.path().filename().string();
      if (c.is_symlink(ec) || !(f == "entries" ? valid_key(n) : is_staging_name(n))) return false;
    }
  }
  return !ec;
}

// Why `dir` cannot be used as a cache ("" when it can): it holds what is not a cache's.
std::string not_a_cache(const fs::path& dir) {
  if (has_cache_tag(dir)) {
    std::error_code ec;
    for (const char* sub : {"entries", "tmp"})
      if (fs::is_symlink(fs::symlink_status(dir / sub, ec)))
        return std::string(sub) + "/ is a symbolic link; a cache's folders are its own";
    return "";
  }
  std::error_code ec;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (!is_history_file(e.path().filename().string())) names.push_back(e.path().filename().string());
  if (names.empty() || is_cache_layout(dir)) return "";
  std::sort(names.begin(), names.end());
  std::string list;
  for (size_t i = 0; i < names.size() && i < 5; ++i) list += (i ? ", " : "") + names[i];
  if (names.size() > 5) list += " and " + std::to_string(names.size() - 5) + " more";
  return "is not a cmgatlas cache (no " + std::string(kCacheTagFile) + " of cmgatlas's" +
         (names.empty() ? std::string(")") : "; it holds " + list + ")") +
         ": nothing there is used, pruned or removed; give a new or empty folder";
}

}  // namespace

std::string corrupt_entry_note(const std::string& key, const std::string& why) {
  return "cache entry " + key.substr(0, 12) + " is corrupt (" + why + "); recomputed";
}

namespace {}  // namespace

StageCache::StageCache(fs::path dir, const std::string& field, Open open) : dir_(std::move(dir)) {
  std::error_code ec;
  const bool existed = fs::exists(dir_, ec);
  if (existed && !fs::is_directory(dir_, ec)) throw InputError(field + " = " + dir_.string() + ": is not a folder");
  if (!existed && open == Open::kExisting) return;  // nothing to list or prune; nothing is created
  if (const std::string why = not_a_cache(dir_); !why.empty())
    throw InputError(field + " = " + dir_.string() + ": " + why);
  fs::create_directories(dir_ / "entries", ec);
  if (!ec) fs::create_directories(dir_ / "tmp", ec);
  if (!ec && !has_cache_tag(dir_)) {
    try {
      io::write_file_atomically((dir_ / kCacheTagFile).string(), kCacheTag);
    } catch (const std::exception& x) {
      ec = std::make_error_code(std::errc::io_error);
    }
  }
  if (ec) throw InputError(field + " = " + dir_.string() + ": cannot be created (" + ec.message() + ")");
}

fs::path StageCache::default_dir() {
  const io::Environment& env = io::environment();
  if (env.xdg_cache_home.starts_with('/')) return fs::path(env.xdg_cache_home) / "cmgatlas";
  return fs::path(env.home.empty() ? "." : env.home) / ".cache" / "cmgatlas";
}

fs::path StageCache::entry_dir(const std::string& key) const { return dir_ / "entries" / key; }

std::optional<CacheEntry> StageCache::find(const std::string& key, std::string* problem, std::string* bytes) {
  assert(valid_key(key) && "a stage cache key is 64 hex digits");
  const fs::path dir = entry_dir(key), rel = fs::path("entries") / key;
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (!fs::exists(st)) return std::nullopt;
  std::string why;
  try {
    if (!fs::is_directory(st)) throw std::runtime_error("the entry is a symbolic link or not a folder");
    if (const auto link = io::first_symlink_below(dir)) throw std::runtime_error(*link + " is a symbolic link");
    CacheEntry e = read_manifest(dir_, rel);
    if (e.key != key) throw std::runtime_error("manifest.json names another key");
    if (bytes && e.files.size() != 1) throw std::runtime_error("one file expected, " + std::to_string(e.files.size()));
    for (const CachedFile& f : e.files) {
      // A one-file entry asked for its bytes is read once: checked as read, then handed over.
      if (bytes) {
        std::string read = read_entry_file(rel, f);
        *bytes = std::move(read);
      } else {
        check_entry_file(rel, f, std::nullopt);
      }
    }
    fs::last_write_time(dir / "manifest.json", fs::file_time_type::clock::now(), ec);  // last use, for prune
    return e;
  } catch (const std::exception& x) {
    why = x.what();
  }
  if (problem) *problem = corrupt_entry_note(key, why);
  discard(key);
  return std::nullopt;
}

std::string StageCache::read_entry_file(const fs::path& entry, const CachedFile& f) const {
  std::string read;
  try {
    read = io::read_beneath(dir_, entry / f.path);
  } catch (const io::BeneathReadError& x) {
    throw std::runtime_error(f.path + " is missing or not a file of the entry");
  }
  if (read.size() != f.size)
    throw std::runtime_error(f.path + " has " + std::to_string(read.size()) + " bytes, not " + std::to_string(f.size) +
                             " (truncated?)");
  if (io::sha256_hex(read) != f.sha256) throw std::runtime_error(f.path + " does not match its checksum");
  return read;
}

void StageCache::check_entry_file(const fs::path& entry, const CachedFile& f,
                                  const std::optional<fs::path>& destination) const {
  io::BeneathDigest d;
  try {
    d = io::digest_beneath(dir_, entry / f.path, destination);
  } catch (const io::BeneathReadError& x) {
    throw std::runtime_error(f.path + " is missing or not a file of the entry");
  }
  if (d.size != f.size)
    throw std::runtime_error(f.path + " has " + std::to_string(d.size) + " bytes, not " + std::to_string(f.size) +
                             " (truncated?)");
  if (d.sha256 != f.sha256) throw std::runtime_error(f.path + " does not match its checksum");
}

void StageCache::copy_out(const CacheEntry& e, const fs::path& to_root) {
  const fs::path rel = fs::path("entries") / e.key;
  for (const CachedFile& f : e.files) {
    const fs::path to = to_root / f.path;
    std::error_code ec;
    fs::create_directories(to.parent_path(), ec);
    if (ec) throw io::DestinationWriteError(to.parent_path().string() + ": cannot be created (" + ec.message() + ")");
    try {
      check_entry_file(rel, f, to);
    } catch (const io::DestinationWriteError&) {
      throw;
    } catch (const std::exception& x) {
      throw CorruptEntryError(x.what());
    }
  }
}

void StageCache::discard(const std::string& key) {
  std::error_code ec;
  if (fs::exists(entry_dir(key), ec)) remove_entry_dir(entry_dir(key), dir_ / "tmp");
}

bool StageCache::stage(CacheEntry e, const std::function<void(const fs::path&, CacheEntry&)>& fill) {
  assert(valid_key(e.key) && "a stage cache key is 64 hex digits");
  const fs::path staging = dir_ / "tmp" / unique_name(e.key.substr(0, 12));
  register_temporary(staging);  // an interrupted run leaves no staging folder
  try {
    fs::create_directories(staging);
    e.files.clear();
    fill(staging, e);
    io::write_file_atomically((staging / "manifest.json").string(), manifest_json(e).dump(1) + "\n");
  } catch (...) {
    std::error_code ec;
    fs::remove_all(staging, ec);
    unregister_temporary(staging);
    throw;
  }
  std::error_code ec;
  fs::rename(staging, entry_dir(e.key), ec);  // fails when the key is there: another run stored it first
  if (!ec) return unregister_temporary(staging), true;
  fs::remove_all(staging, ec);
  unregister_temporary(staging);
  return false;
}

bool StageCache::store(CacheEntry e, const fs::path& root, const std::vector<std::string>& files) {
  return stage(std::move(e), [&](const fs::path& staging, CacheEntry& entry) {
    for (const std::string& f : files) {
      const fs::path to = staging / f;
      fs::create_directories(to.parent_path());
      fs::copy_file(root / f, to);
      entry.files.push_back({f, fs::file_size(to), io::sha256_of_file(to.string())});
    }
  });
}

bool StageCache::store(CacheEntry e, const std::string& file, const std::string& bytes) {
  return stage(std::move(e), [&](const fs::path& staging, CacheEntry& entry) {
    io::write_file_atomically((staging / file).string(), bytes);
    entry.files.push_back({file, bytes.size(), io::sha256_hex(bytes)});
  });
}

std::vector<CacheEntry> StageCache::list() const {
  std::vector<CacheEntry> out;
  std::error_code ec;
  for (const auto& d : fs::directory_iterator(dir_ / "entries", ec)) {
    try {
      if (d.is_symlink(ec)) continue;  // corrupt: never read, removed by prune
      out.push_back(read_manifest(dir_, fs::path("entries") / d.path().filename()));
    } catch (const std::exception&) {  // corrupt: listed by prune's count only, removed by a lookup or prune
    }
  }
  std::sort(out.begin(), out.end(), [](const CacheEntry& a, const CacheEntry& b) {
    return a.last_used != b.last_used ? a.last_used > b.last_used : a.key < b.key;
  });
  return out;
}

PruneOptions prune_options(double older_than_days, std::optional<double> max_size_mb, bool all) {
  if (!(older_than_days >= 0.0))
    throw InputError("cache.older_than_days = " + shortest(older_than_days) + ": must be >= 0");
  PruneOptions o;
  o.older_than_days = older_than_days;
  if (max_size_mb) {
    if (!(*max_size_mb >= 0.0) || *max_size_mb > 1e9)
      throw InputError("cache.max_size_mb = " + shortest(*max_size_mb) + ": must be in [0, 1e9]");
    o.max_bytes = static_cast<std::uintmax_t>(*max_size_mb * 1e6);
  }
  o.all = all;
  return o;
}

PruneResult StageCache::prune(const PruneOptions& o) {
  PruneResult r;
  std::error_code ec;
  const std::time_t now = std::time(nullptr);
  // Unreadable entries and staging folders older than a day (a run that was killed while storing) go first.
  for (const auto& d : fs::directory_iterator(dir_ / "entries", ec)) {
    try {
      if (d.is_symlink(ec)) throw std::runtime_error("a symbolic link");
      read_manifest(dir_, fs::path("entries") / d.path().filename());
    } catch (const std::exception&) {
      remove_entry_dir(d.path(), dir_ / "tmp");
      ++r.removed;
    }
  }
  for (const auto& d : fs::directory_iterator(dir_ / "tmp", ec)) {
    const auto t = fs::last_write_time(d.path(), ec);
    if (!ec && std::chrono::file_clock::now() - t > std::chrono::hours(24)) fs::remove_all(d.path(), ec);
  }
  std::vector<CacheEntry> entries = list();  // newest use first
  std::uintmax_t total = 0;
  for (const CacheEntry& e : entries) {
    const bool old = static_cast<double>(now - e.last_used) > o.older_than_days * 86400.0;
    const bool over = o.max_bytes && total + e.bytes > *o.max_bytes;
    if (o.all || old || over) {
      remove_entry_dir(e.dir, dir_ / "tmp");
      ++r.removed, r.removed_bytes += e.bytes;
    } else {
      ++r.kept, r.kept_bytes += e.bytes, total += e.bytes;
    }
  }
  return r;
}

std::string content_hash(const fs::path& root, const std::vector<std::string>& paths, std::vector<std::string>* out) {
  std::vector<std::string> files;
  for (const std::string& p : paths) {
    if (fs::is_directory(root / p)) {
      for (const auto& f : fs::recursive_directory_iterator(root / p))
        if (f.is_regular_file()) files.push_back(fs::relative(f.path(), root).generic_string());
    } else if (fs::is_regular_file(root / p)) {
      files.push_back(fs::path(p).generic_string());
    }
  }
  std::sort(files.begin(), files.end());
  std::string manifest;
  for (const std::string& f : files) manifest += f + " " + io::sha256_of_file((root / f).string()) + "\n";
  if (out) *out = files;
  return io::sha256_hex(manifest);
}

}  // namespace cmgatlas::atlas
