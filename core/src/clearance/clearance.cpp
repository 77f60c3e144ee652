// The only translation unit that includes FCL (its headers cost about 7 s each).

#include "prehensile/core/clearance/clearance.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "prehensile/core/object/cylinder.hpp"
#include "prehensile/core/object/ellipsoid.hpp"

namespace prehensile {

namespace {

using GeometryPtr = std::shared_ptr<fcl::CollisionGeometryd>;

/// Tessellation of objects that have no FCL primitive (ellipse band, superquadric):
/// 96 x 48 quads, about 9k triangles.
constexpr int kObjectResolution = 96;
/// |cos| above which a shape axis counts as parallel to the phalanx direction.
constexpr double kAlignedCos = 1.0 - 1e-9;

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

GeometryPtr makeMesh(const TriangleMesh& mesh) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(static_cast<int>(mesh.triangles.size()),
                    static_cast<int>(mesh.vertices.size()));
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.triangles.size());
  for (const Eigen::Vector3i& t : mesh.triangles) {
    triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                           static_cast<std::size_t>(t[2]));
  }
  model->addSubModel(mesh.vertices, triangles);
  model->endModel();
  return finish(model);
}

/// A link shape as FCL geometry plus its pose in the link frame.
struct PlacedShape {
  GeometryPtr geometry;
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
};

/// FCL geometry of a collision shape; nullptr for meshes (unsupported for now).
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
      return nullptr;
  }
  return nullptr;
}

/// Largest sphere inside the part {d . y <= c} of a sphere of radius r centred at `centre`
/// (shape frame), d a unit vector: drops it when nothing is left.
void keepSphereCap(const Eigen::Isometry3d& X_LS, const Eigen::Vector3d& centre,
                   const Eigen::Vector3d& d, double c, double r, std::vector<PlacedShape>& out) {
  const double t = c - d.dot(centre);  // plane offset from the centre along d
  if (t <= -r) return;
  Eigen::Isometry3d X = X_LS;
  if (t >= r) {
    X.translate(centre);
    out.push_back({makeSphere(r), X});
    return;
  }
  const double rho = 0.5 * (r + t);  // tangent to the sphere behind and to the plane
  X.translate(centre + (0.5 * (t - r)) * d);
  out.push_back({makeSphere(rho), X});
}

/// Keeps the part of `shape` on the near side {d_L . x <= c_L} of the cut plane (link frame).
/// Exact for spheres and for cylinders, capsules and boxes with an axis along d_L; other
/// shapes are kept whole unless they lie entirely beyond the plane.
void cutShape(const LinkShape& shape, const Eigen::Vector3d& d_L, double c_L,
              std::vector<PlacedShape>& out) {
  const Eigen::Vector3d d = shape.X_LS.linear().transpose() * d_L;  // in the shape frame
  const double c = c_L - d_L.dot(shape.X_LS.translation());
  const Eigen::Isometry3d& X_LS = shape.X_LS;
  // Keeps the interval [-h, min(h, c')] of an extent along axis k (sign s towards the cut).
  auto shortened = [&](int k, double h, double c_axis, auto make) {
    if (c_axis <= -h) return;
    if (c_axis >= h) {
      out.push_back({make(2.0 * h), X_LS});
      return;
    }
    Eigen::Isometry3d X = X_LS;
    Eigen::Vector3d shift = Eigen::Vector3d::Zero();
    shift[k] = 0.5 * (c_axis - h) * (d[k] > 0.0 ? 1.0 : -1.0);
    X.translate(shift);
    out.push_back({make(c_axis + h), X});
  };
  switch (shape.kind) {
    case LinkShape::Kind::kSphere:
      keepSphereCap(X_LS, Eigen::Vector3d::Zero(), d, c, shape.size.x(), out);
      return;
    case LinkShape::Kind::kCylinder: {
      const double r = shape.size.x(), h = 0.5 * shape.size.y();
      if (std::abs(d.z()) >= kAlignedCos) {
        shortened(2, h, c, [&](double length) { return makeCylinder(r, length); });
      } else if (c > -std::hypot(r, h)) {
        out.push_back({makeCylinder(r, 2.0 * h), X_LS});
      }
      return;
    }
    case LinkShape::Kind::kCapsule: {
      const double r = shape.size.x(), h = 0.5 * shape.size.y();
      if (std::abs(d.z()) >= kAlignedCos) {
        if (c - r >= -h) {
          // The segment stops r before the plane, so the end cap touches it.
          shortened(2, h, c - r, [&](double length) { return makeCapsule(r, length); });
        } else {
          // Only part of the near end cap is left.
          keepSphereCap(X_LS, Eigen::Vector3d(0, 0, -std::copysign(h, d.z())), d, c, r, out);
        }
      } else if (c > -(h + r)) {
        out.push_back({makeCapsule(r, 2.0 * h), X_LS});
      }
      return;
    }
    case LinkShape::Kind::kBox: {
      const Eigen::Vector3d half = 0.5 * shape.size;
      for (int k = 0; k < 3; ++k) {
        if (std::abs(d[k]) >= kAlignedCos) {
          shortened(k, half[k], c, [&](double length) {
            Eigen::Vector3d full = shape.size;
            full[k] = length;
            return makeBox(full);
          });
          return;
        }
      }
      if (c > -d.cwiseAbs().dot(half)) out.push_back({makeBox(shape.size), X_LS});
      return;
    }
    case LinkShape::Kind::kMesh:
      return;
  }
}

}  // namespace

struct ClearanceChecker::Impl {
  GeometryPtr object;
  /// Owned copy of the object, for the inside test of tessellated objects; null otherwise.
  std::shared_ptr<const ParametricSurface> mesh_object;
  std::vector<std::vector<PlacedShape>> link_shapes;    ///< Cached, per link.
  std::vector<std::vector<LinkShape>> link_collisions;  ///< Descriptions, for the tip cut.
  std::vector<int> tip_finger;                          ///< Finger whose tip the link is, or -1.
  std::vector<Eigen::Vector3d> default_p_T;             ///< Per finger.

  /// Distance of one placed shape to the object; fills `lc` if smaller than lc.distance.
  void measure(const PlacedShape& shape, const Eigen::Isometry3d& X_WL, LinkClearance& lc) const {
    const fcl::Transform3d X_WS = X_WL * shape.X_LS;
    const fcl::Transform3d X_WO = fcl::Transform3d::Identity();
    fcl::DistanceRequestd request;
    request.enable_nearest_points = true;
    request.enable_signed_distance = false;  // see the header: asserts in Debian's FCL
    fcl::DistanceResultd result;
    fcl::distance(shape.geometry.get(), X_WS, object.get(), X_WO, request, result);
    double distance = result.min_distance;
    Eigen::Vector3d p_link = result.nearest_points[0], p_object = result.nearest_points[1];
    if (distance <= 0.0) {
      // Colliding: FCL's distance is -1; ask collide() for a penetration depth.
      fcl::CollisionRequestd creq(1, true);
      fcl::CollisionResultd cres;
      fcl::collide(shape.geometry.get(), X_WS, object.get(), X_WO, creq, cres);
      distance = distance < 0.0 ? -1.0 : 0.0;
      if (cres.numContacts() > 0) {
        const fcl::Contactd& contact = cres.getContact(0);
        if (contact.penetration_depth > 0.0) distance = -contact.penetration_depth;
        p_link = p_object = contact.pos;
      }
    } else if (mesh_object && mesh_object->insideOutside(p_link).value < 0.0) {
      // A tessellated object is a surface: a shape wholly inside it does not touch it. Its
      // nearest point is then inside, and the gap to the surface is a depth estimate.
      distance = -distance;
    }
    if (distance < lc.distance) {
      lc.distance = distance;
      lc.p_W_link = p_link;
      lc.p_W_object = p_object;
    }
  }
};

ClearanceChecker::ClearanceChecker(const HandModel& hand, const ParametricSurface& object)
    : impl_(std::make_unique<Impl>()) {
  if (const auto* e = dynamic_cast<const Ellipsoid*>(&object)) {
    const Eigen::Vector3d& s = e->semiAxes();
    impl_->object = e->isSphere() ? makeSphere(s.x())
                                  : finish(std::make_shared<fcl::Ellipsoidd>(s.x(), s.y(), s.z()));
  } else if (const auto* c = dynamic_cast<const Cylinder*>(&object)) {
    impl_->object = makeCylinder(c->radius(), c->length());
  } else {
    impl_->object = makeMesh(object.tessellate(kObjectResolution));
    impl_->mesh_object = makeParametricSurface(object.type(), object.parameters());
  }
  const std::size_t n = hand.links.size();
  impl_->link_shapes.resize(n);
  impl_->link_collisions.resize(n);
  impl_->tip_finger.assign(n, -1);
  for (std::size_t l = 0; l < n; ++l) {
    for (const LinkShape& shape : hand.links[l].collisions) {
      if (GeometryPtr g = makeLinkGeometry(shape)) {
        impl_->link_shapes[l].push_back({std::move(g), shape.X_LS});
        impl_->link_collisions[l].push_back(shape);
      }
    }
  }
  for (int f = 0; f < hand.fingerCount(); ++f) {
    const int tip = hand.fingers[static_cast<std::size_t>(f)].tip_link;
    if (tip >= 0 && tip < static_cast<int>(n)) impl_->tip_finger[static_cast<std::size_t>(tip)] = f;
    impl_->default_p_T.push_back(hand.fingers[static_cast<std::size_t>(f)].contact.p_T);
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
    const std::vector<PlacedShape>* shapes = &impl.link_shapes[l];
    if (const int f = impl.tip_finger[l]; f >= 0) {
      const Eigen::Vector3d& p_T = request.p_T_contacts.empty()
                                       ? impl.default_p_T[static_cast<std::size_t>(f)]
                                       : request.p_T_contacts[static_cast<std::size_t>(f)];
      const double length = p_T.norm();
      const double radius =
          request.tip_exclusion_radius < 0.0 ? 0.35 * length : request.tip_exclusion_radius;
      if (radius > 0.0) {
        cut.clear();
        // Phalanx direction: from the joint (link origin) to the contact point. A contact at
        // the origin has none; then cut by the plane through it normal to the link's x.
        const Eigen::Vector3d d = length > 0.0 ? Eigen::Vector3d(p_T / length)
                                               : Eigen::Vector3d(Eigen::Vector3d::UnitX());
        for (const LinkShape& shape : impl.link_collisions[l]) {
          cutShape(shape, d, d.dot(p_T) - radius, cut);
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
  return result;
}

}  // namespace prehensile
