#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "maneuver/maneuver_map.h"
#include "optimal/time_optimal.h"

namespace cmgatlas::atlas {

/// A solver worker process that ended before all its solves, as the cells it left record it.
struct LostWorker {
  enum class End {
    kUnknown,  ///< it exited normally without them
    kSignal,   ///< killed by signal `code`
    kExit,     ///< exited with status `code`
  };
  End end = End::kUnknown;
  int code = 0;
  bool operator==(const LostWorker&) const = default;
};
/// A lost cell's solver_status, "worker_lost_signal_11", "worker_lost_exit_3" or "worker_lost", and back (none for
/// any other status): one table of names both ways.
std::string lost_worker_status(const LostWorker& worker);
std::optional<LostWorker> parse_lost_worker(std::string_view solver_status);
/// "killed by signal 11 (Segmentation fault)", "exited with status 3" or "ended before its solves".
std::string describe_lost_worker(const LostWorker& worker);

/// Whose solve a map cell holds: its own, or (adopt_free_paths() in maps.h) the eigen-axis map's free-path solve of
/// the same maneuver, its outcomes after the cell's own in start_outcomes, joined by kAdoptedSeparator.
enum class CellSource { kOwnSolve, kAdoptedFreePath };

/// What a map keeps of one optimal solve (the trajectory itself is not kept).
struct OptimalCell {
  OptimalStatus status = OptimalStatus::kFailed;
  std::string solver_status;
  double T_s = 0.0, T_approx_s = 0.0, ratio = 0.0;
  int iterations = 0, total_iterations = 0, starts = 0, best_start = -1;
  double wall_time_s = 0.0;
  double final_attitude_error_rad = 0.0, max_bound_violation = 0.0, max_defect = 0.0, final_momentum_Nms = 0.0;
  int segments = 0, refinements = 0;  ///< N of the kept solution, and the solves on finer grids
  std::string start_outcomes;         ///< every start's "label: outcome", joined by "; " (start_outcomes_text())
  /// The eigen-axis path only: at most one cell, the best free-path solve of this cell's solve
  /// (OptimalResult::free_path), for the free-path map of the same maneuver (adopt_free_paths() in maps.h).
  std::vector<OptimalCell> free_path;
  /// Why the cell was never solved: its worker process was lost (solver_status names it, lost_worker_status()).
  std::optional<LostWorker> lost_worker;
  CellSource source = CellSource::kOwnSolve;
};

/// What joins the outcomes of start_outcomes_text().
inline constexpr std::string_view kOutcomeSeparator = "; ";
/// What joins an adopted cell's own outcomes and those of the solve it adopted (CellSource::kAdoptedFreePath).
inline constexpr std::string_view kAdoptedSeparator = "; then from the eigen-axis map's solve of this maneuver: ";
/// Every start's "label (N): outcome at T = ... s", joined by kOutcomeSeparator (no commas: a plain CSV field).
std::string start_outcomes_text(const std::vector<StartOutcome>& outcomes);
/// How many outcomes a start_outcomes_text() holds (0 for none).
size_t outcome_count(std::string_view text);
/// The source that a cell's start outcomes (as a map table or a record holds them) record: kAdoptedFreePath when
/// kAdoptedSeparator joins two solves' outcomes in them, else kOwnSolve.
CellSource start_outcomes_source(std::string_view text);

OptimalCell optimal_cell(const OptimalResult& r);

/// Solves every (angle, direction) of `map` in its shard, along its continuation chains (each solve seeded from a
/// solved neighbour), in `jobs` worker processes (IPOPT with MUMPS is not
/// thread-safe, so never threads; a crash in a solve loses that worker's cells, never the caller). Results use the
/// map's entry indexing; directions outside the shard stay empty; a lost cell is failed, with its lost_worker.
/// `inject_fault` (tests) makes every worker raise SIGSEGV.
std::vector<std::optional<OptimalCell>> optimal_map(const Spacecraft& spacecraft, const ManeuverMap& map,
                                                    const OptimalOptions& options, int jobs,
                                                    const std::function<void(size_t, size_t)>& progress,
                                                    bool inject_fault = false);

/// One line of text for a cell (shortest round-trip numbers), and back; the lost worker and the source are read
/// back from the solver status and the start outcomes.
std::string serialize_cell(const OptimalCell& c);
OptimalCell deserialize_cell(const std::string& line);

}  // namespace cmgatlas::atlas
