#include "render/overlay.h"

#include <cmath>
#include <stdexcept>

#include <imgui.h>

#include "render/axis_range.h"
#include "render/figure.h"
#include "render/gl_functions.h"
#include "render/print_size.h"

namespace cmgatlas::render {

GLuint link_program(const Gl& gl, const char* vs, const char* fs);

namespace {

constexpr const char* kUiVs = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_color;
uniform mat4 u_proj;
out vec2 v_uv;
out vec4 v_color;
void main() { v_uv = a_uv; v_color = a_color; gl_Position = u_proj * vec4(a_pos, 0.0, 1.0); }
)";
constexpr const char* kUiFs = R"(#version 330 core
in vec2 v_uv;
in vec4 v_color;
uniform sampler2D u_tex;
out vec4 frag;
void main() { frag = v_color * texture(u_tex, v_uv); }
)";

}  // namespace

OverlayLayout overlay_layout(const FigureSpec& spec) {
  OverlayLayout l;
  const int W = spec.width_px, H = spec.height_px;
  l.font_px = std::max(6.0, spec.font_pt * spec.dpi / 72.0);
  const int pad = static_cast<int>(std::lround(0.6 * l.font_px));
  const int title_h = spec.title.empty() ? 0 : static_cast<int>(std::lround(1.6 * l.font_px));
  const int caption_h = spec.caption.empty() ? 0 : static_cast<int>(std::lround(1.6 * l.font_px));
  l.title_y = pad;
  l.caption_y = H - caption_h;
  l.scene_x = 0;
  l.scene_y = title_h + pad;
  l.scene_h = std::max(1, H - l.scene_y - caption_h - pad);
  int right = 0;
  if (spec.colorbar) {
    l.has_colorbar = true;
    l.bar_w = std::max(4, static_cast<int>(std::lround(0.9 * l.font_px)));
    const int label_w = static_cast<int>(std::lround(4.5 * l.font_px));
    right = l.bar_w + label_w + 2 * pad;
    l.bar_x = W - right + pad;
    l.bar_y = l.scene_y + static_cast<int>(std::lround(2.0 * l.font_px));
    l.bar_h = std::max(4, l.scene_h - static_cast<int>(std::lround(3.5 * l.font_px)));
  }
  l.scene_w = std::max(1, W - right);
  l.triad_len = static_cast<int>(std::lround(0.07 * std::min(l.scene_w, l.scene_h) + 1.5 * l.font_px));
  l.triad_x = pad + l.triad_len + static_cast<int>(l.font_px);
  l.triad_y = l.scene_y + l.scene_h - l.triad_len - static_cast<int>(l.font_px);
  return l;
}

OverlayRenderer::OverlayRenderer(const Gl& gl) : gl_(gl), program_(link_program(gl, kUiVs, kUiFs)) {}

OverlayRenderer::~OverlayRenderer() { gl_.DeleteProgram(program_); }

namespace {

// Sets up the current ImGui context for a canvas of the figure's size and adds the overlay font at font_px.
ImFont* configure_imgui_io(const FigureSpec& spec, const std::string& font, double font_px) {
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  io.LogFilename = nullptr;
  io.DisplaySize = ImVec2(static_cast<float>(spec.width_px), static_cast<float>(spec.height_px));
  io.DeltaTime = 1.0f / 60.0f;
  ImFontConfig cfg;
  cfg.OversampleH = 2;
  // Latin-1 (°), Greek (φ, θ, ω), super- and subscripts (⁻¹, ₀) and the modifier letters (ᵀ).
  static const ImWchar ranges[] = {0x0020, 0x00FF, 0x0370, 0x03FF, 0x1D2C, 0x1D6A, 0x2070, 0x209F, 0};
  return io.Fonts->AddFontFromFileTTF(font.c_str(), static_cast<float>(font_px), &cfg, ranges);
}

// Uploads the font atlas of the current ImGui context as a GL texture and returns it.
GLuint upload_font_texture(const Gl& gl) {
  ImGuiIO& io = ImGui::GetIO();
  unsigned char* pixels = nullptr;
  int tw = 0, th = 0;
  io.Fonts->GetTexDataAsRGBA32(&pixels, &tw, &th);
  GLuint tex = 0;
  gl.GenTextures(1, &tex);
  gl.BindTexture(GL_TEXTURE_2D, tex);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGBA, tw, th, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
  io.Fonts->SetTexID(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(tex)));
  return tex;
}

ImU32 im(Rgba c) { return IM_COL32(c.r, c.g, c.b, c.a); }

// The overlays into the frame's ImGui draw list.
class ImGuiPainter : public OverlayPainter {
 public:
  ImGuiPainter(ImDrawList* d, ImFont* f, float em, float line) : d_(d), f_(f), em_(em), line_(line) {}
  float em() const override { return em_; }
  float line() const override { return line_; }
  float text_width(const std::string& s) const override { return f_->CalcTextSizeA(line_, 1e9f, 0.0f, s.c_str()).x; }
  void text(float x, float top, const std::string& s, Rgba c) override {
    d_->AddText(f_, line_, ImVec2(x, top), im(c), s.c_str());
  }
  void line(float x0, float y0, float x1, float y1, float w, Rgba c) override {
    d_->AddLine(ImVec2(x0, y0), ImVec2(x1, y1), im(c), w);
  }
  void frame(float x0, float y0, float x1, float y1, float w, Rgba c) override {
    d_->AddRect(ImVec2(x0, y0), ImVec2(x1, y1), im(c), 0.0f, 0, w);
  }
  void gradient(float x0, float y0, float x1, float y1, Rgba top, Rgba bottom) override {
    d_->AddRectFilledMultiColor(ImVec2(x0, y0), ImVec2(x1, y1), im(top), im(top), im(bottom), im(bottom));
  }

 private:
  ImDrawList* d_;
  ImFont* f_;
  float em_, line_;
};

constexpr Rgba kInk{20, 20, 20, 255};

Rgba rgba(const std::array<std::uint8_t, 3>& c) { return {c[0], c[1], c[2], 255}; }

float line_width(const OverlayPainter& p) { return std::max(1.0f, p.em() / 10.0f); }

void draw_text_centred(OverlayPainter& p, const std::string& s, float cx, float y) {
  p.text(std::round(cx - 0.5f * p.text_width(s)), y, s, kInk);
}

// The world axes as seen by the camera, each arm labelled just beyond its tip.
void draw_axes_triad(OverlayPainter& p, const FigureSpec& spec, const OverlayLayout& l, const Camera& cam) {
  const float fs = p.line(), lw = line_width(p);
  const float ox = static_cast<float>(l.triad_x), oy = static_cast<float>(l.triad_y);
  const Rgba colours[3] = {{200, 40, 40, 255}, {30, 150, 50, 255}, {40, 70, 210, 255}};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d v = cam.world_to_view * Eigen::Vector3d::Unit(i);
    const float tx = ox + static_cast<float>(v.x() * l.triad_len), ty = oy - static_cast<float>(v.y() * l.triad_len);
    p.line(ox, oy, tx, ty, 2.0f * lw, colours[i]);
    const std::string& label = spec.axis_labels[i];
    const float w = p.text_width(label), h = fs;
    const float ex = static_cast<float>(v.x()), ey = -static_cast<float>(v.y());
    const float norm = std::max(1e-3f, std::sqrt(ex * ex + ey * ey));
    p.text(tx + (0.5f * w + 0.3f * fs) * ex / norm - 0.5f * w, ty + 0.9f * fs * ey / norm - 0.5f * h, label,
           colours[i]);
  }
}

// The colour gradient (top = hi) in a frame, with ticks and their labels to its right and the label above it.
void draw_colorbar(OverlayPainter& p, const ColorbarSpec& cb, const OverlayLayout& l) {
  const float fs = p.line(), lw = line_width(p);
  const float x0 = static_cast<float>(l.bar_x), x1 = x0 + l.bar_w, y0 = static_cast<float>(l.bar_y), y1 = y0 + l.bar_h;
  const int n = 64;
  for (int k = 0; k < n; ++k) {  // top = hi
    const float ya = y0 + (y1 - y0) * k / n, yb = y0 + (y1 - y0) * (k + 1) / n;
    p.gradient(x0, ya, x1, yb + 0.5f, rgba(cb.colormap(1.0 - static_cast<double>(k) / n)),
               rgba(cb.colormap(1.0 - static_cast<double>(k + 1) / n)));
  }
  p.frame(x0, y0, x1, y1, lw, kInk);
  // A range at rounding level is drawn as a fixed span around its value (drawable_range): its ticks have room.
  const AxisRange axis = drawable_range(cb.range.lo, cb.range.hi);
  const ColorRange range{axis.lo, axis.hi};
  const std::vector<double> ticks = nice_ticks(range.lo, range.hi, 5);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  for (double t : ticks) {
    const float y = y1 - static_cast<float>(range.normalise(t)) * (y1 - y0);
    p.line(x1, y, x1 + 0.4f * fs, y, lw, kInk);
    p.text(x1 + 0.6f * fs, y - 0.5f * fs, tick_label(t, step), kInk);
  }
  p.text(std::round(0.5f * (x0 + x1) - 0.5f * p.text_width(cb.label) + 0.5f * fs), y0 - 1.5f * fs, cb.label, kInk);
}

}  // namespace

const FontMetrics& overlay_font_metrics() {
  static const FontMetrics m = [] {
    const std::string font = overlay_font_path();
    if (font.empty()) throw std::runtime_error("the overlay font is missing: apt-get install fonts-dejavu-core");
    return read_font_metrics(font);
  }();
  return m;
}

void paint_overlays(OverlayPainter& p, const FigureSpec& spec, const OverlayLayout& l, const Camera& cam) {
  if (!spec.title.empty()) draw_text_centred(p, spec.title, 0.5f * spec.width_px, static_cast<float>(l.title_y));
  if (!spec.caption.empty()) draw_text_centred(p, spec.caption, 0.5f * spec.width_px, static_cast<float>(l.caption_y));
  if (spec.axes_triad) draw_axes_triad(p, spec, l, cam);
  if (spec.colorbar && l.has_colorbar) draw_colorbar(p, *spec.colorbar, l);
}

namespace {

// ImDrawData through a small GL 3.3 pipeline: alpha blending, scissored, pixel-exact orthographic projection.
void render_draw_data(const Gl& gl, GLuint program, const ImDrawData* dd, float W, float H) {
  gl.Enable(GL_BLEND);
  gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  gl.Disable(GL_DEPTH_TEST);
  gl.Enable(GL_SCISSOR_TEST);
  gl.UseProgram(program);
  const float proj[16] = {2.0f / W, 0, 0, 0, 0, -2.0f / H, 0, 0, 0, 0, -1, 0, -1, 1, 0, 1};
  gl.UniformMatrix4fv(gl.GetUniformLocation(program, "u_proj"), 1, GL_FALSE, proj);
  gl.Uniform1i(gl.GetUniformLocation(program, "u_tex"), 0);
  gl.ActiveTexture(GL_TEXTURE0);
  GLuint vao, vbo, ibo;
  gl.GenVertexArrays(1, &vao);
  gl.BindVertexArray(vao);
  gl.GenBuffers(1, &vbo);
  gl.GenBuffers(1, &ibo);
  gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
  gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, ibo);
  const GLsizei stride = sizeof(ImDrawVert);
  gl.VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(ImDrawVert, pos)));
  gl.VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offsetof(ImDrawVert, uv)));
  gl.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, stride, reinterpret_cast<void*>(offsetof(ImDrawVert, col)));
  for (GLuint a = 0; a < 3; ++a) gl.EnableVertexAttribArray(a);
  for (int n = 0; n < dd->CmdListsCount; ++n) {
    const ImDrawList* cl = dd->CmdLists[n];
    gl.BufferData(GL_ARRAY_BUFFER, cl->VtxBuffer.Size * static_cast<GLsizeiptr>(sizeof(ImDrawVert)), cl->VtxBuffer.Data,
                  GL_STREAM_DRAW);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, cl->IdxBuffer.Size * static_cast<GLsizeiptr>(sizeof(ImDrawIdx)),
                  cl->IdxBuffer.Data, GL_STREAM_DRAW);
    for (const ImDrawCmd& cmd : cl->CmdBuffer) {
      const ImVec4 r = cmd.ClipRect;
      gl.Scissor(static_cast<GLint>(r.x), static_cast<GLint>(H - r.w), static_cast<GLsizei>(r.z - r.x),
                 static_cast<GLsizei>(r.w - r.y));
      gl.BindTexture(GL_TEXTURE_2D, static_cast<GLuint>(reinterpret_cast<intptr_t>(cmd.GetTexID())));
      gl.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(cmd.ElemCount),
                      sizeof(ImDrawIdx) == 2 ? GL_UNSIGNED_SHORT : GL_UNSIGNED_INT,
                      reinterpret_cast<void*>(static_cast<intptr_t>(cmd.IdxOffset * sizeof(ImDrawIdx))));
    }
  }
  gl.Disable(GL_SCISSOR_TEST);
  gl.DeleteBuffers(1, &vbo);
  gl.DeleteBuffers(1, &ibo);
  gl.DeleteVertexArrays(1, &vao);
}

}  // namespace

void OverlayRenderer::draw(const FigureSpec& spec, const OverlayLayout& l, const Camera& cam) {
  const std::string font = overlay_font_path();
  const FontMetrics& metrics = overlay_font_metrics();
  IMGUI_CHECKVERSION();
  ImGuiContext* ctx = ImGui::CreateContext();
  // Dear ImGui sizes a font by its line (hhea ascender to descender), a text's size is its em: the line in ems.
  const float em = static_cast<float>(l.font_px),
              fs = static_cast<float>(l.font_px * (metrics.ascender - metrics.descender));
  ImFont* f = configure_imgui_io(spec, font, fs);
  const GLuint tex = upload_font_texture(gl_);

  ImGui::NewFrame();
  ImGuiPainter painter(ImGui::GetForegroundDrawList(), f, em, fs);
  paint_overlays(painter, spec, l, cam);
  ImGui::Render();

  const ImGuiIO& io = ImGui::GetIO();
  render_draw_data(gl_, program_, ImGui::GetDrawData(), io.DisplaySize.x, io.DisplaySize.y);
  gl_.DeleteTextures(1, &tex);
  ImGui::DestroyContext(ctx);
}

}  // namespace cmgatlas::render
