#include <map>
#include <optional>
#include <string>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/agility.h"
#include "atlas/stages.h"
#include "errors/input_error.h"

namespace cmgatlas::app {
namespace {

cxxopts::Options plot_options() {
  cxxopts::Options options(
      "cmgatlas plot",
      "2-D figures with PLplot: fig9, fig10, heatmap, histogram, agility, agility-ratio (.svg, .pdf or .png)");
  options.add_options()("what", "fig9 | fig10 | heatmap | histogram | agility | agility-ratio",
                        cxxopts::value<std::string>())(
      "model", "agility, agility-ratio: a `cmgatlas agility --out` file", cxxopts::value<std::string>())(
      "T-s", "agility: the times [s] of its panels, e.g. 10,20,40 (default: 5 spread over the model's)",
      cxxopts::value<std::string>())(
      "angles-deg", "agility-ratio: the model's angles of its panels, e.g. 30,90,180 (default: those nearest these)",
      cxxopts::value<std::string>())("dir", "fig9: a `cmgatlas modify` folder; fig10: a `cmgatlas simulate` folder",
                                     cxxopts::value<std::string>())(
      "panel", "fig10: error | det | rates | omega", cxxopts::value<std::string>()->default_value("error"))(
      "map", "heatmap, histogram: a `cmgatlas map` folder (heatmap default: compute the config's map)",
      cxxopts::value<std::string>())("angle-deg", "heatmap, histogram: which angle (default: the map's first)",
                                     cxxopts::value<double>())(
      "kind", "heatmap: approx | optimal | ratio | settle_ratio (a closed-loop map)",
      cxxopts::value<std::string>()->default_value("approx"))(
      "law", "--kind settle_ratio: which steering law of the map (default: its first)", cxxopts::value<std::string>())(
      "bins", "histogram bins", cxxopts::value<int>()->default_value("20"))(
      "title", "auto (one that says what the figure shows) | none (journals caption outside the figure)",
      cxxopts::value<std::string>()->default_value("auto"))(
      "size-in", "page WIDTHxHEIGHT in inches instead of the printed size", cxxopts::value<std::string>())(
      "config", "scenario TOML (default: built-in Table 2)", cxxopts::value<std::string>())(
      "out", "output file; its extension picks the format", cxxopts::value<std::string>())("h,help", "this help");
  add_print_options(options, "default: one column, 85 x 64 mm, 8 pt, 300 dpi");
  options.parse_positional({"what"});
  return options;
}

atlas::PlotFigure figure_named(const cxxopts::ParseResult& r) {
  if (!r.count("what"))
    throw InputError("cmgatlas plot: expected fig9, fig10, heatmap, histogram, agility or agility-ratio");
  static const std::map<std::string, atlas::PlotFigure> kFigures = {
      {"fig9", atlas::PlotFigure::kFig9},       {"fig10", atlas::PlotFigure::kFig10},
      {"heatmap", atlas::PlotFigure::kHeatmap}, {"histogram", atlas::PlotFigure::kHistogram},
      {"agility", atlas::PlotFigure::kAgility}, {"agility-ratio", atlas::PlotFigure::kAgilityRatio}};
  const std::string what = r["what"].as<std::string>();
  const auto it = kFigures.find(what);
  if (it == kFigures.end())
    throw InputError("cmgatlas plot " + what +
                     ": unknown; expected fig9, fig10, heatmap, histogram, agility or agility-ratio");
  return it->second;
}

atlas::PlotRequest plot_request(const cxxopts::ParseResult& r) {
  atlas::PlotRequest q;
  q.figure = figure_named(r);
  const std::string what = r["what"].as<std::string>();
  q.print = print_size_from(r);
  if (r.count("size-in")) q.size_in = atlas::parse_size_in(r["size-in"].as<std::string>(), "--size-in");
  q.out = r.count("out") ? r["out"].as<std::string>() : "out/plot/" + what + ".svg";
  const std::string title = r["title"].as<std::string>();
  if (title != "auto" && title != "none") throw InputError("--title = " + title + ": must be auto or none");
  q.titled = title == "auto";
  q.dir = r.count("dir") ? r["dir"].as<std::string>() : what == "fig9" ? "out/modify" : "out/simulate";
  q.panel = r["panel"].as<std::string>();
  q.bins = r["bins"].as<int>();
  if (q.figure == atlas::PlotFigure::kHeatmap || q.figure == atlas::PlotFigure::kHistogram) {
    q.scenario = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt);
    q.kind = with_flag("--kind", [&] { return atlas::parse_timemap_kind(r["kind"].as<std::string>(), "kind"); });
    if (r.count("law"))
      q.law = with_flag("--law", [&] { return parse_steering_law(r["law"].as<std::string>(), "law"); });
  }
  if (r.count("map")) q.map_dir = r["map"].as<std::string>();
  if (r.count("angle-deg")) q.angle_deg = r["angle-deg"].as<double>();
  if (r.count("model")) q.model = r["model"].as<std::string>();
  if (r.count("T-s")) q.times_s = parse_number_ranges(r["T-s"].as<std::string>(), "--T-s");
  if (r.count("angles-deg")) q.angles_deg = parse_number_ranges(r["angles-deg"].as<std::string>(), "--angles-deg");
  return q;
}

}  // namespace

int plot_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = plot_options();
  const auto r = parse_options(options, "cmgatlas plot", args);
  if (r.count("help")) return out << options.help(), 0;
  atlas::PlotRequest q = plot_request(r);
  ProgressBars bars(false);  // the config's map: a second or more for another array than the roof
  q.progress = bars.callback();
  // The library's names of the request's quantities, as flags; "map =" alone: a `map: ...` message is of any map.
  with_flags({{"size_in", "--size-in"},
              {"dpi", "--dpi"},
              {"out", "--out"},
              {"panel", "--panel"},
              {"bins", "--bins"},
              {"model", "--model"},
              {"T_s", "--T-s"},
              {"angles_deg", "--angles-deg"},
              {"angle_deg", "--angle-deg"},
              {"map =", "--map ="},
              {"histogram", "plot histogram"},
              {"heatmap", "plot heatmap"}},
             [&] { atlas::plot_figure(q); });
  bars.finish();
  out << "wrote " << q.out << "\n";
  return 0;
}

}  // namespace cmgatlas::app
