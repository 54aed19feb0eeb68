#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/stages.h"
#include "errors/input_error.h"
#include "io/csv.h"
#include "render/plot2d.h"

namespace cmgatlas::app {
namespace {

// A table of a user's folder; a missing file names the command that makes it.
template <class Reader>
auto read_table(const std::filesystem::path& path, const std::string& how_to_make, Reader read) {
  if (!std::filesystem::exists(path)) throw InputError(path.string() + ": not found (" + how_to_make + ")");
  return read(path);
}

cxxopts::Options plot_options() {
  cxxopts::Options options("cmgatlas plot",
                           "2-D figures with PLplot: fig9, fig10, heatmap, histogram (.svg, .pdf or .png)");
  options.add_options()("what", "fig9 | fig10 | heatmap | histogram", cxxopts::value<std::string>())(
      "dir", "fig9: a `cmgatlas modify` folder; fig10: a `cmgatlas simulate` folder", cxxopts::value<std::string>())(
      "panel", "fig10: error | det | rates | omega", cxxopts::value<std::string>()->default_value("error"))(
      "map", "heatmap, histogram: a `cmgatlas map` folder (heatmap default: compute the config's map)",
      cxxopts::value<std::string>())("angle-deg", "heatmap, histogram: which angle (default: the map's first)",
                                     cxxopts::value<double>())("kind", "heatmap: approx | optimal | ratio",
                                                               cxxopts::value<std::string>()->default_value("approx"))(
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

}  // namespace

int plot_command(const std::vector<std::string>& args, std::ostream& out) {
  cxxopts::Options options = plot_options();
  const auto r = parse_options(options, "cmgatlas plot", args);
  if (r.count("help")) return out << options.help(), 0;
  if (!r.count("what")) throw InputError("cmgatlas plot: expected fig9, fig10, heatmap or histogram");
  const std::string what = r["what"].as<std::string>();
  if (what != "fig9" && what != "fig10" && what != "heatmap" && what != "histogram")
    throw InputError("cmgatlas plot " + what + ": unknown; expected fig9, fig10, heatmap or histogram");
  render::PlotPage page = render::plot_page(print_size_from(r));
  if (r.count("size-in")) {
    const std::string s = r["size-in"].as<std::string>();
    try {
      page.width_in = std::stod(s.substr(0, s.find('x')));
      page.height_in = std::stod(s.substr(s.find('x') + 1));
    } catch (const std::logic_error&) {
      throw InputError("--size-in = " + s + ": expected WIDTHxHEIGHT in inches");
    }
    if (!(page.width_in >= 1 && page.width_in <= 40 && page.height_in >= 1 && page.height_in <= 40))
      throw InputError("--size-in = " + s + ": each side must be in [1, 40] inches");
    with_flag("--dpi", [&] {
      render::validate_raster(std::lround(page.width_in * page.dpi), std::lround(page.height_in * page.dpi));
    });
  }
  const render::PlotPage fig9 = atlas::fig9_page(page, 4);  // four panels on a taller page
  if (what == "fig9")
    with_flag("--dpi", [&] {
      render::validate_raster(std::lround(fig9.width_in * fig9.dpi), std::lround(fig9.height_in * fig9.dpi));
    });
  const std::string path = r.count("out") ? r["out"].as<std::string>() : "out/plot/" + what + ".svg";
  with_flag("--out", [&] { render::plot_device_for(path); });  // validates the extension before any work
  const std::string title_flag = r["title"].as<std::string>();
  if (title_flag != "auto" && title_flag != "none")
    throw InputError("--title = " + title_flag + ": must be auto or none");
  // A folder's figures are not known to be the paper's scenario: no paper figure numbers in their titles.
  const atlas::PlotStyle title{title_flag == "auto", false};

  if (what == "fig9") {
    const std::filesystem::path dir = r.count("dir") ? r["dir"].as<std::string>() : "out/modify";
    const atlas::TrajectoryTable a =
        read_table(dir / "approximate.csv", "run cmgatlas modify --out " + dir.string(), atlas::read_trajectory_csv);
    const atlas::TrajectoryTable m =
        read_table(dir / "modified.csv", "run cmgatlas modify --out " + dir.string(), atlas::read_trajectory_csv);
    atlas::plot_fig9(a, m, page, path, title);
  } else if (what == "fig10") {
    const std::filesystem::path dir = r.count("dir") ? r["dir"].as<std::string>() : "out/simulate";
    const std::vector<ControlSample> c =
        read_table(dir / "simulation.csv", "run cmgatlas simulate --out " + dir.string(), atlas::read_simulation_csv);
    with_flag("--panel", [&] { atlas::plot_fig10(c, r["panel"].as<std::string>(), page, path, title); });
  } else {
    const Scenario s = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt);
    const atlas::TimemapKind kind =
        with_flag("--kind", [&] { return atlas::parse_timemap_kind(r["kind"].as<std::string>(), "kind"); });
    const std::vector<atlas::TimemapSlice> slices = timemap_slices_for(r, s);
    const std::optional<double> angle =
        r.count("angle-deg") ? std::optional(r["angle-deg"].as<double>()) : std::nullopt;
    const atlas::TimemapSlice& sl = with_flags({{"angle_deg", "--angle-deg"}}, [&]() -> const atlas::TimemapSlice& {
      return atlas::select_slice(slices, angle);
    });
    with_flags({{"bins", "--bins"}, {"histogram", "plot histogram"}, {"heatmap", "plot heatmap"}}, [&] {
      if (what == "histogram")
        atlas::plot_ratio_histogram(sl, r["bins"].as<int>(), page, path, title);
      else
        atlas::plot_timemap_heatmap(sl, kind, page, path, title);
    });
  }
  out << "wrote " << path << "\n";
  return 0;
}

}  // namespace cmgatlas::app
