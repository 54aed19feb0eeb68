#include <ctime>
#include <filesystem>
#include <map>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/runner.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

constexpr double kBytesPerMB = 1e6;

std::string size_text(std::uintmax_t bytes) { return fixed_text(static_cast<double>(bytes) / kBytesPerMB, 1) + " MB"; }

void list_entries(const atlas::StageCache& cache, std::ostream& out) {
  const std::vector<atlas::CacheEntry> entries = cache.list();
  std::uintmax_t total = 0;
  out << "key           last used (UTC)   created (UTC)     commit         size        computed in  stage\n";
  for (const atlas::CacheEntry& e : entries) {
    total += e.bytes;
    char line[256];
    std::snprintf(line, sizeof line, "%-12s  %-16s  %-16s  %-13s  %10s  %9.1f s  ", e.key.substr(0, 12).c_str(),
                  utc_date_text(e.last_used).c_str(), utc_date_text(e.created).c_str(), e.commit.substr(0, 13).c_str(),
                  size_text(e.bytes).c_str(), e.wall_time_s);
    out << line << e.stage << "\n";
  }
  out << count_text(static_cast<long long>(entries.size()), "entry", "entries") << ", " << size_text(total) << " in "
      << cache.dir().string() << "\n";
}

}  // namespace

int cache_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas cache", "Show or trim the stage cache of `cmgatlas report`");
  options.add_options()("list", "list the entries, most recently used first")(
      "prune", "remove entries not used for --older-than-days, then the least recently used beyond --max-size-mb")(
      "older-than-days", "with --prune", cxxopts::value<double>()->default_value("30"))(
      "max-size-mb", "with --prune: the size to keep at most", cxxopts::value<double>())(
      "all", "with --prune: remove every entry")(
      "cache", "the cache folder (default: $XDG_CACHE_HOME/cmgatlas or ~/.cache/cmgatlas)",
      cxxopts::value<std::string>())("h,help", "this help");
  const auto r = parse_options(options, "cmgatlas cache", args);
  if (r.count("help")) return out << options.help(), 0;
  if (r.count("list") + r.count("prune") != 1) throw InputError("cmgatlas cache: give --list or --prune");
  // Only a folder that carries the cache's tag is listed or pruned; a missing one is an empty cache, not created.
  atlas::StageCache cache = with_flag(
      "--cache", [&] { return atlas::StageCache(cache_dir_flag(r), "cache", atlas::StageCache::Open::kExisting); });
  if (r.count("list")) {
    list_entries(cache, out);
    return 0;
  }
  const atlas::PruneOptions o =
      with_flags({{"cache.older_than_days", "--older-than-days"}, {"cache.max_size_mb", "--max-size-mb"}}, [&] {
        return atlas::prune_options(
            r["older-than-days"].as<double>(),
            r.count("max-size-mb") ? std::optional(r["max-size-mb"].as<double>()) : std::nullopt, r.count("all") > 0);
      });
  const atlas::PruneResult p = cache.prune(o);
  out << "removed " << count_text(static_cast<long long>(p.removed), "entry", "entries") << " ("
      << size_text(p.removed_bytes) << "), kept " << p.kept << " (" << size_text(p.kept_bytes) << ") in "
      << cache.dir().string() << "\n";
  return 0;
}

}  // namespace cmgatlas::app
