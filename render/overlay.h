#pragma once

#include <cstdint>
#include <string>

#include "render/camera.h"
#include "render/print_size.h"

namespace cmgatlas::render {

struct FigureSpec;
struct Gl;

/// Where the overlays and the 3-D scene go on the canvas, in pixels (origin top-left). Computed without GL.
struct OverlayLayout {
  double font_px = 12.0;
  int scene_x = 0, scene_y = 0, scene_w = 0, scene_h = 0;
  bool has_colorbar = false;
  int bar_x = 0, bar_y = 0, bar_w = 0, bar_h = 0;  ///< the colour gradient; ticks and labels to its right
  int title_y = 0, caption_y = 0;                  ///< text baselines' top
  int triad_x = 0, triad_y = 0, triad_len = 0;     ///< axes triad origin and arm length
};

OverlayLayout overlay_layout(const FigureSpec& spec);

/// The camera framing every layer's (scaled) positions in the layout's 3-D viewport.
Camera scene_camera(const FigureSpec& spec, const OverlayLayout& layout);

/// An sRGB colour with alpha.
struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
};

/// What the overlays are drawn with, in pixels of the canvas (origin top-left): Dear ImGui's draw lists into the GL
/// frame, or cairo's vector paths and glyphs into a PDF. One layout and one drawing of the overlays serve both.
class OverlayPainter {
 public:
  virtual ~OverlayPainter() = default;
  /// [px] the font's em and its line (hhea ascender to descender)
  virtual float em() const = 0;
  virtual float line() const = 0;
  virtual float text_width(const std::string& text) const = 0;
  /// Text whose line box has its top-left corner at (x, top).
  virtual void text(float x, float top, const std::string& text, Rgba colour) = 0;
  virtual void line(float x0, float y0, float x1, float y1, float width, Rgba colour) = 0;
  virtual void frame(float x0, float y0, float x1, float y1, float width, Rgba colour) = 0;
  /// A filled rectangle whose colour runs from `top` at y0 to `bottom` at y1.
  virtual void gradient(float x0, float y0, float x1, float y1, Rgba top, Rgba bottom) = 0;
};

/// Title, caption, axes triad and colorbar of `spec` with `painter`.
void paint_overlays(OverlayPainter& painter, const FigureSpec& spec, const OverlayLayout& layout, const Camera& camera);

/// The overlay font's metrics (read once).
const FontMetrics& overlay_font_metrics();

/// Draws title, caption, axes triad and colorbar with Dear ImGui (its draw lists, no windows) in the current GL
/// context, through the renderer's own GL 3.3 pipeline for ImDrawData (the packaged OpenGL3 backend loads libGL through
/// GLX, which fails under OSMesa).
class OverlayRenderer {
 public:
  explicit OverlayRenderer(const Gl& gl);
  ~OverlayRenderer();
  void draw(const FigureSpec& spec, const OverlayLayout& layout, const Camera& camera);

 private:
  const Gl& gl_;
  unsigned program_ = 0;
};

}  // namespace cmgatlas::render
