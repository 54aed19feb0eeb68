#include "atlas/runner/result_codec.h"

#include <stdexcept>

#include "maneuver/direction_set.h"

// Field lists of the result types (NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE): a field missing from the bytes throws.
namespace nlohmann {

template <int R, int C>
struct adl_serializer<Eigen::Matrix<double, R, C>> {
  static void to_json(json& j, const Eigen::Matrix<double, R, C>& m) {
    j = json::array();
    for (int i = 0; i < R * C; ++i) j.push_back(m.data()[i]);
  }
  static void from_json(const json& j, Eigen::Matrix<double, R, C>& m) {
    if (!j.is_array() || j.size() != static_cast<size_t>(R * C))
      throw std::runtime_error("a " + std::to_string(R) + "x" + std::to_string(C) + " matrix expected, " +
                               std::to_string(j.is_array() ? j.size() : 0) + " numbers found");
    for (int i = 0; i < R * C; ++i) m.data()[i] = j[static_cast<size_t>(i)].get<double>();
  }
};

// A vector of gimbal values (cmgatlas::GimbalVector, one per CMG): its numbers, as a fixed-size vector of that size.
template <int MaxRows>
struct adl_serializer<Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxRows, 1>> {
  using Vector = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, MaxRows, 1>;
  static void to_json(json& j, const Vector& v) { j = std::vector<double>(v.begin(), v.end()); }
  static void from_json(const json& j, Vector& v) {
    if (!j.is_array() || j.empty() || j.size() > static_cast<size_t>(MaxRows))
      throw std::runtime_error("1 to " + std::to_string(MaxRows) + " numbers expected, " +
                               std::to_string(j.is_array() ? j.size() : 0) + " found");
    v.resize(static_cast<Eigen::Index>(j.size()));
    for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = j[static_cast<size_t>(i)].get<double>();
  }
};

template <class T>
struct adl_serializer<std::optional<T>> {
  static void to_json(json& j, const std::optional<T>& v) { j = v ? json(*v) : json(nullptr); }
  static void from_json(const json& j, std::optional<T>& v) {
    if (j.is_null())
      v.reset();
    else
      v = j.get<T>();
  }
};

// A direction set is its spec: built again from it, as the map built it.
template <>
struct adl_serializer<cmgatlas::DirectionSet> {
  static void to_json(json& j, const cmgatlas::DirectionSet& d) { j = d.spec; }
  static void from_json(const json& j, cmgatlas::DirectionSet& d) {
    d = cmgatlas::make_direction_set(j.get<std::string>(), "cache: grid");
  }
};

}  // namespace nlohmann

namespace cmgatlas {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SpacecraftConfig, J_kgm2, hw_Nms, gimbal_rate_max_rad_s, gimbal_accel_max_rad_s2,
                                   theta0_deg)
// An array: the fields it had before count and failed existed, then those two only when they are not the defaults, so
// that the keys of the arrays of earlier versions (4 CMGs, one skew, none failed) stay the same.
void to_json(nlohmann::json& j, const ArrayConfig& a) {
  j = {{"kind", std::string(to_string(a.kind))},
       {"skew_deg", a.skew_deg.deg.size() == 1 ? nlohmann::json(a.skew_deg.deg[0]) : nlohmann::json(a.skew_deg.deg)},
       {"gimbal_axes", a.gimbal_axes},
       {"reference_dirs", a.reference_dirs},
       {"theta0_deg", a.theta0_deg}};
  if (a.count != 4) j["count"] = a.count;
  if (!a.failed.empty()) j["failed"] = a.failed;
}
void from_json(const nlohmann::json& j, ArrayConfig& a) {
  a.kind = parse_array_kind(j.at("kind").get<std::string>(), "cache: array.kind");
  const nlohmann::json& skew = j.at("skew_deg");
  a.skew_deg.deg = skew.is_array() ? skew.get<std::vector<double>>() : std::vector<double>{skew.get<double>()};
  j.at("gimbal_axes").get_to(a.gimbal_axes);
  j.at("reference_dirs").get_to(a.reference_dirs);
  j.at("theta0_deg").get_to(a.theta0_deg);
  a.count = j.value("count", 4);
  a.failed = j.value("failed", std::vector<int>{});
}
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ManeuverConfig, axis, angle_deg, mode)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ControlConfig, kp_Nm, kd_Nms_rad, J_actual_offset_kgm2, epsilon, reference,
                                   settle_time_s, singular_threshold)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ManeuverEstimate, status, axis, angle_rad, T_s, T_gimbal_s, T_c_s, omega_c_rad_s,
                                   h_mag_Nms, h_env_Nms, envelope_type, theta_c_rad, gimbal_travel_rad, evaluations,
                                   T_paper_mode_s)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(MapEntry, estimate, final_attitude_error_rad, wall_time_s)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(AngleStatistics, angle_deg, directions, cells, failed, mean_T_s,
                                   area_weighted_mean_T_s, min_T_s, max_T_s, mean_change_vs_paper_mode, wall_time_s)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ManeuverMap, directions, angles_deg, mode, threads, entries, statistics, shard_index,
                                   shard_count, chain_of)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(OptimalOptions, final_gimbals, path, segments, max_segments, starts,
                                   stop_when_two_agree, attitude_tolerance_rad, bound_tolerance,
                                   final_rate_tolerance_rad_s, final_momentum_tolerance, final_gimbal_tolerance_rad,
                                   max_iterations, limited_memory_hessian)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(Verification, final_attitude_error_rad, max_bound_violation, final_momentum_Nms,
                                   final_rate_rad_s, final_gimbal_error_rad, max_defect)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(OptimalTrajectory, T_s, theta_rad, rate_rad_s, q, accel_rad_s2)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ModifiedTrajectory, status, T_case, T_approx_s, T_s, rate_distance, iterations,
                                   wall_time_s, verification, trajectory, estimate)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ControlOptions, kp_Nm, kd_Nms_rad, epsilon, dt_s, settle_s, singular_threshold,
                                   record_every, printed_sign)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ControlSample, t_s, theta_rad, rate_cmd_rad_s, rate_rad_s, q, q_ref, error_deg,
                                   omega_rad_s, omega_ref_rad_s, det_AAT)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ControlResult, samples, final_attitude_error_rad, max_tracking_error_rad,
                                   singular_intervals_s, min_det_AAT, t_min_det_s, max_gimbal_rate_rad_s, settled_at_s,
                                   diverged)

namespace atlas {

NLOHMANN_JSON_SERIALIZE_ENUM(GimbalState, {{GimbalState::kInitial, "theta0"}, {GimbalState::kCoast, "theta_c"}})
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(SingularStateWarning, state, det_AAT, message)

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(LostWorker, end, code)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(OptimalCell, status, solver_status, T_s, T_approx_s, ratio, iterations,
                                   total_iterations, starts, best_start, wall_time_s, final_attitude_error_rad,
                                   max_bound_violation, max_defect, final_momentum_Nms, segments, refinements,
                                   start_outcomes, free_path, lost_worker, source)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(OptimalRun, options, jobs, cells)
NLOHMANN_JSON_SERIALIZE_ENUM(ClosedLoopOutcome, {{ClosedLoopOutcome::kSettled, "settled"},
                                                 {ClosedLoopOutcome::kTrapped, "trapped"},
                                                 {ClosedLoopOutcome::kDiverged, "diverged"}})
NLOHMANN_JSON_SERIALIZE_ENUM(TimeSource, {{TimeSource::kOptimal, "optimal"}, {TimeSource::kApproximate, "approximate"}})
NLOHMANN_JSON_SERIALIZE_ENUM(SlewKind, {{SlewKind::kPlanned, "planned"}, {SlewKind::kFeedback, "feedback"}})
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(ClosedLoopCell, outcome, reason, settle_s, T_s, T_source, ratio,
                                   peak_gimbal_rate_rad_s, min_det_AAT, time_below_s, max_torque_error_Nm,
                                   final_error_deg)

// A closed-loop run: its laws by name, the slew, the control and the cells (an --against map's folder is not kept:
// its hash is).
void to_json(nlohmann::json& j, const ClosedLoopRun& r) {
  std::vector<std::string> laws;
  for (SteeringLaw l : r.options.laws) laws.emplace_back(to_string(l));
  j = {{"laws", laws},
       {"slew", r.options.slew},
       {"control", r.options.control},
       {"cells", r.cells},
       {"against", r.against_provenance_hash}};
}
void from_json(const nlohmann::json& j, ClosedLoopRun& r) {
  r.options.laws.clear();
  for (const std::string& l : j.at("laws").get<std::vector<std::string>>())
    r.options.laws.push_back(parse_steering_law(l, "cache: laws"));
  j.at("slew").get_to(r.options.slew);
  j.at("control").get_to(r.options.control);
  j.at("cells").get_to(r.cells);
  j.at("against").get_to(r.against_provenance_hash);
}

// A map run; "closed_loop" only when it has one, so that a map without stays the bytes it was.
void to_json(nlohmann::json& j, const MapRun& r) {
  j = {{"spacecraft", r.spacecraft},
       {"array", r.array},
       {"with_attitude", r.with_attitude},
       {"map", r.map},
       {"optimal", r.optimal}};
  if (r.closed_loop) j["closed_loop"] = *r.closed_loop;
}
void from_json(const nlohmann::json& j, MapRun& r) {
  j.at("spacecraft").get_to(r.spacecraft);
  j.at("array").get_to(r.array);
  j.at("with_attitude").get_to(r.with_attitude);
  j.at("map").get_to(r.map);
  j.at("optimal").get_to(r.optimal);
  if (j.contains("closed_loop")) r.closed_loop = j["closed_loop"].get<ClosedLoopRun>();
}
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE(TrajectoryTable, t_s, theta_rad, rate_rad_s, accel_rad_s2, q, omega_rad_s)

namespace {

std::string to_bytes(const nlohmann::json& j) {
  const std::vector<std::uint8_t> v = nlohmann::json::to_cbor(j);
  return std::string(v.begin(), v.end());
}

nlohmann::json from_bytes(std::string_view bytes) {
  try {
    return nlohmann::json::from_cbor(bytes.begin(), bytes.end());
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("not a cached result: ") + e.what());
  }
}

// `f()` with the codec's exceptions as std::runtime_error.
template <class F>
auto decoded(F f) -> decltype(f()) {
  try {
    return f();
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(std::string("a cached result that does not decode: ") + e.what());
  }
}

}  // namespace

std::string encode_result(const MapRun& run) { return to_bytes(run); }

MapRun decode_map_run(std::string_view bytes) {
  return decoded([&] {
    MapRun run = from_bytes(bytes).get<MapRun>();
    run.map.has_paper_values =
        to_cmg_array(run.array).has_paper_values();  // what the map's paper values follow, from its array
    return run;
  });
}

std::string encode_result(const ModificationRun& run) {
  return to_bytes({{"nodes", run.nodes},
                   {"result", run.result},
                   {"approx_final_attitude_error_deg", run.approx_final_attitude_error_deg},
                   {"approximate", run.approximate},
                   {"modified", run.modified}});
}

ModificationRun decode_modification_run(std::string_view bytes, const Scenario& scenario) {
  return decoded([&] {
    const nlohmann::json j = from_bytes(bytes);
    ModificationRun run;
    run.scenario = scenario;
    run.nodes = j.at("nodes").get<int>();
    run.result = j.at("result").get<ModifiedTrajectory>();
    run.approx_final_attitude_error_deg = j.at("approx_final_attitude_error_deg").get<double>();
    run.approximate = j.at("approximate").get<TrajectoryTable>();
    run.modified = j.at("modified").get<TrajectoryTable>();
    return run;
  });
}

std::string encode_result(const SimulationRun& run) {
  return to_bytes({{"reference_note", run.reference_note},
                   {"reference_duration_s", run.reference_duration_s},
                   {"options", run.options},
                   {"result", run.result},
                   {"warnings", run.warnings}});
}

SimulationRun decode_simulation_run(std::string_view bytes, const Scenario& scenario) {
  return decoded([&] {
    const nlohmann::json j = from_bytes(bytes);
    SimulationRun run;
    run.scenario = scenario;
    run.reference_note = j.at("reference_note").get<std::string>();
    run.reference_duration_s = j.at("reference_duration_s").get<double>();
    run.options = j.at("options").get<ControlOptions>();
    run.result = j.at("result").get<ControlResult>();
    if (j.contains("warnings")) run.warnings = j["warnings"].get<std::vector<SingularStateWarning>>();  // none before
    return run;
  });
}

std::string encode_result(const AgilityData& d) {
  return to_bytes({{"kind", to_string(d.kind)},
                   {"grid_step_deg", d.grid_step_deg},
                   {"angles_deg", d.angles_deg},
                   {"directions", d.directions},
                   {"latitude_deg", d.latitude_deg},
                   {"longitude_deg", d.longitude_deg},
                   {"area_weights", d.area_weights},
                   {"T_approx_s", d.T_approx_s},
                   {"T_optimal_s", d.T_optimal_s},
                   {"T_eigen_axis_s", d.T_eigen_axis_s},
                   {"optimal_verified", d.optimal_verified},
                   {"eigen_axis_verified", d.eigen_axis_verified},
                   {"scenario_toml", d.scenario_toml},
                   {"provenance_json", d.provenance_json}});
}

AgilityData decode_agility_data(std::string_view bytes) {
  return decoded([&] {
    const nlohmann::json j = from_bytes(bytes);
    AgilityData d;
    d.kind = parse_agility_kind(j.at("kind").get<std::string>(), "kind");
    j.at("grid_step_deg").get_to(d.grid_step_deg);
    j.at("angles_deg").get_to(d.angles_deg);
    j.at("directions").get_to(d.directions);
    j.at("latitude_deg").get_to(d.latitude_deg);
    j.at("longitude_deg").get_to(d.longitude_deg);
    j.at("area_weights").get_to(d.area_weights);
    j.at("T_approx_s").get_to(d.T_approx_s);
    j.at("T_optimal_s").get_to(d.T_optimal_s);
    j.at("T_eigen_axis_s").get_to(d.T_eigen_axis_s);
    j.at("optimal_verified").get_to(d.optimal_verified);
    j.at("eigen_axis_verified").get_to(d.eigen_axis_verified);
    j.at("scenario_toml").get_to(d.scenario_toml);
    j.at("provenance_json").get_to(d.provenance_json);
    return d;
  });
}

nlohmann::json to_key_json(const SpacecraftConfig& s) { return s; }
nlohmann::json to_key_json(const ManeuverConfig& m) { return m; }
// The default array keys as "roof" (and is left out of a key that has no array), as before other arrays existed.
nlohmann::json array_key(const ArrayConfig& a) {
  return is_default_array(a) ? nlohmann::json("roof") : nlohmann::json(a);
}
void add_array_key(nlohmann::json& key, const ArrayConfig& a) {
  if (!is_default_array(a)) key["array"] = array_key(a);
}
nlohmann::json to_key_json(const ControlConfig& c) { return c; }
nlohmann::json to_key_json(const OptimalOptions& o) { return o; }

}  // namespace atlas
}  // namespace cmgatlas
