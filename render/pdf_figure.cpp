// The only translation unit that includes cairo headers: 3-D figures as PDF, the scene a raster, the rest vectors.
#include <cairo-pdf.h>
#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>

#include "render/figure.h"
#include "render/overlay.h"

namespace cmgatlas::render {
namespace {

// The overlays as cairo paths and glyphs, in the canvas's pixels (the context is scaled to points).
class CairoPainter : public OverlayPainter {
 public:
  CairoPainter(cairo_t* cr, float em, const FontMetrics& m) : cr_(cr), em_(em), m_(m) {
    cairo_select_font_face(cr_, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr_, em_);  // cairo's font size is the em
  }
  float em() const override { return em_; }
  float line() const override { return em_ * static_cast<float>(m_.ascender - m_.descender); }
  void text(float x, float top, const std::string& s, Rgba c, float scale) override {
    set(c);
    cairo_set_font_size(cr_, em_ * scale);
    cairo_move_to(cr_, x, top + em_ * scale * m_.ascender);  // the baseline, an ascender below the line's top
    cairo_show_text(cr_, s.c_str());
    cairo_set_font_size(cr_, em_);
  }
  void line(float x0, float y0, float x1, float y1, float w, Rgba c) override {
    set(c);
    cairo_set_line_width(cr_, w);
    cairo_move_to(cr_, x0, y0);
    cairo_line_to(cr_, x1, y1);
    cairo_stroke(cr_);
  }
  void frame(float x0, float y0, float x1, float y1, float w, Rgba c) override {
    set(c);
    cairo_set_line_width(cr_, w);
    cairo_rectangle(cr_, x0, y0, x1 - x0, y1 - y0);
    cairo_stroke(cr_);
  }
  void gradient(float x0, float y0, float x1, float y1, Rgba top, Rgba bottom) override {
    cairo_pattern_t* g = cairo_pattern_create_linear(0, y0, 0, y1);
    cairo_pattern_add_color_stop_rgba(g, 0, top.r / 255.0, top.g / 255.0, top.b / 255.0, top.a / 255.0);
    cairo_pattern_add_color_stop_rgba(g, 1, bottom.r / 255.0, bottom.g / 255.0, bottom.b / 255.0, bottom.a / 255.0);
    cairo_rectangle(cr_, x0, y0, x1 - x0, y1 - y0);
    cairo_set_source(cr_, g);
    cairo_fill(cr_);
    cairo_pattern_destroy(g);
  }

 private:
  void set(Rgba c) { cairo_set_source_rgba(cr_, c.r / 255.0, c.g / 255.0, c.b / 255.0, c.a / 255.0); }
  cairo_t* cr_;
  float em_;
  const FontMetrics& m_;
};

}  // namespace

namespace {

// The image as a cairo surface: cairo's ARGB32 is native-endian 32-bit words, B G R A in memory on little-endian
// machines.
cairo_surface_t* raster_surface(const Image& img) {
  cairo_surface_t* raster = cairo_image_surface_create(CAIRO_FORMAT_ARGB32, img.width, img.height);
  cairo_surface_flush(raster);
  unsigned char* data = cairo_image_surface_get_data(raster);
  const int stride = cairo_image_surface_get_stride(raster);
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const std::uint8_t* s = &img.rgba[(static_cast<size_t>(y) * img.width + x) * 4];
      const std::uint32_t v = (0xFFu << 24) | (static_cast<std::uint32_t>(s[0]) << 16) |
                              (static_cast<std::uint32_t>(s[1]) << 8) | s[2];  // opaque: no premultiplication
      std::memcpy(data + static_cast<size_t>(y) * stride + 4 * static_cast<size_t>(x), &v, 4);
    }
  cairo_surface_mark_dirty(raster);
  return raster;
}

}  // namespace

void FigureRenderer::render_pdf(const FigureSpec& spec, const std::string& path) { render_pdf({spec}, 1, path); }

void FigureRenderer::render_pdf(const std::vector<FigureSpec>& panels, int cols, const std::string& path) {
  if (panels.empty() || cols < 1) throw std::invalid_argument("render_pdf: no panels");
  std::vector<FigureSpec> specs;
  int cw = 0, ch = 0;  // the cells, as compose() lays out the PNG
  for (const FigureSpec& p : panels) {
    specs.push_back(p);
    specs.back().height_px = overlay_layout(p).height_px;  // as render() grows it
    cw = std::max(cw, p.width_px), ch = std::max(ch, specs.back().height_px);
  }
  const int n = static_cast<int>(specs.size()), c = std::min(cols, n), rows = (n + c - 1) / c;
  const double pt_per_px = 72.0 / specs.front().dpi;
  cairo_surface_t* pdf = cairo_pdf_surface_create(path.c_str(), c * cw * pt_per_px, rows * ch * pt_per_px);
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> pdf_owner(pdf, cairo_surface_destroy);
  if (cairo_surface_status(pdf) != CAIRO_STATUS_SUCCESS) throw std::runtime_error("cannot write " + path);
  cairo_t* cr = cairo_create(pdf);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr_owner(cr, cairo_destroy);
  cairo_scale(cr, pt_per_px, pt_per_px);  // draw in the canvas's pixels
  for (int k = 0; k < n; ++k) {
    const FigureSpec& spec = specs[static_cast<size_t>(k)];
    FigureSpec scene = spec;
    scene.overlays = false;
    Camera cam;  // the scene's, for the triad
    const Image img = render(scene, cam);
    std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> raster(raster_surface(img),
                                                                              cairo_surface_destroy);
    cairo_save(cr);
    cairo_translate(cr, (k % c) * cw + (cw - img.width) / 2, (k / c) * ch + (ch - img.height) / 2);
    cairo_set_source_surface(cr, raster.get(), 0, 0);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
    cairo_paint(cr);
    const OverlayLayout layout = overlay_layout(spec);
    CairoPainter painter(cr, static_cast<float>(layout.font_px), overlay_font_metrics());
    paint_overlays(painter, spec, layout, cam);
    cairo_restore(cr);
  }
  cairo_show_page(cr);
  cr_owner.reset();
  cairo_surface_finish(pdf);
  if (cairo_surface_status(pdf) != CAIRO_STATUS_SUCCESS) throw std::runtime_error("cannot write " + path);
  pdf_owner.reset();
  make_pdf_reproducible(path);
}

}  // namespace cmgatlas::render
