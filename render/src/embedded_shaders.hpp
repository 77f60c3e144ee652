#pragma once
// GLSL sources compiled into the library (see render/cmake/embed_shaders.cmake).

#include <string>
#include <string_view>

namespace prehensile::render::internal {

struct EmbeddedShader {
  const char* name;  ///< File name in resources/shaders, e.g. "mesh.frag".
  const char* source;
};

extern const EmbeddedShader kEmbeddedShaders[];
extern const int kEmbeddedShaderCount;

/// @throws std::runtime_error when no shader has that name.
std::string_view embeddedShader(std::string_view name);

}  // namespace prehensile::render::internal
