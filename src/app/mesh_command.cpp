#include <iomanip>
#include <optional>
#include <string>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/stages.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

void print_meshes(const nlohmann::json& j, std::ostream& out) {
  out << std::fixed << std::setprecision(6);
  for (const auto& m : j["meshes"]) {
    out << m["name"].get<std::string>() << " (" << m["kind"].get<std::string>() << "): " << m["vertices"]
        << " vertices, " << m["faces"] << " faces, closed " << m["is_closed"] << ", outward " << m["is_outward"]
        << ", self-intersects " << m["self_intersects"] << ", area " << m["area"].get<double>();
    if (!m["volume"].is_null()) out << ", volume " << m["volume"].get<double>();
    if (!m["volume_rel_error"].is_null())
      out << " (" << 100 * m["volume_rel_error"].get<double>() << "% vs 32\u03c0 h_w\u00b3)";
    if (!m["max_radial_rel_error"].is_null())
      out << ", max radial error " << 100 * m["max_radial_rel_error"].get<double>() << "%";
    if (m.contains("elliptic_vertices"))
      out << ", " << m["elliptic_vertices"] << " elliptic and " << m["hyperbolic_vertices"] << " hyperbolic vertices";
    out << "\n";
  }
  if (j.contains("collapsed_sign_sets") && j["collapsed_sign_sets"] > 0)
    out << count_text(j["collapsed_sign_sets"].get<long long>(), "surface")
        << " left out: their sign sets collapse to a circle or a point (gimbal axes in common)\n";
}

cxxopts::Options mesh_options() {
  cxxopts::Options options("cmgatlas mesh",
                           "Meshes (CGAL) and their export (assimp): envelope, singular surfaces, time maps");
  options.add_options()("what", "envelope | singular | timemap | all", cxxopts::value<std::string>())(
      "map", "folder of a `cmgatlas map` run (default for timemap: compute the config's map)",
      cxxopts::value<std::string>())(
      "resolution", "level L: icosphere L for the envelope and an array's singular surfaces, 2^L cells per roof part",
      cxxopts::value<int>()->default_value("5"))("format", "formats: glb,obj,stl,ply,vtp",
                                                 cxxopts::value<std::string>()->default_value("glb,obj,stl,ply,vtp"))(
      "colormap", "colour map for time maps: viridis | gray", cxxopts::value<std::string>()->default_value("viridis"))(
      "out", "output folder", cxxopts::value<std::string>()->default_value("out/mesh"))(
      "config", "scenario TOML (default: built-in Table 2)", cxxopts::value<std::string>())(
      "json", "print the checks as JSON")("quiet", "no progress output")("h,help", "this help");
  options.parse_positional({"what"});
  return options;
}

atlas::MeshFolderRequest mesh_request(const cxxopts::ParseResult& r) {
  if (!r.count("what")) throw InputError("cmgatlas mesh: expected envelope, singular, timemap or all");
  const std::string what = r["what"].as<std::string>();
  if (what != "envelope" && what != "singular" && what != "timemap" && what != "all")
    throw InputError("cmgatlas mesh " + what + ": unknown; expected envelope, singular, timemap or all");
  atlas::MeshFolderRequest q;
  q.level = r["resolution"].as<int>();
  q.formats = split(r["format"].as<std::string>(), ',');
  q.colormap = r["colormap"].as<std::string>();
  q.scenario = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt, "table2");
  q.envelope = what == "envelope" || what == "all";
  q.singular = what == "singular" || what == "all";
  q.timemaps = what == "timemap" || what == "all";
  if (r.count("map")) q.map_dir = r["map"].as<std::string>();
  q.dir = r["out"].as<std::string>();
  return q;
}

}  // namespace

int mesh_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = mesh_options();
  const auto r = parse_options(options, "cmgatlas mesh", args);
  if (r.count("help")) return out << options.help(), 0;
  atlas::MeshFolderRequest q = mesh_request(r);
  ProgressBars bars(false);  // the config's map: a second or more for another array than the roof
  q.progress = bars.callback();
  // The library's names of the request's quantities, as flags; "map =" alone: a `map: ...` message is of any map.
  const atlas::MeshFolder f = with_flags({{"level", "--resolution"},
                                          {"formats", "--format"},
                                          {"colormap", "--colormap"},
                                          {"timemaps", "--map"},
                                          {"map =", "--map ="},
                                          {"out", "--out"}},
                                         [&] { return atlas::write_mesh_folder(q); });
  bars.finish();
  if (r.count("json")) {
    out << f.json.dump(2) << "\n";
  } else {
    print_meshes(f.json, out);
    out << "wrote " << count_text(static_cast<long long>(q.formats.size()), "format") << " to " << q.dir.string()
        << " in " << std::setprecision(2) << f.set.wall_time_s << " s\n";
  }
  return f.set.all_read_back ? 0 : failure_status("mesh: a file does not read back as written: " + f.set.first_bad);
}

}  // namespace cmgatlas::app
