#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "atlas/modification.h"
#include "config/scenario.h"
#include "control/attitude_control.h"

namespace cmgatlas::atlas {

/// The closed-loop attitude control simulation (Section 5, Fig. 10) of the scenario's maneuver.
struct SimulationRun {
  Scenario scenario;           ///< what ran (control, spacecraft, maneuver)
  std::string reference_note;  ///< "modified (kept_T)" or "approximate"
  double reference_duration_s = 0.0;
  ControlOptions options;
  ControlResult result;
};

/// Runs the simulation along control.reference. With the modified reference it uses `modification` when given (the
/// modification stage's result, so IPOPT solves once) and runs the modification itself otherwise. Throws InputError
/// naming control.reference, control.epsilon or maneuver.*; std::runtime_error when the reference cannot be built.
SimulationRun run_simulation(const Scenario& scenario, const ModificationRun* modification = nullptr);

/// Why the run did not end at the target ("" when it did).
std::string simulation_failure(const SimulationRun& run);

/// simulation.json: the errors, the singular intervals and the gains, the table by name (relative to its folder).
nlohmann::json simulation_json(const SimulationRun& run);

/// Writes DIR/simulation.csv and DIR/simulation.json.
void write_simulation_folder(const SimulationRun& run, const std::filesystem::path& dir);

/// simulation.csv, and back (plot fig10 --dir reads a user's folder; InputError names file, line and column).
std::string simulation_csv(const std::vector<ControlSample>& samples);
std::vector<ControlSample> read_simulation_csv(const std::filesystem::path& path);

}  // namespace cmgatlas::atlas
