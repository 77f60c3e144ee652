#pragma once
// Exact clearance between the hand's collision geometry and the object, through FCL.
// FCL stays inside clearance.cpp; this header only speaks Eigen and core types.

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"
#include "prehensile/core/object/parametric_surface.hpp"

namespace prehensile {

/// Options of a clearance query.
struct ClearanceRequest {
  /// Contact point of each finger in its tip link frame (hand.fingers order). Geometry of the
  /// tip link closer than `tip_exclusion_radius` to that point is not counted: the fingertip
  /// is meant to touch. Empty: each finger's FingertipContact::p_T.
  std::vector<Eigen::Vector3d> p_T_contacts;
  /// Length (hand unit). Negative: 0.35 of the tip link's length (joint to contact point).
  double tip_exclusion_radius = -1.0;
  bool include_palm = true;
};

/// Distance of one link to the object.
struct LinkClearance {
  int link = -1;
  double distance = 0.0;  ///< Hand length unit; negative (-1 or a depth estimate) when colliding.
  Eigen::Vector3d p_W_link = Eigen::Vector3d::Zero();    ///< Nearest point on the link.
  Eigen::Vector3d p_W_object = Eigen::Vector3d::Zero();  ///< Nearest point on the object.
};

/// Result of a clearance query.
struct ClearanceResult {
  double min_distance = 0.0;  ///< Smallest LinkClearance::distance.
  int closest_link = -1;
  std::vector<LinkClearance> links;  ///< Every link that has collision geometry.
};

/// Caches the FCL geometry of one hand and one object; queries are const and thread-safe.
///
/// Geometry. The object is an FCL primitive when it is one (sphere, ellipsoid, capped
/// cylinder: exact distances); other objects (superquadric, the planar ellipse's band) are a
/// BVHModel<OBBRSSd> of tessellate(96), an inscribed mesh, so distances to them are slightly
/// too large (by the tessellation's sagitta). Link collision shapes of kind box, cylinder,
/// sphere and capsule become FCL primitives; kMesh shapes are unsupported for now and
/// ignored (they arrive with mesh loading).
///
/// Tip exclusion. The fingertip is meant to touch, so the tip link of each finger is cut
/// by the plane normal to the phalanx direction d = p_T / |p_T| (from the link origin, the
/// joint, to the contact point) at tip_exclusion_radius before the contact point, and only
/// the part before the plane is measured. FCL has no clipped primitives, so the cut shapes
/// are rebuilt per query: cylinders, capsules and boxes with an axis along d are shortened
/// exactly (a capsule keeps its radius and its end cap stops at the plane); a sphere that
/// straddles the plane is replaced by the largest sphere inside the kept cap (slightly
/// optimistic); shapes with no axis along d are kept whole unless they lie entirely beyond
/// the plane (conservative). A slab, not the ball of that radius, is removed: for a slender
/// phalanx they coincide up to its radius. A tip link with nothing left is not reported.
/// tip_exclusion_radius = 0 measures the tip link whole.
///
/// Penetration. FCL is run without signed distance (Debian's libfcl asserts with it on
/// mesh pairs); a colliding pair is then measured with fcl::collide and reported as minus
/// the penetration depth of its first contact (a depth estimate: EPA for primitives, the
/// deepest triangle for meshes), or -1 if collide gives no depth; both nearest points are
/// then the contact position. A shape wholly inside a tessellated object (no triangle
/// touched) is detected with the object's insideOutside at its nearest point and reported
/// as minus its distance to the surface.
class ClearanceChecker {
 public:
  /// Builds the geometry once. The object is copied (through makeParametricSurface) where
  /// the checker needs it later, so it need not outlive the checker.
  /// @throws std::invalid_argument if the object cannot be copied by makeParametricSurface.
  ClearanceChecker(const HandModel& hand, const ParametricSurface& object);
  ~ClearanceChecker();
  ClearanceChecker(const ClearanceChecker&) = delete;
  ClearanceChecker& operator=(const ClearanceChecker&) = delete;
  ClearanceChecker(ClearanceChecker&&) noexcept;
  ClearanceChecker& operator=(ClearanceChecker&&) noexcept;

  /// Clearance of the hand at `state` (forward kinematics done) with palm pose X_WP. The
  /// object is at the world origin. Every link with collision geometry is reported (the palm,
  /// links[0], only if request.include_palm); min_distance is +infinity when none is left.
  /// @pre state built for this hand.
  /// @throws std::invalid_argument if state has the wrong number of link poses or
  /// request.p_T_contacts is neither empty nor one per finger.
  ClearanceResult compute(const HandState& state, const Eigen::Isometry3d& X_WP,
                          const ClearanceRequest& request = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace prehensile
