#include "render/gl_functions.h"

#include <stdexcept>
#include <string>

namespace cmgatlas::render {

Gl::Gl(const GlContext& c) {
#define CMGATLAS_GL_LOAD(type, name)                                                      \
  name = reinterpret_cast<type>(c.proc("gl" #name));                                      \
  if (!name) throw std::runtime_error("the GL context lacks gl" + std::string(#name));
  CMGATLAS_GL_FUNCTIONS(CMGATLAS_GL_LOAD)
#undef CMGATLAS_GL_LOAD
}

}  // namespace cmgatlas::render
