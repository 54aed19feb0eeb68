#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "atlas/common.h"
#include "atlas/maps/timemap_source.h"
#include "atlas/stages/figures.h"
#include "config/scenario.h"
#include "render/print_size.h"

namespace cmgatlas::atlas {

/// The 3-D figures that render_figure draws: the envelope (Table 1), the singular surfaces (Fig. 2), one time map,
/// Fig. 7 (approximate | optimal | ratio of one angle), or an agility model's envelope for one T
/// (agility_surface_figure).
enum class RenderFigure { kEnvelope, kSingular, kTimemap, kFig7, kAgility };

/// How a time map is drawn: a smooth surface on an icosphere (timemap_surface), or the hull of the map's own
/// directions in flat triangles.
enum class TimemapDrawing { kSmooth, kHull };

/// "smooth" | "hull"; throws InputError naming `field` for another.
TimemapDrawing parse_timemap_drawing(std::string_view text, std::string_view field);

/// One 3-D figure to render: what, of which scenario and map, at which size, view and text.
struct RenderRequest {
  RenderFigure figure = RenderFigure::kEnvelope;
  /// The array and hw of the envelope and singular surfaces; the time maps' spacecraft, and their map when there is
  /// no map_dir.
  Scenario scenario;
  std::optional<std::filesystem::path> map_dir;  ///< timemap, fig7: a `cmgatlas map` folder; none: compute the map
  std::optional<double> angle_deg;               ///< [deg] timemap, fig7: which angle of the map (none: its first)
  TimemapKind kind = TimemapKind::kApprox;       ///< timemap: which values (fig7 draws all three)
  std::optional<SteeringLaw> law;                ///< kind settle_ratio: the closed-loop law (none: the map's first)
  TimemapDrawing drawing = TimemapDrawing::kSmooth;
  std::string model;          ///< agility: the model file (`cmgatlas agility --out`)
  std::optional<double> T_s;  ///< [s] agility: the time (none: default_surface_time_s)
  int level = 5;  ///< mesh level in [1, 7]: the envelope's and time maps' icosphere; 2^level cells per singular part
  std::string colormap = "viridis";
  /// The printed size: the figure's pixels at its dpi and its text size; fig7: the layout of its three panels
  /// (composite_layout).
  render::PrintSize print;
  std::optional<std::array<int, 2>> size_px;  ///< [px] width, height in [16, 8192] instead of the printed size's
  std::string view = "iso";                   ///< iso, +x, -x, +y, -y, +z, -z or AZ,EL (render::make_camera)
  bool perspective = false;
  std::optional<std::string> title;           ///< none: the figure's own; "none": no title (fig7 takes only "none")
  std::optional<std::string> caption;         ///< a caption under the figure (not fig7)
  std::string out = "out/render/figure.png";  ///< the file written: .png, or .pdf (the scene a raster at the dpi)
  ProgressFn progress;                        ///< the map computed, and the approximate T on the icosphere
};

/// What render_figure wrote.
struct RenderedFigure {
  std::string out;
  int width_px = 0, height_px = 0;  ///< [px] as written: taller than asked where the text needed the room
  double dpi = 0.0;                 ///< [px/inch]
  double font_pt = 0.0;             ///< [pt]
  std::string view;
  size_t triangles = 0;
  std::string gl_renderer;   ///< the OpenGL renderer that drew it
  double wall_time_s = 0.0;  ///< [s] the whole call, the map computed included
};

/// Throws InputError naming the request's quantity (width_mm, height_mm, dpi, font_pt, size_px, out, title, caption,
/// view, level, colormap, model or T_s) when the request cannot be drawn, before any work.
void validate(const RenderRequest& request);

/// Validates the request, makes its figure (computing the scenario's map when it has no map_dir) and draws it to
/// request.out with an offscreen renderer (its folder created). Throws InputError for bad input, naming kind,
/// angle_deg or map when the map lacks what the figure needs; std::runtime_error when OSMesa is missing, before
/// anything is written.
RenderedFigure render_figure(const RenderRequest& request);

}  // namespace cmgatlas::atlas
