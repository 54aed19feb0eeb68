#include "atlas/bench/slew_time_bench.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

#include "agility/slew_batch.h"
#include "atlas/agility/agility_compute.h"
#include "atlas/bench/bench_support.h"
#include "atlas/common/machine.h"
#include "atlas/common/text_format.h"
#include "atlas/maps/map_compute.h"
#include "errors/input_error.h"
#include "maneuver/approximate.h"

namespace cmgatlas::atlas {

namespace {

SlewPairs random_pairs(long n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g;
  SlewPairs p;
  p.from.reserve(4 * n), p.to.reserve(4 * n);
  for (long i = 0; i < n; ++i)
    for (std::vector<double>* v : {&p.from, &p.to}) {
      Eigen::Vector4d q(g(rng), g(rng), g(rng), g(rng));
      q.normalize();
      v->insert(v->end(), {q[0], q[1], q[2], q[3]});
    }
  return p;
}

// [s] The CLI's stream (stream_slew_times) over `input`, blocks of the text in, blocks of CSV out; the CSV.
std::string stream_csv(const AgilityModel& model, const std::string& input, double* seconds) {
  std::string output;
  output.reserve(input.size() / 2);
  size_t at = 0;
  const ReadFn read = [&](char* buffer, size_t size) {
    const size_t n = std::min(size, input.size() - at);
    std::memcpy(buffer, input.data() + at, n);
    at += n;
    return n;
  };
  const double t0 = bench::now_s();
  stream_slew_times(
      model, read, [&](std::string_view t) { output.append(t); }, "bench");
  *seconds = bench::now_s() - t0;
  return output;
}

// [s] The baseline: the direct approximate estimate of the first `n` pairs (cycled), for the model's scenario.
double direct_baseline_s(const Scenario& s, const SlewPairs& pairs, int n) {
  const MapRequest m = map_request(s);
  ApproximateOptions ao;
  ao.mode = m.mode;
  const ManeuverPlanner planner(to_spacecraft(m.spacecraft, m.array), ao);
  const double t0 = bench::now_s();
  for (int i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(i) % pairs.size();
    const SlewAnswer a = body_rotation(Quaternion(&pairs.from[4 * k]), Quaternion(&pairs.to[4 * k]));
    if (a.angle_deg > 0.0) planner.estimate(a.axis, a.angle_deg * 3.141592653589793 / 180.0);
  }
  return bench::now_s() - t0;
}

}  // namespace

void validate(const SlewTimeBenchRequest& q) {
  if (q.pairs < 1 || q.pairs > 100000000)
    throw InputError("slew_time_bench.pairs = " + std::to_string(q.pairs) + ": must be in [1, 1e8]");
  if (q.direct_pairs < 1 || q.direct_pairs > 100000)
    throw InputError("slew_time_bench.direct_pairs = " + std::to_string(q.direct_pairs) + ": must be in [1, 1e5]");
}

SlewTimeBenchResult run_slew_time_bench(const SlewTimeBenchRequest& q) {
  validate(q);
  SlewTimeBenchResult r;
  r.request = q;
  r.cpu = cpu_model();
  const Scenario paper = builtin_scenario("table2");
  double t0 = bench::now_s();
  std::optional<AgilityModel> model;
  if (q.model.empty()) {
    AgilityRequest a;
    a.scenario = paper;
    a.grid = "latlong:5";
    model.emplace(compute_agility(a));
  } else {
    model.emplace(AgilityModel::load(q.model));
  }
  r.model_s = bench::now_s() - t0;
  r.grid = "latlong:" + shortest(model->data().grid_step_deg);
  r.directions = model->data().directions.size(), r.angles = model->data().angles_deg.size();
  const SlewPairs pairs = random_pairs(q.pairs, q.seed);
  std::vector<double> T(static_cast<size_t>(q.pairs));
  t0 = bench::now_s();
  model->slew_times(pairs.from.data(), pairs.to.data(), pairs.size(), T.data());
  r.memory_s = bench::now_s() - t0;
  const std::string input = slew_pairs_csv(pairs);
  std::string output = stream_csv(*model, input, &r.csv_s);
  t0 = bench::now_s();
  if (parse_slew_pairs(input, "bench").size() != pairs.size()) throw std::logic_error("bench: pairs lost in the CSV");
  r.parse_s = bench::now_s() - t0;
  // The CSV's T column read back against the batch in memory.
  const char* p = output.data() + output.find('\n') + 1;
  for (size_t i = 0; i < T.size(); ++i) {
    const double v = std::strtod(p, nullptr);
    if (T[i] > 0.0) r.max_rel_difference = std::max(r.max_rel_difference, std::abs(v / T[i] - 1.0));
    p = std::strchr(p, '\n') + 1;
  }
  if (!q.model.empty() && model->data().scenario_toml.empty())
    throw InputError("slew_time_bench.model = " + q.model + ": has no scenario (a CSV twin); give its HDF5 file");
  r.direct_s = direct_baseline_s(q.model.empty() ? paper : scenario_from_toml(model->data().scenario_toml, q.model),
                                 pairs, q.direct_pairs);
  return r;
}

nlohmann::json bench_json(const SlewTimeBenchResult& r) {
  return {
      {"model", r.request.model.empty() ? nlohmann::json("paper scenario, computed") : nlohmann::json(r.request.model)},
      {"grid", r.grid},
      {"directions", r.directions},
      {"angles", r.angles},
      {"pairs", r.request.pairs},
      {"seed", r.request.seed},
      {"model_s", r.model_s},
      {"memory_s", r.memory_s},
      {"memory_pairs_per_s", r.memory_pairs_per_s()},
      {"csv_s", r.csv_s},
      {"csv_parse_s", r.parse_s},
      {"csv_pairs_per_s", r.csv_pairs_per_s()},
      {"direct_pairs", r.request.direct_pairs},
      {"direct_pairs_per_s", r.direct_pairs_per_s()},
      {"csv_over_direct", r.csv_pairs_per_s() / r.direct_pairs_per_s()},
      {"target_pairs_per_s", kSlewTimeTargetPairsPerS},
      {"meets_target", r.csv_pairs_per_s() >= kSlewTimeTargetPairsPerS},
      {"max_rel_difference", r.max_rel_difference},
      {"threads", 1},
      {"cpu", r.cpu}};
}

std::string bench_text(const SlewTimeBenchResult& r) {
  char buf[1024];
  std::snprintf(buf, sizeof buf,
                "bench slew-time: %s model, grid %s (%zu directions x %zu angles), %ld seeded random pairs, one "
                "core, CPU %s\n"
                "  model %s:        %8.3f s\n"
                "  batch in memory:    %8.3f s  %12.0f pairs/s\n"
                "  batch CSV to CSV:   %8.3f s  %12.0f pairs/s  (target %.0f: %s; reading the CSV %.3f s)\n"
                "  direct estimate:    %8.3f s  %12.0f pairs/s  (%d pairs; the CSV batch is %.0fx faster)\n",
                r.request.model.empty() ? "the paper scenario's approximate" : r.request.model.c_str(), r.grid.c_str(),
                r.directions, r.angles, r.request.pairs, r.cpu.c_str(),
                r.request.model.empty() ? "computed" : "loaded  ", r.model_s, r.memory_s, r.memory_pairs_per_s(),
                r.csv_s, r.csv_pairs_per_s(), kSlewTimeTargetPairsPerS,
                r.csv_pairs_per_s() >= kSlewTimeTargetPairsPerS ? "met" : "NOT met", r.parse_s, r.direct_s,
                r.direct_pairs_per_s(), r.request.direct_pairs, r.csv_pairs_per_s() / r.direct_pairs_per_s());
  return buf;
}

}  // namespace cmgatlas::atlas
