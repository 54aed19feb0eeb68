#include "render/gl_context.h"

#include <dlfcn.h>

#include <cstdlib>
#include <stdexcept>
#include <vector>

#include <GL/osmesa.h>

#include "io/environment.h"

namespace cmgatlas::render {
namespace {

using CreateAttribsFn = OSMesaContext (*)(const int*, OSMesaContext);
using MakeCurrentFn = GLboolean (*)(OSMesaContext, void*, GLenum, GLsizei, GLsizei);
using GetProcFn = OSMESAproc (*)(const char*);
using DestroyFn = void (*)(OSMesaContext);

struct OsMesaLibrary {
  void* handle = nullptr;
  CreateAttribsFn create = nullptr;
  MakeCurrentFn make_current = nullptr;
  GetProcFn get_proc = nullptr;
  DestroyFn destroy = nullptr;
  std::string error;
};

const OsMesaLibrary& library() {
  static const OsMesaLibrary lib = [] {
    OsMesaLibrary l;
    std::vector<std::string> names;
    if (const auto& env = io::environment().osmesa_library) names = {*env};
    else names = {"libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"};
    for (const std::string& n : names) {
      l.handle = dlopen(n.c_str(), RTLD_NOW | RTLD_LOCAL);
      if (l.handle) break;
      l.error += (l.error.empty() ? "" : "; ") + std::string(dlerror());
    }
    if (!l.handle) return l;
    l.create = reinterpret_cast<CreateAttribsFn>(dlsym(l.handle, "OSMesaCreateContextAttribs"));
    l.make_current = reinterpret_cast<MakeCurrentFn>(dlsym(l.handle, "OSMesaMakeCurrent"));
    l.get_proc = reinterpret_cast<GetProcFn>(dlsym(l.handle, "OSMesaGetProcAddress"));
    l.destroy = reinterpret_cast<DestroyFn>(dlsym(l.handle, "OSMesaDestroyContext"));
    if (!l.create || !l.make_current || !l.get_proc || !l.destroy) {
      l.error = "libOSMesa lacks OSMesaCreateContextAttribs/OSMesaMakeCurrent/OSMesaGetProcAddress";
      l.handle = nullptr;
    }
    return l;
  }();
  return lib;
}

class OsMesaContext : public GlContext {
 public:
  OsMesaContext() {
    const OsMesaLibrary& l = library();
    const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                           OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
    ctx_ = l.create(attribs, nullptr);
    if (!ctx_) throw std::runtime_error("OSMesa could not create a GL 3.3 core context");
    // Scenes draw into their own framebuffers; the default one only has to exist.
    if (!l.make_current(ctx_, buffer_, GL_UNSIGNED_BYTE, 1, 1)) throw std::runtime_error("OSMesaMakeCurrent failed");
  }
  ~OsMesaContext() override { library().destroy(ctx_); }
  void* proc(const char* name) const override { return reinterpret_cast<void*>(library().get_proc(name)); }
  std::string backend() const override { return "OSMesa"; }

 private:
  OSMesaContext ctx_ = nullptr;
  unsigned char buffer_[4] = {0, 0, 0, 0};
};

}  // namespace

bool is_osmesa_available(std::string* why) {
  const OsMesaLibrary& l = library();
  if (!l.handle && why) *why = l.error;
  return l.handle != nullptr;
}

std::unique_ptr<GlContext> create_osmesa_context() {
  std::string why;
  if (!is_osmesa_available(&why))
    throw std::runtime_error("offscreen rendering needs OSMesa, which could not be loaded (" + why +
                             "); install it with: apt-get install libosmesa6");
  return std::make_unique<OsMesaContext>();
}

}  // namespace cmgatlas::render
