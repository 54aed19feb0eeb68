#include <iomanip>
#include <map>
#include <optional>
#include <string>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/stages.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

cxxopts::Options render_options() {
  cxxopts::Options options("cmgatlas render", "Offscreen figures of the envelope, the singular surfaces and time maps");
  options.add_options()("what",
                        "envelope | singular | timemap | fig7 (approximate | optimal | ratio of one angle) | agility "
                        "(an agility model's envelope)",
                        cxxopts::value<std::string>())("model", "agility: a `cmgatlas agility --out` file",
                                                       cxxopts::value<std::string>())(
      "T-s", "agility: the time [s] (default: the middle of 5 spread over the model's)", cxxopts::value<double>())(
      "map", "folder of a `cmgatlas map` run (timemap; default: compute the config's map)",
      cxxopts::value<std::string>())("angle-deg", "timemap: which angle of the map (default: its first)",
                                     cxxopts::value<double>())(
      "kind", "timemap: approx | optimal | ratio | settle_ratio (a closed-loop map)",
      cxxopts::value<std::string>()->default_value("approx"))(
      "law", "--kind settle_ratio: which steering law of the map (default: its first)", cxxopts::value<std::string>())(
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

atlas::RenderFigure figure_named(const cxxopts::ParseResult& r) {
  if (!r.count("what")) throw InputError("cmgatlas render: expected envelope, singular, timemap, fig7 or agility");
  static const std::map<std::string, atlas::RenderFigure> kFigures = {{"envelope", atlas::RenderFigure::kEnvelope},
                                                                      {"singular", atlas::RenderFigure::kSingular},
                                                                      {"timemap", atlas::RenderFigure::kTimemap},
                                                                      {"fig7", atlas::RenderFigure::kFig7},
                                                                      {"agility", atlas::RenderFigure::kAgility}};
  const std::string what = r["what"].as<std::string>();
  const auto it = kFigures.find(what);
  if (it == kFigures.end())
    throw InputError("cmgatlas render " + what + ": unknown; expected envelope, singular, timemap, fig7 or agility");
  return it->second;
}

// fig7 is three panels of the printed size's layout, each with its own title: nothing else sets its size or text.
void check_fig7_flags(const cxxopts::ParseResult& r) {
  for (const std::string flag : {"size", "title", "caption", "kind"})
    if (r.count(flag) && !(flag == "title" && r["title"].as<std::string>() == "none"))
      throw InputError("--" + flag + ": not for fig7 (its three panels are fixed; --title none drops theirs)");
}

template <class T>
std::optional<T> optional_flag(const cxxopts::ParseResult& r, const std::string& name) {
  return r.count(name) ? std::optional(r[name].as<T>()) : std::nullopt;
}

atlas::RenderRequest render_request(const cxxopts::ParseResult& r) {
  atlas::RenderRequest q;
  q.figure = figure_named(r);
  q.print = print_size_from(r);
  if (r.count("size")) {
    const auto [w, h] = render::parse_size(r["size"].as<std::string>(), "--size");
    q.size_px = {w, h};
  }
  q.out = r.count("out") ? r["out"].as<std::string>() : "out/render/" + r["what"].as<std::string>() + ".png";
  q.drawing = atlas::parse_timemap_drawing(r["surface"].as<std::string>(), "--surface");
  if (q.figure == atlas::RenderFigure::kFig7) check_fig7_flags(r);
  q.view = r["view"].as<std::string>();
  q.perspective = r.count("perspective") > 0;
  q.title = optional_flag<std::string>(r, "title");
  q.caption = optional_flag<std::string>(r, "caption");
  q.level = r["resolution"].as<int>();
  q.colormap = r["colormap"].as<std::string>();
  q.kind = with_flag("--kind", [&] { return atlas::parse_timemap_kind(r["kind"].as<std::string>(), "kind"); });
  if (r.count("law")) q.law = with_flag("--law", [&] { return parse_steering_law(r["law"].as<std::string>(), "law"); });
  q.scenario = load_scenario(optional_flag<std::string>(r, "config"), "table2");
  if (r.count("map")) q.map_dir = r["map"].as<std::string>();
  q.angle_deg = optional_flag<double>(r, "angle-deg");
  q.model = optional_flag<std::string>(r, "model").value_or("");
  q.T_s = optional_flag<double>(r, "T-s");
  return q;
}

void print_rendered(const atlas::RenderedFigure& f, bool json, std::ostream& out) {
  if (json) {
    const nlohmann::json j = {{"path", f.out},
                              {"width_px", f.width_px},
                              {"height_px", f.height_px},
                              {"dpi", f.dpi},
                              {"font_pt", f.font_pt},
                              {"view", f.view},
                              {"triangles", f.triangles},
                              {"wall_time_s", f.wall_time_s},
                              {"gl_renderer", f.gl_renderer}};
    out << j.dump(2) << "\n";
  } else {
    out << "wrote " << f.out << " (" << f.width_px << "x" << f.height_px << " px, " << f.dpi << " dpi, " << f.font_pt
        << " pt, " << f.triangles << " triangles) in " << std::setprecision(3) << f.wall_time_s << " s with "
        << f.gl_renderer << "\n";
  }
}

}  // namespace

int render_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = render_options();
  const auto r = parse_options(options, "cmgatlas render", args);
  if (r.count("help")) return out << options.help(), 0;
  atlas::RenderRequest q = render_request(r);
  ProgressBars bars(false);  // the map and the approximate T on the icosphere: seconds for another array than the roof
  q.progress = bars.callback();
  // The library's names of the request's quantities, as flags; "map =" alone: a `map: ...` message is of any map.
  const atlas::RenderedFigure f = with_flags({{"size_px", "--size"},
                                              {"out", "--out"},
                                              {"dpi", "--dpi"},
                                              {"view", "--view"},
                                              {"level", "--resolution"},
                                              {"colormap", "--colormap"},
                                              {"kind", "--kind"},
                                              {"angle_deg", "--angle-deg"},
                                              {"model", "--model"},
                                              {"T_s", "--T-s"},
                                              {"map =", "--map ="}},
                                             [&] { return atlas::render_figure(q); });
  bars.finish();
  print_rendered(f, r.count("json") > 0, out);
  return 0;
}

}  // namespace cmgatlas::app
