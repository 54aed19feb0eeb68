#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "agility/agility_model.h"
#include "atlas/maps/map_compute.h"
#include "atlas/stages/modification.h"
#include "atlas/stages/simulation.h"
#include "config/scenario.h"

namespace cmgatlas::atlas {

/// The typed stage results as bytes for the stage cache, and back: CBOR (nlohmann) of every field, so that every
/// double, NaN included, reads back exactly and a result from the cache is the result that was computed. The format
/// belongs to the build (the cache key holds the source hash), so it needs no version of its own. A decoder throws
/// std::runtime_error for bytes it does not understand.

std::string encode_result(const MapRun& run);
MapRun decode_map_run(std::string_view bytes);

/// The scenario is the stage's input (part of its cache key), so it is not stored: the decoder takes it back.
std::string encode_result(const ModificationRun& run);
ModificationRun decode_modification_run(std::string_view bytes, const Scenario& scenario);

std::string encode_result(const SimulationRun& run);
SimulationRun decode_simulation_run(std::string_view bytes, const Scenario& scenario);

/// An agility model's data (report --agility), every field.
std::string encode_result(const AgilityData& data);
AgilityData decode_agility_data(std::string_view bytes);

/// The scenario's parts as JSON, for the stage cache keys: each stage's key holds the parts it reads.
nlohmann::json to_key_json(const SpacecraftConfig& spacecraft);
nlohmann::json to_key_json(const ManeuverConfig& maneuver);
/// An array in a cache key: "roof", or the whole array (kind, skew, axes, θ0).
nlohmann::json array_key(const ArrayConfig& array);
/// Adds "array" to a cache key unless `array` is the roof (whose keys stay as they were before arrays).
void add_array_key(nlohmann::json& key, const ArrayConfig& array);
nlohmann::json to_key_json(const ControlConfig& control);
nlohmann::json to_key_json(const OptimalOptions& options);

}  // namespace cmgatlas::atlas
