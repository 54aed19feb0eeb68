#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/map_output.h"
#include "app/options.h"
#include "cmg/input_error.h"

namespace cmgatlas::app {
namespace {

struct Shard {
  std::filesystem::path dir;
  nlohmann::json summary;
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

Shard read_shard(const std::filesystem::path& dir) {
  Shard s;
  s.dir = dir;
  std::ifstream js(dir / "summary.json");
  if (!js) throw InputError("merge: " + dir.string() + " has no summary.json (is it a `cmgatlas map --out` folder?)");
  try {
    js >> s.summary;
  } catch (const std::exception& e) {
    throw InputError("merge: " + (dir / "summary.json").string() + ": " + e.what());
  }
  std::ifstream csv(dir / "map.csv");
  if (!csv) throw InputError("merge: " + dir.string() + " has no map.csv");
  std::string line;
  std::getline(csv, line);
  s.header = split_csv_line(line);
  while (std::getline(csv, line)) {
    s.rows.push_back(split_csv_line(line));
    if (s.rows.back().size() != s.header.size())
      throw InputError("merge: " + (dir / "map.csv").string() + ": row " + std::to_string(s.rows.size() + 1) +
                       " has the wrong number of fields");
  }
  return s;
}

double as_double(const std::string& v) { return v.empty() ? 0.0 : std::stod(v); }

// The radians whose conversion to degrees, as the map writer does it, gives back exactly `deg`, so that a merged map
// prints the same digits as the unsharded one.
double rad_from_deg(double deg) {
  constexpr double k = 180.0 / 3.141592653589793;
  double r = deg / k;
  for (int i = 0; i < 8 && r * k != deg; ++i) r = std::nextafter(r, r * k < deg ? INFINITY : -INFINITY);
  return r;
}

EnvelopeType parse_envelope_type(const std::string& t) {
  return t == "2H-x" ? EnvelopeType::k2Hx : t == "2H-y" ? EnvelopeType::k2Hy : EnvelopeType::k4H;
}

OptimalStatus parse_optimal_status(const std::string& t) {
  return t == "ok" ? OptimalStatus::kOk : t == "unverified" ? OptimalStatus::kUnverified : OptimalStatus::kFailed;
}

}  // namespace

int merge_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas merge", "Join the outputs of `cmgatlas map --shard K/N` into one map");
  options.add_options()
      ("out", "output folder", cxxopts::value<std::string>())
      ("shards", "shard folders", cxxopts::value<std::vector<std::string>>())
      ("json", "print the summary as JSON")
      ("h,help", "this help");
  options.parse_positional({"shards"});
  const auto r = parse_options(options, "cmgatlas merge", args);
  if (r.count("help")) return out << options.help(), 0;
  if (!r.count("out")) throw InputError("--out: required");
  if (!r.count("shards")) throw InputError("merge: name the shard folders");
  std::vector<Shard> shards;
  for (const std::string& d : r["shards"].as<std::vector<std::string>>()) shards.push_back(read_shard(d));

  const nlohmann::json& first = shards[0].summary;
  const int count = std::stoi(first["shard"].get<std::string>().substr(first["shard"].get<std::string>().find('/') + 1));
  std::set<int> seen;
  for (const Shard& s : shards) {
    for (const char* k : {"grid", "mode", "angles_deg"})
      if (s.summary[k] != first[k]) throw InputError("merge: " + s.dir.string() + ": " + k + " differs from the first shard's");
    auto settings = [](const nlohmann::json& summary) {  // what the results depend on (not the job count)
      nlohmann::json o = summary.value("optimal", nlohmann::json());
      if (o.is_object()) o.erase("jobs");
      return o;
    };
    if (settings(s.summary) != settings(first))
      throw InputError("merge: " + s.dir.string() + ": the optimal settings differ from the first shard's");
    if (s.header != shards[0].header) throw InputError("merge: " + s.dir.string() + ": map.csv columns differ");
    const std::string sh = s.summary["shard"];
    const int k = std::stoi(sh.substr(0, sh.find('/'))), n = std::stoi(sh.substr(sh.find('/') + 1));
    if (n != count) throw InputError("merge: " + s.dir.string() + " is shard " + sh + ", not of " + std::to_string(count));
    if (!seen.insert(k).second) throw InputError("merge: shard " + sh + " is given twice");
  }
  for (int k = 0; k < count; ++k)
    if (!seen.count(k)) throw InputError("merge: shard " + std::to_string(k) + "/" + std::to_string(count) + " is missing");

  ManeuverMap map;
  map.directions = make_direction_set(first["grid"].get<std::string>(), "grid");
  map.angles_deg = first["angles_deg"].get<std::vector<double>>();
  map.mode = parse_mode(first["mode"].get<std::string>(), "mode");
  map.threads = first["threads"].get<int>();
  const size_t n_dir = map.directions.directions.size();
  map.entries.resize(map.angles_deg.size() * n_dir);
  const bool with_optimal = first.contains("optimal");
  OptimalRun optimal;
  if (with_optimal) {
    const auto& o = first["optimal"];
    optimal.options.final_gimbals = parse_final_gimbals(o["final_gimbals"].get<std::string>(), "final_gimbals");
    optimal.options.path = parse_path(o["path"].get<std::string>(), "path");
    optimal.options.starts = o["starts"];
    optimal.options.segments = o["nodes"];
    optimal.jobs = o["jobs"];
    optimal.cells.resize(map.entries.size());
  }
  std::map<std::string, size_t> col;
  for (size_t i = 0; i < shards[0].header.size(); ++i) col[shards[0].header[i]] = i;
  std::vector<int> filled(map.entries.size(), 0);
  for (const Shard& s : shards) {
    for (const auto& f : s.rows) {
      const size_t d = std::stoul(f[col["direction_index"]]);
      const double angle = std::stod(f[col["angle_deg"]]);
      size_t a = 0;
      while (a < map.angles_deg.size() && map.angles_deg[a] != angle) ++a;
      if (a == map.angles_deg.size() || d >= n_dir) throw InputError("merge: " + s.dir.string() + ": a row is not on the grid");
      const size_t e = a * n_dir + d;
      ++filled[e];
      MapEntry& m = map.entries[e];
      ManeuverEstimate& est = m.estimate;
      est.status = f[col["status"]] == "ok" ? EstimateStatus::kOk : EstimateStatus::kInfeasible;
      est.axis = map.directions.directions[d];
      est.angle_rad = angle * 3.141592653589793 / 180.0;
      est.T_s = as_double(f[col["T_s"]]);
      est.T_gimbal_s = as_double(f[col["T_gimbal_s"]]);
      est.T_c_s = as_double(f[col["T_c_s"]]);
      est.omega_c_rad_s = as_double(f[col["omega_c_rad_s"]]);
      est.h_mag_Nms = as_double(f[col["h_mag_Nms"]]);
      est.h_env_Nms = as_double(f[col["h_env_Nms"]]);
      est.envelope_type = parse_envelope_type(f[col["envelope_type"]]);
      for (int i = 0; i < 4; ++i) est.theta_c_rad[i] = as_double(f[col["theta_c" + std::to_string(i + 1) + "_rad"]]);
      est.gimbal_travel_rad = as_double(f[col["gimbal_travel_rad"]]);
      if (!f[col["T_paper_mode_s"]].empty()) est.T_paper_mode_s = std::stod(f[col["T_paper_mode_s"]]);
      est.evaluations = std::stoi(f[col["evaluations"]]);
      m.wall_time_s = std::stod(f[col["wall_time_s"]]);
      if (!f[col["final_attitude_error_deg"]].empty())
        m.final_attitude_error_rad = rad_from_deg(std::stod(f[col["final_attitude_error_deg"]]));
      if (with_optimal && f[col["optimal_status"]] != "not_computed") {
        OptimalCell c;
        c.status = parse_optimal_status(f[col["optimal_status"]]);
        c.solver_status = f[col["optimal_solver_status"]];
        c.T_s = as_double(f[col["optimal_T_s"]]);
        c.ratio = as_double(f[col["optimal_ratio"]]);
        c.T_approx_s = est.T_s;
        c.iterations = std::stoi(f[col["optimal_iterations"]]);
        c.starts = std::stoi(f[col["optimal_starts"]]);
        c.best_start = std::stoi(f[col["optimal_best_start"]]);
        c.final_attitude_error_rad = rad_from_deg(as_double(f[col["optimal_final_attitude_error_deg"]]));
        c.max_bound_violation = as_double(f[col["optimal_max_bound_violation"]]);
        c.max_defect = as_double(f[col["optimal_max_defect"]]);
        c.final_momentum_Nms = as_double(f[col["optimal_final_momentum_Nms"]]);
        c.wall_time_s = as_double(f[col["optimal_wall_time_s"]]);
        optimal.cells[e] = c;
      }
    }
  }
  for (size_t e = 0; e < filled.size(); ++e)
    if (filled[e] != 1)
      throw InputError("merge: direction " + std::to_string(e % n_dir) + " at " + std::to_string(map.angles_deg[e / n_dir]) +
                       " deg appears " + std::to_string(filled[e]) + " times over the shards");
  for (size_t a = 0; a < map.angles_deg.size(); ++a) {
    map.statistics.push_back(angle_statistics(map, a));
    double wall = 0.0;  // the shards' elapsed times, added
    for (const Shard& s : shards) wall += s.summary["angles"][a]["wall_time_s"].get<double>();
    map.statistics.back().wall_time_s = wall;
  }
  const OptimalRun* opt_run = with_optimal ? &optimal : nullptr;
  const std::filesystem::path dir = r["out"].as<std::string>();
  std::filesystem::create_directories(dir);
  write_file_atomically((dir / "map.csv").string(), map_csv(map, opt_run));
  const nlohmann::json summary = map_summary_json(map, opt_run);
  write_file_atomically((dir / "summary.json").string(), summary.dump(2) + "\n");
  if (r.count("json")) out << summary.dump(2) << "\n";
  else {
    print_map_table(map, opt_run, out);
    out << "merged " << shards.size() << " shards into " << dir.string() << "\n";
  }
  return 0;
}

}  // namespace cmgatlas::app
