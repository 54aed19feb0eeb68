#include <chrono>
#include <filesystem>
#include <iomanip>
#include <numbers>
#include <tuple>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/maps.h"
#include "atlas/stages.h"
#include "errors/input_error.h"
#include "mesh/mesh_cgal.h"
#include "mesh/surface_meshes.h"
#include "render/figure.h"

namespace cmgatlas::app {
namespace {

// "WIDTHxHEIGHT" in pixels, each side in [16, 8192].
std::pair<int, int> parse_size(const std::string& size) {
  const auto x = size.find('x');
  int w = 0, h = 0;
  try {
    if (x == std::string::npos) throw std::invalid_argument(size);
    w = std::stoi(size.substr(0, x));
    h = std::stoi(size.substr(x + 1));
  } catch (const std::logic_error&) {
    throw InputError("--size = " + size + ": expected WIDTHxHEIGHT, e.g. 1600x1200");
  }
  if (w < 16 || h < 16 || w > 8192 || h > 8192)
    throw InputError("--size = " + size + ": each side must be in [16, 8192]");
  return {w, h};
}

cxxopts::Options render_options() {
  cxxopts::Options options("cmgatlas render", "Offscreen figures of the envelope, the singular surfaces and time maps");
  options.add_options()("what", "envelope | singular | timemap | fig7 (approximate | optimal | ratio of one angle)",
                        cxxopts::value<std::string>())(
      "map", "folder of a `cmgatlas map` run (timemap; default: compute the config's map)",
      cxxopts::value<std::string>())("angle-deg", "timemap: which angle of the map (default: its first)",
                                     cxxopts::value<double>())("kind", "timemap: approx | optimal | ratio",
                                                               cxxopts::value<std::string>()->default_value("approx"))(
      "view", "iso, +x, -x, +y, -y, +z, -z or AZ,EL", cxxopts::value<std::string>()->default_value("iso"))(
      "perspective", "perspective projection (default: orthographic)")(
      "size",
      "WIDTHxHEIGHT in pixels instead of the printed size (text stays --font-pt at --dpi; the height grows where "
      "the text needs it)",
      cxxopts::value<std::string>())(
      "surface",
      "timemap: smooth (an icosphere of --resolution; optimal and ratio interpolated between the solves) | hull (the "
      "map's own directions, flat triangles)",
      cxxopts::value<std::string>()->default_value("smooth"))(
      "resolution", "mesh level (envelope and time-map icosphere level; 2^L cells per singular part)",
      cxxopts::value<int>()->default_value("5"))("colormap", "viridis | gray",
                                                 cxxopts::value<std::string>()->default_value("viridis"))(
      "title", "figure title (default: one that says what it shows; none: no title)", cxxopts::value<std::string>())(
      "caption", "caption under the figure", cxxopts::value<std::string>()->default_value(""))(
      "out", "PNG file, or PDF (.pdf: the scene a raster at --dpi, the text and colorbar vectors)",
      cxxopts::value<std::string>())("config", "scenario TOML (default: built-in Table 2)",
                                     cxxopts::value<std::string>())("json", "print what was written as JSON")(
      "h,help", "this help");
  add_print_options(options, "default: one column, 85 x 64 mm, 8 pt, 300 dpi");
  options.parse_positional({"what"});
  return options;
}

}  // namespace

int render_command(const std::vector<std::string>& args, std::ostream& out) {
  const auto t0 = std::chrono::steady_clock::now();  // the printed time is the whole command's (maps included)
  cxxopts::Options options = render_options();
  const auto r = parse_options(options, "cmgatlas render", args);
  if (r.count("help")) return out << options.help(), 0;
  if (!r.count("what")) throw InputError("cmgatlas render: expected envelope, singular, timemap or fig7");
  const std::string what = r["what"].as<std::string>();
  if (what != "envelope" && what != "singular" && what != "timemap" && what != "fig7")
    throw InputError("cmgatlas render " + what + ": unknown; expected envelope, singular, timemap or fig7");
  const render::PrintSize print = print_size_from(r);
  atlas::FigureStyle style = atlas::figure_style(print);
  if (r.count("size")) std::tie(style.width_px, style.height_px) = parse_size(r["size"].as<std::string>());
  const std::string path = r.count("out") ? r["out"].as<std::string>() : "out/render/" + what + ".png";
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".png" && ext != ".pdf") throw InputError("--out = " + path + ": must end in .png or .pdf");
  const std::string surface = r["surface"].as<std::string>();
  if (surface != "smooth" && surface != "hull") throw InputError("--surface = " + surface + ": must be smooth or hull");
  // fig7 is three panels of the printed size's layout, each with its own title: nothing else sets its size or text.
  const atlas::CompositeLayout layout = atlas::composite_layout(print);
  if (what == "fig7") {
    for (const char* flag : {"size", "title", "caption", "kind"})
      if (r.count(flag) && !(flag == std::string("title") && r["title"].as<std::string>() == "none"))
        throw InputError("--" + std::string(flag) +
                         ": not for fig7 (its three panels are fixed; --title none drops theirs)");
    const atlas::FigureStyle panel = atlas::figure_style(layout.panel);
    with_flag("--dpi",
              [&] { render::validate_raster(layout.cols * panel.width_px, (3 / layout.cols) * panel.height_px); });
  }
  style.view = r["view"].as<std::string>();
  style.perspective = r.count("perspective") > 0;
  with_flag("--view", [&] { render::make_camera(style.view, Eigen::Vector3d::Zero(), 1.0, 10, 10); });  // validates
  if (r.count("title")) style.title = r["title"].as<std::string>();
  style.caption = r["caption"].as<std::string>();
  const int level = r["resolution"].as<int>();
  if (level < 1 || level > 7) throw InputError("--resolution = " + std::to_string(level) + ": must be in [1, 7]");
  const Colormap cmap = with_flag("--colormap", [&] { return Colormap::by_name(r["colormap"].as<std::string>()); });
  const atlas::TimemapKind kind =
      with_flag("--kind", [&] { return atlas::parse_timemap_kind(r["kind"].as<std::string>(), "kind"); });
  const Scenario s =
      load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt, "table2");
  const double hw = s.spacecraft.hw_Nms;
  atlas::SurfaceFigure figure;
  std::vector<atlas::SurfaceFigure> panels;  // fig7
  if (what == "envelope") {
    figure = atlas::envelope_figure(s.array, hw, level);
  } else if (what == "singular") {
    figure = atlas::singular_figure(s.array, hw, level);
  } else {
    const std::vector<atlas::TimemapSlice> slices = timemap_slices_for(r, s);
    const std::optional<double> angle =
        r.count("angle-deg") ? std::optional(r["angle-deg"].as<double>()) : std::nullopt;
    const atlas::TimemapSlice& sl = with_flags({{"angle_deg", "--angle-deg"}}, [&]() -> const atlas::TimemapSlice& {
      return atlas::select_slice(slices, angle);
    });
    // The approximate T is computed on the fine surface only for the map's own spacecraft and mode: another
    // scenario's map is interpolated.
    // The approximate T on the icosphere computed once for all of fig7's panels (a memo per angle).
    atlas::SurfaceSampling sampling{level, atlas::map_request(s),
                                    std::make_shared<std::map<double, std::vector<double>>>()};
    if (r.count("map") && !atlas::is_same_approximate_scenario(r["map"].as<std::string>(), *sampling.approximate))
      sampling.approximate.reset();
    ProgressBars bars(false);  // the approximate T on the icosphere: seconds for another array than the roof
    if (sampling.approximate) sampling.approximate->progress = bars.callback();
    const atlas::SurfaceSampling* how = surface == "smooth" ? &sampling : nullptr;
    if (what == "fig7")
      panels = with_flag("--kind", [&] { return atlas::fig7_panels(sl, cmap, how); });
    else
      figure = with_flag("--kind", [&] { return atlas::timemap_figure(sl, kind, cmap, how); });
    bars.finish();
  }
  render::FigureRenderer renderer;  // fails here, before anything is written, when OSMesa is missing
  atlas::DrawnFigure d;
  if (what == "fig7") {
    // Approximate | optimal | ratio: three to a row at two-column width, else stacked in one column.
    atlas::FigureStyle panel = atlas::figure_style(layout.panel);
    panel.view = style.view, panel.perspective = style.perspective, panel.title = style.title;
    d = atlas::draw_composite(renderer, std::move(panels), layout.cols, panel, path);
    style.width_px = layout.cols * panel.width_px;  // as render::compose sets the panels
    style.height_px = (3 / layout.cols) * d.panel_height_px;
  } else {
    d = atlas::draw_surface_figure(renderer, std::move(figure), style, path);
    style.height_px = d.panel_height_px;  // taller than asked when its text needed the room
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const nlohmann::json j = {{"path", path},
                            {"width_px", style.width_px},
                            {"height_px", style.height_px},
                            {"dpi", style.dpi},
                            {"font_pt", style.font_pt},
                            {"view", style.view},
                            {"triangles", d.triangles},
                            {"wall_time_s", wall},
                            {"gl_renderer", renderer.gl_renderer()}};
  if (r.count("json"))
    out << j.dump(2) << "\n";
  else
    out << "wrote " << path << " (" << style.width_px << "x" << style.height_px << " px, " << style.dpi << " dpi, "
        << style.font_pt << " pt, " << d.triangles << " triangles) in " << std::setprecision(3) << wall << " s with "
        << renderer.gl_renderer() << "\n";
  return 0;
}

}  // namespace cmgatlas::app
