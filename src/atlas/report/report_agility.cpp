// report --agility: the scenario's approximate agility model (agility_compute.h), its stage and its section.
#include <algorithm>
#include <cmath>

#include "agility/agility_file.h"
#include "atlas/agility/agility_compute.h"
#include "atlas/report/report_internal.h"
#include "atlas/report/report_text.h"
#include "atlas/runner/result_codec.h"
#include "atlas/stages/agility_figures.h"

namespace cmgatlas::atlas {

using reports::ReportSection;
using reports::ReportTable;

namespace {

const char* kAgilityFile = "data/agility.h5";

// A component to 2 decimals, never "-0.00".
std::string component_text(double v) { return fixed_text(std::round(v * 100.0) / 100.0 + 0.0, 2); }

// "latitude 0°, longitude 90° (0.00, 1.00, 0.00)": a direction of the model by its grid angles and its axis.
std::string axis_text(const AgilityData& m, size_t d) {
  const Eigen::Vector3d& u = m.directions[d];
  return "latitude " + shortest(m.latitude_deg[d]) + "°, longitude " + shortest(m.longitude_deg[d]) + "° (" +
         component_text(u.x()) + ", " + component_text(u.y()) + ", " + component_text(u.z()) + ")";
}

// The worst, mean and best reach per T, as the envelope rows say.
ReportTable envelope_table(const std::vector<EnvelopeRow>& rows, size_t directions) {
  ReportTable t{"agility_envelope",
                "Agility envelope: the largest angle reached in T",
                "Per axis of the model's " + std::to_string(directions) +
                    " axes, the largest angle phi* such that every slew about it by at most phi* takes at most T "
                    "(the model's interpolant); worst and best over the axes, the mean weighted by each axis' area.",
                {"T [s]", "worst [deg]", "mean [deg]", "best [deg]"},
                {}};
  for (const EnvelopeRow& r : rows)
    t.rows.push_back(
        {shortest(r.T_s), fixed_text(r.worst_deg, 2), fixed_text(r.mean_deg, 2), fixed_text(r.best_deg, 2)});
  return t;
}

size_t worst_axis(const EnvelopeRow& r) {
  return static_cast<size_t>(std::min_element(r.reach_deg.begin(), r.reach_deg.end()) - r.reach_deg.begin());
}

// The area share of the axes whose reach in r.T_s is the model's largest angle.
double share_at_max(const AgilityData& m, const EnvelopeRow& r) {
  double share = 0.0;
  for (size_t d = 0; d < m.directions.size(); ++d)
    if (r.reach_deg[d] >= m.angles_deg.back()) share += m.area_weights[d];
  return share;
}

// The sentences computed from the data: the fastest and slowest axes at the largest angle, the worst axis of the
// first T against the mean, and the last T at which only part of the sphere of axes reaches the largest angle.
std::vector<std::string> agility_sentences(const AgilityData& m, const std::vector<EnvelopeRow>& rows) {
  std::vector<std::string> out;
  const size_t D = m.directions.size(), A = m.angles_deg.size();
  const std::string largest = shortest(m.angles_deg.back()) + "°";
  const std::vector<double>& T = m.table(m.kind);
  const auto first = T.begin() + static_cast<std::ptrdiff_t>((A - 1) * D);
  const size_t slow = static_cast<size_t>(std::max_element(first, T.end()) - first),
               fast = static_cast<size_t>(std::min_element(first, T.end()) - first);
  out.push_back("A slew of " + largest + " takes from " + fixed_text(first[fast], 2) + " s about the fastest axis, " +
                axis_text(m, fast) + ", to " + fixed_text(first[slow], 2) + " s about the slowest, " +
                axis_text(m, slow) + ": a factor of " + fixed_text(first[slow] / first[fast], 2) + ".");
  if (rows.empty()) return out;
  const EnvelopeRow& r0 = rows.front();
  out.push_back("In " + shortest(r0.T_s) + " s every axis reaches " + reach_text(r0.worst_deg) + "° (the worst, " +
                axis_text(m, worst_axis(r0)) + "); the area-weighted mean is " + reach_text(r0.mean_deg) + "°, " +
                fixed_text(r0.mean_deg / r0.worst_deg, 2) + " times the worst, and the best axis " +
                reach_text(r0.best_deg) + "°.");
  for (auto r = rows.rbegin(); r != rows.rend(); ++r) {
    const double share = share_at_max(m, *r);
    if (share > 0.0 && r->worst_deg < m.angles_deg.back()) {
      out.push_back("In " + shortest(r->T_s) + " s the axes of " + fixed_text(100.0 * share, 0) +
                    "% of the sphere (by area) reach " + largest + ", the slowest " + reach_text(r->worst_deg) + "°.");
      break;
    }
  }
  return out;
}

}  // namespace

std::string agility_grid(const ReportPreset& preset) { return preset.name == "quick" ? "latlong:10" : "latlong:3"; }

std::vector<double> report_agility_times_s(const AgilityModel& model) { return default_envelope_times_s(model); }

double report_agility_surface_time_s(const AgilityModel& model) { return default_surface_time_s(model); }

void run_agility(const ReportRequest& q, StageRunner& runner, ReportRuns& runs) {
  if (!q.agility) return;
  AgilityRequest request;
  request.scenario = q.maps_scenario;
  request.kind = AgilityKind::kApproximate;
  request.grid = agility_grid(q.preset);
  request.angles_deg = default_agility_angles_deg();
  request.progress = runner.work_progress(kAgilityStage);
  ComputeStage<AgilityData> s;
  s.name = kAgilityStage;
  s.compute = [&] { return compute_agility(request); };
  s.emit = [&](const AgilityData& d) {
    write_agility_file(d, (runner.dir() / kAgilityFile).string(), "agility");
    return std::vector<std::string>{kAgilityFile, agility_csv_path(kAgilityFile)};
  };
  s.inputs = {{"scenario", scenario_to_toml(q.maps_scenario)},
              {"kind", to_string(request.kind)},
              {"grid", request.grid},
              {"angles_deg", request.angles_deg}};
  s.encode = [](const AgilityData& d) { return encode_result(d); };
  s.decode = [](std::string_view b) { return decode_agility_data(b); };
  runs.agility = runner.compute(s);
}

ReportSection agility_section(const ReportRequest& q, const ReportRuns& runs) {
  ReportSection s{"agility", "Agility envelope", {}, {}, {}};
  if (!runs.agility) {
    s.paragraphs.push_back("The agility model did not run (see Failures).");
    return s;
  }
  const AgilityModel model(*runs.agility, kAgilityFile);
  const AgilityData& m = model.data();
  const std::vector<EnvelopeRow> rows = agility_envelope(model, report_agility_times_s(model));
  s.paragraphs.push_back(
      "The agility model of the scenario for mission planners: the approximate minimum time of a rest-to-rest slew "
      "with the final gimbals back at θ0 (so that slews chain), per axis and angle of the rotation in the body frame, "
      "on " +
      agility_grid(q.preset) + " (" + std::to_string(m.directions.size()) + " axes) × " +
      std::to_string(m.angles_deg.size()) + " angles from 0 to " + shortest(m.angles_deg.back()) +
      "°. It is the file " + kAgilityFile + " (HDF5) and its CSV twin " + agility_csv_path(kAgilityFile) +
      ", which cmgatlas slew-time --model and the Python module read.");
  for (const std::string& line : agility_sentences(m, rows)) s.paragraphs.push_back(line);
  s.tables.push_back(envelope_table(rows, m.directions.size()));
  s.figures.push_back({"agility-envelope",
                       "Agility envelope: the largest angle reached in T, per axis",
                       "One panel per T over the axes' latitude and longitude, one colour range; each titled with the "
                       "worst axis' reach and the area-weighted mean.",
                       "figures/agility_envelope.png",
                       {kAgilityFile, agility_csv_path(kAgilityFile)},
                       {}});
  const double T = report_agility_surface_time_s(model);
  const EnvelopeRow surface = agility_envelope(model, {T}).front();
  s.figures.push_back({"agility-surface",
                       "Agility envelope in " + shortest(T) + " s as a surface",
                       "The radius along each axis is the largest angle [deg] reached in " + shortest(T) +
                           " s (worst " + reach_text(surface.worst_deg) + "°, mean " + reach_text(surface.mean_deg) +
                           "°), drawn on the icosphere of level " + std::to_string(q.preset.mesh_level) +
                           " from the model's interpolant.",
                       "figures/agility_surface.png",
                       {kAgilityFile},
                       {}});
  return s;
}

}  // namespace cmgatlas::atlas
