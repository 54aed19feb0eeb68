#include <chrono>
#include <filesystem>
#include <iomanip>
#include <numbers>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/timemap_source.h"
#include "cmg/input_error.h"
#include "mesh/mesh_cgal.h"
#include "mesh/surface_meshes.h"
#include "render/figure.h"

namespace cmgatlas::app {

int render_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options("cmgatlas render", "Offscreen figures of the envelope, the singular surfaces and time maps");
  options.add_options()
      ("what", "envelope | singular | timemap", cxxopts::value<std::string>())
      ("map", "folder of a `cmgatlas map` run (timemap; default: compute the config's map)", cxxopts::value<std::string>())
      ("angle-deg", "timemap: which angle of the map (default: its first)", cxxopts::value<double>())
      ("kind", "timemap: approx | optimal | ratio", cxxopts::value<std::string>()->default_value("approx"))
      ("view", "iso, +x, -x, +y, -y, +z, -z or AZ,EL", cxxopts::value<std::string>()->default_value("iso"))
      ("perspective", "perspective projection (default: orthographic)")
      ("size", "WIDTHxHEIGHT in pixels", cxxopts::value<std::string>()->default_value("1600x1200"))
      ("dpi", "print resolution written to the PNG", cxxopts::value<double>()->default_value("300"))
      ("resolution", "mesh level (envelope icosphere level; 2^L cells per singular part)", cxxopts::value<int>()->default_value("5"))
      ("colormap", "viridis | gray", cxxopts::value<std::string>()->default_value("viridis"))
      ("title", "figure title (default: one that says what it shows)", cxxopts::value<std::string>())
      ("caption", "caption under the figure", cxxopts::value<std::string>()->default_value(""))
      ("out", "PNG file", cxxopts::value<std::string>())
      ("config", "scenario TOML (default: built-in Table 2)", cxxopts::value<std::string>())
      ("json", "print what was written as JSON")
      ("h,help", "this help");
  options.parse_positional({"what"});
  const auto r = parse_options(options, "cmgatlas render", args);
  if (r.count("help")) return out << options.help(), 0;
  if (!r.count("what")) throw InputError("cmgatlas render: expected envelope, singular or timemap");
  const std::string what = r["what"].as<std::string>();
  if (what != "envelope" && what != "singular" && what != "timemap")
    throw InputError("cmgatlas render " + what + ": unknown; expected envelope, singular or timemap");
  render::FigureSpec spec;
  {
    const std::string size = r["size"].as<std::string>();
    const auto x = size.find('x');
    try {
      if (x == std::string::npos) throw std::invalid_argument(size);
      spec.width_px = std::stoi(size.substr(0, x));
      spec.height_px = std::stoi(size.substr(x + 1));
    } catch (const std::logic_error&) {
      throw InputError("--size = " + size + ": expected WIDTHxHEIGHT, e.g. 1600x1200");
    }
    if (spec.width_px < 16 || spec.height_px < 16 || spec.width_px > 8192 || spec.height_px > 8192)
      throw InputError("--size = " + size + ": each side must be in [16, 8192]");
  }
  spec.dpi = r["dpi"].as<double>();
  if (!(spec.dpi >= 10 && spec.dpi <= 2400)) throw InputError("--dpi: must be in [10, 2400]");
  spec.view = r["view"].as<std::string>();
  spec.perspective = r.count("perspective") > 0;
  render::make_camera(spec.view, Eigen::Vector3d::Zero(), 1.0, 10, 10);  // validates the view name
  const int level = r["resolution"].as<int>();
  if (level < 1 || level > 7) throw InputError("--resolution = " + std::to_string(level) + ": must be in [1, 7]");
  const Colormap cmap = Colormap::by_name(r["colormap"].as<std::string>());
  const std::string kind = r["kind"].as<std::string>();
  if (kind != "approx" && kind != "optimal" && kind != "ratio") throw InputError("--kind = " + kind + ": must be approx, optimal or ratio");
  const Scenario s = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt);
  const double hw = s.spacecraft.hw_Nms;

  std::vector<MeshData> meshes;
  std::string title;
  if (what == "envelope" || what == "singular") {
    spec.position_scale = 1.0 / hw;
    spec.axis_labels = {"hx/hw", "hy/hw", "hz/hw"};
    // The external singular parts are the envelope itself: drawn semi-transparent, they show the internal ones.
    if (what == "singular") meshes = singular_meshes(hw, 1 << level);
    else meshes.push_back(envelope_mesh(hw, level));
    for (const MeshData& m : meshes) spec.layers.push_back({&m, what == "singular" && m.is_external ? 0.28f : 1.0f});
    title = what == "envelope" ? "Momentum envelope of the roof array (Table 1)"
                               : "Singular surfaces (Fig. 2): external (the envelope) blue, internal orange";
  } else {
    const std::vector<TimemapSlice> slices = r.count("map") ? read_timemap_slices(r["map"].as<std::string>())
                                                            : compute_timemap_slices(s);
    const TimemapSlice* sl = &select_slice(slices, r.count("angle-deg") ? std::optional(r["angle-deg"].as<double>()) : std::nullopt);
    const TimemapSeries& ser = kind == "approx" ? sl->approx : kind == "optimal" ? sl->optimal : sl->ratio;
    if (ser.directions.size() < 4) throw InputError("--kind = " + kind + ": the map has no " + kind + " values at this angle");
    ColorRange range = timemap_range(*sl, kind);
    meshes.push_back(timemap_mesh("timemap", ser.directions, ser.values, unit_sphere_triangulation(ser.directions), cmap,
                                  range, kind == "ratio" ? "ratio" : "T_s"));
    spec.layers.push_back({&meshes[0], 1.0f});
    spec.colorbar = render::ColorbarSpec{cmap, range, kind == "ratio" ? "T_opt / T_approx" : "T [s]"};
    spec.axis_labels = {"x", "y", "z"};
    title = std::string(kind == "approx" ? "Approximate" : kind == "optimal" ? "Optimal" : "Optimal / approximate") +
            (kind == "ratio" ? " time" : " minimum time") + " over rotation axes, phi_f = " + shortest(sl->angle_deg) + " deg";
  }
  spec.title = r.count("title") ? r["title"].as<std::string>() : title;
  spec.caption = r["caption"].as<std::string>();
  const std::string path = r.count("out") ? r["out"].as<std::string>() : "out/render/" + what + ".png";
  const auto t0 = std::chrono::steady_clock::now();
  render::FigureRenderer renderer;  // fails here, before anything is written, when OSMesa is missing
  if (std::filesystem::path(path).has_parent_path()) std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  const render::Image img = renderer.render(spec);
  render::write_png(path, img, spec.dpi);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  size_t faces = 0;
  for (const auto& m : meshes) faces += m.faces.size();
  const nlohmann::json j = {{"path", path}, {"width_px", spec.width_px}, {"height_px", spec.height_px}, {"dpi", spec.dpi},
                            {"view", spec.view}, {"triangles", faces}, {"wall_time_s", wall},
                            {"gl_renderer", renderer.gl_renderer()}};
  if (r.count("json")) out << j.dump(2) << "\n";
  else
    out << "wrote " << path << " (" << spec.width_px << "x" << spec.height_px << " px, " << spec.dpi << " dpi, " << faces
        << " triangles) in " << std::setprecision(3) << wall << " s with " << renderer.gl_renderer() << "\n";
  return 0;
}

}  // namespace cmgatlas::app
