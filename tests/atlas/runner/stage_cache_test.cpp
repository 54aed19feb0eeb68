// The stage cache: entries whole or absent, checked on every lookup, trimmed by prune.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "atlas/runner/stage_cache.h"
#include "errors/input_error.h"
#include "io/beneath.h"
#include "io/sha256.h"
#include "test_support.h"

namespace fs = std::filesystem;
using namespace cmgatlas::atlas;

namespace {

fs::path fresh(const std::string& name) { return cmgatlas::test::fresh_dir("stage_cache_unit/" + name); }

void write(const fs::path& p, const std::string& text) { cmgatlas::test::write_file(p.string(), text); }

CacheEntry entry(const std::string& key_text, const std::string& stage) {
  CacheEntry e;
  e.key = cmgatlas::io::sha256_hex(key_text), e.stage = stage, e.commit = "c", e.created = 1800000000;
  e.wall_time_s = 2.5, e.content = "x";
  return e;
}

}  // namespace

TEST_CASE("SHA-256 is the standard one") {
  CHECK(cmgatlas::io::sha256_hex("") == "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  CHECK(cmgatlas::io::sha256_hex("abc") == "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
}

TEST_CASE("A stored entry is found with its files, and one of another size or checksum is reported and removed") {
  const fs::path root = fresh("files"), dir = fresh("cache");
  write(root / "figures/a.png", "0123456789");
  write(root / "data/b.csv", "x,y\n1,2\n");
  StageCache cache(dir);
  const CacheEntry e = entry("k1", "figure: a");
  CHECK(cache.store(e, root, {"figures/a.png", "data/b.csv"}));
  std::string problem;
  const auto found = cache.find(e.key, &problem);
  REQUIRE(found);
  CHECK(problem.empty());
  CHECK(found->stage == "figure: a");
  CHECK(found->wall_time_s == 2.5);
  REQUIRE(found->files.size() == 2);
  CHECK(found->bytes == 18);
  // A second store of the key keeps the first entry.
  write(root / "figures/a.png", "another content");
  CHECK_FALSE(cache.store(e, root, {"figures/a.png"}));
  const auto kept = cache.find(e.key, &problem);
  REQUIRE(kept);
  CHECK(kept->files.size() == 2);

  // The same size, one byte changed.
  write(found->dir / "figures/a.png", "0123456788");
  problem.clear();
  CHECK_FALSE(cache.find(e.key, &problem));
  CHECK(problem.find("figures/a.png does not match its checksum") != std::string::npos);
  CHECK_FALSE(fs::exists(found->dir));
  // Truncated.
  write(root / "figures/a.png", "0123456789");
  REQUIRE(cache.store(e, root, {"figures/a.png"}));
  fs::resize_file(found->dir / "figures/a.png", 4);
  problem.clear();
  CHECK_FALSE(cache.find(e.key, &problem));
  CHECK(problem.find("figures/a.png has 4 bytes, not 10 (truncated?)") != std::string::npos);
  // A manifest cut short, or edited.
  REQUIRE(cache.store(e, root, {"figures/a.png"}));
  const std::string manifest = cmgatlas::test::read_text((found->dir / "manifest.json").string());
  write(found->dir / "manifest.json", manifest.substr(0, manifest.size() / 2));
  problem.clear();
  CHECK_FALSE(cache.find(e.key, &problem));
  CHECK(problem.find("manifest.json does not parse") != std::string::npos);
  REQUIRE(cache.store(e, root, {"figures/a.png"}));
  std::string edited = manifest;
  edited.replace(edited.find("2.5"), 3, "0.1");
  write(found->dir / "manifest.json", edited);
  problem.clear();
  CHECK_FALSE(cache.find(e.key, &problem));
  CHECK(problem.find("manifest.json does not match its checksum") != std::string::npos);
  CHECK(fs::is_empty(dir / "tmp"));

  // A manifest whose checksum holds but which names a file outside the entry (a shared cache written by another
  // program): refused, so that a restore never writes outside the report folder.
  REQUIRE(cache.store(e, root, {"figures/a.png"}));
  nlohmann::json m = nlohmann::json::parse(cmgatlas::test::read_text((found->dir / "manifest.json").string()));
  m["entry"]["files"][0]["path"] = "../../outside.png";
  m["sha256"] = cmgatlas::io::sha256_hex(m["entry"].dump());
  write(found->dir / "manifest.json", m.dump());
  problem.clear();
  CHECK_FALSE(cache.find(e.key, &problem));
  CHECK_MESSAGE(problem.find("manifest.json names a file outside the entry: ../../outside.png") != std::string::npos,
                problem);
}

TEST_CASE("prune removes what was not used lately, then the least recently used beyond the size, or all") {
  const fs::path root = fresh("prune_files"), dir = fresh("prune_cache");
  write(root / "f", std::string(1000, 'a'));
  StageCache cache(dir);
  std::vector<CacheEntry> es;
  for (int i = 0; i < 4; ++i) {
    es.push_back(entry("key" + std::to_string(i), "s" + std::to_string(i)));
    REQUIRE(cache.store(es.back(), root, {"f"}));
  }
  // Entry 0 was last used 40 days ago, entry 1 ten days ago, 2 and 3 now (3 the newest).
  const auto now = fs::file_time_type::clock::now();
  fs::last_write_time(dir / "entries" / es[0].key / "manifest.json", now - std::chrono::hours(24 * 40));
  fs::last_write_time(dir / "entries" / es[1].key / "manifest.json", now - std::chrono::hours(24 * 10));
  fs::last_write_time(dir / "entries" / es[3].key / "manifest.json", now + std::chrono::seconds(5));
  REQUIRE(cache.list().size() == 4);
  CHECK(cache.list().front().stage == "s3");
  PruneResult r = cache.prune({});  // 30 days
  CHECK(r.removed == 1);
  CHECK(r.kept == 3);
  CHECK_FALSE(fs::exists(dir / "entries" / es[0].key));
  PruneOptions size;
  size.max_bytes = 2500;  // room for two entries: the two used last
  r = cache.prune(size);
  CHECK(r.removed == 1);
  CHECK(r.kept_bytes == 2000);
  CHECK_FALSE(fs::exists(dir / "entries" / es[1].key));
  PruneOptions all;
  all.all = true;
  CHECK(cache.prune(all).removed == 2);
  CHECK(cache.list().empty());
}

TEST_CASE("content_hash depends on each file's path and bytes, not on the order they are named in") {
  const fs::path root = fresh("content");
  write(root / "d/a.csv", "1");
  write(root / "d/b.csv", "2");
  const std::string h = content_hash(root, {"d"});
  CHECK(h == content_hash(root, {"d/b.csv", "d/a.csv"}));
  write(root / "d/b.csv", "3");
  CHECK(h != content_hash(root, {"d"}));
  write(root / "d/b.csv", "2");
  fs::rename(root / "d/b.csv", root / "d/c.csv");
  CHECK(h != content_hash(root, {"d"}));
}

namespace {

// The manifest of `entry_dir` with file 0 set to `size` and `sha256`, its checksum made right again: what someone
// with write access to a shared cache could write.
void forge_manifest(const fs::path& entry_dir, std::uintmax_t size, const std::string& sha256) {
  nlohmann::json m = nlohmann::json::parse(cmgatlas::test::read_text((entry_dir / "manifest.json").string()));
  m["entry"]["files"][0]["size"] = size;
  m["entry"]["files"][0]["sha256"] = sha256;
  m["sha256"] = cmgatlas::io::sha256_hex(m["entry"].dump());
  write(entry_dir / "manifest.json", m.dump());
}

}  // namespace

TEST_CASE("An entry's file that is a symbolic link to a file outside the cache is corrupt and never read") {
  const fs::path root = fresh("link_files"), dir = fresh("link_cache"), out = fresh("link_out");
  const fs::path secret = fresh("link_secret") / "shadow";
  const std::string secret_text = "root:$6$secret-hash:19000:0:99999:7:::\n";
  write(secret, secret_text);
  write(root / "figures/envelope.png", "PNG bytes");
  StageCache cache(dir);
  const CacheEntry e = entry("link", "figure: envelope");
  REQUIRE(cache.store(e, root, {"figures/envelope.png"}));
  const fs::path entry_dir = dir / "entries" / e.key;
  fs::remove(entry_dir / "figures/envelope.png");
  fs::create_symlink(secret, entry_dir / "figures/envelope.png");
  forge_manifest(entry_dir, secret_text.size(), cmgatlas::io::sha256_hex(secret_text));
  std::string problem;
  CHECK_FALSE(cache.find(e.key, &problem));
  CHECK_MESSAGE(problem.find("figures/envelope.png is a symbolic link") != std::string::npos, problem);
  CHECK_FALSE(fs::exists(fs::symlink_status(entry_dir)));            // the entry (the link itself) is gone
  CHECK(cmgatlas::test::read_text(secret.string()) == secret_text);  // the target is untouched
  // The bytes path of a typed result is checked the same way.
  REQUIRE(cache.store(e, "result.bin", "bytes"));
  fs::remove(entry_dir / "result.bin");
  fs::create_symlink(secret, entry_dir / "result.bin");
  forge_manifest(entry_dir, secret_text.size(), cmgatlas::io::sha256_hex(secret_text));
  std::string bytes;
  problem.clear();
  CHECK_FALSE(cache.find(e.key, &problem, &bytes));
  CHECK(bytes.empty());
  CHECK(problem.find("is a symbolic link") != std::string::npos);
}

TEST_CASE("An entry folder that is a symbolic link to a folder outside the cache is corrupt, and the folder stays") {
  const fs::path root = fresh("dirlink_files"), dir = fresh("dirlink_cache"), outside = fresh("dirlink_outside");
  write(root / "f.csv", "a,b\n");
  StageCache cache(dir);
  const CacheEntry e = entry("dirlink", "stage");
  REQUIRE(cache.store(e, root, {"f.csv"}));
  const fs::path entry_dir = dir / "entries" / e.key;
  fs::copy(entry_dir, outside / "entry", fs::copy_options::recursive);  // a well-formed entry, outside
  fs::remove_all(entry_dir);
  fs::create_directory_symlink(outside / "entry", entry_dir);
  std::string problem;
  CHECK_FALSE(cache.find(e.key, &problem));
  CHECK(problem.find("the entry is a symbolic link or not a folder") != std::string::npos);
  CHECK(fs::exists(outside / "entry" / "f.csv"));
  // The lookup removed the link, not what it points to. Listed as nothing, and prune removes such a link too.
  fs::create_directory_symlink(outside / "entry", entry_dir);
  CHECK(cache.list().empty());
  const PruneResult r = cache.prune({});
  CHECK(r.removed == 1);
  CHECK(fs::exists(outside / "entry" / "manifest.json"));
}

TEST_CASE("A copy-out that cannot write its destination keeps the entry, and a corrupt file is CorruptEntryError") {
  const fs::path root = fresh("copy_files"), dir = fresh("copy_cache"), out = fresh("copy_out");
  write(root / "figures/a.png", "0123456789");
  StageCache cache(dir);
  const CacheEntry e = entry("copy", "figure: a");
  REQUIRE(cache.store(e, root, {"figures/a.png"}));
  std::string problem;
  const auto found = cache.find(e.key, &problem);
  REQUIRE(found);
  // The destination's folder is a file: nothing can be written below it (as on a vanished or read-only output).
  write(out / "figures", "not a folder");
  CHECK_THROWS_AS(cache.copy_out(*found, out), cmgatlas::io::DestinationWriteError);
  CHECK(cache.find(e.key, &problem));
  fs::remove(out / "figures");
  cache.copy_out(*found, out);
  CHECK(cmgatlas::test::read_text((out / "figures/a.png").string()) == "0123456789");
  // The file changed after the lookup: the copy sees it.
  write(found->dir / "figures/a.png", "0123456788");
  CHECK_THROWS_AS(cache.copy_out(*found, out), CorruptEntryError);
}

TEST_CASE("A folder that is not a cache is never used, pruned or written into") {
  const fs::path d = fresh("not_a_cache");
  write(d / "entries" / "thesis.tex", "\\chapter{CMGs}");
  write(d / "tmp" / "notes.txt", "old but mine");
  fs::last_write_time(d / "tmp" / "notes.txt", fs::file_time_type::clock::now() - std::chrono::hours(24 * 400));
  for (StageCache::Open open : {StageCache::Open::kCreate, StageCache::Open::kExisting})
    CHECK_THROWS_WITH_AS(
        StageCache(d, "--cache", open),
        doctest::Contains(("--cache = " + d.string() + ": is not a cmgatlas cache (no CACHEDIR.TAG").c_str()),
        cmgatlas::InputError);
  CHECK(fs::exists(d / "entries" / "thesis.tex"));
  CHECK(fs::exists(d / "tmp" / "notes.txt"));
  CHECK_FALSE(fs::exists(d / "CACHEDIR.TAG"));
  // A missing folder opened to be listed or pruned is an empty cache, and is not created.
  const fs::path missing = fresh("missing_cache") / "none";
  StageCache listed(missing, "--cache", StageCache::Open::kExisting);
  CHECK(listed.list().empty());
  CHECK(listed.prune({}).removed == 0);
  CHECK_FALSE(fs::exists(missing));
  // A new cache is tagged; an untagged one laid out as an earlier cmgatlas's is tagged when opened.
  StageCache created(missing);
  CHECK(cmgatlas::test::read_text((missing / "CACHEDIR.TAG").string())
            .rfind("Signature: 8a477f597d28d172789f06886806bc55", 0) == 0);
  const fs::path root = fresh("legacy_files");
  write(root / "f", "x");
  REQUIRE(created.store(entry("legacy", "s"), root, {"f"}));
  fs::remove(missing / "CACHEDIR.TAG");
  StageCache legacy(missing, "--cache", StageCache::Open::kExisting);
  CHECK(legacy.list().size() == 1);
  CHECK(fs::exists(missing / "CACHEDIR.TAG"));
}

TEST_CASE("A cache another run is creating now is taken, and a user's tmp/ of other names is not") {
  // What a second run sees while the first creates the cache: entries/, tmp/ and the tag's temporary file.
  const fs::path creating = fresh("being_created");
  fs::create_directories(creating / "entries");
  fs::create_directories(creating / "tmp");
  write(creating / "CACHEDIR.TAG.tmp", "Signature: 8a47");
  CHECK_NOTHROW(StageCache(creating, "--cache"));
  const fs::path user = fresh("user_tmp");
  write(user / "tmp" / "notes.txt", "mine");
  CHECK_THROWS_AS(StageCache(user, "--cache", StageCache::Open::kExisting), cmgatlas::InputError);
  CHECK(fs::exists(user / "tmp" / "notes.txt"));
}

TEST_CASE("prune_options: the library checks the age and the size, naming its own quantities") {
  const PruneOptions o = prune_options(7.5, 2.5, false);
  CHECK(o.older_than_days == 7.5);
  REQUIRE(o.max_bytes.has_value());
  CHECK(*o.max_bytes == 2500000u);  // MB are 10^6 bytes
  CHECK_FALSE(o.all);
  CHECK_FALSE(prune_options(0.0, std::nullopt, true).max_bytes.has_value());
  CHECK(prune_options(0.0, 1e9, true).all);
  const auto message = [](double days, std::optional<double> mb) {
    try {
      prune_options(days, mb, false);
    } catch (const cmgatlas::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(message(-1.0, std::nullopt) == "cache.older_than_days = -1: must be >= 0");
  CHECK(message(std::nan(""), std::nullopt).rfind("cache.older_than_days = ", 0) == 0);
  CHECK(message(1.0, -0.5) == "cache.max_size_mb = -0.5: must be in [0, 1e9]");
  CHECK(message(1.0, 2e9).rfind("cache.max_size_mb = 2", 0) == 0);
  CHECK(message(1.0, 1e9).empty());
}
