#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <tuple>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/map_output.h"
#include "atlas/map_table.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

struct Shard {
  std::filesystem::path dir;
  nlohmann::json summary;
  int index = 0, count = 1;
  MapTable table;
};

nlohmann::json read_summary(const std::filesystem::path& dir) {
  const std::filesystem::path p = dir / "summary.json";
  std::ifstream js(p);
  if (!js) throw InputError(dir.string() + ": no summary.json (is it a `cmgatlas map --out` folder?)");
  nlohmann::json j = nlohmann::json::parse(js, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw InputError(p.string() + ": not a JSON object");
  if (!j.contains("provenance") || !j["provenance"].is_object() || !j.contains("provenance_hash"))
    throw InputError(p.string() + ": provenance: missing (written by an older cmgatlas; compute the shard again)");
  if (j["provenance_hash"] != provenance_hash(j["provenance"]))
    throw InputError(p.string() + ": provenance_hash does not match its provenance (the file was edited)");
  const nlohmann::json& pv = j["provenance"];
  if (!pv.value("grid", nlohmann::json()).is_string() || !pv.value("mode", nlohmann::json()).is_string() ||
      !pv.value("angles_deg", nlohmann::json()).is_array() || !pv.value("spacecraft", nlohmann::json()).is_object())
    throw InputError(p.string() + ": provenance: needs grid, mode, angles_deg and spacecraft");
  for (const auto& a : pv["angles_deg"])
    if (!a.is_number()) throw InputError(p.string() + ": provenance.angles_deg: " + a.dump() + " is not a number");
  if (!j.value("angles", nlohmann::json()).is_array() || j["angles"].size() != pv["angles_deg"].size())
    throw InputError(p.string() + ": angles: one entry per angle expected");
  for (const auto& a : j["angles"])
    if (!a.is_object() || !a.value("wall_time_s", nlohmann::json()).is_number())
      throw InputError(p.string() + ": angles[].wall_time_s: a number expected");
  return j;
}

Shard read_shard(const std::filesystem::path& dir) {
  Shard s;
  s.dir = dir;
  s.summary = read_summary(dir);
  const nlohmann::json shard = s.summary.value("shard", nlohmann::json());
  std::tie(s.index, s.count) = parse_shard(shard.is_string() ? shard.get<std::string>() : shard.dump(),
                                           (dir / "summary.json").string() + ": shard");
  s.table = read_map_table(dir.string(), "merge", true);
  return s;
}

// The provenance entries that differ, as "key: this vs first" (recursively flattened).
std::string provenance_differences(const nlohmann::json& a, const nlohmann::json& b) {
  std::string out;
  const nlohmann::json fa = a.flatten(), fb = b.flatten();
  for (const auto& [k, v] : fa.items())
    if (!fb.contains(k) || fb[k] != v)
      out += (out.empty() ? "" : "; ") + k.substr(1) + " = " + v.dump() + " here, " +
             (fb.contains(k) ? fb[k].dump() : "absent") + " in the first";
  for (const auto& [k, v] : fb.items())
    if (!fa.contains(k)) out += (out.empty() ? "" : "; ") + k.substr(1) + " absent here, " + v.dump() + " in the first";
  return out;
}

void check_shards(const std::vector<Shard>& shards) {
  const Shard& first = shards[0];
  std::set<int> seen;
  for (const Shard& s : shards) {
    if (s.summary["provenance_hash"] != first.summary["provenance_hash"])
      throw InputError("merge: " + s.dir.string() + " was computed for another scenario or grid than " +
                       first.dir.string() + ": " +
                       provenance_differences(s.summary["provenance"], first.summary["provenance"]));
    if (s.count != first.count)
      throw InputError("merge: " + s.dir.string() + " is shard " + std::to_string(s.index) + "/" +
                       std::to_string(s.count) + ", not of " + std::to_string(first.count));
    if (!seen.insert(s.index).second)
      throw InputError("merge: shard " + std::to_string(s.index) + "/" + std::to_string(s.count) + " is given twice (" +
                       s.dir.string() + ")");
    if (s.table.has_optimal_columns != first.summary["provenance"]["optimal"].is_object())
      throw InputError("merge: " + (s.dir / "map.csv").string() + ": the optimal columns do not match summary.json");
  }
  for (int k = 0; k < first.count; ++k)
    if (!seen.count(k))
      throw InputError("merge: shard " + std::to_string(k) + "/" + std::to_string(first.count) + " is missing");
}

ManeuverMap empty_map(const nlohmann::json& provenance, const nlohmann::json& summary) {
  ManeuverMap map;
  map.directions = make_direction_set(provenance["grid"].get<std::string>(), "provenance.grid");
  map.angles_deg = provenance["angles_deg"].get<std::vector<double>>();
  map.mode = parse_mode(provenance["mode"].get<std::string>(), "provenance.mode");
  map.threads = summary.value("threads", nlohmann::json(1)).is_number_integer() ? summary["threads"].get<int>() : 1;
  map.entries.resize(map.angles_deg.size() * map.directions.directions.size());
  return map;
}

OptimalRun optimal_run(const nlohmann::json& o, const nlohmann::json& summary, size_t entries) {
  OptimalRun run;
  auto integer = [&](const char* k) {
    if (!o.value(k, nlohmann::json()).is_number_integer())
      throw InputError("provenance.optimal." + std::string(k) + ": an integer expected");
    return o[k].get<int>();
  };
  run.options.final_gimbals =
      parse_final_gimbals(o.value("final_gimbals", std::string()), "provenance.optimal.final_gimbals");
  run.options.path = parse_path(o.value("path", std::string()), "provenance.optimal.path");
  run.options.starts = integer("starts");
  run.options.segments = integer("nodes");
  const nlohmann::json jobs = summary.value("optimal", nlohmann::json::object()).value("jobs", nlohmann::json(1));
  run.jobs = jobs.is_number_integer() ? jobs.get<int>() : 1;
  run.cells.resize(entries);
  return run;
}

// Puts every shard row into its entry; each entry must come exactly once, on the grid.
void fill_entries(const std::vector<Shard>& shards, ManeuverMap& map, OptimalRun* optimal) {
  const size_t n_dir = map.directions.directions.size();
  std::vector<int> filled(map.entries.size(), 0);
  const std::vector<int> chain_of = map_chain_of_directions(map.directions.directions);  // shards hold whole chains
  for (const Shard& s : shards) {
    for (const MapTableRow& row : s.table.rows) {
      const std::string where = s.table.source + ":" + std::to_string(row.line);
      size_t a = 0;
      while (a < map.angles_deg.size() && map.angles_deg[a] != row.angle_deg) ++a;
      if (a == map.angles_deg.size())
        throw InputError(where + ": angle_deg = " + shortest(row.angle_deg) + ": not an angle of the map");
      if (row.direction_index >= n_dir || map.directions.directions[row.direction_index] != row.axis ||
          chain_of[row.direction_index] % s.count != s.index)
        throw InputError(where + ": direction " + std::to_string(row.direction_index) +
                         " is not on this shard's part of " + map.directions.spec);
      if (optimal && (row.optimal.has_value() ? s.table.final_gimbals != optimal->options.final_gimbals ||
                                                    s.table.path != optimal->options.path
                                              : false))
        throw InputError(where + ": the optimal formulation differs from summary.json's");
      const size_t e = a * n_dir + row.direction_index;
      if (++filled[e] > 1)
        throw InputError(where + ": direction " + std::to_string(row.direction_index) + " at " +
                         shortest(row.angle_deg) + " deg appears twice over the shards");
      map.entries[e] = row.entry;
      if (optimal && row.optimal) {
        optimal->cells[e] = *row.optimal;
        optimal->cells[e]->T_approx_s = row.entry.estimate.T_s;
      }
    }
  }
  for (size_t e = 0; e < filled.size(); ++e)
    if (filled[e] == 0)
      throw InputError("merge: direction " + std::to_string(e % n_dir) + " at " + shortest(map.angles_deg[e / n_dir]) +
                       " deg is in no shard (a shard's map.csv is incomplete)");
}

}  // namespace

int merge_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas merge", "Join the outputs of `cmgatlas map --shard K/N` into one map");
  options.add_options()("out", "output folder", cxxopts::value<std::string>())(
      "shards", "shard folders", cxxopts::value<std::vector<std::string>>())("json", "print the summary as JSON")(
      "h,help", "this help");
  options.parse_positional({"shards"});
  const auto r = parse_options(options, "cmgatlas merge", args);
  if (r.count("help")) return out << options.help(), 0;
  if (!r.count("out")) throw InputError("--out: required");
  if (!r.count("shards")) throw InputError("merge: name the shard folders");
  std::vector<Shard> shards;
  for (const std::string& d : r["shards"].as<std::vector<std::string>>()) shards.push_back(read_shard(d));
  check_shards(shards);
  const nlohmann::json& provenance = shards[0].summary["provenance"];
  ManeuverMap map = empty_map(provenance, shards[0].summary);
  const bool with_optimal = provenance["optimal"].is_object();
  OptimalRun optimal =
      with_optimal ? optimal_run(provenance["optimal"], shards[0].summary, map.entries.size()) : OptimalRun{};
  fill_entries(shards, map, with_optimal ? &optimal : nullptr);
  for (size_t a = 0; a < map.angles_deg.size(); ++a) {
    map.statistics.push_back(angle_statistics(map, a));
    double wall = 0.0;  // the shards' elapsed times, added
    for (const Shard& s : shards) wall += s.summary["angles"][a]["wall_time_s"].get<double>();
    map.statistics.back().wall_time_s = wall;
  }
  const OptimalRun* opt_run = with_optimal ? &optimal : nullptr;
  const std::filesystem::path dir = r["out"].as<std::string>();
  std::filesystem::create_directories(dir);
  nlohmann::json summary = map_summary_json(map, opt_run);
  summary["provenance"] = provenance;
  summary["provenance_hash"] = shards[0].summary["provenance_hash"];
  write_file_atomically((dir / "map.csv").string(), map_csv(map, opt_run));
  write_file_atomically((dir / "summary.json").string(), summary.dump(2) + "\n");
  if (r.count("json"))
    out << summary.dump(2) << "\n";
  else {
    print_map_table(map, opt_run, out);
    out << "merged " << shards.size() << " shards into " << dir.string() << "\n";
  }
  return 0;
}

}  // namespace cmgatlas::app
