#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/print_size.h"

namespace cmgatlas::render {

struct FigureSpec;
struct Gl;

/// An sRGB colour with alpha.
struct Rgba {
  std::uint8_t r = 0, g = 0, b = 0, a = 255;
};

/// One text of the overlays, measured and placed: its line box (top-left x, top; width, height) in canvas pixels,
/// origin top-left. `text` may hold subscripts: "_" then one character or a {group} ("φ_f", "T_{opt}"), set at 70%.
struct PlacedText {
  std::string text, role;  ///< role: title, caption, key, colorbar label, tick, axis label
  double x = 0.0, top = 0.0, width = 0.0, height = 0.0;
  Rgba colour{20, 20, 20, 255};
};

/// A line, a frame or a filled box of the overlays (a triad arm, a tick, a key's swatch), in canvas pixels.
struct PlacedLine {
  enum class Shape { kLine, kFrame, kBox };  ///< frame and box: from corner (x0, y0) to (x1, y1)
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0, width = 1.0;
  Rgba colour;
  Shape shape = Shape::kLine;
};

/// Where the overlays and the 3-D scene go on the canvas, in pixels (origin top-left). Every text is measured with
/// the overlay font's advances before it is placed: a title or caption wider than the canvas wraps onto more lines,
/// the colorbar's column is as wide as its widest label, and when the text leaves the scene less than 40% of the
/// canvas's width in height the canvas grows (height_px > the spec's). The axes triad goes in the corner of the scene
/// that the meshes cover least, or, when every corner is covered, in a strip left of the scene.
struct OverlayLayout {
  int width_px = 0, height_px = 0;  ///< the canvas: the spec's width, its height or more
  double font_px = 12.0;
  int scene_x = 0, scene_y = 0, scene_w = 0, scene_h = 0;
  bool has_colorbar = false;
  int bar_x = 0, bar_y = 0, bar_w = 0, bar_h = 0;  ///< the colour gradient; ticks and labels to its right
  int triad_x = 0, triad_y = 0, triad_len = 0;     ///< axes triad origin and arm length
  std::vector<PlacedText> texts;                   ///< every text drawn
  std::vector<PlacedLine> lines;                   ///< every line and box drawn but the gradient
};

/// The layout of `spec` (the camera of its scene: scene_camera). Throws std::runtime_error without the overlay font.
OverlayLayout overlay_layout(const FigureSpec& spec);

/// A text's width [px] at `font_px` (subscripts at 70%), with the overlay font's advances.
double overlay_text_width(const std::string& text, double font_px);

/// Texts of `layout` that leave its canvas or overlap another text (a pair overlaps when their boxes share more than
/// `tolerance_px` in both directions): each as "ROLE 'TEXT' ...". Empty when every text fits.
std::vector<std::string> overlay_text_problems(const OverlayLayout& layout, double tolerance_px = 0.5);

/// The camera framing every layer's (scaled) positions in the layout's 3-D viewport.
Camera scene_camera(const FigureSpec& spec, const OverlayLayout& layout);

/// What the overlays are drawn with, in pixels of the canvas (origin top-left): Dear ImGui's draw lists into the GL
/// frame, or cairo's vector paths and glyphs into a PDF. One layout and one drawing of the overlays serve both.
class OverlayPainter {
 public:
  virtual ~OverlayPainter() = default;
  /// [px] the font's em and its line (hhea ascender to descender)
  virtual float em() const = 0;
  virtual float line() const = 0;
  /// Plain text (no subscript markup) whose line box has its top-left corner at (x, top), at `scale` × the em.
  virtual void text(float x, float top, const std::string& text, Rgba colour, float scale = 1.0f) = 0;
  virtual void line(float x0, float y0, float x1, float y1, float width, Rgba colour) = 0;
  virtual void frame(float x0, float y0, float x1, float y1, float width, Rgba colour) = 0;
  /// A filled rectangle whose colour runs from `top` at y0 to `bottom` at y1.
  virtual void gradient(float x0, float y0, float x1, float y1, Rgba top, Rgba bottom) = 0;
};

/// Title, caption, key, axes triad and colorbar of `spec`, as `layout` placed them, with `painter`.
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
