#pragma once
// The convex hull of a point set (Qhull), as the solver's in-loop collision rows use a mesh
// collision shape (vertices, face planes and edges) and the post-check's FCL model of it
// (triangles).

#include <Eigen/Core>
#include <utility>
#include <vector>

namespace prehensile::internal {

struct ConvexHull {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector4d> planes;     ///< Outward unit normal n, offset h: inside n.x <= h.
  std::vector<std::pair<int, int>> edges;  ///< Into vertices.
  /// The faces, triangulated, counter-clockwise seen from outside; into vertices.
  std::vector<Eigen::Vector3i> triangles;
};

/// The hull of `points`; empty when they span no volume.
/// @throws std::runtime_error with Qhull's message if Qhull fails otherwise.
ConvexHull convexHull(const std::vector<Eigen::Vector3d>& points);

}  // namespace prehensile::internal
