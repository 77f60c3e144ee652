#include "gl/gl_functions.hpp"

#include <stdexcept>
#include <string>

namespace prehensile::render::internal {

void GlFunctions::load(const GlProcAddress& get_proc_address) {
  std::string missing;
#define PREHENSILE_GL_LOAD(type, name)                         \
  name = reinterpret_cast<type>(get_proc_address("gl" #name)); \
  if (name == nullptr) missing += (missing.empty() ? "gl" : ", gl") + std::string(#name);
  PREHENSILE_GL_FUNCTIONS(PREHENSILE_GL_LOAD)
#undef PREHENSILE_GL_LOAD
  if (!missing.empty()) {
    throw std::runtime_error("OpenGL functions not found: " + missing);
  }
}

}  // namespace prehensile::render::internal
