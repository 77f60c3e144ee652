// The only translation unit that includes FCL (its headers cost about 7 s each).

#include "prehensile/core/clearance/clearance.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/detail/gjk_solver_libccd.h>
#include <fcl/narrowphase/distance.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "internal/shape_distance.hpp"
#include "kinematics/shape_cut.hpp"
#include "prehensile/core/object/cylinder.hpp"
#include "prehensile/core/object/ellipsoid.hpp"
#include "prehensile/core/object/mesh_surface.hpp"

namespace prehensile {

double linkRadius(const Link& link) {
  double r = 0.0;
  for (const LinkShape& s : link.collisions) {
    switch (s.kind) {
      case LinkShape::Kind::kCylinder:
      case LinkShape::Kind::kCapsule:
      case LinkShape::Kind::kSphere:
        r = std::max(r, s.size.x());
        break;
      case LinkShape::Kind::kBox:
        r = std::max(r, 0.5 * s.size.minCoeff());
        break;
      case LinkShape::Kind::kMesh: {
        // As for a box: half the hull's smallest extent.
        Eigen::AlignedBox3d box;
        for (const Eigen::Vector3d& v : s.hull_vertices) box.extend(v);
        if (!box.isEmpty()) r = std::max(r, 0.5 * box.sizes().minCoeff());
        break;
      }
    }
  }
  return r;
}

double defaultTipExclusion(double tip_length, double tip_radius) {
  return std::max(2.0 * tip_radius, 0.25 * tip_length);
}

namespace {

using GeometryPtr = std::shared_ptr<fcl::CollisionGeometryd>;

/// Tessellation of objects that have no FCL primitive: the ellipse band at 96 x 48 quads
/// (about 9k triangles), measured by FCL; a superquadric at 256 x 128 (about 65k), measured
/// as a mesh object is (its signed distance field and the depth sampling of
/// meshDepthEstimate). FCL's collide() depth against a fine tessellation is a per-triangle
/// figure, not the shape's depth: on a superquadric's pointed pole it read 0.075 mm, then
/// 0.015 mm on a finer mesh, for a tip link 0.25 mm inside.
constexpr int kObjectResolution = 96;
constexpr int kSuperquadricResolution = 256;
/// Half height of the prism a planar mesh object is stretched to, in bounding radii.
constexpr double kPlanarHalfHeight = 100.0;

GeometryPtr finish(GeometryPtr g) {
  g->computeLocalAABB();
  return g;
}

GeometryPtr makeBox(const Eigen::Vector3d& full) {
  return finish(std::make_shared<fcl::Boxd>(full.x(), full.y(), full.z()));
}
GeometryPtr makeCylinder(double r, double length) {
  return finish(std::make_shared<fcl::Cylinderd>(r, length));
}
GeometryPtr makeCapsule(double r, double length) {
  return finish(std::make_shared<fcl::Capsuled>(r, length));
}
GeometryPtr makeSphere(double r) { return finish(std::make_shared<fcl::Sphered>(r)); }

GeometryPtr makeMesh(const std::vector<Eigen::Vector3d>& vertices,
                     const std::vector<Eigen::Vector3i>& faces) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(static_cast<int>(faces.size()), static_cast<int>(vertices.size()));
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(faces.size());
  for (const Eigen::Vector3i& t : faces) {
    triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                           static_cast<std::size_t>(t[2]));
  }
  model->addSubModel(vertices, triangles);
  model->endModel();
  return finish(model);
}
GeometryPtr makeMesh(const TriangleMesh& mesh) { return makeMesh(mesh.vertices, mesh.triangles); }

/// A mesh collision shape's convex hull (LinkShape::hull_*), as FCL's convex polytope.
GeometryPtr makeConvex(const LinkShape& shape) {
  auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(shape.hull_vertices);
  auto faces = std::make_shared<std::vector<int>>();
  faces->reserve(4 * shape.hull_triangles.size());
  for (const Eigen::Vector3i& t : shape.hull_triangles)
    faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  return finish(std::make_shared<fcl::Convexd>(
      vertices, static_cast<int>(shape.hull_triangles.size()), faces));
}

/// A mesh collision shape's hull as the support-function and depth code uses it.
struct HullData {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector4d> planes;  ///< Outward n, offset h: inside n.x <= h.
  std::vector<std::pair<int, int>> edges;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< Of its bounding box.
  double radius = 0.0;                               ///< Of the ball around centre holding it.
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();  ///< Sides of its bounding box.
  double min_extent = 0.0;                           ///< The smallest of them.
};

/// A link shape as FCL geometry plus its pose in the link frame.
struct PlacedShape {
  GeometryPtr geometry;
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
  std::shared_ptr<const HullData> hull;  ///< Mesh shapes only.
};

/// FCL geometry of a collision shape: a mesh counts as its convex hull (as in the solver's
/// rows); nullptr for a mesh with no hull.
GeometryPtr makeLinkGeometry(const LinkShape& shape) {
  switch (shape.kind) {
    case LinkShape::Kind::kBox:
      return makeBox(shape.size);
    case LinkShape::Kind::kCylinder:
      return makeCylinder(shape.size.x(), shape.size.y());
    case LinkShape::Kind::kSphere:
      return makeSphere(shape.size.x());
    case LinkShape::Kind::kCapsule:
      return makeCapsule(shape.size.x(), shape.size.y());
    case LinkShape::Kind::kMesh:
      return shape.hull_triangles.empty() ? nullptr : makeConvex(shape);
  }
  return nullptr;
}

/// A collision shape ready to measure; empty geometry when it has none.
PlacedShape placeShape(const LinkShape& shape) {
  PlacedShape p{makeLinkGeometry(shape), shape.X_LS, nullptr};
  if (p.geometry && shape.kind == LinkShape::Kind::kMesh) {
    auto hull = std::make_shared<HullData>();
    hull->vertices = shape.hull_vertices;
    hull->planes = shape.hull_planes;
    hull->edges = shape.hull_edges;
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& v : hull->vertices) box.extend(v);
    hull->centre = box.center();
    hull->extent = box.sizes();
    hull->min_extent = box.sizes().minCoeff();
    for (const Eigen::Vector3d& v : hull->vertices)
      hull->radius = std::max(hull->radius, (v - hull->centre).norm());
    p.hull = std::move(hull);
  }
  return p;
}

// ---- Support functions: exact signed distance between convex shapes -------------------
//
// For convex sets S (a link shape) and E (the object), the signed distance (the distance
// when apart, minus the penetration depth when overlapping) is
//   sd = max over unit u of g(u),  g(u) = min_{s in S} u.s - max_{e in E} u.e
//      = -h_S(-u) - h_E(u),
// h the support functions; u points from the object to the link. A planar object is the
// infinite prism over its curve (insideOutside ignores z), whose separating directions lie
// in the z = 0 plane, so the maximum is over the unit circle there.

/// Support function and support point of one placed FCL primitive, in the world frame.
struct ShapeSupport {
  enum class Kind { kSphere, kCapsule, kCylinder, kBox, kConvex, kNone } kind = Kind::kNone;
  Eigen::Vector3d dims = Eigen::Vector3d::Zero();  ///< radius, half-length / half-sides
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  const HullData* hull = nullptr;  ///< kConvex

  static ShapeSupport of(const PlacedShape& p, const Eigen::Isometry3d& X_WS) {
    ShapeSupport s;
    s.X_WS = X_WS;
    const fcl::CollisionGeometryd* g = p.geometry.get();
    if (p.hull) {
      s.kind = Kind::kConvex;
      s.hull = p.hull.get();
    } else if (const auto* sp = dynamic_cast<const fcl::Sphered*>(g)) {
      s.kind = Kind::kSphere;
      s.dims.x() = sp->radius;
    } else if (const auto* ca = dynamic_cast<const fcl::Capsuled*>(g)) {
      s.kind = Kind::kCapsule;
      s.dims = Eigen::Vector3d(ca->radius, 0.5 * ca->lz, 0.0);
    } else if (const auto* cy = dynamic_cast<const fcl::Cylinderd*>(g)) {
      s.kind = Kind::kCylinder;
      s.dims = Eigen::Vector3d(cy->radius, 0.5 * cy->lz, 0.0);
    } else if (const auto* bx = dynamic_cast<const fcl::Boxd*>(g)) {
      s.kind = Kind::kBox;
      s.dims = 0.5 * bx->side;
    }
    return s;
  }

  /// max over the shape of u . x (u unit, world frame).
  double h(const Eigen::Vector3d& u) const {
    const Eigen::Vector3d v = X_WS.linear().transpose() * u;
    const double c = u.dot(X_WS.translation());
    switch (kind) {
      case Kind::kSphere:
        return c + dims.x() * v.norm();
      case Kind::kCapsule:
        return c + dims.y() * std::abs(v.z()) + dims.x() * v.norm();
      case Kind::kCylinder:
        return c + dims.y() * std::abs(v.z()) + dims.x() * std::hypot(v.x(), v.y());
      case Kind::kBox:
        return c + v.cwiseAbs().dot(dims);
      case Kind::kConvex:
        return c + v.dot(hull->vertices[extreme(v)]);
      case Kind::kNone:
        break;
    }
    return c;
  }

  /// Index of a hull vertex where v . x is largest (shape frame).
  std::size_t extreme(const Eigen::Vector3d& v) const {
    std::size_t best = 0;
    double best_dot = -std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < hull->vertices.size(); ++i) {
      const double d = v.dot(hull->vertices[i]);
      if (d > best_dot) {
        best_dot = d;
        best = i;
      }
    }
    return best;
  }

  /// A point of the shape where u . x is largest (the middle of a flat face).
  Eigen::Vector3d point(const Eigen::Vector3d& u) const {
    const Eigen::Vector3d v = X_WS.linear().transpose() * u;
    auto sgn = [](double x) { return x > 0.0 ? 1.0 : (x < 0.0 ? -1.0 : 0.0); };
    Eigen::Vector3d local = Eigen::Vector3d::Zero();
    switch (kind) {
      case Kind::kSphere:
        if (v.norm() > 0.0) local = dims.x() * v.normalized();
        break;
      case Kind::kCapsule:
        local.z() = sgn(v.z()) * dims.y();
        if (v.norm() > 0.0) local += dims.x() * v.normalized();
        break;
      case Kind::kCylinder: {
        local.z() = sgn(v.z()) * dims.y();
        const double rho = std::hypot(v.x(), v.y());
        if (rho > 0.0) local.head<2>() = dims.x() * v.head<2>() / rho;
        break;
      }
      case Kind::kBox:
        for (int k = 0; k < 3; ++k) local[k] = sgn(v[k]) * dims[k];
        break;
      case Kind::kConvex:
        local = hull->vertices[extreme(v)];
        break;
      case Kind::kNone:
        break;
    }
    return X_WS * local;
  }
};

/// Support function of a convex object at the origin (semi-axes for the quadrics).
struct ObjectSupport {
  enum class Kind { kEllipsePrism, kEllipsoid, kCylinder } kind = Kind::kEllipsoid;
  Eigen::Vector3d dims = Eigen::Vector3d::Zero();  ///< semi-axes; cylinder: (R, H, 0)

  double h(const Eigen::Vector3d& u) const {
    switch (kind) {
      case Kind::kEllipsePrism:  // only in-plane u are used
        return std::hypot(dims.x() * u.x(), dims.y() * u.y());
      case Kind::kEllipsoid:
        return dims.cwiseProduct(u).norm();
      case Kind::kCylinder:
        return dims.y() * std::abs(u.z()) + dims.x() * std::hypot(u.x(), u.y());
    }
    return 0.0;
  }

  Eigen::Vector3d point(const Eigen::Vector3d& u) const {
    switch (kind) {
      case Kind::kEllipsePrism: {
        const double hu = h(u);
        if (hu <= 0.0) return Eigen::Vector3d::Zero();
        return Eigen::Vector3d(dims.x() * dims.x() * u.x() / hu, dims.y() * dims.y() * u.y() / hu,
                               0.0);
      }
      case Kind::kEllipsoid: {
        const double hu = h(u);
        if (hu <= 0.0) return Eigen::Vector3d::Zero();
        return dims.cwiseProduct(dims).cwiseProduct(u) / hu;
      }
      case Kind::kCylinder: {
        Eigen::Vector3d p(0.0, 0.0, u.z() > 0.0 ? dims.y() : (u.z() < 0.0 ? -dims.y() : 0.0));
        const double rho = std::hypot(u.x(), u.y());
        if (rho > 0.0) p.head<2>() = dims.x() * u.head<2>() / rho;
        return p;
      }
    }
    return Eigen::Vector3d::Zero();
  }
};

/// Signed distance of a shape to the object and the two witness points.
struct SignedDistance {
  double distance = 0.0;
  Eigen::Vector3d p_link = Eigen::Vector3d::Zero(), p_object = Eigen::Vector3d::Zero();
};

/// Directions sampled before refining the best one.
constexpr int kCircleSamples = 720;
constexpr int kSphereSamples = 4000;

/// Witness points for the best direction u (see the comment above ShapeSupport).
SignedDistance witness(const ShapeSupport& s, const ObjectSupport& e, const Eigen::Vector3d& u,
                       double g, bool prism) {
  SignedDistance r;
  r.distance = g;
  const Eigen::Vector3d deepest = s.point(-u);
  r.p_object = e.point(u);
  if (prism) r.p_object.z() = deepest.z();
  // Apart, the object's support point is unique (strictly convex curve or surface) and the
  // link's nearest point is g along u from it; overlapping, report the deepest link point.
  r.p_link = g > 0.0 ? Eigen::Vector3d(r.p_object + g * u) : deepest;
  return r;
}

/// Exact (to about 1e-12 of the size) signed distance to an ellipse's prism: a maximum
/// over the unit circle, sampled then refined by golden-section search.
SignedDistance planarSignedDistance(const ShapeSupport& s, const ObjectSupport& e) {
  auto dir = [](double t) { return Eigen::Vector3d(std::cos(t), std::sin(t), 0.0); };
  auto g = [&](double t) {
    const Eigen::Vector3d u = dir(t);
    return -s.h(-u) - e.h(u);
  };
  const double step = 2.0 * std::numbers::pi / kCircleSamples;
  int best = 0;
  double best_g = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < kCircleSamples; ++i) {
    const double gi = g(step * i);
    if (gi > best_g) {
      best_g = gi;
      best = i;
    }
  }
  double lo = step * (best - 1), hi = step * (best + 1);
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
  double g1 = g(x1), g2 = g(x2);
  for (int it = 0; it < 100 && hi - lo > 1e-13; ++it) {
    if (g1 < g2) {
      lo = x1;
      x1 = x2;
      g1 = g2;
      x2 = lo + phi * (hi - lo);
      g2 = g(x2);
    } else {
      hi = x2;
      x2 = x1;
      g2 = g1;
      x1 = hi - phi * (hi - lo);
      g1 = g(x1);
    }
  }
  double t = 0.5 * (lo + hi), gt = g(t);
  if (best_g > gt) {
    t = step * best;
    gt = best_g;
  }
  return witness(s, e, dir(t), gt, true);
}

/// Signed distance over the unit sphere of directions: a Fibonacci sampling, then a pattern
/// search with a shrinking step. Used for the penetration depth of primitive pairs.
/// Maximises g over unit directions: the best of `samples` directions of a Fibonacci sphere,
/// then a pattern search on the sphere down to step `tolerance`. Used for signed distances
/// of convex shapes from their support functions.
template <typename Function>
std::pair<Eigen::Vector3d, double> maximiseOverSphere(const Function& g, int samples,
                                                      double tolerance) {
  Eigen::Vector3d best_u = Eigen::Vector3d::UnitZ();
  double best_g = -std::numeric_limits<double>::infinity();
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < samples; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / samples;
    const double rho = std::sqrt(std::max(0.0, 1.0 - z * z));
    const Eigen::Vector3d u(rho * std::cos(golden * i), rho * std::sin(golden * i), z);
    const double gi = g(u);
    if (gi > best_g) {
      best_g = gi;
      best_u = u;
    }
  }
  for (double delta = 0.1; delta > tolerance;) {
    const Eigen::Vector3d a = best_u.unitOrthogonal(), b = best_u.cross(a);
    bool moved = false;
    for (const Eigen::Vector3d& t : std::array<Eigen::Vector3d, 4>{a, -a, b, -b}) {
      const Eigen::Vector3d u = (best_u + delta * t).normalized();
      const double gu = g(u);
      if (gu > best_g) {
        best_g = gu;
        best_u = u;
        moved = true;
        break;
      }
    }
    if (!moved) delta *= 0.5;
  }
  return {best_u, best_g};
}

SignedDistance spatialSignedDistance(const ShapeSupport& s, const ObjectSupport& e) {
  auto g = [&](const Eigen::Vector3d& u) { return -s.h(-u) - e.h(u); };
  const auto [best_u, best_g] = maximiseOverSphere(g, kSphereSamples, 1e-10);
  return witness(s, e, best_u, best_g, false);
}

/// Signed distance of two convex link shapes from their support functions (the same search
/// over the unit sphere as spatialSignedDistance): for colliding hand pairs.
SignedDistance shapePairSignedDistance(const ShapeSupport& a, const ShapeSupport& b) {
  // u points from b to a: g(u) = min_{x in a} u.x - max_{y in b} u.y.
  auto g = [&](const Eigen::Vector3d& u) { return -a.h(-u) - b.h(u); };
  const auto [best_u, best_g] = maximiseOverSphere(g, 1000, 1e-9);
  SignedDistance r;
  r.distance = best_g;
  r.p_link = a.point(-best_u);
  r.p_object = b.point(best_u);
  return r;
}

// ---- Shape to mesh distance ------------------------------------------------------------
//
// fcl::distance(shape, BVHModel) bounds the shape by an RSS fitted to its bounding vertices,
// which for a cylinder reaches about its radius beyond the side: nearly every triangle within
// a radius of the nearest one then passes the bound and costs a GJK call (800 to 9000 of
// them for a phalanx near a 100k-triangle mesh, 8-11 ms). Instead: the mesh's own box tree,
// bounded by the shape's core (a segment or point and a radius: the shape lies inside that
// capsule), a closed-form capsule-triangle bound per triangle, and FCL's GJK, the narrow phase
// fcl::distance uses, on the few triangles that may still be nearest. Same exact distance.

/// Squared distance from the segment a + t (b - a), t in [0, 1], to a box: the minimum of a
/// convex piecewise-quadratic function of t, found exactly on each piece between the values
/// of t where a coordinate enters or leaves the box's slab.
double segmentBoxSquaredDistance(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                 const Eigen::AlignedBox3d& box) {
  const Eigen::Vector3d d = b - a;
  auto at = [&](double t) {
    const Eigen::Vector3d x = a + t * d;
    return (box.min() - x).cwiseMax(x - box.max()).cwiseMax(0.0).squaredNorm();
  };
  std::array<double, 8> ts{};
  int n = 0;
  ts[static_cast<std::size_t>(n++)] = 0.0;
  ts[static_cast<std::size_t>(n++)] = 1.0;
  for (int k = 0; k < 3; ++k) {
    if (d[k] == 0.0) continue;
    for (const double bound : {box.min()[k], box.max()[k]}) {
      const double t = (bound - a[k]) / d[k];
      if (t > 0.0 && t < 1.0) ts[static_cast<std::size_t>(n++)] = t;
    }
  }
  for (int i = 1; i < n; ++i)  // insertion sort of at most 8 values
    for (int j = i; j > 0 && ts[static_cast<std::size_t>(j - 1)] > ts[static_cast<std::size_t>(j)];
         --j)
      std::swap(ts[static_cast<std::size_t>(j - 1)], ts[static_cast<std::size_t>(j)]);
  double best = std::min(at(0.0), at(1.0));
  for (int i = 0; i + 1 < n; ++i) {
    const double t0 = ts[static_cast<std::size_t>(i)], t1 = ts[static_cast<std::size_t>(i + 1)];
    if (t1 <= t0) continue;
    // On this piece each coordinate is below, inside or above its slab throughout: the
    // squared distance is sum (c_k + t d_k)^2 over the coordinates outside.
    const Eigen::Vector3d mid = a + (0.5 * (t0 + t1)) * d;
    double A = 0.0, B = 0.0;
    for (int k = 0; k < 3; ++k) {
      double c = 0.0;
      if (mid[k] < box.min()[k]) {
        c = a[k] - box.min()[k];
      } else if (mid[k] > box.max()[k]) {
        c = a[k] - box.max()[k];
      } else {
        continue;
      }
      A += d[k] * d[k];
      B += 2.0 * c * d[k];
    }
    if (A > 0.0) best = std::min(best, at(std::clamp(-B / (2.0 * A), t0, t1)));
  }
  return best;
}

/// Closest points between a segment a + t (b - a), t in [0, 1], and something else.
struct SegmentClosest {
  double squared_distance = std::numeric_limits<double>::infinity();
  double t = 0.0;                               ///< On the segment.
  Eigen::Vector3d q = Eigen::Vector3d::Zero();  ///< On the other thing.
};

/// Closest points of segments p1-q1 and p2-q2.
SegmentClosest segmentSegmentClosest(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                                     const Eigen::Vector3d& p2, const Eigen::Vector3d& q2) {
  double s = 0.0, t = 0.0;
  internal::closestSegmentParameters(p1, q1, p2, q2, s, t);
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2;
  SegmentClosest r_;
  r_.t = s;
  r_.q = p2 + t * d2;
  r_.squared_distance = (p1 + s * d1 - r_.q).squaredNorm();
  return r_;
}

/// Closest points of segment a-b and triangle p0 p1 p2: distance 0 if it crosses the
/// triangle, else the nearest of its end points' and its edges' closest points.
SegmentClosest segmentTriangleClosest(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                      const Eigen::Vector3d& p0, const Eigen::Vector3d& p1,
                                      const Eigen::Vector3d& p2) {
  const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0);
  const double da = n.dot(a - p0), db = n.dot(b - p0);
  SegmentClosest best;
  if (((da <= 0.0 && db >= 0.0) || (da >= 0.0 && db <= 0.0)) && da != db) {
    best.t = da / (da - db);
    const Eigen::Vector3d x = a + best.t * (b - a);
    // Inside when x is on the inner side of every edge.
    if (n.dot((p1 - p0).cross(x - p0)) >= 0.0 && n.dot((p2 - p1).cross(x - p1)) >= 0.0 &&
        n.dot((p0 - p2).cross(x - p2)) >= 0.0) {
      best.squared_distance = 0.0;
      best.q = x;
      return best;
    }
  }
  auto consider = [&](const SegmentClosest& c) {
    if (c.squared_distance < best.squared_distance) best = c;
  };
  for (const double t : {0.0, 1.0}) {
    SegmentClosest c;
    c.t = t;
    const Eigen::Vector3d x = a + t * (b - a);
    c.q = closestPointOnTriangle(x, p0, p1, p2);
    c.squared_distance = (x - c.q).squaredNorm();
    consider(c);
  }
  consider(segmentSegmentClosest(a, b, p0, p1));
  consider(segmentSegmentClosest(a, b, p1, p2));
  consider(segmentSegmentClosest(a, b, p2, p0));
  return best;
}

/// Distance from the origin to the 2-D triangle abc (0 inside; any orientation, or none).
double originTriangleDistance2d(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                const Eigen::Vector2d& c) {
  auto cross = [](const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
    return u.x() * v.y() - u.y() * v.x();
  };
  const double s0 = cross(b - a, -a), s1 = cross(c - b, -b), s2 = cross(a - c, -c);
  if ((s0 >= 0.0 && s1 >= 0.0 && s2 >= 0.0) || (s0 <= 0.0 && s1 <= 0.0 && s2 <= 0.0)) return 0.0;
  auto edge = [](const Eigen::Vector2d& p, const Eigen::Vector2d& q) {
    const Eigen::Vector2d d = q - p;
    const double len = d.squaredNorm();
    const double t = len > 0.0 ? std::clamp(-p.dot(d) / len, 0.0, 1.0) : 0.0;
    return (p + t * d).squaredNorm();
  };
  return std::sqrt(std::min({edge(a, b), edge(b, c), edge(c, a)}));
}

/// Distance of one placed convex primitive to a mesh (see above). distance <= 0: touching or
/// overlapping (no depth; the caller measures it), as fcl::distance reports it.
///
/// Bounds, all from one fact: a point's distance to a cylinder is the hypotenuse of its gap
/// beyond the end planes and its gap beyond the radius, to a box the norm of its gaps beyond
/// the three face pairs, and each gap over a set is at least the set's smallest gap.
/// Closed forms: a sphere or capsule is its core; a cylinder whose nearest core point is
/// inside the axis is as far as its capsule (the offset is then normal to the axis); a
/// triangle beyond one face plane of a cylinder or box whose nearest vertex lies over that
/// face is as far as the plane. Other cases go to FCL's GJK.
class ShapeMeshSearch final : public MeshDistanceField::TriangleSearch {
 public:
  ShapeMeshSearch(const fcl::CollisionGeometryd* geometry, const ShapeSupport& s,
                  const MeshDistanceField& field)
      : geometry_(geometry), s_(s), mesh_(field.mesh()) {
    // Core: the shape lies within radius_ of the segment a_-b_.
    Eigen::Vector3d half = Eigen::Vector3d::Zero(), centre = Eigen::Vector3d::Zero();
    switch (s.kind) {
      case ShapeSupport::Kind::kSphere:
        radius_ = s.dims.x();
        break;
      case ShapeSupport::Kind::kCapsule:
      case ShapeSupport::Kind::kCylinder:
        half.z() = s.dims.y();
        radius_ = s.dims.x();
        break;
      case ShapeSupport::Kind::kBox: {
        int k = 0;
        s.dims.maxCoeff(&k);
        half[k] = s.dims[k];
        radius_ = std::hypot(s.dims[(k + 1) % 3], s.dims[(k + 2) % 3]);
        break;
      }
      case ShapeSupport::Kind::kConvex:
        centre = s.hull->centre;
        radius_ = s.hull->radius;
        break;
      case ShapeSupport::Kind::kNone:
        break;
    }
    a_ = s.X_WS * (centre - half);
    b_ = s.X_WS * (centre + half);
    R_ = s.X_WS.linear();
    c_ = s.X_WS.translation();
  }

  double bound(const Eigen::AlignedBox3d& box) const override {
    double lower = std::sqrt(segmentBoxSquaredDistance(a_, b_, box)) - radius_;
    if (s_.kind != ShapeSupport::Kind::kCylinder && s_.kind != ShapeSupport::Kind::kBox)
      return lower;
    // Gaps of the box's projection beyond the shape's face pairs (shape frame axes).
    const Eigen::Vector3d centre = R_.transpose() * (box.center() - c_);
    const Eigen::Vector3d extent = R_.transpose().cwiseAbs() * (0.5 * box.diagonal());
    if (s_.kind == ShapeSupport::Kind::kCylinder) {
      lower = std::max(lower, std::abs(centre.z()) - extent.z() - s_.dims.y());
    } else {
      lower = std::max(lower, (centre.cwiseAbs() - extent - s_.dims).cwiseMax(0.0).norm());
    }
    // Convexity at the box centre (see exact()): tight for boxes small against the distance.
    Eigen::Vector3d on = Eigen::Vector3d::Zero();
    const double f = pointDistance(centre, on);
    if (f > 0.0) lower = std::max(lower, f - ((centre - on) / f).cwiseAbs().dot(extent));
    return lower;
  }

  double exact(int t, double best) override {
    const Eigen::Vector3i& v = mesh_.triangles[static_cast<std::size_t>(t)];
    const std::array<const Eigen::Vector3d*, 3> p{&mesh_.vertices[static_cast<std::size_t>(v[0])],
                                                  &mesh_.vertices[static_cast<std::size_t>(v[1])],
                                                  &mesh_.vertices[static_cast<std::size_t>(v[2])]};
    const bool flat =
        s_.kind == ShapeSupport::Kind::kBox || s_.kind == ShapeSupport::Kind::kCylinder;
    double lower = -std::numeric_limits<double>::infinity();
    std::array<Eigen::Vector3d, 3> l;  // the triangle in the shape frame
    Eigen::Vector3d gap = Eigen::Vector3d::Zero();
    std::array<int, 3> nearest{-1, -1, -1};
    if (flat) {
      for (std::size_t k = 0; k < 3; ++k) l[k] = R_.transpose() * (*p[k] - c_);
      // The distance to the shape is convex: at a point q0 of the triangle with distance f and
      // unit gradient g, every q of it is at least f + g . (q - q0), and so at least
      // f + min over the vertices of g . (v - q0); a vertex whose own bound is f is nearest.
      for (std::size_t i = 0; i < 3; ++i) {
        double f = 0.0;
        const double slope = linearBound(l[i], l, f);
        if (!(f > 0.0)) continue;
        if (slope >= 0.0) {
          Eigen::Vector3d on = Eigen::Vector3d::Zero();
          pointDistance(l[i], on);
          record(f, best, c_ + R_ * on, *p[i]);
          return f;
        }
        lower = std::max(lower, f + slope);
      }
      if (lower >= best) return lower;
      // Gap beyond each face pair (each the smallest over the triangle, from its interval),
      // and the vertex nearest to the face it is beyond.
      const Eigen::Vector3d lo = l[0].cwiseMin(l[1]).cwiseMin(l[2]);
      const Eigen::Vector3d hi = l[0].cwiseMax(l[1]).cwiseMax(l[2]);
      const bool box = s_.kind == ShapeSupport::Kind::kBox;
      for (int a = box ? 0 : 2; a < 3; ++a) {
        const double h = box ? s_.dims[a] : s_.dims.y();
        const bool above = lo[a] - h > 0.0, below = -hi[a] - h > 0.0;
        if (!above && !below) continue;
        gap[a] = above ? lo[a] - h : -hi[a] - h;
        int k = 0;
        for (int j = 1; j < 3; ++j)
          if (above ? l[static_cast<std::size_t>(j)][a] < l[static_cast<std::size_t>(k)][a]
                    : l[static_cast<std::size_t>(j)][a] > l[static_cast<std::size_t>(k)][a])
            k = j;
        nearest[static_cast<std::size_t>(a)] = k;
      }
      if (box) {
        lower = std::max(lower, gap.norm());
      } else {
        // Radial gap: the triangle's distance from the axis line, less the radius.
        auto flat2 = [&](std::size_t k) { return Eigen::Vector2d(l[k].x(), l[k].y()); };
        const double radial = originTriangleDistance2d(flat2(0), flat2(1), flat2(2)) - radius_;
        lower = std::max({lower, gap.z(), radial > 0.0 ? std::hypot(gap.z(), radial) : 0.0});
      }
      if (lower >= best) return lower;
    }
    const SegmentClosest core = segmentTriangleClosest(a_, b_, *p[0], *p[1], *p[2]);
    const double core_distance = std::sqrt(core.squared_distance);
    const double capsule = core_distance - radius_;
    lower = std::max(lower, capsule);
    if (lower >= best) return lower;
    if (flat) {
      double f = 0.0;
      const double slope = linearBound(R_.transpose() * (core.q - c_), l, f);
      if (f > 0.0) lower = std::max(lower, f + slope);
      if (lower >= best) return lower;
    }
    if (capsule > 0.0) {
      // A capsule is its core; so is a cylinder whose nearest core point is inside the axis
      // (the offset is then normal to the axis, and the capsule's nearest point is on the
      // cylinder's side).
      constexpr double kInside = 1e-9;
      if (s_.kind == ShapeSupport::Kind::kSphere || s_.kind == ShapeSupport::Kind::kCapsule ||
          (s_.kind == ShapeSupport::Kind::kCylinder && core.t > kInside &&
           core.t < 1.0 - kInside)) {
        const Eigen::Vector3d x = a_ + core.t * (b_ - a_);
        record(capsule, best, x + (radius_ / core_distance) * (core.q - x), core.q);
        return capsule;
      }
    }
    if (lower > 0.0 && flat) {
      // Beyond exactly one face plane, with its nearest vertex over that face.
      int beyond = -1, count = 0;
      for (int a = 0; a < 3; ++a)
        if (gap[a] > 0.0) {
          beyond = a;
          ++count;
        }
      if (count == 1 && gap[beyond] == lower) {
        const int k = nearest[static_cast<std::size_t>(beyond)];
        Eigen::Vector3d foot = l[static_cast<std::size_t>(k)];
        const double h = s_.kind == ShapeSupport::Kind::kBox ? s_.dims[beyond] : s_.dims.y();
        foot[beyond] = foot[beyond] > 0.0 ? h : -h;
        bool over = true;
        if (s_.kind == ShapeSupport::Kind::kBox) {
          for (int a = 0; a < 3; ++a)
            if (a != beyond && std::abs(foot[a]) > s_.dims[a]) over = false;
        } else {
          over = std::hypot(foot.x(), foot.y()) <= radius_;
        }
        if (over) {
          record(lower, best, c_ + R_ * foot, *p[static_cast<std::size_t>(k)]);
          return lower;
        }
      }
    }
    double d = 0.0;
    Eigen::Vector3d on_shape = Eigen::Vector3d::Zero(), on_mesh = Eigen::Vector3d::Zero();
    const fcl::Transform3d& X = s_.X_WS;
    bool apart = false;
    switch (s_.kind) {
      case ShapeSupport::Kind::kSphere:
        apart = solver_.shapeTriangleDistance(*static_cast<const fcl::Sphered*>(geometry_), X,
                                              *p[0], *p[1], *p[2], &d, &on_shape, &on_mesh);
        break;
      case ShapeSupport::Kind::kCapsule:
        apart = solver_.shapeTriangleDistance(*static_cast<const fcl::Capsuled*>(geometry_), X,
                                              *p[0], *p[1], *p[2], &d, &on_shape, &on_mesh);
        break;
      case ShapeSupport::Kind::kCylinder:
        apart = solver_.shapeTriangleDistance(*static_cast<const fcl::Cylinderd*>(geometry_), X,
                                              *p[0], *p[1], *p[2], &d, &on_shape, &on_mesh);
        break;
      case ShapeSupport::Kind::kBox:
        apart = solver_.shapeTriangleDistance(*static_cast<const fcl::Boxd*>(geometry_), X, *p[0],
                                              *p[1], *p[2], &d, &on_shape, &on_mesh);
        break;
      case ShapeSupport::Kind::kConvex:
        apart = solver_.shapeTriangleDistance(*static_cast<const fcl::Convexd*>(geometry_), X,
                                              *p[0], *p[1], *p[2], &d, &on_shape, &on_mesh);
        break;
      case ShapeSupport::Kind::kNone:
        return best;
    }
    if (!apart || d <= 0.0) {
      d = 0.0;
      on_shape = on_mesh = core.q;
    }
    record(d, best, on_shape, on_mesh);
    return d;
  }

  Eigen::Vector3d p_shape = Eigen::Vector3d::Zero(), p_mesh = Eigen::Vector3d::Zero();

 private:
  /// Distance from a point (shape frame) to the cylinder or box, and the nearest shape point.
  double pointDistance(const Eigen::Vector3d& x, Eigen::Vector3d& on) const {
    if (s_.kind == ShapeSupport::Kind::kCylinder) {
      const double rho = std::hypot(x.x(), x.y());
      const double scale = rho > radius_ ? radius_ / rho : 1.0;
      on = Eigen::Vector3d(scale * x.x(), scale * x.y(),
                           std::clamp(x.z(), -s_.dims.y(), s_.dims.y()));
    } else {
      on = x.cwiseMax(-s_.dims).cwiseMin(s_.dims);
    }
    return (x - on).norm();
  }

  /// Convexity bound at q0 (shape frame): returns min over the triangle's vertices of
  /// g . (v - q0), g the unit gradient there, and sets f, the distance at q0 (0: inside).
  double linearBound(const Eigen::Vector3d& q0, const std::array<Eigen::Vector3d, 3>& l,
                     double& f) const {
    Eigen::Vector3d on = Eigen::Vector3d::Zero();
    f = pointDistance(q0, on);
    if (!(f > 0.0)) return 0.0;
    const Eigen::Vector3d g = (q0 - on) / f;
    return std::min({g.dot(l[0] - q0), g.dot(l[1] - q0), g.dot(l[2] - q0)});
  }

  void record(double d, double best, const Eigen::Vector3d& on_shape,
              const Eigen::Vector3d& on_mesh) {
    if (d < best) {
      p_shape = on_shape;
      p_mesh = on_mesh;
    }
  }

  const fcl::CollisionGeometryd* geometry_;
  ShapeSupport s_;
  const Mesh& mesh_;
  Eigen::Vector3d a_, b_, c_;
  Eigen::Matrix3d R_;
  double radius_ = 0.0;
  fcl::detail::GJKSolver_libccd<double> solver_;
};

/// Inside a convex polytope {n_k . x <= h_k}: the largest n_k . x - h_k, which is minus the
/// distance to its boundary, and that face's normal. Outside, a lower bound of the distance.
double polytopeSignedDistance(const Eigen::Vector3d& x, const std::vector<Eigen::Vector4d>& planes,
                              Eigen::Vector3d& grad) {
  double best = -std::numeric_limits<double>::infinity();
  for (const Eigen::Vector4d& p : planes) {
    const double d = p.head<3>().dot(x) - p[3];
    if (d > best) {
      best = d;
      grad = p.head<3>();
    }
  }
  return best;
}

/// Depth of a link shape in a mesh object: the deepest of (a) the shape's surface points
/// inside the mesh, by the mesh's signed distance, (b) balls inside the shape (filling a
/// sphere, capsule or cylinder; along the longest axis of a box or a mesh's hull), by their
/// radius less the signed distance of their centre, and (c) the mesh's
/// vertices inside the shape, by the shape's own signed distance. (a) and (b) find a corner,
/// edge or rounded side of the shape pressed into the object; (c) an object corner or edge
/// pressed into a flat face of the shape, which neither sees. Surface points are at most a
/// sixteenth of the shape's smaller sides apart. 0 or negative when nothing is inside. Also
/// gives the deepest point and its nearest object point.
double meshDepthEstimate(const ShapeSupport& s, const MeshDistanceField& field,
                         Eigen::Vector3d& deepest, Eigen::Vector3d& surface) {
  double depth = -std::numeric_limits<double>::infinity();
  auto sample = [&](const Eigen::Vector3d& local, double radius) {
    const Eigen::Vector3d x = s.X_WS * local;
    const MeshClosestPoint c = field.closest(x);
    const double d = radius - c.distance;
    if (d > depth) {
      depth = d;
      deepest = x;
      surface = c.point;
    }
  };
  constexpr int kSamples = 16;
  constexpr double kPi = 3.14159265358979323846;
  const double r = s.dims.x(), h = s.dims.y();
  switch (s.kind) {
    case ShapeSupport::Kind::kSphere:
      sample(Eigen::Vector3d::Zero(), r);
      break;
    case ShapeSupport::Kind::kCapsule:
      for (int i = 0; i <= 4 * kSamples; ++i)
        sample(Eigen::Vector3d(0.0, 0.0, h * (2.0 * i / (4 * kSamples) - 1.0)), r);
      break;
    case ShapeSupport::Kind::kCylinder: {
      // Spheres of the full radius where they fit, then the two end faces and the rims.
      const double inner = std::max(0.0, h - r);
      for (int i = 0; i <= 4 * kSamples; ++i)
        sample(Eigen::Vector3d(0.0, 0.0, inner * (2.0 * i / (4 * kSamples) - 1.0)), std::min(r, h));
      // The end faces, rims included, and the side next to each end: where the spheres'
      // rounded ends leave the corners.
      for (const double side : {-1.0, 1.0}) {
        const double z = side * h;
        for (int j = 0; j < 4 * kSamples; ++j) {
          const double a = 2.0 * kPi * j / (4 * kSamples);
          const Eigen::Vector3d u(std::cos(a), std::sin(a), 0.0);
          for (int i = 1; i <= kSamples / 2; ++i)
            sample(Eigen::Vector3d(r * i / (kSamples / 2) * u + Eigen::Vector3d(0, 0, z)), 0.0);
          for (int i = 1; i <= kSamples / 2; ++i) {
            const double back = std::min(2.0 * h, r) * i / (kSamples / 2);
            sample(Eigen::Vector3d(r * u + Eigen::Vector3d(0, 0, z - side * back)), 0.0);
          }
        }
      }
      break;
    }
    case ShapeSupport::Kind::kBox: {
      // Balls inside it along its longest axis (as for a cylinder), the corners and edges
      // finely (a tilted box enters a face edge or corner first), the faces coarsely: an
      // object bump against a face is (c)'s.
      const int n = 4 * kSamples;
      int k = 0;
      s.dims.maxCoeff(&k);
      for (int i = 0; i <= n; ++i) {
        Eigen::Vector3d c = Eigen::Vector3d::Zero();
        c[k] = s.dims[k] * (2.0 * i / n - 1.0);
        const double inside = (s.dims - c.cwiseAbs()).minCoeff();
        if (inside > 0.0) sample(c, inside);
      }
      for (int axis = 0; axis < 3; ++axis)
        for (const double s1 : {-1.0, 1.0})
          for (const double s2 : {-1.0, 1.0})
            for (int i = 0; i <= n; ++i) {
              Eigen::Vector3d f;
              f(axis) = 2.0 * i / n - 1.0;
              f((axis + 1) % 3) = s1;
              f((axis + 2) % 3) = s2;
              sample(s.dims.cwiseProduct(f), 0.0);
            }
      for (int axis = 0; axis < 3; ++axis)
        for (const double side : {-1.0, 1.0})
          for (int i = 1; i < kSamples / 2; ++i)
            for (int j = 1; j < kSamples / 2; ++j) {
              Eigen::Vector3d f;
              f(axis) = side;
              f((axis + 1) % 3) = 4.0 * i / kSamples - 1.0;
              f((axis + 2) % 3) = 4.0 * j / kSamples - 1.0;
              sample(s.dims.cwiseProduct(f), 0.0);
            }
      break;
    }
    case ShapeSupport::Kind::kConvex: {
      // Balls inside the hull along its longest extent, as for a cylinder's axis (a shape
      // sunk deep is found by how far its bulk is from the surface), then its vertices and
      // points along its edges.
      const HullData& hull = *s.hull;
      int k = 0;
      hull.extent.maxCoeff(&k);
      for (int i = 0; i <= 4 * kSamples; ++i) {
        Eigen::Vector3d c = hull.centre;
        c[k] += 0.5 * hull.extent[k] * (2.0 * i / (4 * kSamples) - 1.0);
        double inside = std::numeric_limits<double>::infinity();
        for (const Eigen::Vector4d& pl : hull.planes)
          inside = std::min(inside, pl[3] - pl.head<3>().dot(c));
        if (inside > 0.0) sample(c, inside);
      }
      const double step = std::max(hull.min_extent, 1e-12) / kSamples;
      for (const Eigen::Vector3d& v : hull.vertices) sample(v, 0.0);
      for (const auto& [i, j] : hull.edges) {
        const Eigen::Vector3d& a = hull.vertices[static_cast<std::size_t>(i)];
        const Eigen::Vector3d& b = hull.vertices[static_cast<std::size_t>(j)];
        const int n = std::min(4 * kSamples, static_cast<int>(std::ceil((b - a).norm() / step)));
        for (int k = 1; k < n; ++k) sample(a + (b - a) * (double(k) / n), 0.0);
      }
      break;
    }
    case ShapeSupport::Kind::kNone:
      sample(Eigen::Vector3d::Zero(), 0.0);
      break;
  }
  // (c) the mesh's vertices and points along its edges inside the shape.
  if (s.kind == ShapeSupport::Kind::kBox || s.kind == ShapeSupport::Kind::kCylinder ||
      s.kind == ShapeSupport::Kind::kCapsule || s.kind == ShapeSupport::Kind::kConvex) {
    const bool convex = s.kind == ShapeSupport::Kind::kConvex;
    const Eigen::Isometry3d X_SW = s.X_WS.inverse();
    const double reach = convex                               ? s.hull->radius
                         : s.kind == ShapeSupport::Kind::kBox ? s.dims.norm()
                                                              : h + r;
    const double step = (convex                               ? s.hull->min_extent
                         : s.kind == ShapeSupport::Kind::kBox ? s.dims.minCoeff()
                                                              : std::min(r, h)) /
                        kSamples;
    const Eigen::Vector3d c = s.X_WS * (convex ? s.hull->centre : Eigen::Vector3d::Zero());
    const Mesh& mesh = field.mesh();
    std::vector<Eigen::Vector3d> points;
    for (const Eigen::Vector3i& t : mesh.triangles)
      for (int e = 0; e < 3; ++e) {
        const Eigen::Vector3d& a = mesh.vertices[t(e)];
        const Eigen::Vector3d& b = mesh.vertices[t((e + 1) % 3)];
        // Segment a-b against the shape's bounding sphere.
        const Eigen::Vector3d ab = b - a;
        const double len2 = ab.squaredNorm();
        const double f = len2 > 0 ? std::clamp((c - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        if ((a + f * ab - c).squaredNorm() > reach * reach) continue;
        const int n = std::min(4096, static_cast<int>(std::ceil(std::sqrt(len2) / step)));
        for (int i = 0; i <= n; ++i) points.push_back(a + ab * (n > 0 ? double(i) / n : 0.0));
      }
    Eigen::Vector3d g;
    for (const Eigen::Vector3d& v : points) {
      if ((v - c).squaredNorm() > reach * reach) continue;
      const Eigen::Vector3d x = X_SW * v;
      const double sd =
          convex                                    ? polytopeSignedDistance(x, s.hull->planes, g)
          : s.kind == ShapeSupport::Kind::kBox      ? internal::boxSignedDistance(x, s.dims, g)
          : s.kind == ShapeSupport::Kind::kCylinder ? internal::cylinderSignedDistance(x, r, h, g)
                                                    : internal::capsuleSignedDistance(x, r, h, g);
      if (-sd > depth) {
        depth = -sd;
        surface = v;
        deepest = s.X_WS * (x - sd * g);
      }
    }
  }
  return depth;
}

}  // namespace

struct ClearanceChecker::Impl {
  GeometryPtr object;
  /// Support function of a convex primitive object (ellipse prism, ellipsoid, sphere,
  /// cylinder): exact penetration depths; for the ellipse, exact distances too.
  std::optional<ObjectSupport> support;
  bool planar_exact = false;  ///< The ellipse: measured in 2-D, FCL is not used.
  /// Owned copy of the object, for the inside test of tessellated objects; null otherwise.
  std::shared_ptr<const ParametricSurface> mesh_object;
  /// Mesh objects: the mesh's signed distance, for the sign and depth (see the header).
  std::shared_ptr<const MeshDistanceField> mesh_field;
  /// Hand pairs to measure (see the header), whole link shapes.
  struct HandPair {
    LinkPairClearance::Kind kind;
    int a, b;
  };
  std::vector<HandPair> hand_pairs;
  std::vector<std::vector<PlacedShape>> link_shapes;    ///< Cached, per link.
  std::vector<std::vector<LinkShape>> link_collisions;  ///< Descriptions, for the tip cut.
  std::vector<int> tip_finger;                          ///< Finger whose tip the link is, or -1.
  std::vector<double> link_radius;                      ///< Per link, see defaultTipExclusion.
  std::vector<Eigen::Vector3d> default_p_T;             ///< Per finger.

  /// Distance of one placed shape to the object; fills `lc` if smaller than lc.distance.
  void measure(const PlacedShape& shape, const Eigen::Isometry3d& X_WL, LinkClearance& lc) const {
    const Eigen::Isometry3d X_WS = X_WL * shape.X_LS;
    // A point inside the shape (a mesh's frame need not be).
    const Eigen::Vector3d inner =
        X_WS * (shape.hull ? shape.hull->centre : Eigen::Vector3d::Zero());
    double distance = 0.0;
    Eigen::Vector3d p_link = Eigen::Vector3d::Zero(), p_object = Eigen::Vector3d::Zero();
    if (planar_exact) {
      const SignedDistance sd = planarSignedDistance(ShapeSupport::of(shape, X_WS), *support);
      distance = sd.distance;
      p_link = sd.p_link;
      p_object = sd.p_object;
    } else if (mesh_field) {
      const ShapeSupport ss = ShapeSupport::of(shape, X_WS);
      ShapeMeshSearch search(shape.geometry.get(), ss, *mesh_field);
      // Stops at the first contact: its depth comes from the signed distance below.
      distance =
          mesh_field->minimumOverTriangles(search, std::numeric_limits<double>::infinity(), 0.0);
      p_link = search.p_shape;
      p_object = search.p_mesh;
      // Colliding, or apart but possibly wholly inside: the mesh's own inside test decides.
      if (distance <= 0.0 || mesh_field->signedDistance(inner).value < 0.0) {
        Eigen::Vector3d deepest = inner, surface = inner;
        const double depth = meshDepthEstimate(ss, *mesh_field, deepest, surface);
        // Touching at least, whatever the estimate says.
        distance = depth > 0.0 ? -depth : 0.0;
        p_link = deepest;
        p_object = surface;
      }
    } else {
      const fcl::Transform3d X_WO = fcl::Transform3d::Identity();
      fcl::DistanceRequestd request;
      request.enable_nearest_points = true;
      request.enable_signed_distance = false;  // see the header: asserts in Debian's FCL
      fcl::DistanceResultd result;
      fcl::distance(shape.geometry.get(), X_WS, object.get(), X_WO, request, result);
      distance = result.min_distance;
      p_link = result.nearest_points[0];
      p_object = result.nearest_points[1];
      if (distance <= 0.0 && support) {
        // Colliding convex primitives: exact depth from the support functions.
        const SignedDistance sd = spatialSignedDistance(ShapeSupport::of(shape, X_WS), *support);
        distance = std::min(sd.distance, 0.0);
        p_link = sd.p_link;
        p_object = sd.p_object;
      } else if (distance <= 0.0) {
        // Colliding with a mesh: FCL's distance is -1; ask collide() for a depth estimate.
        fcl::CollisionRequestd creq(1, true);
        fcl::CollisionResultd cres;
        fcl::collide(shape.geometry.get(), X_WS, object.get(), X_WO, creq, cres);
        distance = distance < 0.0 ? -1.0 : 0.0;
        if (cres.numContacts() > 0) {
          const fcl::Contactd& contact = cres.getContact(0);
          if (contact.penetration_depth > 0.0) distance = -contact.penetration_depth;
          p_link = p_object = contact.pos;
        }
      } else if (mesh_object && mesh_object->insideOutside(inner).value < 0.0) {
        // A tessellated object is a surface: a shape wholly inside it does not touch it.
        // Apart from the surface, a convex shape is wholly inside or wholly outside; its
        // centre tells which (FCL's nearest points are not reliable enough for this test).
        // The gap to the surface is then a depth estimate.
        distance = -distance;
      }
    }
    if (distance < lc.distance) {
      lc.distance = distance;
      lc.p_W_link = p_link;
      lc.p_W_object = p_object;
    }
  }

  /// Smallest signed distance between the whole shapes of two links.
  LinkPairClearance pairDistance(const HandPair& pair, const HandState& state,
                                 const Eigen::Isometry3d& X_WP) const {
    LinkPairClearance r;
    r.kind = pair.kind;
    r.link_a = pair.a;
    r.link_b = pair.b;
    r.distance = std::numeric_limits<double>::infinity();
    const Eigen::Isometry3d X_WA = X_WP * state.X_PL[static_cast<std::size_t>(pair.a)];
    const Eigen::Isometry3d X_WB = X_WP * state.X_PL[static_cast<std::size_t>(pair.b)];
    for (const PlacedShape& sa : link_shapes[static_cast<std::size_t>(pair.a)]) {
      for (const PlacedShape& sb : link_shapes[static_cast<std::size_t>(pair.b)]) {
        const Eigen::Isometry3d A = X_WA * sa.X_LS, B = X_WB * sb.X_LS;
        fcl::DistanceRequestd request;
        request.enable_nearest_points = true;
        fcl::DistanceResultd result;
        fcl::distance(sa.geometry.get(), A, sb.geometry.get(), B, request, result);
        double d = result.min_distance;
        Eigen::Vector3d pa = result.nearest_points[0], pb = result.nearest_points[1];
        if (d <= 0.0) {
          // FCL reports -1 when colliding: the depth from the support functions.
          const SignedDistance sd =
              shapePairSignedDistance(ShapeSupport::of(sa, A), ShapeSupport::of(sb, B));
          d = std::min(sd.distance, 0.0);
          pa = sd.p_link;
          pb = sd.p_object;
        }
        if (d < r.distance) {
          r.distance = d;
          r.p_W_a = pa;
          r.p_W_b = pb;
        }
      }
    }
    return r;
  }
};

ClearanceChecker::ClearanceChecker(const HandModel& hand, const ParametricSurface& object)
    : impl_(std::make_unique<Impl>()) {
  if (const auto* e = dynamic_cast<const Ellipsoid*>(&object)) {
    const Eigen::Vector3d& s = e->semiAxes();
    impl_->object = e->isSphere() ? makeSphere(s.x())
                                  : finish(std::make_shared<fcl::Ellipsoidd>(s.x(), s.y(), s.z()));
    impl_->support = ObjectSupport{ObjectSupport::Kind::kEllipsoid, s};
  } else if (const auto* c = dynamic_cast<const Cylinder*>(&object)) {
    impl_->object = makeCylinder(c->radius(), c->length());
    impl_->support = ObjectSupport{ObjectSupport::Kind::kCylinder,
                                   Eigen::Vector3d(c->radius(), 0.5 * c->length(), 0.0)};
  } else if (const auto* el = dynamic_cast<const Ellipse*>(&object)) {
    impl_->support =
        ObjectSupport{ObjectSupport::Kind::kEllipsePrism, Eigen::Vector3d(el->a(), el->b(), 0.0)};
    impl_->planar_exact = true;
  } else if (const auto* m = dynamic_cast<const MeshSurface*>(&object)) {
    // The mesh's own box tree serves the distance queries: no FCL model to build.
    impl_->mesh_field = m->field();
  } else if (!object.planar()) {
    const TriangleMesh tessellation = object.tessellate(kSuperquadricResolution);
    Mesh mesh;
    mesh.vertices = tessellation.vertices;
    mesh.triangles = tessellation.triangles;
    impl_->mesh_field = std::make_shared<MeshDistanceField>(std::move(mesh));
  } else {
    // A planar object's thin band stands for a prism (insideOutside ignores z): stretch it
    // far beyond any link's radius, else a link thicker than the band pokes through its caps.
    TriangleMesh mesh = object.tessellate(kObjectResolution);
    double h = 0.0;
    for (const Eigen::Vector3d& v : mesh.vertices) h = std::max(h, std::abs(v.z()));
    const double stretch = h > 0.0 ? kPlanarHalfHeight * object.boundingRadius() / h : 1.0;
    for (Eigen::Vector3d& v : mesh.vertices) v.z() *= stretch;
    impl_->object = makeMesh(mesh);
    impl_->mesh_object = makeParametricSurface(object.type(), object.parameters());
  }
  const std::size_t n = hand.links.size();
  impl_->link_shapes.resize(n);
  impl_->link_collisions.resize(n);
  impl_->tip_finger.assign(n, -1);
  impl_->link_radius.assign(n, 0.0);
  for (std::size_t l = 0; l < n; ++l) {
    impl_->link_radius[l] = linkRadius(hand.links[l]);
    for (const LinkShape& shape : hand.links[l].collisions) {
      if (PlacedShape placed = placeShape(shape); placed.geometry) {
        impl_->link_shapes[l].push_back(std::move(placed));
        impl_->link_collisions[l].push_back(shape);
      }
    }
  }
  for (int f = 0; f < hand.fingerCount(); ++f) {
    const int tip = hand.fingers[static_cast<std::size_t>(f)].tip_link;
    if (tip >= 0 && tip < static_cast<int>(n)) impl_->tip_finger[static_cast<std::size_t>(tip)] = f;
    impl_->default_p_T.push_back(hand.fingers[static_cast<std::size_t>(f)].contact.p_T);
  }
  // Hand pairs: finger links with geometry, per finger, in chain order.
  std::vector<std::vector<int>> finger_links(static_cast<std::size_t>(hand.fingerCount()));
  for (int f = 0; f < hand.fingerCount(); ++f) {
    for (int l : hand.fingers[static_cast<std::size_t>(f)].links) {
      if (l > 0 && l < static_cast<int>(n) &&
          !impl_->link_shapes[static_cast<std::size_t>(l)].empty())
        finger_links[static_cast<std::size_t>(f)].push_back(l);
    }
  }
  std::vector<Impl::HandPair> candidates;
  for (std::size_t f = 0; f < finger_links.size(); ++f) {
    for (std::size_t g = f + 1; g < finger_links.size(); ++g)
      for (int a : finger_links[f])
        for (int b : finger_links[g])
          candidates.push_back({LinkPairClearance::Kind::kFingerFinger, a, b});
    if (!impl_->link_shapes[0].empty()) {
      // Every finger link but those mounted on the palm (one revolute joint from it); pairs
      // overlapping at rest are left out below.
      for (const int l : finger_links[f])
        if (!hand.mountedOnPalm(l))
          candidates.push_back({LinkPairClearance::Kind::kFingerPalm, l, 0});
    }
  }
  HandState zero(hand);
  const Eigen::VectorXd q0 =
      Eigen::VectorXd::Zero(hand.dofCount()).cwiseMax(hand.dof_lower).cwiseMin(hand.dof_upper);
  forwardKinematics(hand, q0, zero);
  for (const Impl::HandPair& p : candidates) {
    if (impl_->pairDistance(p, zero, Eigen::Isometry3d::Identity()).distance > 0.0)
      impl_->hand_pairs.push_back(p);
  }
}

ClearanceChecker::~ClearanceChecker() = default;
ClearanceChecker::ClearanceChecker(ClearanceChecker&&) noexcept = default;
ClearanceChecker& ClearanceChecker::operator=(ClearanceChecker&&) noexcept = default;

ClearanceResult ClearanceChecker::compute(const HandState& state, const Eigen::Isometry3d& X_WP,
                                          const ClearanceRequest& request) const {
  const Impl& impl = *impl_;
  if (state.X_PL.size() != impl.link_shapes.size()) {
    throw std::invalid_argument("ClearanceChecker::compute: state has " +
                                std::to_string(state.X_PL.size()) + " link poses, hand has " +
                                std::to_string(impl.link_shapes.size()) + " links");
  }
  if (!request.in_contact.empty() && request.in_contact.size() != impl.default_p_T.size()) {
    throw std::invalid_argument("ClearanceRequest: in_contact has " +
                                std::to_string(request.in_contact.size()) + " entries, hand has " +
                                std::to_string(impl.default_p_T.size()) + " fingers");
  }
  if (!request.p_T_contacts.empty() && request.p_T_contacts.size() != impl.default_p_T.size()) {
    throw std::invalid_argument(
        "ClearanceRequest: p_T_contacts has " + std::to_string(request.p_T_contacts.size()) +
        " entries, hand has " + std::to_string(impl.default_p_T.size()) + " fingers");
  }
  ClearanceResult result;
  result.min_distance = std::numeric_limits<double>::infinity();
  std::vector<PlacedShape> cut;
  for (std::size_t l = 0; l < impl.link_shapes.size(); ++l) {
    if (l == 0 && !request.include_palm) continue;
    if (std::find(request.site_links.begin(), request.site_links.end(), static_cast<int>(l)) !=
        request.site_links.end())
      continue;
    const std::vector<PlacedShape>* shapes = &impl.link_shapes[l];
    if (const int f = impl.tip_finger[l];
        f >= 0 && (request.in_contact.empty() || request.in_contact[static_cast<std::size_t>(f)])) {
      const Eigen::Vector3d& p_T = request.p_T_contacts.empty()
                                       ? impl.default_p_T[static_cast<std::size_t>(f)]
                                       : request.p_T_contacts[static_cast<std::size_t>(f)];
      const double length = p_T.norm();
      const double radius = request.tip_exclusion_radius < 0.0
                                ? defaultTipExclusion(length, impl.link_radius[l])
                                : request.tip_exclusion_radius;
      const bool pad = static_cast<std::size_t>(f) < request.pad_normals.size() &&
                       request.pad_normals[static_cast<std::size_t>(f)].squaredNorm() > 0.0 &&
                       request.tip_exclusion_radius < 0.0;
      if (pad || radius > 0.0) {
        // A pad: the plane normal to its normal there, pad_cut below the contact point. Else
        // the phalanx direction, from the joint (link origin) to the contact point; a contact
        // at the origin has none, then the plane through it normal to the link's x.
        const Eigen::Vector3d axis =
            pad ? Eigen::Vector3d(request.pad_normals[static_cast<std::size_t>(f)].normalized())
            : length > 0.0 ? Eigen::Vector3d(p_T / length)
                           : Eigen::Vector3d(Eigen::Vector3d::UnitX());
        const double keep_below = axis.dot(p_T) - (pad ? request.pad_cut : radius);
        cut.clear();
        for (const LinkShape& shape :
             internal::cutShapesAtPlane(impl.link_collisions[l], axis, keep_below)) {
          if (PlacedShape placed = placeShape(shape); placed.geometry)
            cut.push_back(std::move(placed));
        }
        shapes = &cut;
      }
    }
    if (shapes->empty()) continue;
    LinkClearance lc;
    lc.link = static_cast<int>(l);
    lc.distance = std::numeric_limits<double>::infinity();
    const Eigen::Isometry3d X_WL = X_WP * state.X_PL[l];
    for (const PlacedShape& shape : *shapes) impl.measure(shape, X_WL, lc);
    if (lc.distance < result.min_distance) {
      result.min_distance = lc.distance;
      result.closest_link = lc.link;
    }
    result.links.push_back(lc);
  }
  result.min_finger_finger = std::numeric_limits<double>::infinity();
  result.min_finger_palm = std::numeric_limits<double>::infinity();
  if (request.include_hand_pairs) {
    for (const Impl::HandPair& p : impl.hand_pairs) {
      if (p.kind == LinkPairClearance::Kind::kFingerPalm && !request.include_palm) continue;
      const LinkPairClearance pc = impl.pairDistance(p, state, X_WP);
      double& m = p.kind == LinkPairClearance::Kind::kFingerFinger ? result.min_finger_finger
                                                                   : result.min_finger_palm;
      m = std::min(m, pc.distance);
      result.hand_pairs.push_back(pc);
    }
  }
  return result;
}

}  // namespace prehensile
