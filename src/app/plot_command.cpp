#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "app/cli_support.h"
#include "app/commands.h"
#include "app/options.h"
#include "atlas/timemap_source.h"
#include "cmg/input_error.h"
#include "io/csv.h"
#include "render/plot2d.h"

namespace cmgatlas::app {
namespace {

using Columns = std::map<std::string, std::vector<double>>;

// A numeric CSV as columns; throws InputError naming the file, line and column of anything not a finite number.
Columns read_columns(const std::filesystem::path& path, const std::string& how_to_make) {
  if (!std::filesystem::exists(path)) throw InputError(path.string() + ": not found (" + how_to_make + ")");
  const io::CsvTable t = io::read_csv_file(path.string());
  const io::CsvReader in(t);
  Columns c;
  for (size_t col = 0; col < t.header.size(); ++col) {
    std::vector<double>& v = c[t.header[col]];
    for (size_t row = 0; row < t.rows.size(); ++row) v.push_back(in.number(row, col));
  }
  return c;
}

const std::vector<double>& column(const Columns& c, const std::string& name, const std::filesystem::path& path) {
  const auto it = c.find(name);
  if (it == c.end()) throw InputError(path.string() + ": column " + name + " is missing");
  return it->second;
}

}  // namespace

int plot_command(const std::vector<std::string>& args, std::ostream& out) {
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
      "size-in", "page WIDTHxHEIGHT in inches", cxxopts::value<std::string>()->default_value("6.4x4"))(
      "dpi", "resolution of PNG output", cxxopts::value<double>()->default_value("150"))(
      "config", "scenario TOML (default: built-in Table 2)", cxxopts::value<std::string>())(
      "out", "output file; its extension picks the format", cxxopts::value<std::string>())("h,help", "this help");
  options.parse_positional({"what"});
  const auto r = parse_options(options, "cmgatlas plot", args);
  if (r.count("help")) return out << options.help(), 0;
  if (!r.count("what")) throw InputError("cmgatlas plot: expected fig9, fig10, heatmap or histogram");
  const std::string what = r["what"].as<std::string>();
  if (what != "fig9" && what != "fig10" && what != "heatmap" && what != "histogram")
    throw InputError("cmgatlas plot " + what + ": unknown; expected fig9, fig10, heatmap or histogram");
  render::PlotPage page;
  {
    const std::string s = r["size-in"].as<std::string>();
    try {
      page.width_in = std::stod(s.substr(0, s.find('x')));
      page.height_in = std::stod(s.substr(s.find('x') + 1));
    } catch (const std::logic_error&) {
      throw InputError("--size-in = " + s + ": expected WIDTHxHEIGHT in inches");
    }
    if (!(page.width_in >= 1 && page.width_in <= 40 && page.height_in >= 1 && page.height_in <= 40))
      throw InputError("--size-in = " + s + ": each side must be in [1, 40] inches");
  }
  page.dpi = r["dpi"].as<double>();
  if (!(page.dpi >= 30 && page.dpi <= 1200)) throw InputError("--dpi: must be in [30, 1200]");
  const std::string path = r.count("out") ? r["out"].as<std::string>() : "out/plot/" + what + ".svg";
  render::plot_device_for(path);  // validates the extension before any work
  const auto parent = std::filesystem::path(path).parent_path();

  auto make_parent = [&] {
    if (!parent.empty()) std::filesystem::create_directories(parent);
  };
  if (what == "fig9") {
    const std::filesystem::path dir = r.count("dir") ? r["dir"].as<std::string>() : "out/modify";
    const Columns a = read_columns(dir / "approximate.csv", "run cmgatlas modify --out " + dir.string());
    const Columns m = read_columns(dir / "modified.csv", "run cmgatlas modify --out " + dir.string());
    std::vector<render::PlotSeries> series;
    for (int i = 1; i <= 4; ++i) {
      const std::string c = "rate" + std::to_string(i) + "_rad_s";
      series.push_back(
          {"#gh#d" + std::to_string(i) + "#u approximate", column(a, "t_s", dir), column(a, c, dir), true});
      series.push_back({"#gh#d" + std::to_string(i) + "#u modified", column(m, "t_s", dir), column(m, c, dir), false});
    }
    make_parent();
    render::plot_lines(path, page, "Gimbal rates: approximate and modified (Fig. 9)", "t [s]", "gimbal rate [rad/s]",
                       series);
  } else if (what == "fig10") {
    const std::filesystem::path dir = r.count("dir") ? r["dir"].as<std::string>() : "out/simulate";
    const Columns c = read_columns(dir / "simulation.csv", "run cmgatlas simulate --out " + dir.string());
    const std::vector<double>& t = column(c, "t_s", dir);
    const std::string panel = r["panel"].as<std::string>();
    std::vector<render::PlotSeries> series;
    std::string y_label, title;
    if (panel == "error") {
      series = {{"attitude error", t, column(c, "error_deg", dir)}};
      y_label = "error from the reference [deg]", title = "Tracking error (Fig. 10 c)";
    } else if (panel == "det") {
      series = {{"det(AA#uT#d)", t, column(c, "det_AAT", dir)}};
      y_label = "det(AA#uT#d)", title = "Singularity measure (Fig. 10 d)";
    } else if (panel == "rates") {
      for (int i = 1; i <= 4; ++i)
        series.push_back(
            {"#gh#d" + std::to_string(i) + "#u", t, column(c, "rate" + std::to_string(i) + "_rad_s", dir)});
      y_label = "gimbal rate [rad/s]", title = "Applied gimbal rates (Fig. 10 a)";
    } else if (panel == "omega") {
      for (int i = 1; i <= 3; ++i) {
        series.push_back(
            {"#gw#d" + std::to_string(i) + "#u", t, column(c, "omega" + std::to_string(i) + "_rad_s", dir)});
        series.push_back({"#gw#d" + std::to_string(i) + "#u ref", t,
                          column(c, "omega_ref" + std::to_string(i) + "_rad_s", dir), true});
      }
      y_label = "body rate [rad/s]", title = "Body rates and reference (Fig. 10 b)";
    } else {
      throw InputError("--panel = " + panel + ": must be error, det, rates or omega");
    }
    make_parent();
    render::plot_lines(path, page, title, "t [s]", y_label, series);
  } else {
    const Scenario s = load_scenario(r.count("config") ? std::optional(r["config"].as<std::string>()) : std::nullopt);
    const std::vector<TimemapSlice> slices =
        r.count("map") ? read_timemap_slices(r["map"].as<std::string>()) : compute_timemap_slices(s);
    const TimemapSlice* sl =
        &select_slice(slices, r.count("angle-deg") ? std::optional(r["angle-deg"].as<double>()) : std::nullopt);
    if (what == "histogram") {
      if (sl->ratio.values.empty())
        throw InputError("plot histogram: the map has no optimal ratios (run cmgatlas map --optimal)");
      const ColorRange range = timemap_range(*sl, "ratio");
      const int bins = r["bins"].as<int>();
      if (bins < 2 || bins > 500) throw InputError("--bins: must be in [2, 500]");
      make_parent();
      render::plot_histogram(path, page, "Optimal / approximate time, #gf#df#u = " + shortest(sl->angle_deg) + " deg",
                             "T#dopt#u / T#dapprox#u", sl->ratio.values, range.lo, range.hi, bins);
    } else {
      const std::string kind = r["kind"].as<std::string>();
      if (kind != "approx" && kind != "optimal" && kind != "ratio")
        throw InputError("--kind = " + kind + ": must be approx, optimal or ratio");
      const TimemapSeries& ser = kind == "approx" ? sl->approx : kind == "optimal" ? sl->optimal : sl->ratio;
      if (ser.latitude_deg.empty()) throw InputError("plot heatmap: needs a latlong map with " + kind + " values");
      std::vector<double> lats = ser.latitude_deg, lons;
      std::sort(lats.begin(), lats.end());
      lats.erase(std::unique(lats.begin(), lats.end()), lats.end());
      for (size_t i = 0; i < ser.values.size(); ++i)
        if (std::abs(ser.latitude_deg[i]) < 90) lons.push_back(ser.longitude_deg[i]);
      std::sort(lons.begin(), lons.end());
      lons.erase(std::unique(lons.begin(), lons.end()), lons.end());
      if (lats.size() < 2 || lons.size() < 2)
        throw InputError("plot heatmap: the map's latitude-longitude grid is " + std::to_string(lats.size()) + " x " +
                         std::to_string(lons.size()) + "; a heat map needs at least 2 x 2 (a finer --grid)");
      std::vector<std::vector<double>> grid(lats.size(), std::vector<double>(lons.size(), NAN));
      for (size_t i = 0; i < ser.values.size(); ++i) {
        const size_t row = std::lower_bound(lats.begin(), lats.end(), ser.latitude_deg[i]) - lats.begin();
        if (std::abs(ser.latitude_deg[i]) >= 90)
          std::fill(grid[row].begin(), grid[row].end(), ser.values[i]);
        else
          grid[row][std::lower_bound(lons.begin(), lons.end(), ser.longitude_deg[i]) - lons.begin()] = ser.values[i];
      }
      if (lons.size() > 1 && std::abs(lons.back() + (lons[1] - lons[0]) - 360.0) < 1e-9) {  // close the circle
        lons.push_back(360.0);
        for (auto& row : grid) row.push_back(row.front());
      }
      const ColorRange range = timemap_range(*sl, kind);
      make_parent();
      render::plot_heatmap(path, page,
                           std::string(kind == "ratio"     ? "T#dopt#u / T#dapprox#u"
                                       : kind == "optimal" ? "Optimal T"
                                                           : "Approximate T") +
                               " over rotation axes, #gf#df#u = " + shortest(sl->angle_deg) + " deg",
                           lats, lons, grid, Colormap::by_name("viridis"), range, kind == "ratio" ? "ratio" : "T [s]");
    }
  }
  out << "wrote " << path << "\n";
  return 0;
}

}  // namespace cmgatlas::app
