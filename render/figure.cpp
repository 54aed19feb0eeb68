#include "render/figure.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numeric>
#include <stdexcept>

#include "render/gl_functions.h"
#include "render/overlay.h"

namespace cmgatlas::render {
namespace {

constexpr const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec4 a_color;
uniform mat4 u_view;
uniform mat4 u_proj;
out vec3 v_normal;
out vec3 v_pos;
out vec4 v_color;
void main() {
  vec4 p = u_view * vec4(a_pos, 1.0);
  v_pos = p.xyz;
  v_normal = mat3(u_view) * a_normal;
  v_color = a_color;
  gl_Position = u_proj * p;
}
)";

// Two directional lights in view space, Blinn–Phong, lit from both sides (the singular sheets are open).
constexpr const char* kMeshFs = R"(#version 330 core
in vec3 v_normal;
in vec3 v_pos;
in vec4 v_color;
uniform float u_alpha;
uniform float u_ortho;
out vec4 frag;
void main() {
  vec3 n = normalize(v_normal);
  vec3 v = u_ortho > 0.5 ? vec3(0.0, 0.0, 1.0) : normalize(-v_pos);
  if (dot(n, v) < 0.0) n = -n;
  vec3 lights[2] = vec3[2](normalize(vec3(-0.4, 0.6, 1.0)), normalize(vec3(0.7, -0.2, 0.6)));
  float weights[2] = float[2](0.75, 0.35);
  vec3 c = 0.22 * v_color.rgb;
  for (int i = 0; i < 2; ++i) {
    float d = max(dot(n, lights[i]), 0.0);
    float s = pow(max(dot(n, normalize(lights[i] + v)), 0.0), 48.0);
    c += weights[i] * (d * v_color.rgb + 0.25 * s * vec3(1.0));
  }
  frag = vec4(min(c, vec3(1.0)), u_alpha * v_color.a);
}
)";

GLuint compile(const Gl& gl, GLenum type, const char* src) {
  const GLuint s = gl.CreateShader(type);
  gl.ShaderSource(s, 1, &src, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader compile failed: ") + log);
  }
  return s;
}

}  // namespace

GLuint link_program(const Gl& gl, const char* vs, const char* fs) {
  const GLuint v = compile(gl, GL_VERTEX_SHADER, vs), f = compile(gl, GL_FRAGMENT_SHADER, fs);
  const GLuint p = gl.CreateProgram();
  gl.AttachShader(p, v);
  gl.AttachShader(p, f);
  gl.LinkProgram(p);
  GLint ok = 0;
  gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
  gl.DeleteShader(v);
  gl.DeleteShader(f);
  if (!ok) {
    char log[2048];
    gl.GetProgramInfoLog(p, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("shader link failed: ") + log);
  }
  return p;
}

std::string overlay_font_path() {
  for (const char* p : {"/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

struct FigureRenderer::Impl {
  std::unique_ptr<GlContext> context;
  std::unique_ptr<Gl> gl;
  GLuint mesh_program = 0;
  std::unique_ptr<OverlayRenderer> overlay;
};

namespace {

// A 4× MSAA colour + depth target (fbo[0], rb[0..1]) and the single-sample one it is resolved into (fbo[1], rb[2]).
struct Framebuffers {
  GLuint fbo[2], rb[3];
};

struct Vertex {
  float p[3], n[3];
  unsigned char c[4];
};

// Every layer's vertices, and its triangles' indices split by whether the layer is transparent.
struct SceneGeometry {
  std::vector<Vertex> verts;
  std::vector<unsigned> opaque, transparent;
};

// Creates the framebuffers, binds the MSAA one and clears it to the background.
Framebuffers create_framebuffers(const Gl& gl, const FigureSpec& spec) {
  const int W = spec.width_px, H = spec.height_px;
  Framebuffers fb;
  gl.GenFramebuffers(2, fb.fbo);
  gl.GenRenderbuffers(3, fb.rb);
  gl.BindRenderbuffer(GL_RENDERBUFFER, fb.rb[0]);
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, spec.msaa_samples, GL_RGBA8, W, H);
  gl.BindRenderbuffer(GL_RENDERBUFFER, fb.rb[1]);
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, spec.msaa_samples, GL_DEPTH_COMPONENT24, W, H);
  gl.BindFramebuffer(GL_FRAMEBUFFER, fb.fbo[0]);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, fb.rb[0]);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, fb.rb[1]);
  if (gl.CheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("MSAA framebuffer incomplete");
  gl.BindRenderbuffer(GL_RENDERBUFFER, fb.rb[2]);
  gl.RenderbufferStorageMultisample(GL_RENDERBUFFER, 0, GL_RGBA8, W, H);
  gl.BindFramebuffer(GL_FRAMEBUFFER, fb.fbo[1]);
  gl.FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, fb.rb[2]);
  gl.BindFramebuffer(GL_FRAMEBUFFER, fb.fbo[0]);
  gl.Viewport(0, 0, W, H);
  gl.ClearColor(spec.background[0], spec.background[1], spec.background[2], 1.0f);
  gl.Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  return fb;
}

SceneGeometry scene_geometry(const FigureSpec& spec) {
  SceneGeometry g;
  std::vector<Vertex>& verts = g.verts;
  for (const FigureLayer& l : spec.layers) {
    const unsigned base = static_cast<unsigned>(verts.size());
    const MeshData& m = *l.mesh;
    for (size_t i = 0; i < m.positions.size(); ++i) {
      Vertex v{};
      const Eigen::Vector3d p = m.positions[i] * spec.position_scale;
      for (int k = 0; k < 3; ++k)
        v.p[k] = static_cast<float>(p[k]), v.n[k] = static_cast<float>(i < m.normals.size() ? m.normals[i][k] : 0.0);
      const auto c = i < m.colors.size() ? m.colors[i] : std::array<std::uint8_t, 4>{200, 200, 200, 255};
      for (int k = 0; k < 4; ++k) v.c[k] = c[k];
      if (l.alpha < 1.0f) v.c[3] = static_cast<unsigned char>(std::lround(255.0f * l.alpha));
      verts.push_back(v);
    }
    for (const auto& f : m.faces) {
      std::vector<unsigned>& dst = l.alpha < 1.0f ? g.transparent : g.opaque;
      for (int k = 0; k < 3; ++k) dst.push_back(base + static_cast<unsigned>(f[k]));
    }
  }
  return g;
}

// The transparent triangles back to front: sorted by the view depth of their centroids.
std::vector<unsigned> back_to_front(const SceneGeometry& g, const Eigen::Matrix4f& view) {
  const std::vector<Vertex>& verts = g.verts;
  const std::vector<unsigned>& transparent = g.transparent;
  std::vector<std::pair<float, unsigned>> order;  // (view depth, triangle start) of transparent triangles
  const Eigen::Vector3f zrow = view.block<1, 3>(2, 0).transpose();
  for (size_t t = 0; t < transparent.size(); t += 3) {
    float z = 0.0f;
    for (int k = 0; k < 3; ++k) z += zrow.dot(Eigen::Vector3f(verts[transparent[t + k]].p));
    order.emplace_back(z, static_cast<unsigned>(t));
  }
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<unsigned> sorted;
  sorted.reserve(transparent.size());
  for (const auto& [z, t] : order)
    for (int k = 0; k < 3; ++k) sorted.push_back(transparent[t + k]);
  return sorted;
}

// Draws the opaque triangles, then the sorted transparent ones blended over them without writing depth.
void draw_scene(const Gl& gl, GLuint program, const FigureSpec& spec, const OverlayLayout& layout,
                const SceneGeometry& g, const std::vector<unsigned>& sorted, const Eigen::Matrix4f& view,
                const Eigen::Matrix4f& proj) {
  const int H = spec.height_px;
  const std::vector<Vertex>& verts = g.verts;
  GLuint vao, buf[3];
  gl.GenVertexArrays(1, &vao);
  gl.BindVertexArray(vao);
  gl.GenBuffers(3, buf);
  gl.BindBuffer(GL_ARRAY_BUFFER, buf[0]);
  gl.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(verts.size() * sizeof(Vertex)), verts.data(), GL_STATIC_DRAW);
  gl.VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, p)));
  gl.VertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, n)));
  gl.VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex), reinterpret_cast<void*>(offsetof(Vertex, c)));
  for (GLuint a = 0; a < 3; ++a) gl.EnableVertexAttribArray(a);
  gl.Viewport(layout.scene_x, H - layout.scene_y - layout.scene_h, layout.scene_w, layout.scene_h);
  gl.UseProgram(program);
  gl.UniformMatrix4fv(gl.GetUniformLocation(program, "u_view"), 1, GL_FALSE, view.data());
  gl.UniformMatrix4fv(gl.GetUniformLocation(program, "u_proj"), 1, GL_FALSE, proj.data());
  gl.Uniform1f(gl.GetUniformLocation(program, "u_ortho"), spec.perspective ? 0.0f : 1.0f);
  gl.Uniform1f(gl.GetUniformLocation(program, "u_alpha"), 1.0f);  // alpha is per vertex
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LEQUAL);
  auto draw = [&](GLuint b, const std::vector<unsigned>& idx) {
    if (idx.empty()) return;
    gl.BindBuffer(GL_ELEMENT_ARRAY_BUFFER, b);
    gl.BufferData(GL_ELEMENT_ARRAY_BUFFER, static_cast<GLsizeiptr>(idx.size() * sizeof(unsigned)), idx.data(),
                  GL_STATIC_DRAW);
    gl.DrawElements(GL_TRIANGLES, static_cast<GLsizei>(idx.size()), GL_UNSIGNED_INT, nullptr);
  };
  gl.Disable(GL_BLEND);
  gl.DepthMask(GL_TRUE);
  draw(buf[1], g.opaque);
  gl.Enable(GL_BLEND);
  gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  gl.DepthMask(GL_FALSE);
  draw(buf[2], sorted);
  gl.DepthMask(GL_TRUE);
  gl.Disable(GL_DEPTH_TEST);
  gl.DeleteBuffers(3, buf);
  gl.DeleteVertexArrays(1, &vao);
}

// Resolves the MSAA target, reads it back top-down as an opaque image and deletes the framebuffers.
Image read_back_and_delete(const Gl& gl, const Framebuffers& fb, int W, int H) {
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, fb.fbo[0]);
  gl.BindFramebuffer(GL_DRAW_FRAMEBUFFER, fb.fbo[1]);
  gl.BlitFramebuffer(0, 0, W, H, 0, 0, W, H, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  gl.BindFramebuffer(GL_READ_FRAMEBUFFER, fb.fbo[1]);
  Image img;
  img.width = W;
  img.height = H;
  img.rgba.resize(static_cast<size_t>(W) * H * 4);
  std::vector<std::uint8_t> bottom_up(img.rgba.size());
  gl.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl.ReadPixels(0, 0, W, H, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up.data());
  for (int y = 0; y < H; ++y)  // GL rows run bottom-up; PNG rows top-down
    std::copy_n(bottom_up.data() + static_cast<size_t>(H - 1 - y) * W * 4, static_cast<size_t>(W) * 4,
                img.rgba.data() + static_cast<size_t>(y) * W * 4);
  for (size_t i = 3; i < img.rgba.size(); i += 4) img.rgba[i] = 255;  // opaque figure
  gl.BindFramebuffer(GL_FRAMEBUFFER, 0);
  gl.DeleteFramebuffers(2, fb.fbo);
  gl.DeleteRenderbuffers(3, fb.rb);
  return img;
}

}  // namespace

// The camera framing every layer's (scaled) positions in the 3-D viewport, which is what the overlays leave free.
Camera scene_camera(const FigureSpec& spec, const OverlayLayout& layout) {
  std::vector<Eigen::Vector3d> all;
  for (const FigureLayer& l : spec.layers)
    for (const auto& p : l.mesh->positions) all.push_back(p * spec.position_scale);
  const auto [centre, radius] = bounding_sphere(all);
  Camera cam = make_camera(spec.view, centre, radius, layout.scene_w, layout.scene_h);
  cam.perspective = spec.perspective;
  return cam;
}

FigureRenderer::FigureRenderer() : impl_(std::make_unique<Impl>()) {
  impl_->context = create_osmesa_context();
  impl_->gl = std::make_unique<Gl>(*impl_->context);
  impl_->mesh_program = link_program(*impl_->gl, kMeshVs, kMeshFs);
  impl_->overlay = std::make_unique<OverlayRenderer>(*impl_->gl);
}

FigureRenderer::~FigureRenderer() {
  if (impl_ && impl_->gl) impl_->gl->DeleteProgram(impl_->mesh_program);
}

std::string FigureRenderer::gl_renderer() const {
  return reinterpret_cast<const char*>(impl_->gl->GetString(GL_RENDERER));
}

Image FigureRenderer::render(const FigureSpec& spec) {
  Camera cam;
  return render(spec, cam);
}

Image FigureRenderer::render(const FigureSpec& spec, Camera& cam) {
  const OverlayLayout layout = overlay_layout(spec);
  if (layout.height_px != spec.height_px) {  // the text needed a taller canvas
    FigureSpec grown = spec;
    grown.height_px = layout.height_px;
    return render(grown, cam);
  }
  const Gl& gl = *impl_->gl;
  const int W = spec.width_px, H = spec.height_px;
  const Framebuffers fb = create_framebuffers(gl, spec);
  cam = scene_camera(spec, layout);
  const Eigen::Matrix4f view = cam.view_matrix(), proj = cam.projection_matrix();
  const SceneGeometry geometry = scene_geometry(spec);
  const std::vector<unsigned> sorted = back_to_front(geometry, view);
  draw_scene(gl, impl_->mesh_program, spec, layout, geometry, sorted, view, proj);
  gl.Viewport(0, 0, W, H);
  if (spec.overlays) impl_->overlay->draw(spec, layout, cam);
  return read_back_and_delete(gl, fb, W, H);
}

}  // namespace cmgatlas::render
