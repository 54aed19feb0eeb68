#pragma once

#include <chrono>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "atlas/common.h"
#include "atlas/runner/stage_cache.h"

namespace cmgatlas::atlas {

/// How a stage used the stage cache.
enum class CacheUse {
  kNone,       ///< not cached: no cache, an uncacheable stage, an injected fault
  kMiss,       ///< computed, then stored
  kHit,        ///< read from the cache
  kRefreshed,  ///< its entry was corrupt: reported, removed and computed again
  kImported,   ///< its result was computed elsewhere and given to the run (report --maps): never stored
};
/// "none", "miss", "hit", "refreshed" or "imported" (timings.js).
const char* to_string(CacheUse use);

/// How one pipeline stage went.
struct StageRecord {
  std::string name;
  bool ok = false;
  bool skipped = false;      ///< not run: a stage it needs failed
  std::string message;       ///< why it failed: the exception's text, the exit status or the signal
  double wall_time_s = 0.0;  ///< [s] in this run
  std::string output;        ///< what a batch job returned
  CacheUse cache = CacheUse::kNone;
  std::string cache_note;             ///< what was wrong with a corrupt entry
  std::string store_note;             ///< why its result could not be stored (a full or read-only cache)
  std::string content;                ///< hash of its report outputs ("" when not known): the keys after it hold it
  double computed_wall_time_s = 0.0;  ///< [s] what computing it took: this run's, or the cache entry's on a hit

  static StageRecord named(std::string name) {
    StageRecord r;
    r.name = std::move(name);
    return r;
  }
  /// "ok", "cached", "failed" or "skipped"; with `tell_cached` false, "ok" for a cache hit too (index.html, which is
  /// the same whether its stages came from the cache or not).
  std::string status(bool tell_cached = true) const;
};

/// What the runner reports as it goes, for a progress display.
struct StageEvent {
  enum class Kind { kStart, kWork, kEnd };
  Kind kind = Kind::kStart;
  std::string stage;
  size_t index = 0, count = 0;            ///< the stage's place in the run (1-based) and the number of stages
  size_t done = 0, total = 0;             ///< kWork: the stage's own progress
  std::string work;                       ///< kWork: which part of the stage (the library's label)
  const StageRecord* record = nullptr;    ///< kEnd: how it went
  double elapsed_s = 0.0;                 ///< [s] since the run began
  std::optional<double> remaining_s;      ///< [s] the estimate of what is left, when there is one
  bool remaining_is_lower_bound = false;  ///< some stages left have no estimate
};
using StageEventFn = std::function<void(const StageEvent&)>;

/// What a runner works with.
struct RunnerOptions {
  std::filesystem::path dir;                 ///< the folder stages write into; their outputs are named relative to it
  StageCache* cache = nullptr;               ///< none: every stage computes
  StageEventFn events;                       ///< progress (none: silent)
  std::vector<std::string> plan;             ///< every stage's name in order, for "k of n" and the estimate
  std::map<std::string, double> expected_s;  ///< [s] each stage's wall time in an earlier run, for the estimate
  /// [s] how long one batch job (a figure) may run before its child is killed and the job failed "timed out after N
  /// s", the rest going on in a new child as after a crash; 0: no limit. Measured on 2 cores: the quick preset's
  /// longest figure 0.17 s, a 600 dpi time map as the full preset draws them 1.5 s (render timemap --dpi 600
  /// --resolution 6, latlong:5); 300 s leaves two orders of magnitude for a slow machine and still ends a figure
  /// that never would.
  double batch_job_time_limit_s = 300.0;
  /// Test hook (ReportHooks::fault_stage): the stage of this name crashes (SIGSEGV in its child) or fails, as a fault
  /// would; empty: none.
  std::string fault_stage;
};

/// A stage that computes a typed result in this process.
template <class T>
struct ComputeStage {
  std::string name;
  std::vector<std::string> needs;  ///< stages whose results it reads: skipped when one failed; their outputs' hashes
                                   ///< are part of its cache key
  std::function<T()> compute;
  std::function<std::string(const T&)> failure;            ///< non-empty: the result is a failure (not cached)
  std::function<std::vector<std::string>(const T&)> emit;  ///< writes its report files, returns their paths
  nlohmann::json inputs;  ///< what else determines the result (scenario parts, options); null: never cached
  std::function<std::string(const T&)> encode;
  std::function<T(std::string_view)> decode;
  bool body_takes_fault = false;  ///< `compute` handles an injected fault itself (see StageRunner)
  /// Non-empty: `compute` gives a result computed elsewhere, read from here (the record's output): the cache is
  /// neither read nor written for it.
  std::string imported_from;
};

/// A stage that writes files through a third-party library, in a child process.
struct FileStage {
  std::string name;
  std::vector<std::string> needs;
  std::function<int(std::ostream&)> body;  ///< writes the outputs; 0 when it succeeded
  std::vector<std::string> outputs;        ///< files or folders it writes, relative to the run's folder
  nlohmann::json inputs;                   ///< as ComputeStage::inputs
};

/// One job of a batch: a leaf stage (a figure) that writes files and returns nothing.
struct BatchJob {
  std::string name;
  std::vector<std::string> needs;
  std::function<std::string()> body;  ///< writes its files; returns a short output for the record (or "")
  std::vector<std::string> outputs;   ///< as FileStage::outputs
  nlohmann::json inputs;              ///< as ComputeStage::inputs
};

/// Runs the pipeline's stages and keeps a record of each: whether it ran, how long, and why it failed. A stage whose
/// `needs` failed is skipped. Stages that compute typed results run in this process (an exception is their failure;
/// IPOPT's solves run in worker processes of their own); stages that only write files through third-party libraries
/// (CGAL, assimp, OSMesa, PLplot) run in child processes, so that a crash there is recorded and the run goes on.
///
/// With a cache, a stage with inputs is looked up under the SHA-256 of: the build's source hash and version, the
/// stage's name, its inputs, and the hashes of the outputs of the stages it needs. A hit gives the stored result (a
/// typed result decoded, or the files copied into place); a miss computes and stores it, unless it failed.
///
/// For tests, RunnerOptions::fault_stage = NAME (CMGATLAS_FAULT_STAGE) injects a fault into stage NAME, which then
/// never reads the cache: SIGSEGV in a child process (or in the solver workers of a stage that has them), an
/// exception in this process.
class StageRunner {
 public:
  explicit StageRunner(RunnerOptions options);

  /// In this process: the result, unless a stage in `needs` failed, `compute` threw, or `failure` named a failure.
  template <class T>
  std::optional<T> compute(const ComputeStage<T>& s) {
    StageRecord rec = StageRecord::named(s.name);
    if (!start(rec, s.needs)) return std::nullopt;
    const auto t0 = std::chrono::steady_clock::now();
    std::optional<T> result;
    try {
      const std::string key = s.imported_from.empty() ? cache_key(s.name, s.needs, s.inputs) : std::string();
      if (!s.imported_from.empty()) rec.cache = CacheUse::kImported, rec.output = s.imported_from;
      if (const std::optional<std::string> bytes = cached_result(rec, key)) {
        try {
          result = s.decode(*bytes);
        } catch (const std::exception& e) {
          refresh(rec, key, e.what());
        }
      }
      if (!result) {
        if (!s.body_takes_fault && fault_injected(s.name))
          throw std::runtime_error("fault injected (CMGATLAS_FAULT_STAGE)");
        result = s.compute();
      }
      rec.message = s.failure ? s.failure(*result) : "";
      rec.content = content_hash(options_.dir, s.emit(*result));
      if (rec.message.empty() && rec.cache != CacheUse::kHit)
        store_result(rec, key, key.empty() ? std::string() : s.encode(*result), t0);
    } catch (const std::exception& e) {
      rec.message = e.what();
    }
    rec.ok = result && rec.message.empty();
    finish(rec, t0);
    if (!rec.ok) result.reset();
    return result;
  }

  /// In a child process (its output stream is captured into *captured when given). Whether it succeeded.
  bool run(const FileStage& stage, std::string* captured = nullptr);

  /// The jobs, in order: those in the cache copied into place, the others in one child process (so that one
  /// context, a GL context for figures, serves them all); a job that throws is failed and the next goes on; a crash,
  /// or a job that runs longer than RunnerOptions::batch_job_time_limit_s (its child killed), fails that job and a
  /// new child takes the rest.
  void run_batch(const std::vector<BatchJob>& jobs);

  /// A progress function for the work inside stage `name` (thread-safe).
  ProgressFn work_progress(const std::string& name);

  /// Whether RunnerOptions::fault_stage names `name`.
  bool fault_injected(const std::string& name) const;

  const std::vector<StageRecord>& records() const { return records_; }
  /// The folder the stages write into.
  const std::filesystem::path& dir() const { return options_.dir; }
  /// Whether stage `name` ran and succeeded.
  bool succeeded(const std::string& name) const;
  /// "stage NAME: message" for every failed or skipped stage.
  std::vector<std::string> failure_messages() const;
  int failed_count() const;
  /// The corrupt cache entries this run found, one line each.
  std::vector<std::string> cache_notes() const;
  /// The results this run could not store in the cache (a full or read-only cache), one line each.
  std::vector<std::string> store_notes() const;

 private:
  /// False (the record kept as skipped) when a stage in `needs` failed; else the stage starts (announced or not).
  bool start(StageRecord& rec, const std::vector<std::string>& needs, bool announce = true);
  void finish(StageRecord& rec, std::chrono::steady_clock::time_point t0);
  void emit(StageEvent::Kind kind, const std::string& stage, const StageRecord* rec, size_t done = 0, size_t total = 0,
            const std::string& work = "");
  bool has_failed(const std::string& name) const;
  /// The stage's cache key, or "" when it is not looked up (no cache, no inputs, a fault, a need without a hash).
  std::string cache_key(const std::string& name, const std::vector<std::string>& needs,
                        const nlohmann::json& inputs) const;
  /// The checked entry under `key` (rec.cache: a miss, or refreshed when it was corrupt); nullopt when none.
  /// With `bytes`: the one file of the entry, read once (a typed result).
  std::optional<CacheEntry> lookup(StageRecord& rec, const std::string& key, std::string* bytes = nullptr);
  void take_hit(StageRecord& rec, const CacheEntry& entry);
  /// A hit's stored result bytes (rec.cache set); nullopt on a miss.
  std::optional<std::string> cached_result(StageRecord& rec, const std::string& key);
  /// The stored entry's files copied into the run's folder; false on a miss.
  bool restore_files(StageRecord& rec, const std::string& key);
  void refresh(StageRecord& rec, const std::string& key, const std::string& why);
  void store_result(StageRecord& rec, const std::string& key, const std::string& bytes,
                    std::chrono::steady_clock::time_point t0);
  /// The outputs hashed into rec.content and, when the stage succeeded, stored; a store that fails is noted.
  void store_files(StageRecord& rec, const std::string& key, const std::vector<std::string>& outputs);
  /// The record as a cache entry given to `store`; an exception there is noted, never the stage's failure.
  void store_entry(StageRecord& rec, const std::string& key, const std::function<bool(CacheEntry)>& store);
  void begin(const std::string& name);  ///< the stage starts: announced
  void run_batch_misses(const std::vector<const BatchJob*>& jobs, const std::vector<std::string>& keys);

  RunnerOptions options_;
  std::chrono::steady_clock::time_point run_start_;
  std::vector<StageRecord> records_;
  std::vector<StageRecord> pending_;  ///< the batch jobs not in the cache, as their lookup left them
  std::string current_;
  std::chrono::steady_clock::time_point current_start_;
  std::mutex event_mutex_;
};

}  // namespace cmgatlas::atlas
