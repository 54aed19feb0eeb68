#pragma once

#include <optional>
#include <string>
#include <vector>

#include "mesh/colormap.h"
#include "render/print_size.h"

namespace cmgatlas::render {

/// One curve of a line plot.
struct PlotSeries {
  std::string label;
  std::vector<double> x, y;
  bool dashed = false;
  bool markers = false;  ///< a symbol at every point too (a trend of few runs)
};

/// Page of a 2-D figure: size in inches at a dpi; the format comes from the file name (.svg, .pdf or .png).
struct PlotPage {
  double width_in = 85.0 / 25.4, height_in = 64.0 / 25.4;
  double dpi = 300.0;
  double font_pt = 8.0;  ///< every text's em [pt] at the page's size
};

/// The page of a figure printed at `size`.
PlotPage plot_page(const PrintSize& size);

/// The format of a plot file from its extension: "svg", "pdfcairo" or "pngcairo" (PLplot's drivers). Throws
/// InputError for another extension.
std::string plot_device_for(const std::string& path);

/// How the x axis of a line plot counts: continuously (a time), or in whole steps (run numbers: integer ticks, half a
/// step of room at each end so that the first and last points show).
enum class XAxis { kContinuous, kWhole };

/// How a line plot is dressed.
struct PlotOptions {
  std::string title;  ///< empty: no title (journals caption outside the figure)
  XAxis x_axis = XAxis::kContinuous;
  /// false: the legend is placed (PlotLayout::legend) but not drawn, so that what lies under its box shows (tests)
  bool draw_legend = true;
};

/// A box: x0..x1 across, y0..y1 up, in page fractions (0..1 from the bottom left) or in a panel's plot coordinates.
struct PlotBox {
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;
};

/// One set of axes of a plot: the plot coordinates it spans (window) and where it sits on the page (viewport, page
/// fractions). A curve point (x, y) is drawn at viewport.x0 + (x - window.x0) / (window.x1 - window.x0) * width, ...
struct PanelLayout {
  PlotBox window, viewport;
};

/// Where a line plot put its axes and its legend.
struct PlotLayout {
  std::vector<PanelLayout> panels;
  std::optional<PlotBox> legend;  ///< page fractions; none when no series has a label
  bool legend_outside = false;    ///< true: beside or above the axes, else in a corner that no curve crosses
};

/// Line plot with a legend (Fig. 10 panels). PLplot text escapes work: "#gf" is φ, "#d...#u" a subscript. Each series
/// has its own colour (Okabe–Ito, colour-blind safe, black kept for the axes) and its line style (dashed or solid).
/// The legend goes in the first corner of the axes (top right, top left, bottom right, bottom left) whose box no
/// curve segment crosses, else outside to the right. The axes span drawable_range of the points (a constant curve
/// gets a span around its value); tick labels are plain numbers. A point that is not finite is an InputError naming
/// its series and index, before anything is written.
PlotLayout plot_lines(const std::string& path, const PlotPage& page, const PlotOptions& options,
                      const std::string& x_label, const std::string& y_label, const std::vector<PlotSeries>& series);
/// The same with a title (empty: none) and an x axis.
PlotLayout plot_lines(const std::string& path, const PlotPage& page, const std::string& title,
                      const std::string& x_label, const std::string& y_label, const std::vector<PlotSeries>& series,
                      XAxis x_axis = XAxis::kContinuous);

/// One panel of plot_line_panels.
struct LinePanel {
  std::string y_label;
  std::vector<PlotSeries> series;
};

/// Small multiples (Fig. 9): panels stacked over one x axis (labelled under the bottom panel), all on one y range,
/// and one legend above the top panel, outside the axes, from the first panel's series (the k-th series of every
/// panel has the same label, colour and style). Same checks as plot_lines.
PlotLayout plot_line_panels(const std::string& path, const PlotPage& page, const PlotOptions& options,
                            const std::string& x_label, const std::vector<LinePanel>& panels);

/// Latitude–longitude heat map: values[row][col] over rows of latitude_deg and columns of longitude_deg, coloured by
/// `colormap` over drawable_range(range), with a colorbar labelled `value_label`; a value that is not finite is a cell
/// without data, left blank.
void plot_heatmap(const std::string& path, const PlotPage& page, const std::string& title,
                  const std::vector<double>& latitude_deg, const std::vector<double>& longitude_deg,
                  const std::vector<std::vector<double>>& values, const Colormap& colormap, const ColorRange& range,
                  const std::string& value_label);

/// One panel of plot_heatmaps: a plot_heatmap's data.
struct HeatmapPanel {
  std::string title;
  std::vector<double> latitude_deg, longitude_deg;
  std::vector<std::vector<double>> values;
  Colormap colormap = Colormap::by_name("viridis");
  ColorRange range;
  std::string value_label;
};

/// Heat maps side by side, `cols` to a row, each on a `page` of its own size (the file is cols × rows pages).
void plot_heatmaps(const std::string& path, const PlotPage& page, const std::vector<HeatmapPanel>& panels, int cols);

/// Counts of `values` in `bins` (≥ 1) equal bins over drawable_range(lo, hi): a span at rounding level (a single
/// value) is widened around it by 0.1%. Values outside go to the first or last bin; a value that is not finite is an
/// InputError naming it.
std::vector<double> histogram_counts(const std::vector<double>& values, double lo, double hi, int bins);

/// Histogram of values over drawable_range(lo, hi) in `bins` bins (histogram_counts).
void plot_histogram(const std::string& path, const PlotPage& page, const std::string& title, const std::string& x_label,
                    const std::vector<double>& values, double lo, double hi, int bins);

}  // namespace cmgatlas::render
