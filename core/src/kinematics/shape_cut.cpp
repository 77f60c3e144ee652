#include "kinematics/shape_cut.hpp"

#include <algorithm>
#include <cmath>

#include "kinematics/convex_hull.hpp"

namespace prehensile::internal {

using Eigen::Vector3d;

namespace {

/// The largest sphere inside the part {x . axis <= keep_below} of the sphere (centre, r) of
/// shape `s`, appended to `out`; nothing when that part is empty.
void keepSphereCap(const LinkShape& s, const Vector3d& centre, double r, const Vector3d& axis,
                   double keep_below, std::vector<LinkShape>& out) {
  const double t = keep_below - centre.dot(axis);  // plane offset from the centre along axis
  if (t <= -r) return;
  LinkShape k = s;
  k.kind = LinkShape::Kind::kSphere;
  k.size = Vector3d(r, 0.0, 0.0);
  k.X_LS.translation() = centre;
  if (t < r) {
    // Tangent to the sphere behind and to the plane.
    k.size.x() = 0.5 * (r + t);
    k.X_LS.translation() = centre + (0.5 * (t - r)) * axis;
  }
  out.push_back(k);
}

}  // namespace

std::vector<LinkShape> cutShapesAtPlane(const std::vector<LinkShape>& shapes, const Vector3d& axis,
                                        double keep_below) {
  std::vector<LinkShape> out;
  constexpr double kParallel = 1.0 - 1e-9;
  for (const LinkShape& s : shapes) {
    const Vector3d c = s.X_LS.translation();
    const double cd = c.dot(axis);
    switch (s.kind) {
      case LinkShape::Kind::kSphere:
        keepSphereCap(s, c, s.size.x(), axis, keep_below, out);
        break;
      case LinkShape::Kind::kCylinder:
      case LinkShape::Kind::kCapsule:
      case LinkShape::Kind::kBox: {
        // The shape axis along `axis`, if any (a cylinder's and a capsule's is z).
        int k = -1;
        for (int i = 0; i < 3; ++i)
          if (std::abs(s.X_LS.linear().col(i).dot(axis)) > kParallel) k = i;
        if (s.kind != LinkShape::Kind::kBox && k != 2) k = -1;
        const double r = s.size.x();
        if (k < 0) {
          // Not aligned: kept whole unless its bounding sphere is wholly beyond.
          const double reach = s.kind == LinkShape::Kind::kBox ? 0.5 * s.size.norm()
                               : s.kind == LinkShape::Kind::kCylinder
                                   ? std::hypot(r, 0.5 * s.size.y())
                                   : 0.5 * s.size.y() + r;
          if (cd - reach < keep_below) out.push_back(s);
          break;
        }
        const double half = s.kind == LinkShape::Kind::kBox ? 0.5 * s.size(k) : 0.5 * s.size.y();
        const double cap = s.kind == LinkShape::Kind::kCapsule ? r : 0.0;
        const double lo = cd - half, hi = std::min(cd + half, keep_below - cap);
        if (hi <= lo) {
          // A capsule cut within its near end cap keeps part of that sphere.
          if (s.kind == LinkShape::Kind::kCapsule)
            keepSphereCap(s, c + (lo - cd) * axis, r, axis, keep_below, out);
          break;
        }
        LinkShape t = s;
        t.X_LS.translation() = c + (0.5 * (lo + hi) - cd) * axis;
        if (s.kind == LinkShape::Kind::kBox)
          t.size(k) = hi - lo;
        else
          t.size.y() = hi - lo;
        out.push_back(t);
        break;
      }
      case LinkShape::Kind::kMesh: {
        // The hull's vertices on the near side and where its edges cross the plane, and the
        // hull of those: the clipped polytope.
        const Eigen::Isometry3d& X = s.X_LS;
        const Vector3d axis_S = X.linear().transpose() * axis;
        const double keep_S = keep_below - X.translation().dot(axis);
        std::vector<Vector3d> kept;
        for (const Vector3d& v : s.hull_vertices)
          if (v.dot(axis_S) <= keep_S) kept.push_back(v);
        if (kept.size() == s.hull_vertices.size()) {
          out.push_back(s);
          break;
        }
        for (const auto& [i, j] : s.hull_edges) {
          const double a = s.hull_vertices[i].dot(axis_S) - keep_S;
          const double b = s.hull_vertices[j].dot(axis_S) - keep_S;
          if ((a < 0) != (b < 0))
            kept.push_back(s.hull_vertices[i] +
                           (a / (a - b)) * (s.hull_vertices[j] - s.hull_vertices[i]));
        }
        ConvexHull hull = convexHull(kept);
        if (hull.vertices.empty()) break;  // nothing with a volume is left
        LinkShape t = s;
        t.hull_vertices = std::move(hull.vertices);
        t.hull_planes = std::move(hull.planes);
        t.hull_edges = std::move(hull.edges);
        t.hull_triangles = std::move(hull.triangles);
        out.push_back(std::move(t));
        break;
      }
    }
  }
  return out;
}

}  // namespace prehensile::internal
