#pragma once
// The GLSL sources the renderer is built with, for other GL front ends (the workbench's view)
// that draw the same scenes and must shade exactly alike.

#include <string_view>

namespace prehensile::render {

/// The source of a shader shipped in resources/shaders, by file name (e.g. "mesh.frag").
/// @throws std::runtime_error when no shader has that name.
std::string_view shaderSource(std::string_view name);

}  // namespace prehensile::render
