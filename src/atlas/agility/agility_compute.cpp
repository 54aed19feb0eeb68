#include "atlas/agility/agility_compute.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "atlas/build_info.h"
#include "atlas/maps.h"
#include "config/number_text.h"
#include "errors/input_error.h"
#include "maneuver/approximate.h"

namespace cmgatlas::atlas {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// The request with its defaults filled in and 0 among its angles, sorted.
AgilityRequest with_defaults(const AgilityRequest& r) {
  AgilityRequest q = r;
  if (q.grid.empty()) q.grid = default_agility_grid(q.kind);
  if (q.angles_deg.empty()) q.angles_deg = default_agility_angles_deg(q.kind);
  if (std::find(q.angles_deg.begin(), q.angles_deg.end(), 0.0) == q.angles_deg.end()) q.angles_deg.push_back(0.0);
  std::sort(q.angles_deg.begin(), q.angles_deg.end());
  q.optimal.final_gimbals = FinalGimbals::kInitial;
  q.optimal.path = PathConstraint::kFree;
  return q;
}

MapRequest map_request_of(const AgilityRequest& r) {
  MapRequest q = map_request(r.scenario);
  q.grid = r.grid;
  q.angles_deg.assign(r.angles_deg.begin() + 1, r.angles_deg.end());  // without 0
  q.with_attitude = false;
  q.threads = r.threads;
  q.progress = r.progress;
  if (r.kind == AgilityKind::kOptimal) q.optimal = r.optimal, q.jobs = r.jobs;
  return q;
}

// The optimal cells of `run` as a table with row 0 at φ = 0, each unverified cell holding the approximate T.
void optimal_table(const MapRun& run, const std::vector<double>& T_approx, std::vector<double>& T,
                   std::vector<int>& verified) {
  const size_t D = run.map.directions.directions.size();
  T = T_approx, verified.assign(T_approx.size(), 1);
  for (size_t c = D; c < T.size(); ++c) {
    const std::optional<OptimalCell>& cell = run.optimal->cells[c - D];
    if (cell && cell->status == OptimalStatus::kOk)
      T[c] = cell->T_s;
    else
      verified[c] = 0;
  }
}

double round_2(double v) {
  if (!(v > 0.0)) return v;
  const int e = static_cast<int>(std::floor(std::log10(v))) - 1;
  const double p = std::pow(10.0, std::abs(e));  // exact: divide by it below 10, so that 66 / 10 is 6.6
  return e < 0 ? std::round(v * p) / p : std::round(v / p) * p;
}

}  // namespace

std::string default_agility_grid(AgilityKind kind) {
  return kind == AgilityKind::kOptimal ? "latlong:15" : "latlong:3";
}

std::vector<double> default_agility_angles_deg(AgilityKind kind) {
  if (kind == AgilityKind::kOptimal) return {0, 5, 10, 20, 30, 45, 60, 90, 120, 150, 180};
  std::vector<double> angles = {0, 1, 2, 3, 4, 5};
  for (int a = 10; a <= 180; a += 5) angles.push_back(a);
  return angles;
}

void validate(const AgilityRequest& r0) {
  const AgilityRequest r = with_defaults(r0);
  if (r.grid.rfind("latlong:", 0) != 0)
    throw InputError("agility.grid = " + r.grid + ": the model's grid must be latlong:STEP (its interpolant is on it)");
  validate_direction_set_spec(r.grid, "agility.grid");
  for (size_t k = 0; k < r.angles_deg.size(); ++k) {
    const double a = r.angles_deg[k];
    if (!(a >= 0.0 && a <= 180.0))
      throw InputError("agility.angles_deg = " + shortest(a) + ": every angle must be in [0, 180]");
    if (k > 0 && a == r.angles_deg[k - 1]) throw InputError("agility.angles_deg = " + shortest(a) + ": given twice");
  }
  if (r.angles_deg.size() < 2) throw InputError("agility.angles_deg: needs an angle above 0");
  if (r.eigen_axis && r.kind != AgilityKind::kOptimal)
    throw InputError("agility.eigen_axis: the eigen-axis comparison needs --kind optimal");
  MapRequest q = map_request_of(r);
  validate(q);
}

AgilityData compute_agility(const AgilityRequest& r0) {
  validate(r0);
  const AgilityRequest r = with_defaults(r0);
  const MapRequest q = map_request_of(r);
  MapRun run = compute_map(q);
  std::optional<MapRun> eigen;
  MapRequest qe = q;
  if (r.eigen_axis) {
    qe.optimal->path = PathConstraint::kEigenaxis;
    eigen = compute_map(qe);
    adopt_free_paths(run, *eigen);
  }
  const DirectionSet& set = run.map.directions;
  AgilityData m;
  m.kind = r.kind;
  m.grid_step_deg = 180.0 / (set.lat_rows - 1);
  m.angles_deg = r.angles_deg;
  m.directions = set.directions;
  m.latitude_deg = set.latitude_deg, m.longitude_deg = set.longitude_deg, m.area_weights = set.area_weights;
  const size_t D = set.directions.size();
  m.T_approx_s.assign(m.cells(), 0.0);
  for (size_t c = D; c < m.cells(); ++c) {
    const MapEntry& e = run.map.entries[c - D];
    if (e.estimate.status != EstimateStatus::kOk)
      throw InputError("agility: the approximate estimate is infeasible about axis " +
                       config_internal::vector_text(e.estimate.axis) + " by " + shortest(m.angles_deg[c / D]) +
                       " deg; a model needs every cell of its grid");
    m.T_approx_s[c] = e.estimate.T_s;
  }
  if (run.optimal) optimal_table(run, m.T_approx_s, m.T_optimal_s, m.optimal_verified);
  if (eigen) optimal_table(*eigen, m.T_approx_s, m.T_eigen_axis_s, m.eigen_axis_verified);
  m.scenario_toml = scenario_to_toml(r.scenario);
  nlohmann::json pv = {{"cmgatlas", kVersion}, {"commit", build_git_commit()}, {"kind", to_string(r.kind)},
                       {"grid", r.grid},       {"angles_deg", r.angles_deg},   {"map", map_provenance(q)}};
  if (eigen) pv["eigen_axis_map"] = map_provenance(qe);
  m.provenance_json = pv.dump();
  return m;
}

DirectSlew direct_slew_time(const AgilityData& model, const Eigen::Vector3d& axis, double angle_deg,
                            const OptimalOptions& options) {
  if (model.scenario_toml.empty())
    throw InputError("--check: the model has no scenario (a CSV twin); check with its HDF5 file");
  const Scenario s = scenario_from_toml(model.scenario_toml, "the model's scenario_toml");
  const MapRequest q = map_request(s);
  const Spacecraft sc = to_spacecraft(q.spacecraft, q.array);
  if (angle_deg <= 0.0) return {0.0, "ok"};
  if (model.kind == AgilityKind::kApproximate) {
    ApproximateOptions ao;
    ao.mode = q.mode;
    const ManeuverEstimate e = approximate_minimum_time(sc, axis, angle_deg * kDeg, ao);
    if (e.status != EstimateStatus::kOk) return {std::nullopt, std::string(to_string(e.status))};
    return {e.T_s, "ok"};
  }
  OptimalOptions o = options;
  o.final_gimbals = FinalGimbals::kInitial;
  o.path = PathConstraint::kFree;
  const OptimalResult res = solve_time_optimal(sc, axis, angle_deg * kDeg, o);
  if (res.status != OptimalStatus::kOk) return {std::nullopt, std::string(to_string(res.status))};
  return {res.T_s, "ok"};
}

std::vector<EnvelopeRow> agility_envelope(const AgilityModel& model, const std::vector<double>& times_s) {
  const AgilityData& m = model.data();
  std::vector<EnvelopeRow> rows;
  for (const double T : times_s) {
    EnvelopeRow row;
    row.T_s = T;
    row.worst_deg = 180.0, row.best_deg = 0.0;
    for (size_t d = 0; d < m.directions.size(); ++d) {
      const double r = model.reach_deg(m.directions[d], T);
      row.reach_deg.push_back(r);
      row.worst_deg = std::min(row.worst_deg, r), row.best_deg = std::max(row.best_deg, r);
      row.mean_deg += m.area_weights[d] * r;
    }
    row.mean_deg = std::clamp(row.mean_deg, row.worst_deg, row.best_deg);  // the weights sum to 1 within rounding
    rows.push_back(std::move(row));
  }
  return rows;
}

std::vector<double> default_envelope_times_s(const AgilityModel& model) {
  const AgilityData& m = model.data();
  const std::vector<double>& T = m.table(m.kind);
  const size_t D = m.directions.size(), A = m.angles_deg.size();
  const size_t a30 =
      std::min<size_t>(A - 1, std::lower_bound(m.angles_deg.begin(), m.angles_deg.end(), 30.0) - m.angles_deg.begin());
  const double lo = *std::min_element(T.begin() + a30 * D, T.begin() + (a30 + 1) * D);
  // Up to the area-weighted mean T at the largest angle: beyond it most axes reach it, and a panel is all one colour.
  double hi = 0.0;
  for (size_t d = 0; d < D; ++d) hi += m.area_weights[d] * T[(A - 1) * D + d];
  std::vector<double> times;
  for (int k = 0; k < 5; ++k) {
    const double t = round_2(lo + (hi - lo) * k / 4.0);
    if (times.empty() || t > times.back()) times.push_back(t);
  }
  return times;
}

std::vector<EigenAxisRatioRow> eigen_axis_ratios(const AgilityData& m) {
  std::vector<EigenAxisRatioRow> rows;
  if (m.T_eigen_axis_s.empty()) return rows;
  const std::vector<double>& T = m.table(m.kind);
  const std::vector<int>* verified = m.kind == AgilityKind::kOptimal ? &m.optimal_verified : nullptr;
  const size_t D = m.directions.size();
  for (size_t a = 1; a < m.angles_deg.size(); ++a) {
    EigenAxisRatioRow row;
    row.angle_deg = m.angles_deg[a];
    row.min_ratio = 1e300, row.max_ratio = 0.0;
    for (size_t d = 0; d < D; ++d) {
      const size_t c = a * D + d;
      if (!m.eigen_axis_verified[c] || (verified && !(*verified)[c])) continue;
      const double ratio = T[c] / m.T_eigen_axis_s[c];
      ++row.cells, row.mean_ratio += ratio;
      row.min_ratio = std::min(row.min_ratio, ratio), row.max_ratio = std::max(row.max_ratio, ratio);
    }
    if (row.cells > 0)
      row.mean_ratio /= row.cells;
    else
      row.min_ratio = 0.0;
    rows.push_back(row);
  }
  return rows;
}

nlohmann::json agility_summary(const AgilityData& m) {
  nlohmann::json angles = nlohmann::json::array();
  const size_t D = m.directions.size();
  const auto stats = [&](const std::vector<double>& T, size_t a) {
    double lo = 1e300, hi = 0.0, mean = 0.0;
    for (size_t d = 0; d < D; ++d) {
      const double t = T[a * D + d];
      lo = std::min(lo, t), hi = std::max(hi, t), mean += m.area_weights[d] * t;
    }
    return nlohmann::json{{"min_T_s", lo}, {"area_weighted_mean_T_s", mean}, {"max_T_s", hi}};
  };
  for (size_t a = 1; a < m.angles_deg.size(); ++a) {
    nlohmann::json row = {{"angle_deg", m.angles_deg[a]}, {"approx", stats(m.T_approx_s, a)}};
    if (!m.T_optimal_s.empty()) {
      row["optimal"] = stats(m.T_optimal_s, a);
      row["optimal"]["unverified"] =
          std::count(m.optimal_verified.begin() + a * D, m.optimal_verified.begin() + (a + 1) * D, 0);
    }
    angles.push_back(row);
  }
  nlohmann::json j = {{"kind", to_string(m.kind)}, {"grid", "latlong:" + shortest(m.grid_step_deg)},
                      {"directions", D},           {"angles", m.angles_deg.size()},
                      {"cells", m.cells()},        {"per_angle", angles}};
  const std::vector<EigenAxisRatioRow> ratios = eigen_axis_ratios(m);
  for (const EigenAxisRatioRow& r : ratios)
    j["eigen_axis_ratio"].push_back({{"angle_deg", r.angle_deg},
                                     {"cells", r.cells},
                                     {"min", r.min_ratio},
                                     {"mean", r.mean_ratio},
                                     {"max", r.max_ratio}});
  return j;
}

}  // namespace cmgatlas::atlas
