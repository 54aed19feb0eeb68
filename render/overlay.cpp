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

namespace {

constexpr double kSubscript = 0.7;  // a subscript's size in ems, its baseline 0.2 em lower
constexpr Rgba kInk{20, 20, 20, 255};

// "T_{opt}" as runs of (text, subscript): "_" takes the next character, or a {group}.
std::vector<std::pair<std::string, bool>> text_runs(const std::string& s) {
  std::vector<std::pair<std::string, bool>> runs{{"", false}};
  for (size_t i = 0; i < s.size();) {
    if (s[i] == '_' && i + 1 < s.size()) {
      size_t n = 1, skip = 1;
      if (s[i + 1] == '{' && s.find('}', i + 2) != std::string::npos) {
        n = s.find('}', i + 2) - i - 2, skip = 2;
      } else {
        const unsigned char b = static_cast<unsigned char>(s[i + 1]);
        n = b < 0x80 ? 1 : b < 0xE0 ? 2 : b < 0xF0 ? 3 : 4;
      }
      runs.push_back({s.substr(i + skip, n), true});
      runs.push_back({"", false});
      i += skip + n + (skip == 2 ? 1 : 0);
    } else {
      runs.back().first += s[i++];
    }
  }
  return runs;
}

bool has_subscript(const std::string& s) {
  for (const auto& r : text_runs(s))
    if (r.second) return true;
  return false;
}

// The line box's height [px] of a text: the font's line, and a subscript's drop below it.
double text_height(const std::string& s, double em) {
  const FontMetrics& m = overlay_font_metrics();
  return em * (m.ascender - m.descender) + (has_subscript(s) ? 0.2 * em : 0.0);
}

// Words of `s` on lines at most `width` wide; a word wider than a line is broken between characters.
std::vector<std::string> wrap(const std::string& s, double em, double width) {
  std::vector<std::string> lines;
  std::string line, word;
  auto fits = [&](const std::string& t) { return overlay_text_width(t, em) <= width; };
  auto push_word = [&] {
    if (word.empty()) return;
    const std::string joined = line.empty() ? word : line + " " + word;
    if (fits(joined)) {
      line = joined;
    } else {
      if (!line.empty()) lines.push_back(line);
      line.clear();
      while (!fits(word) && word.size() > 1) {  // break at the last UTF-8 boundary that fits
        size_t cut = word.size() - 1;
        while (cut > 1 && (!fits(word.substr(0, cut)) || (static_cast<unsigned char>(word[cut]) & 0xC0) == 0x80)) --cut;
        lines.push_back(word.substr(0, cut));
        word = word.substr(cut);
      }
      line = word;
    }
    word.clear();
  };
  for (char c : s) c == ' ' ? push_word() : void(word += c);
  push_word();
  if (!line.empty()) lines.push_back(line);
  return lines;
}

// Centred lines of text from `top` down; returns the top below them.
double place_lines(OverlayLayout& l, const std::vector<std::string>& lines, const std::string& role, double top) {
  for (const std::string& t : lines) {
    const double w = overlay_text_width(t, l.font_px), h = text_height(t, l.font_px);
    l.texts.push_back({t, role, std::round(0.5 * (l.width_px - w)), top, w, h, kInk});
    top += h;
  }
  return top;
}

// The key's entries in centred rows from `top`: a swatch, its label, a gap. Returns the top below them.
double place_key(OverlayLayout& l, const std::vector<KeyEntry>& key, double pad, double top) {
  const double em = l.font_px, sw = 0.9 * em, gap = 0.35 * em, sep = 1.2 * em, line = text_height("", em);
  std::vector<std::vector<size_t>> rows(1);
  double row_w = 0.0;
  auto entry_w = [&](size_t i) { return sw + gap + overlay_text_width(key[i].label, em); };
  for (size_t i = 0; i < key.size(); ++i) {
    const double add = (rows.back().empty() ? 0.0 : sep) + entry_w(i);
    if (!rows.back().empty() && row_w + add > l.width_px - 2 * pad) rows.push_back({}), row_w = 0.0;
    row_w += rows.back().empty() ? entry_w(i) : add;
    rows.back().push_back(i);
  }
  for (const std::vector<size_t>& row : rows) {
    double w = 0.0;
    for (size_t i : row) w += (w > 0 ? sep : 0.0) + entry_w(i);
    double x = std::round(0.5 * (l.width_px - w));
    for (size_t i : row) {
      const auto& c = key[i].colour;
      const double y0 = top + 0.5 * (line - sw);
      l.lines.push_back({x, y0, x + sw, y0 + sw, 1.0, Rgba{c[0], c[1], c[2], 255}, PlacedLine::Shape::kBox});
      l.lines.push_back({x, y0, x + sw, y0 + sw, std::max(1.0, em / 10.0), kInk, PlacedLine::Shape::kFrame});
      const double tw = overlay_text_width(key[i].label, em);
      l.texts.push_back({key[i].label, "key", x + sw + gap, top, tw, line, kInk});
      x += entry_w(i) + sep;
    }
    top += line;
  }
  return top;
}

// Ticks of `axis` at most 5, as many as keep their labels 1.2 lines apart on a bar `bar_h` tall (at least one).
std::vector<double> spaced_ticks(const AxisRange& axis, double bar_h, double line) {
  std::vector<double> ticks;
  for (int target = 5; target >= 1; --target) {
    ticks = nice_ticks(axis.lo, axis.hi, target);
    const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 0.0;
    if (ticks.size() <= 1 || step / (axis.hi - axis.lo) * bar_h >= 1.2 * line) return ticks;
  }
  if (ticks.size() > 1) ticks = {ticks[ticks.size() / 2]};
  return ticks;
}

double widest_label(const std::vector<double>& ticks, double em) {
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  double w = 0.0;
  for (double t : ticks) w = std::max(w, overlay_text_width(tick_label(t, step), em));
  return w;
}

// The colorbar's column right of the scene: ticks of drawable_range labelled to its right, its label above it
// (wrapped to at most a third of the canvas). Returns the column's width.
int place_colorbar(OverlayLayout& l, const ColorbarSpec& cb, double pad, double scene_top, double scene_bottom) {
  const double em = l.font_px, line = text_height("", em);
  const AxisRange axis = drawable_range(cb.range.lo, cb.range.hi);
  l.has_colorbar = true;
  l.bar_w = std::max(4, static_cast<int>(std::lround(0.9 * em)));
  auto column = [&](double label_w) { return static_cast<int>(std::ceil(l.bar_w + 0.6 * line + label_w + 2 * pad)); };
  const double first_w = widest_label(nice_ticks(axis.lo, axis.hi, 5), em);
  const std::vector<std::string> title = wrap(cb.label, em, std::max<double>(column(first_w) - pad, l.width_px / 3.0));
  double top = scene_top;
  for (const std::string& t : title) top += text_height(t, em);
  l.bar_y = static_cast<int>(std::ceil(top + 0.6 * line));
  l.bar_h = std::max(4, static_cast<int>(scene_bottom - 0.6 * line) - l.bar_y);
  const std::vector<double> ticks = spaced_ticks(axis, l.bar_h, line);
  const int right = column(std::max(first_w, widest_label(ticks, em)));
  l.bar_x = static_cast<int>(l.width_px - right + pad);
  top = scene_top;
  for (const std::string& t : title) {  // centred on the bar, kept inside the canvas
    const double w = overlay_text_width(t, em), h = text_height(t, em);
    const double x = std::min(l.bar_x + 0.5 * l.bar_w - 0.5 * w, l.width_px - pad - w);
    l.texts.push_back({t, "colorbar label", std::round(x), top, w, h, kInk});
    top += h;
  }
  const double lw = std::max(1.0, em / 10.0), x1 = l.bar_x + l.bar_w;
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  const ColorRange range{axis.lo, axis.hi};
  for (double t : ticks) {
    const double y = l.bar_y + l.bar_h - range.normalise(t) * l.bar_h;
    l.lines.push_back({x1, y, x1 + 0.4 * line, y, lw, kInk});
    const std::string label = tick_label(t, step);
    l.texts.push_back({label, "tick", x1 + 0.6 * line, y - 0.5 * line, overlay_text_width(label, em), line, kInk});
  }
  return right;
}

// The triad's arms and labels for origin (0, 0) as the camera sees the world axes.
void triad_parts(const FigureSpec& spec, const Camera& cam, double len, double em, std::vector<PlacedLine>& arms,
                 std::vector<PlacedText>& labels) {
  const Rgba colours[3] = {{200, 40, 40, 255}, {30, 150, 50, 255}, {40, 70, 210, 255}};
  const double fs = text_height("", em), lw = 2.0 * std::max(1.0, em / 10.0);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d v = cam.world_to_view * Eigen::Vector3d::Unit(i);
    const double tx = v.x() * len, ty = -v.y() * len;
    arms.push_back({0.0, 0.0, tx, ty, lw, colours[i]});
    const std::string& label = spec.axis_labels[i];
    const double w = overlay_text_width(label, em), h = text_height(label, em);
    const double ex = v.x(), ey = -v.y(), norm = std::max(1e-3, std::hypot(ex, ey));
    labels.push_back({label, "axis label", tx + (0.5 * w + 0.3 * fs) * ex / norm - 0.5 * w,
                      ty + 0.9 * fs * ey / norm - 0.5 * h, w, h, colours[i]});
  }
}

// The screen positions of (a sample of) every layer's vertices, in canvas pixels.
std::vector<Eigen::Vector2d> projected_vertices(const FigureSpec& spec, const OverlayLayout& l, const Camera& cam) {
  size_t n = 0;
  for (const FigureLayer& layer : spec.layers) n += layer.mesh->positions.size();
  const size_t stride = std::max<size_t>(1, n / 20000);
  std::vector<Eigen::Vector2d> out;
  size_t k = 0;
  for (const FigureLayer& layer : spec.layers)
    for (const Eigen::Vector3d& p : layer.mesh->positions)
      if (k++ % stride == 0)
        out.push_back(cam.project_px(p * spec.position_scale) + Eigen::Vector2d(l.scene_x, l.scene_y));
  return out;
}

// The triad in the least covered corner of the scene, or in a strip left of it when every corner is covered.
void place_triad(OverlayLayout& l, const FigureSpec& spec, double pad) {
  const double em = l.font_px;
  l.triad_len = static_cast<int>(std::lround(0.07 * std::min(l.scene_w, l.scene_h) + 1.5 * em));
  std::vector<PlacedLine> arms;
  std::vector<PlacedText> labels;
  triad_parts(spec, scene_camera(spec, l), l.triad_len, em, arms, labels);
  double bx0 = 0, bx1 = 0, by0 = 0, by1 = 0;  // the triad's box about its origin
  for (const PlacedLine& a : arms)
    bx0 = std::min(bx0, a.x1), bx1 = std::max(bx1, a.x1), by0 = std::min(by0, a.y1), by1 = std::max(by1, a.y1);
  for (const PlacedText& t : labels)
    bx0 = std::min(bx0, t.x), bx1 = std::max(bx1, t.x + t.width), by0 = std::min(by0, t.top),
    by1 = std::max(by1, t.top + t.height);
  const std::vector<Eigen::Vector2d> pts = projected_vertices(spec, l, scene_camera(spec, l));
  const double left = l.scene_x + pad - bx0, right = l.scene_x + l.scene_w - pad - bx1;
  const double top = l.scene_y + pad - by0, bottom = l.scene_y + l.scene_h - pad - by1;
  const Eigen::Vector2d corners[4] = {{left, bottom}, {left, top}, {right, bottom}, {right, top}};
  size_t best = SIZE_MAX;
  Eigen::Vector2d origin = corners[0];
  for (const Eigen::Vector2d& c : corners) {
    size_t covered = 0;
    for (const Eigen::Vector2d& p : pts)
      covered += p.x() >= c.x() + bx0 && p.x() <= c.x() + bx1 && p.y() >= c.y() + by0 && p.y() <= c.y() + by1;
    if (covered < best) best = covered, origin = c;
  }
  if (best > 0) {  // a strip of its own, the scene narrower
    const int strip = static_cast<int>(std::ceil(bx1 - bx0 + 2 * pad));
    l.scene_x += strip, l.scene_w = std::max(1, l.scene_w - strip);
    origin = {pad - bx0, bottom};
  }
  l.triad_x = static_cast<int>(std::lround(origin.x())), l.triad_y = static_cast<int>(std::lround(origin.y()));
  for (PlacedLine a : arms) {
    a.x0 += l.triad_x, a.x1 += l.triad_x, a.y0 += l.triad_y, a.y1 += l.triad_y;
    l.lines.push_back(a);
  }
  for (PlacedText t : labels) t.x += l.triad_x, t.top += l.triad_y, l.texts.push_back(t);
}

}  // namespace

double overlay_text_width(const std::string& text, double font_px) {
  const FontMetrics& m = overlay_font_metrics();
  double w = 0.0;
  for (const auto& [run, sub] : text_runs(text)) w += m.width(run) * font_px * (sub ? kSubscript : 1.0);
  return w;
}

OverlayLayout overlay_layout(const FigureSpec& spec) {
  OverlayLayout l;
  l.width_px = spec.width_px, l.height_px = spec.height_px;
  l.font_px = std::max(6.0, spec.font_pt * spec.dpi / 72.0);
  const double em = l.font_px, pad = std::round(0.6 * em), avail = l.width_px - 2 * pad;
  double top = pad;
  if (!spec.title.empty()) top = place_lines(l, wrap(spec.title, em, avail), "title", top) + 0.3 * em;
  if (!spec.key.empty()) top = place_key(l, spec.key, pad, top) + 0.3 * em;
  const std::vector<std::string> caption = wrap(spec.caption, em, avail);
  double caption_h = 0.0;
  for (const std::string& c : caption) caption_h += text_height(c, em);
  // The scene keeps at least 40% of the canvas's width in height: the canvas grows for the text, never the reverse.
  const double min_scene = std::round(0.4 * l.width_px);
  const double bottom_text = caption_h + (caption.empty() ? 0.0 : 0.3 * em) + pad;
  l.height_px = std::max(l.height_px, static_cast<int>(std::ceil(top + min_scene + bottom_text)));
  l.scene_x = 0;
  l.scene_y = static_cast<int>(std::ceil(top));
  l.scene_h = std::max(1, static_cast<int>(std::floor(l.height_px - bottom_text)) - l.scene_y);
  place_lines(l, caption, "caption", l.height_px - pad - caption_h);
  int right = 0;
  if (spec.colorbar) right = place_colorbar(l, *spec.colorbar, pad, l.scene_y, l.scene_y + l.scene_h);
  l.scene_w = std::max(1, l.width_px - right);
  if (spec.axes_triad) place_triad(l, spec, pad);
  return l;
}

std::vector<std::string> overlay_text_problems(const OverlayLayout& l, double tol) {
  std::vector<std::string> out;
  auto name = [](const PlacedText& t) { return t.role + " '" + t.text + "'"; };
  for (size_t i = 0; i < l.texts.size(); ++i) {
    const PlacedText& a = l.texts[i];
    if (a.x < -tol || a.top < -tol || a.x + a.width > l.width_px + tol || a.top + a.height > l.height_px + tol)
      out.push_back(name(a) + " leaves the " + std::to_string(l.width_px) + " x " + std::to_string(l.height_px) +
                    " canvas");
    for (size_t j = i + 1; j < l.texts.size(); ++j) {
      const PlacedText& b = l.texts[j];
      const double ox = std::min(a.x + a.width, b.x + b.width) - std::max(a.x, b.x);
      const double oy = std::min(a.top + a.height, b.top + b.height) - std::max(a.top, b.top);
      if (ox > tol && oy > tol) out.push_back(name(a) + " overlaps " + name(b));
    }
  }
  return out;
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
  void text(float x, float top, const std::string& s, Rgba c, float scale) override {
    d_->AddText(f_, line_ * scale, ImVec2(x, top), im(c), s.c_str());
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

Rgba rgba(const std::array<std::uint8_t, 3>& c) { return {c[0], c[1], c[2], 255}; }

// A placed text, its subscripts smaller and lower.
void draw_text(OverlayPainter& p, const PlacedText& t) {
  const FontMetrics& m = overlay_font_metrics();
  float x = static_cast<float>(t.x);
  const float em = p.em();
  for (const auto& [run, sub] : text_runs(t.text)) {
    if (run.empty()) continue;
    const float scale = sub ? static_cast<float>(kSubscript) : 1.0f;
    // A subscript's baseline 0.2 em below the text's: its line's top moves by the difference of the ascenders.
    const float top =
        static_cast<float>(t.top) + (sub ? static_cast<float>(em * (m.ascender * (1.0 - kSubscript) + 0.2)) : 0.0f);
    p.text(x, top, run, t.colour, scale);
    x += static_cast<float>(m.width(run) * em * scale);
  }
}

// The colour gradient (top = hi) in a frame.
void draw_gradient(OverlayPainter& p, const ColorbarSpec& cb, const OverlayLayout& l) {
  const float x0 = static_cast<float>(l.bar_x), x1 = x0 + l.bar_w, y0 = static_cast<float>(l.bar_y), y1 = y0 + l.bar_h;
  const int n = 64;
  for (int k = 0; k < n; ++k) {  // top = hi
    const float ya = y0 + (y1 - y0) * k / n, yb = y0 + (y1 - y0) * (k + 1) / n;
    p.gradient(x0, ya, x1, yb + 0.5f, rgba(cb.colormap(1.0 - static_cast<double>(k) / n)),
               rgba(cb.colormap(1.0 - static_cast<double>(k + 1) / n)));
  }
  p.frame(x0, y0, x1, y1, std::max(1.0f, p.em() / 10.0f), kInk);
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

void paint_overlays(OverlayPainter& p, const FigureSpec& spec, const OverlayLayout& l, const Camera&) {
  if (spec.colorbar && l.has_colorbar) draw_gradient(p, *spec.colorbar, l);
  for (const PlacedLine& a : l.lines) {
    const float x0 = static_cast<float>(a.x0), y0 = static_cast<float>(a.y0), x1 = static_cast<float>(a.x1),
                y1 = static_cast<float>(a.y1);
    switch (a.shape) {
      case PlacedLine::Shape::kBox:
        p.gradient(x0, y0, x1, y1, a.colour, a.colour);
        break;
      case PlacedLine::Shape::kFrame:
        p.frame(x0, y0, x1, y1, static_cast<float>(a.width), a.colour);
        break;
      case PlacedLine::Shape::kLine:
        p.line(x0, y0, x1, y1, static_cast<float>(a.width), a.colour);
        break;
    }
  }
  for (const PlacedText& t : l.texts) draw_text(p, t);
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
