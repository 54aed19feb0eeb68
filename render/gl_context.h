#pragma once

#include <memory>
#include <string>

namespace cmgatlas::render {

/// An offscreen OpenGL context. Scenes talk to this interface only, so another backend (EGL surfaceless, say) can be
/// added without touching them.
class GlContext {
 public:
  virtual ~GlContext() = default;
  /// The address of a GL entry point, or nullptr.
  virtual void* proc(const char* name) const = 0;
  /// "OSMesa", ...
  virtual std::string backend() const = 0;
};

/// True when libOSMesa can be loaded at run time; otherwise `why` says what failed.
bool is_osmesa_available(std::string* why = nullptr);

/// An OSMesa context (GL 3.3 core, llvmpipe) made current on the calling thread. libOSMesa is loaded with dlopen, so
/// the program runs without it and reports its absence: throws std::runtime_error with a clear message then.
/// CMGATLAS_OSMESA_LIBRARY overrides the library's file name.
std::unique_ptr<GlContext> create_osmesa_context();

}  // namespace cmgatlas::render
