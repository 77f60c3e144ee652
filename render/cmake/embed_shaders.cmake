# Writes OUTPUT, a C++ file holding every shader of SHADER_DIR as a raw string literal, so the
# renderer needs no data files at run time. Run as: cmake -DSHADER_DIR=... -DOUTPUT=... -P
file(GLOB shaders RELATIVE "${SHADER_DIR}" "${SHADER_DIR}/*.vert" "${SHADER_DIR}/*.frag")
list(SORT shaders)
set(body "")
foreach(name IN LISTS shaders)
  file(READ "${SHADER_DIR}/${name}" source)
  string(FIND "${source}" ")glsl\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${name} contains the raw-string delimiter )glsl\"")
  endif()
  string(APPEND body "    {\"${name}\", R\"glsl(${source})glsl\"},\n")
endforeach()
set(text "// Generated from resources/shaders by render/cmake/embed_shaders.cmake. Do not edit.
#include \"embedded_shaders.hpp\"

namespace prehensile::render::internal {

const EmbeddedShader kEmbeddedShaders[] = {
${body}};
const int kEmbeddedShaderCount = static_cast<int>(sizeof(kEmbeddedShaders) / sizeof(kEmbeddedShaders[0]));

}  // namespace prehensile::render::internal
")
# Only touch the file when it changes, so an unchanged shader set rebuilds nothing.
if(EXISTS "${OUTPUT}")
  file(READ "${OUTPUT}" previous)
endif()
if(NOT "${previous}" STREQUAL "${text}")
  file(WRITE "${OUTPUT}" "${text}")
endif()
