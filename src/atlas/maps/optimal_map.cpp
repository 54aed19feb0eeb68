#include "atlas/maps/optimal_map.h"

#include "atlas/common.h"
#include "atlas/runner/child_process.h"

#include <poll.h>
#include <signal.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <new>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace cmgatlas::atlas {

OptimalCell optimal_cell(const OptimalResult& r) {
  OptimalCell c;
  c.status = r.status;
  c.solver_status = r.solver_status;
  c.T_s = r.T_s;
  c.T_approx_s = r.T_approx_s;
  c.ratio = r.ratio;
  c.iterations = r.iterations;
  c.total_iterations = r.total_iterations;
  c.starts = r.starts;
  c.best_start = r.best_start;
  c.wall_time_s = r.wall_time_s;
  c.final_attitude_error_rad = r.verification.final_attitude_error_rad;
  c.max_bound_violation = r.verification.max_bound_violation;
  c.max_defect = r.verification.max_defect;
  c.final_momentum_Nms = r.verification.final_momentum_Nms;
  c.segments = r.segments;
  c.refinements = r.refinements;
  c.start_outcomes = start_outcomes_text(r.outcomes);
  if (r.free_path) c.free_path.push_back(optimal_cell(*r.free_path));
  return c;
}

std::string start_outcomes_text(const std::vector<StartOutcome>& outcomes) {
  std::string text;
  for (const StartOutcome& o : outcomes) {
    if (!text.empty()) text += kOutcomeSeparator;
    text += o.start + " (" + std::to_string(o.segments) + "): " + o.outcome;
    if (o.T_s > 0.0) text += " at T = " + shortest(o.T_s) + " s";
  }
  for (char& ch : text)
    if (ch == '\n') ch = ' ';
  return text;
}

CellSource start_outcomes_source(std::string_view text) {
  return text.find(kAdoptedSeparator) != std::string_view::npos ? CellSource::kAdoptedFreePath : CellSource::kOwnSolve;
}

size_t outcome_count(std::string_view text) {
  if (text.empty()) return 0;
  size_t n = 1;
  for (size_t at = 0; (at = text.find(kOutcomeSeparator, at)) != std::string_view::npos; at += kOutcomeSeparator.size())
    ++n;
  return n;
}

namespace {

// Every field of a cell but its start outcomes and free-path cell, as space-separated tokens, and back.
std::string core_fields(const OptimalCell& c) {
  std::string status = c.solver_status;
  for (char& ch : status)
    if (ch == ' ' || ch == '\n') ch = '_';
  return std::to_string(static_cast<int>(c.status)) + " " + (status.empty() ? "-" : status) + " " + shortest(c.T_s) +
         " " + shortest(c.T_approx_s) + " " + shortest(c.ratio) + " " + std::to_string(c.iterations) + " " +
         std::to_string(c.total_iterations) + " " + std::to_string(c.starts) + " " + std::to_string(c.best_start) +
         " " + shortest(c.wall_time_s) + " " + shortest(c.final_attitude_error_rad) + " " +
         shortest(c.max_bound_violation) + " " + shortest(c.max_defect) + " " + shortest(c.final_momentum_Nms) + " " +
         std::to_string(c.segments) + " " + std::to_string(c.refinements);
}

void read_core_fields(std::istream& is, OptimalCell& c) {
  int status = 0;
  is >> status >> c.solver_status >> c.T_s >> c.T_approx_s >> c.ratio >> c.iterations >> c.total_iterations >>
      c.starts >> c.best_start >> c.wall_time_s >> c.final_attitude_error_rad >> c.max_bound_violation >>
      c.max_defect >> c.final_momentum_Nms >> c.segments >> c.refinements;
  c.status = static_cast<OptimalStatus>(status);
  c.lost_worker = parse_lost_worker(c.solver_status);
}

}  // namespace

// The free-path cell, when there is one, follows the core fields as "1 <core fields> <length> <its outcomes>"
// (else "0"), and the cell's own start outcomes are the rest of the line.
std::string serialize_cell(const OptimalCell& c) {
  std::string line = core_fields(c);
  if (c.free_path.empty()) {
    line += " 0";
  } else {
    const OptimalCell& f = c.free_path.front();
    line += " 1 " + core_fields(f) + " " + std::to_string(f.start_outcomes.size()) + " " + f.start_outcomes;
  }
  return line + " " + c.start_outcomes;
}

OptimalCell deserialize_cell(const std::string& line) {
  std::istringstream is(line);
  OptimalCell c;
  read_core_fields(is, c);
  int with_free_path = 0;
  is >> with_free_path;
  if (with_free_path == 1) {
    OptimalCell f;
    read_core_fields(is, f);
    long long length = -1;
    is >> length;
    const auto left = static_cast<long long>(line.size()) - static_cast<long long>(is.tellg());
    if (!is || length < 0 || length >= left || is.get() != ' ')  // the space before the outcomes
      throw std::runtime_error("malformed optimal record: " + line);
    f.start_outcomes.resize(static_cast<size_t>(length));
    is.read(f.start_outcomes.data(), static_cast<std::streamsize>(length));
    f.source = start_outcomes_source(f.start_outcomes);
    c.free_path.push_back(std::move(f));
  }
  if (!is || with_free_path < 0 || with_free_path > 1) throw std::runtime_error("malformed optimal record: " + line);
  std::getline(is >> std::ws, c.start_outcomes);  // the rest of the line
  c.source = start_outcomes_source(c.start_outcomes);
  return c;
}

namespace {

OptimalCell failed_cell(const std::string& reason) {
  OptimalCell c;
  c.status = OptimalStatus::kFailed;
  c.solver_status = reason;
  return c;
}

// A cell that `worker` left unsolved.
OptimalCell lost_cell(const LostWorker& worker) {
  OptimalCell c = failed_cell(lost_worker_status(worker));
  c.lost_worker = worker;
  return c;
}

// The solver workers of one map: each takes the next chain from a counter they share (anonymous shared memory) when
// it is free, and writes "entry record\n" lines to its pipe. The chains are independent, so which worker runs which
// does not change a result; given longest first, the workers finish together.
struct Workers {
  std::vector<int> fds;
  std::vector<pid_t> pids;
  std::atomic<size_t>* next = nullptr;
};

Workers start_workers(size_t chains, int jobs, bool inject_fault, const std::function<void(size_t, int)>& run_chain) {
  Workers w;
  static_assert(std::atomic<size_t>::is_always_lock_free, "the chain counter is shared between processes");
  void* shared = mmap(nullptr, sizeof(std::atomic<size_t>), PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (shared == MAP_FAILED) throw std::runtime_error("mmap failed");
  w.next = new (shared) std::atomic<size_t>(0);
  for (int j = 0; j < jobs; ++j) {
    int p[2];
    if (pipe(p) != 0) throw std::runtime_error("pipe failed");
    const pid_t pid = fork();
    if (pid < 0) throw std::runtime_error("fork failed");
    if (pid == 0) {
      die_with_parent();
      if (inject_fault) raise(SIGSEGV);
      close(p[0]);
      for (size_t c; (c = w.next->fetch_add(1)) < chains;) run_chain(c, p[1]);
      close(p[1]);
      _exit(0);
    }
    close(p[1]);
    w.fds.push_back(p[0]);
    w.pids.push_back(pid);
  }
  return w;
}

// Takes the complete lines of `buffer` as records into `out`.
void take_records(std::string& buffer, std::vector<std::optional<OptimalCell>>& out, const std::function<void()>& one) {
  for (size_t nl; (nl = buffer.find('\n')) != std::string::npos;) {
    const std::string line = buffer.substr(0, nl);
    buffer.erase(0, nl + 1);
    const size_t sp = line.find(' ');
    const size_t entry = std::stoul(line.substr(0, sp));
    if (entry >= out.size() || sp == std::string::npos) throw std::runtime_error("malformed worker record: " + line);
    out[entry] = deserialize_cell(line.substr(sp + 1));
    one();
  }
}

// Reads every worker's records until all pipes close.
void collect_records(const Workers& w, std::vector<std::optional<OptimalCell>>& out, const std::function<void()>& one) {
  std::vector<std::string> buffers(w.fds.size());
  std::vector<bool> open(w.fds.size(), true);
  size_t open_count = w.fds.size();
  while (open_count > 0) {
    std::vector<pollfd> pf;
    std::vector<size_t> which;
    for (size_t i = 0; i < w.fds.size(); ++i)
      if (open[i]) pf.push_back({w.fds[i], POLLIN, 0}), which.push_back(i);
    if (poll(pf.data(), pf.size(), -1) < 0) throw std::runtime_error("poll failed");
    for (size_t k = 0; k < pf.size(); ++k) {
      if (!(pf[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const size_t i = which[k];
      char buf[4096];
      const ssize_t n = read(w.fds[i], buf, sizeof buf);
      if (n <= 0) {
        open[i] = false;
        --open_count;
        close(w.fds[i]);
        continue;
      }
      buffers[i].append(buf, static_cast<size_t>(n));
      take_records(buffers[i], out, one);
    }
  }
}

// How each worker ended, for the records it did not write: a signal, an exit status other than 0, or kUnknown.
std::vector<LostWorker> reap_workers(const Workers& w) {
  std::vector<LostWorker> lost(w.pids.size());
  for (size_t j = 0; j < w.pids.size(); ++j) {
    const int status = wait_for(w.pids[j]);
    if (WIFSIGNALED(status))
      lost[j] = {LostWorker::End::kSignal, WTERMSIG(status)};
    else if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      lost[j] = {LostWorker::End::kExit, WEXITSTATUS(status)};
  }
  return lost;
}

// The cells of `chains` (at `angles` angles of `directions` directions) that no record filled, as lost. Which worker
// held a lost chain is not recorded: the reason is the first worker's that did not end normally.
void fill_lost_cells(const std::vector<ContinuationChain>& chains, size_t angles, size_t directions,
                     const std::vector<LostWorker>& lost, std::vector<std::optional<OptimalCell>>& out) {
  LostWorker reason;
  for (const LostWorker& l : lost)
    if (l.end != LostWorker::End::kUnknown) {
      reason = l;
      break;
    }
  for (const ContinuationChain& c : chains)
    for (size_t a = 0; a < angles; ++a)
      for (size_t d : c.directions)
        if (!out[a * directions + d]) out[a * directions + d] = lost_cell(reason);
}

}  // namespace

std::vector<std::optional<OptimalCell>> optimal_map(const Spacecraft& sc, const ManeuverMap& map,
                                                    const OptimalOptions& options, int jobs,
                                                    const std::function<void(size_t, size_t)>& progress,
                                                    bool inject_fault) {
  const size_t n_dir = map.directions.directions.size();
  // The chains of the whole set; a shard holds whole chains, so each solve has the seed it has unsharded.
  std::vector<ContinuationChain> chains;
  size_t shard_directions = 0;
  for (ContinuationChain& c : map_continuation_chains(map.directions.directions)) {
    if (c.directions.empty() || !map.in_shard(c.directions[0])) continue;
    shard_directions += c.directions.size();
    chains.push_back(std::move(c));
  }
  std::stable_sort(chains.begin(), chains.end(), [](const ContinuationChain& a, const ContinuationChain& b) {
    return a.directions.size() > b.directions.size();
  });
  const size_t items = shard_directions * map.angles_deg.size();
  std::vector<std::optional<OptimalCell>> out(map.entries.size());
  // One chain, in one worker: per angle, its directions in order, each seeded from its parent's solution at the same
  // angle (else its own at the previous angle). A solve that throws is a failed cell with the reason.
  auto run_chain = [&](size_t c, int fd) {
    const ContinuationChain& chain = chains[c];
    std::vector<std::vector<std::optional<OptimalSeed>>> solved(
        map.angles_deg.size(), std::vector<std::optional<OptimalSeed>>(chain.directions.size()));
    for (size_t a = 0; a < map.angles_deg.size(); ++a) {
      for (size_t k = 0; k < chain.directions.size(); ++k) {
        const size_t d = chain.directions[k];
        std::vector<OptimalSeed> seeds;
        if (chain.parent[k] >= 0 && solved[a][chain.parent[k]])
          seeds.push_back(*solved[a][chain.parent[k]]);
        else if (a > 0 && solved[a - 1][k])
          seeds.push_back(*solved[a - 1][k]);
        OptimalCell cell;
        try {
          const OptimalResult r = solve_time_optimal(sc, map.directions.directions[d],
                                                     map.angles_deg[a] * std::numbers::pi / 180.0, options, seeds);
          cell = optimal_cell(r);
          if (r.status == OptimalStatus::kOk)
            solved[a][k] =
                OptimalSeed{r.trajectory, r.T_approx_s,
                            "direction " + std::to_string(d) + " at " + shortest(map.angles_deg[a]) + " deg"};
        } catch (const std::exception& e) {
          cell = failed_cell(std::string("error: ") + e.what());
        }
        write_all_or_exit(fd, std::to_string(a * n_dir + d) + " " + serialize_cell(cell) + "\n");
      }
    }
  };
  jobs = std::max(1, std::min<int>(jobs, static_cast<int>(std::max<size_t>(chains.size(), 1))));
  const Workers w = start_workers(chains.size(), jobs, inject_fault, run_chain);
  size_t done = 0;
  collect_records(w, out, [&] {
    if (progress) progress(++done, items);
  });
  // A worker that died (a signal, an exit) leaves holes: those solves count as failed with the reason, never dropped.
  const std::vector<LostWorker> lost = reap_workers(w);
  munmap(w.next, sizeof(std::atomic<size_t>));
  fill_lost_cells(chains, map.angles_deg.size(), n_dir, lost, out);
  return out;
}

namespace {

// The solver status of each way a worker ends, followed by its code for a signal and an exit.
constexpr std::pair<LostWorker::End, std::string_view> kLostWorkerNames[] = {
    {LostWorker::End::kSignal, "worker_lost_signal_"},
    {LostWorker::End::kExit, "worker_lost_exit_"},
    {LostWorker::End::kUnknown, "worker_lost"},
};

}  // namespace

std::string lost_worker_status(const LostWorker& worker) {
  for (const auto& [end, name] : kLostWorkerNames)
    if (end == worker.end)
      return std::string(name) + (end == LostWorker::End::kUnknown ? "" : std::to_string(worker.code));
  return "worker_lost";
}

std::optional<LostWorker> parse_lost_worker(std::string_view text) {
  for (const auto& [end, name] : kLostWorkerNames) {
    if (end == LostWorker::End::kUnknown) {
      if (text == name) return LostWorker{};
      continue;
    }
    if (text.substr(0, name.size()) != name) continue;
    const std::string_view digits = text.substr(name.size());
    int code = 0;
    const auto [at, error] = std::from_chars(digits.data(), digits.data() + digits.size(), code);
    if (!digits.empty() && error == std::errc{} && at == digits.data() + digits.size()) return LostWorker{end, code};
  }
  return std::nullopt;
}

std::string describe_lost_worker(const LostWorker& worker) {
  switch (worker.end) {
    case LostWorker::End::kSignal:
      return "killed by signal " + std::to_string(worker.code) + " (" + strsignal(worker.code) + ")";
    case LostWorker::End::kExit:
      return "exited with status " + std::to_string(worker.code);
    case LostWorker::End::kUnknown:
      break;
  }
  return "ended before its solves";
}

}  // namespace cmgatlas::atlas
