#pragma once

#include <string>
#include <vector>

#include "atlas/maps/closed_loop_map.h"
#include "atlas/maps/timemap_source.h"
#include "atlas/stages/modification.h"
#include "atlas/stages/timemap_surface.h"
#include "cmg/cmg_array.h"
#include "config/scenario.h"
#include "control/attitude_control.h"
#include "mesh/colormap.h"
#include "mesh/mesh_data.h"
#include "render/figure.h"
#include "render/plot2d.h"
#include "render/print_size.h"

namespace cmgatlas::atlas {

/// The figures of the CLI's render and plot commands and of the report, each from typed data. 3-D figures are drawn
/// by a renderer the caller holds (one GL context for a whole run); 2-D figures by PLplot.

/// A 3-D figure: its meshes and the spec that draws them (the layers point into `meshes` when drawn).
struct SurfaceFigure {
  std::vector<MeshData> meshes;
  std::vector<float> alphas;  ///< one per mesh
  render::FigureSpec spec;    ///< title: one that says what it shows
};

/// The momentum envelope (Table 1) at icosphere level `level`, axes in hw.
SurfaceFigure envelope_figure(double hw_Nms, int level);
/// The singular surfaces (Fig. 2), 2^level cells per part, external ones semi-transparent, axes in hw.
SurfaceFigure singular_figure(double hw_Nms, int level);
/// Any array's envelope (support function) at icosphere level `level`, titled with `label` (array_label).
SurfaceFigure envelope_figure(const CmgArray& array, const std::string& label, double hw_Nms, int level);
/// Any array's singular surfaces (array_singular_meshes at `level`) coloured by class, elliptic orange and
/// hyperbolic blue; the envelope and the hyperbolic parts translucent, so that the elliptic ones inside show.
SurfaceFigure singular_figure(const CmgArray& array, const std::string& label, double hw_Nms, int level);
/// The envelope or the singular surfaces of the array a scenario names: the roof's by its analytic forms above,
/// another's by the general ones.
SurfaceFigure envelope_figure(const ArrayConfig& array, double hw_Nms, int level);
SurfaceFigure singular_figure(const ArrayConfig& array, double hw_Nms, int level);
/// A time map on the sphere of rotation axes: kind approx | optimal | ratio. With `sampling` a smooth surface on its
/// icosphere (timemap_surface) with the solves as dots and a caption saying how it was made; without, the hull of
/// the map's own directions. `range`: the colour range (default: the slice's, timemap_range). Throws InputError
/// naming "kind" when the slice has fewer than 4 values of that kind.
SurfaceFigure timemap_figure(const TimemapSlice& slice, TimemapKind kind, const Colormap& colormap,
                             const SurfaceSampling* sampling = nullptr, const ColorRange* range = nullptr);

/// The size, view and text of a 3-D figure; a style's empty title keeps the figure's own, "none" drops it.
struct FigureStyle {
  int width_px = 1004, height_px = 756;
  double dpi = 300.0;
  double font_pt = 8.0;  ///< every text's em at the figure's dpi
  std::string view = "iso";
  bool perspective = false;
  std::string title, caption;
};

/// How the panels of a composite go when it is printed at `size`: `wide_cols` to a row (three: Fig. 7's; two: the
/// agility envelope's), each that share of the width, when it is at least 150 mm wide (two journal columns); else one
/// to a row, each of the full size (a column's stack).
struct CompositeLayout {
  int cols = 1;
  render::PrintSize panel;
};
CompositeLayout composite_layout(const render::PrintSize& size, int wide_cols = 3);

/// The panels of Fig. 7 for one angle: approximate | optimal | ratio, the first two in one colour range; `short_titles`
/// for small multiples ("Approximate, 30°").
std::vector<SurfaceFigure> fig7_panels(const TimemapSlice& slice, const Colormap& colormap,
                                       const SurfaceSampling* sampling, bool short_titles = false);

/// The same three of a latlong slice as heat maps, on the slice's own grid.
std::vector<render::HeatmapPanel> heatmap_panels(const TimemapSlice& slice, bool short_titles = false);
/// One heat-map panel of values per direction of a latlong grid (latitude_deg, longitude_deg per value; a pole fills
/// its row, the longitude circle closed at 360°), NaN a cell left blank. Throws InputError naming "heatmap" for fewer
/// than 2 x 2 latitudes and longitudes.
render::HeatmapPanel latlong_heatmap_panel(const std::string& title, const std::vector<double>& latitude_deg,
                                           const std::vector<double>& longitude_deg, const std::vector<double>& values,
                                           const ColorRange& range, const std::string& value_label);
/// A closed-loop slice's settle time over T as heat maps, one panel per law in the slice's order, all in one colour
/// range (timemap_range of kSettleRatio).
std::vector<render::HeatmapPanel> law_heatmap_panels(const TimemapSlice& slice);
/// A law's worst closed-loop cell: its momentum path h_cmg(t) (dark markers, its start and end larger) inside the
/// array's singular surfaces (translucent), axes in hw, titled with the law, axis and angle.
SurfaceFigure law_path_figure(const ArrayConfig& array, double hw_Nms, int level, const ClosedLoopPath& path);

/// The style of a figure printed at `size`: its pixels at its dpi, its text size.
FigureStyle figure_style(const render::PrintSize& size);

/// What a drawn figure was.
struct DrawnFigure {
  size_t triangles = 0;
  std::string title;
  int panel_height_px = 0;  ///< [px] each panel's height as drawn (the text may have made it taller than asked)
};

/// The spec that draws `figure` in `style`, its layers pointing into figure.meshes: what draw_surface_figure draws
/// (render::overlay_layout of it places every text).
render::FigureSpec figure_spec(SurfaceFigure& figure, const FigureStyle& style);

/// Renders `figure` in `style` to `path` (its folder created): a PNG, or for a .pdf path a PDF with the scene as a
/// raster at the style's dpi under vector text, colorbar and triad. `with_pdf`: a PNG's PDF too, at pdf_twin(path).
DrawnFigure draw_surface_figure(render::FigureRenderer& renderer, SurfaceFigure figure, const FigureStyle& style,
                                const std::string& path, bool with_pdf = false);

/// Panels each drawn in `panel` style, `cols` to a row, all as tall as the tallest one's text needs, as one PNG or
/// PDF at `path` (and with `with_pdf` a PNG's PDF at pdf_twin(path)).
DrawnFigure draw_composite(render::FigureRenderer& renderer, std::vector<SurfaceFigure> panels, int cols,
                           const FigureStyle& panel, const std::string& path, bool with_pdf = false);

/// "figures/a.png" -> "figures/a.pdf": where a figure's vector twin goes.
std::string pdf_twin(const std::string& path);

/// How a 2-D figure is dressed: `shown` false for no title (journals caption outside the figure); the paper's figure
/// number ("(Fig. 9)") only when `paper`, the figure drawing the paper's own scenario; `draw_legend` as in
/// render::PlotOptions.
struct PlotStyle {
  bool shown = true;
  bool paper = false;
  bool draw_legend = true;
};

/// Whether a modification's and simulation's scenario is the paper's Table 5 (spacecraft, roof array, maneuver and
/// control as built in), so that its Figs. 9 and 10 are the paper's.
bool is_paper_control_scenario(const Scenario& scenario);

/// The page of Fig. 9 for `gimbals` panels: `page` made gimbals / 2 times as tall (at least as tall).
render::PlotPage fig9_page(const render::PlotPage& page, size_t gimbals);
/// Fig. 9 as small multiples: one panel per gimbal of its rate θ̇_i [rad/s], approximate dashed and modified solid,
/// over one time axis (any number of gimbals), on fig9_page(page, gimbals).
render::PlotLayout plot_fig9(const TrajectoryTable& approximate, const TrajectoryTable& modified,
                             const render::PlotPage& page, const std::string& path, const PlotStyle& style = {});
/// A Fig. 10 panel: error | det | rates | omega. Throws InputError naming "panel" for another.
render::PlotLayout plot_fig10(const std::vector<ControlSample>& samples, const std::string& panel,
                              const render::PlotPage& page, const std::string& path, const PlotStyle& style = {});
/// The Fig. 10 panels, in the report's order.
const std::vector<std::string>& fig10_panels();
/// Throws InputError naming "panel" unless `panel` is one of fig10_panels().
void validate_fig10_panel(const std::string& panel);
/// A latitude-longitude heat map of a slice (kind approx | optimal | ratio). Throws InputError when the slice is not
/// a latlong map with at least 2 x 2 values of that kind.
void plot_timemap_heatmap(const TimemapSlice& slice, TimemapKind kind, const render::PlotPage& page,
                          const std::string& path, const PlotStyle& style = {});
/// Throws InputError naming "bins" unless a histogram's bin count is in [2, 500].
void validate_histogram_bins(int bins);
/// The histogram of a slice's optimal / approximate ratios. Throws InputError when it has none.
void plot_ratio_histogram(const TimemapSlice& slice, int bins, const render::PlotPage& page, const std::string& path,
                          const PlotStyle& style = {});

}  // namespace cmgatlas::atlas
