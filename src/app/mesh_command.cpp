#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/timemap_source.h"
#include "cmg/envelope.h"
#include "cmg/input_error.h"
#include "maneuver/maneuver_map.h"
#include "mesh/mesh_cgal.h"
#include "mesh/mesh_export.h"
#include "mesh/surface_meshes.h"

namespace cmgatlas::app {

int mesh_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas mesh",
                           "Meshes (CGAL) and their export (assimp): envelope, singular surfaces, time maps");
  options.add_options()("what", "envelope | singular | timemap | all", cxxopts::value<std::string>())(
      "map", "folder of a `cmgatlas map` run (default for timemap: compute the config's map)",
      cxxopts::value<std::string>())("resolution", "level L: icosphere L for the envelope, 2^L cells per singular part",
                                     cxxopts::value<int>()->default_value("5"))(
      "format", "formats: glb,obj,stl,ply", cxxopts::value<std::string>()->default_value("glb,obj,stl,ply"))(
      "colormap", "colour map for time maps: viridis | gray", cxxopts::value<std::string>()->default_value("viridis"))(
      "out", "output folder", cxxopts::value<std::string>()->default_value("out/mesh"))(
      "config", "scenario TOML (default: built-in Table 2)", cxxopts::value<std::string>())(
      "json", "print the checks as JSON")("quiet", "no progress output")("h,help", "this help");
  options.parse_positional({"what"});
  const auto r = parse_options(options, "cmgatlas mesh", args);
  if (r.count("help")) return out << options.help(), 0;
  if (!r.count("what")) throw InputError("cmgatlas mesh: expected envelope, singular, timemap or all");
  const std::string what = r["what"].as<std::string>();
  if (what != "envelope" && what != "singular" && what != "timemap" && what != "all")
    throw InputError("cmgatlas mesh " + what + ": unknown; expected envelope, singular, timemap or all");
  const int level = r["resolution"].as<int>();
  if (level < 1 || level > 7) throw InputError("--resolution = " + std::to_string(level) + ": must be in [1, 7]");
  std::vector<std::string> formats;
  {
    std::istringstream is(r["format"].as<std::string>());
    for (std::string f; std::getline(is, f, ',');) {
      const auto known = mesh_formats();
      if (std::find(known.begin(), known.end(), f) == known.end())
        throw InputError("--format = " + r["format"].as<std::string>() + ": \"" + f +
                         "\" is not one of glb, obj, stl, ply");
      formats.push_back(f);
    }
  }
  const Colormap cmap = Colormap::by_name(r["colormap"].as<std::string>());
  const Scenario s = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt);
  const double hw = s.spacecraft.hw_Nms;
  const bool want_env = what == "envelope" || what == "all", want_sing = what == "singular" || what == "all",
             want_time = what == "timemap" || what == "all";
  std::vector<TimemapSlice> slices;
  if (want_time) {
    if (r.count("map")) {
      slices = read_timemap_slices(r["map"].as<std::string>());
    } else {
      slices = compute_timemap_slices(s);
    }
  }
  for (const TimemapSlice& sl : slices)  // before anything is written
    if (sl.approx.directions.size() < 4)
      throw InputError("--map: the approximate map at " + shortest(sl.angle_deg) +
                       " deg has fewer than 4 successful directions");
  const std::filesystem::path dir = r["out"].as<std::string>();
  std::filesystem::create_directories(dir);
  const auto t0 = std::chrono::steady_clock::now();

  nlohmann::json meshes = nlohmann::json::array();
  auto files_json = [](const std::vector<ExportedFile>& files) {
    nlohmann::json j = nlohmann::json::array();
    for (const ExportedFile& f : files)
      j.push_back({{"path", f.path}, {"format", f.format}, {"round_trip_ok", f.round_trip_ok}, {"message", f.message}});
    return j;
  };
  auto record = [&](const MeshData& m, const MeshChecks& c, const std::vector<ExportedFile>& files,
                    std::optional<double> vol_err, std::optional<double> radial_err) {
    meshes.push_back(
        {{"name", m.name},
         {"kind", m.kind},
         {"is_external", m.kind == "singular" ? nlohmann::json(m.is_external) : nlohmann::json(nullptr)},
         {"vertices", m.positions.size()},
         {"faces", m.faces.size()},
         {"is_closed", c.is_closed},
         {"is_manifold", c.is_manifold},
         {"is_outward", c.is_outward ? nlohmann::json(*c.is_outward) : nlohmann::json(nullptr)},
         {"self_intersects", c.self_intersects ? nlohmann::json(*c.self_intersects) : nlohmann::json(nullptr)},
         {"area", c.area},
         {"volume", opt(c.volume)},
         {"volume_rel_error", opt(vol_err)},
         {"max_radial_rel_error", opt(radial_err)},
         {"files", files_json(files)}});
  };
  bool all_ok = true;
  std::string first_bad;
  auto note_files = [&](const std::vector<ExportedFile>& files) {
    for (const ExportedFile& f : files) {
      if (!f.round_trip_ok && first_bad.empty()) first_bad = f.path + ": " + f.message;
      all_ok = all_ok && f.round_trip_ok;
    }
  };

  if (want_env) {
    const MeshData m = envelope_mesh(hw, level);
    const MeshChecks c = check_mesh(m, true);
    const auto files = export_meshes({m}, (dir / "envelope").string(), formats);
    note_files(files);
    const double vol_err = c.volume ? *c.volume / momentum_set_volume(hw) - 1.0 : 0.0;
    record(m, c, files, vol_err, envelope_max_radial_rel_error(m, hw));
    all_ok = all_ok && c.is_closed && c.is_outward.value_or(false) && !c.self_intersects.value_or(true);
  }
  if (want_sing) {
    const std::vector<MeshData> parts = singular_meshes(hw, 1 << level);
    const auto files = export_meshes(parts, (dir / "singular").string(), formats);
    note_files(files);
    for (const MeshData& m : parts) record(m, check_mesh(m, false), files, std::nullopt, std::nullopt);
  }
  for (const TimemapSlice& sl : slices) {
    std::ostringstream angle;
    angle << sl.angle_deg << "deg";
    // Approximate and optimal maps of one angle share one colour range, so that a figure can set them side by side.
    const ColorRange T_range = timemap_range(sl, "approx"), ratio_range = timemap_range(sl, "ratio");
    struct Item {
      const TimemapSeries* series;
      const char* kind;
      const char* scalar;
      ColorRange range;
    };
    const Item items[] = {{&sl.approx, "approx", "T_s", T_range},
                          {&sl.optimal, "optimal", "T_s", T_range},
                          {&sl.ratio, "ratio", "ratio", ratio_range}};
    for (const Item& it : items) {
      const TimemapSeries& ser = *it.series;
      if (ser.values.empty() && std::string(it.kind) != "approx") continue;
      // Too few verified optimal solutions at this angle for a surface: no optimal or ratio mesh (the approximate
      // map was checked before anything was written).
      if (ser.directions.size() < 4) continue;
      const std::string name = "timemap_" + std::string(it.kind) + "_" + angle.str();
      const MeshData m = timemap_mesh(name, ser.directions, ser.values, unit_sphere_triangulation(ser.directions), cmap,
                                      it.range, it.scalar);
      const MeshChecks c = check_mesh(m, true);
      const auto files = export_meshes({m}, (dir / name).string(), formats);
      note_files(files);
      record(m, c, files, std::nullopt, std::nullopt);
      meshes.back()["color_range"] = {it.range.lo, it.range.hi};
      if (!ser.latitude_deg.empty())
        write_file_atomically((dir / (name + "_latlong.csv")).string(), latlong_grid_csv(ser));
    }
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const nlohmann::json j = {{"meshes", meshes}, {"wall_time_s", wall}, {"resolution", level}, {"out", dir.string()}};
  write_file_atomically((dir / "meshes.json").string(), j.dump(2) + "\n");
  if (r.count("json")) {
    out << j.dump(2) << "\n";
  } else {
    out << std::fixed << std::setprecision(6);
    for (const auto& m : meshes) {
      out << m["name"].get<std::string>() << " (" << m["kind"].get<std::string>() << "): " << m["vertices"]
          << " vertices, " << m["faces"] << " faces, closed " << m["is_closed"] << ", outward " << m["is_outward"]
          << ", self-intersects " << m["self_intersects"] << ", area " << m["area"].get<double>();
      if (!m["volume"].is_null()) out << ", volume " << m["volume"].get<double>();
      if (!m["volume_rel_error"].is_null())
        out << " (" << 100 * m["volume_rel_error"].get<double>() << "% vs 32 pi hw^3)";
      if (!m["max_radial_rel_error"].is_null())
        out << ", max radial error " << 100 * m["max_radial_rel_error"].get<double>() << "%";
      out << "\n";
    }
    out << "wrote " << formats.size() << " formats to " << dir.string() << " in " << std::setprecision(2) << wall
        << " s\n";
  }
  return all_ok ? 0 : failure_status("mesh: a file does not read back as written: " + first_bad);
}

}  // namespace cmgatlas::app
