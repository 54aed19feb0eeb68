#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mesh/colormap.h"
#include "mesh/mesh_data.h"
#include "render/camera.h"
#include "render/gl_context.h"
#include "render/png_writer.h"

namespace cmgatlas::render {

struct ColorbarSpec {
  Colormap colormap = Colormap::by_name("viridis");
  ColorRange range;
  std::string label;  ///< with its unit, e.g. "T [s]"
};

/// One entry of a figure's key: a swatch of a mesh colour and what it means ("elliptic").
struct KeyEntry {
  std::string label;
  std::array<std::uint8_t, 4> colour = {0, 0, 0, 255};
};

/// One mesh of a figure. alpha < 1 draws it semi-transparent, sorted back to front over the opaque ones.
struct FigureLayer {
  const MeshData* mesh = nullptr;
  float alpha = 1.0f;
};

struct FigureSpec {
  int width_px = 1600, height_px = 1200;
  double dpi = 300.0;
  std::string view = "iso";
  bool perspective = false;
  std::vector<FigureLayer> layers;
  double position_scale = 1.0;  ///< positions are multiplied by this (e.g. 1/hw for axes in hw units)
  std::string title, caption;
  std::array<std::string, 3> axis_labels = {"x", "y", "z"};
  bool axes_triad = true;
  std::vector<KeyEntry> key;  ///< a row of swatches under the title (the singular surfaces' classes)
  std::optional<ColorbarSpec> colorbar;
  double font_pt = 8.0;  ///< text size at the figure's dpi
  int msaa_samples = 4;
  bool overlays = true;  ///< false: the shaded scene alone (what a PDF embeds under its vector overlays)
  std::array<float, 3> background = {1.0f, 1.0f, 1.0f};
};

/// Renders figures offscreen: shaded meshes (two-light Blinn–Phong per pixel, two-sided), sorted transparency, 4×
/// MSAA, and Dear ImGui overlays (title, caption, axes triad, colorbar) drawn in the same context with DejaVu Sans.
class FigureRenderer {
 public:
  /// Throws std::runtime_error when OSMesa or a GL entry point is missing.
  FigureRenderer();
  ~FigureRenderer();
  Image render(const FigureSpec& spec);
  /// The figure as a PDF of its printed size (width_px / dpi inches): the shaded scene as an embedded raster at the
  /// spec's dpi, the title, caption, colorbar and axes triad as vector paths and glyphs (cairo). Throws
  /// std::runtime_error when the file cannot be written.
  void render_pdf(const FigureSpec& spec, const std::string& path);
  /// Panels in one PDF, `cols` to a row in cells of the largest panel's size (as compose() sets their PNG).
  void render_pdf(const std::vector<FigureSpec>& panels, int cols, const std::string& path);
  /// GL_RENDERER of the context, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)".
  std::string gl_renderer() const;

 private:
  /// render(), also giving the camera the scene was drawn with (render_pdf draws the triad with it).
  Image render(const FigureSpec& spec, Camera& camera);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The font the overlays use (fonts-dejavu-core), or "" when it is missing.
std::string overlay_font_path();

}  // namespace cmgatlas::render
