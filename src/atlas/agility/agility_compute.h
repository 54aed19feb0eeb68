#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "agility/agility_model.h"
#include "atlas/common.h"
#include "config/scenario.h"
#include "optimal/time_optimal.h"

namespace cmgatlas::atlas {

/// What `cmgatlas agility` computes: the scenario's spacecraft and array over a lat-long grid × angles, with the
/// approximate estimate, and for kOptimal the time-optimal solve of every cell with the final gimbals at θ0 (so that
/// slews chain), and with `eigen_axis` the eigen-axis path's solves too (the comparison planners make).
struct AgilityRequest {
  Scenario scenario;
  AgilityKind kind = AgilityKind::kApproximate;
  std::string grid;                ///< latlong:STEP; "" is the kind's default (default_agility_grid)
  std::vector<double> angles_deg;  ///< 0 is added when missing; empty: default_agility_angles_deg(kind)
  bool eigen_axis = false;
  OptimalOptions optimal;  ///< starts, nodes, budgets; its final gimbals and path are set by the kind
  int threads = 0, jobs = 1;
  ProgressFn progress;
};

/// latlong:2 for approx (16022 directions: its T is within 0.5% of the direct estimate on random pairs of other
/// spacecraft, README), latlong:15 for optimal.
std::string default_agility_grid(AgilityKind kind);
/// approx: 0 to 5 deg in 1 deg steps, then to 180 in 5 deg steps (small slews are where T bends most); optimal, a
/// solve a cell: 0, 5, 10, 20, 30, 45, 60, 90, 120, 150, 180.
std::vector<double> default_agility_angles_deg(AgilityKind kind = AgilityKind::kApproximate);

/// Throws InputError naming the quantity (agility.grid, agility.angles_deg, agility.eigen_axis, the optimal options)
/// for a request that cannot be computed. Computes nothing.
void validate(const AgilityRequest& request);

/// Computes the model's tables (validate() first): maps over the grid and angles (compute_map), the cells of failed
/// optimal solves filled with the approximate T (and marked), the eigen-axis solves adopting nothing from the free
/// path but lending it any shorter verified solution (adopt_free_paths). Throws InputError when an approximate cell
/// is infeasible: a model needs every cell.
AgilityData compute_agility(const AgilityRequest& request);

/// The direct computation of one slew for the model's scenario and kind (--check): the approximate estimate, or the
/// optimal solve with the final gimbals at θ0. nullopt when the solve did not verify. Throws InputError when the
/// model has no scenario (read from its CSV twin).
struct DirectSlew {
  std::optional<double> T_s;
  std::string status;  ///< "ok", or the estimate's or the solve's status
};
DirectSlew direct_slew_time(const AgilityData& model, const Eigen::Vector3d& axis, double angle_deg,
                            const OptimalOptions& options = {});

/// The agility envelope over the model's directions for each time: per time, the reach (AgilityModel::reach_deg) of
/// every direction, and its worst (least) and area-weighted mean.
struct EnvelopeRow {
  double T_s = 0.0;
  std::vector<double> reach_deg;  ///< per direction of the model
  double worst_deg = 0.0, mean_deg = 0.0, best_deg = 0.0;
};
std::vector<EnvelopeRow> agility_envelope(const AgilityModel& model, const std::vector<double>& times_s);
/// Times for an envelope when none are given: 5 values of 2 significant digits spread between the model's least T at
/// 30 deg and its area-weighted mean T at its largest angle.
std::vector<double> default_envelope_times_s(const AgilityModel& model);

/// The eigen-axis comparison: per angle of the model, T (the model's kind) over the eigen-axis path's optimal T,
/// cell by cell where both verified: its least, mean and largest, and the cells compared.
struct EigenAxisRatioRow {
  double angle_deg = 0.0;
  int cells = 0;
  double min_ratio = 0.0, mean_ratio = 0.0, max_ratio = 0.0;
};
std::vector<EigenAxisRatioRow> eigen_axis_ratios(const AgilityData& model);

/// The model's summary for `agility --json` and the report: grid, angles, kind, cells, T ranges per angle.
nlohmann::json agility_summary(const AgilityData& model);

}  // namespace cmgatlas::atlas
