#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "atlas/common.h"
#include "atlas/maps/timemap_source.h"
#include "atlas/stages/figures.h"
#include "config/scenario.h"
#include "render/print_size.h"

namespace cmgatlas::atlas {

/// The 2-D figures that plot_figure draws with PLplot: Fig. 9 from a modification's folder, a Fig. 10 panel from a
/// simulation's, a time map's latitude-longitude heat map or ratio histogram, and an agility model's envelope (a
/// panel per T) or eigen-axis ratio map (a panel per angle) on its latitude-longitude grid.
enum class PlotFigure { kFig9, kFig10, kHeatmap, kHistogram, kAgility, kAgilityRatio };

/// The most panels an agility figure draws (each a page of its own).
inline constexpr size_t kMaxAgilityPanels = 12;

/// One 2-D figure to plot: what, from which folder or map, on which page.
struct PlotRequest {
  PlotFigure figure = PlotFigure::kFig10;
  render::PrintSize print;                       ///< the page's printed size, dpi and text size
  std::optional<std::array<double, 2>> size_in;  ///< [in] page width, height in [1, 40] instead of the printed size's
  std::string out = "out/plot/figure.svg";       ///< the file written: .svg, .pdf or .png (its format)
  bool titled = true;                            ///< false: no title (journals caption outside the figure)
  /// fig9: a `cmgatlas modify` folder (approximate.csv, modified.csv); fig10: a `cmgatlas simulate` folder
  /// (simulation.csv).
  std::filesystem::path dir;
  std::string panel = "error";  ///< fig10: error | det | rates | omega
  /// heatmap, histogram: the map's scenario, the map in map_dir (none: the scenario's approximate map, computed) and
  /// its angle (none: the first).
  Scenario scenario;
  std::optional<std::filesystem::path> map_dir;
  std::optional<double> angle_deg;          ///< [deg]
  TimemapKind kind = TimemapKind::kApprox;  ///< heatmap
  std::optional<SteeringLaw> law;           ///< kind settle_ratio: the closed-loop law (none: the map's first)
  int bins = 20;                            ///< histogram: in [2, 500]
  /// agility, agility-ratio: the model file (`cmgatlas agility --out`), and the panels: the times [s] of the
  /// envelope (none: default_envelope_times_s), the angles [deg] of the ratio map (none: default_ratio_angles_deg).
  /// Each panel is a page of the printed size, stacked in a column; two to a row, each half the width, at 150 mm
  /// and wider (composite_layout, two wide); size_in sets each panel's page instead.
  std::string model;
  std::vector<double> times_s, angles_deg;
  ProgressFn progress;  ///< the map computed
};

/// "WIDTHxHEIGHT" [in] of a page, each side in [1, 40] (a single number: a square page); throws InputError naming
/// `field` and quoting `text`.
std::array<double, 2> parse_size_in(const std::string& text, const std::string& field);

/// Throws InputError naming the request's quantity (width_mm, height_mm, dpi, font_pt, size_in, out, panel, bins,
/// model, T_s or angles_deg) when the request cannot be plotted, before any work.
void validate(const PlotRequest& request);

/// Validates the request, reads its folder or map (computing the scenario's map when it has no map_dir) and plots
/// the figure to request.out (its folder created). Throws InputError naming a missing file and the command that
/// writes it, or naming angle_deg, map, heatmap or histogram when the map lacks what the figure needs.
void plot_figure(const PlotRequest& request);

}  // namespace cmgatlas::atlas
