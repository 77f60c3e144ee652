#pragma once
// The object description of problem and solution files ({"type": ..., dimensions} or a mesh
// with its contact regions), read and written in one place so that both files agree.
// Never installed.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "internal/json_helpers.hpp"
#include "prehensile/core/object/parametric_surface.hpp"

namespace prehensile::internal {

/// What reading an object needs from the file around it.
struct ObjectReadContext {
  /// Where a relative mesh file is looked up, in order (an absolute one is taken as is).
  std::vector<std::filesystem::path> mesh_dirs;
  /// The hand's length unit, which a mesh "unit" converts to.
  std::string hand_length_unit;
};

/// Reads the object at `at`: a parametric surface by type and dimensions, or a mesh
/// ({"type": "mesh", "file", "scale" | "unit", "regions": [{"name", "center", "radius"}]}).
/// @throws std::runtime_error "<origin>: <pointer>: <what>", pointing at the field at fault.
std::shared_ptr<const ParametricSurface> readObjectJson(const Json& value, const Pointer& at,
                                                        const JsonReader& r,
                                                        const ObjectReadContext& context);

/// An object as problem and solution files write it: its type and named dimensions, and for
/// a mesh its file (absolute), scale and contact regions.
Json objectJson(const ParametricSurface& object);

}  // namespace prehensile::internal
