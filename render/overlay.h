#pragma once

#include "render/camera.h"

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
