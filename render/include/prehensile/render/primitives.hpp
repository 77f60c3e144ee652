#pragma once
// Tessellated primitives and conversion of core meshes, for link shapes, markers and arrows.
// Shapes follow LinkShape's conventions: centred on the origin, axis along z.

#include <Eigen/Core>
#include <cstddef>

#include "prehensile/core/object/parametric_surface.hpp"
#include "prehensile/render/scene.hpp"

namespace prehensile::render {

/// Box of full extents `size`, flat-shaded.
Mesh makeBox(const Eigen::Vector3d& size);
/// Closed cylinder, axis z from -length/2 to +length/2. @pre segments >= 3.
Mesh makeCylinder(double radius, double length, int segments = 32);
/// UV sphere. @pre segments >= 4.
Mesh makeSphere(double radius, int segments = 32);
/// Cylinder of `length` with hemispherical caps (total length + 2 radius), axis z.
Mesh makeCapsule(double radius, double length, int segments = 32);
/// Closed cone with its base disc (radius) at z = 0 and its apex at z = height.
Mesh makeCone(double radius, double height, int segments = 32);
/// Copies a core mesh; computes area-weighted vertex normals when it has none.
Mesh toMesh(const TriangleMesh& mesh);
/// A coarser copy of `mesh` with about `target_triangles` faces: vertices clustered on a grid
/// over its box (positions averaged, normals summed), collapsed faces dropped. The mesh itself
/// when its normals do not match its positions.
Mesh coarseMesh(const Mesh& mesh, std::size_t target_triangles);

}  // namespace prehensile::render
