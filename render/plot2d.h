#pragma once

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

/// Line plot with a legend (Figs. 9 and 10 panels). PLplot text escapes work: "#gf" is φ, "#d...#u" a subscript.
/// The axes span drawable_range of the points (a constant curve gets a span around its value); a point that is not
/// finite is an InputError naming its series and index, before anything is written.
void plot_lines(const std::string& path, const PlotPage& page, const std::string& title, const std::string& x_label,
                const std::string& y_label, const std::vector<PlotSeries>& series, XAxis x_axis = XAxis::kContinuous);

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
