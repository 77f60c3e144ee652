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

/// Radius of a link's collision geometry: the largest radius of its cylinders, capsules
/// and spheres, or half the smallest side of its boxes (meshes are not counted); 0 when it
/// has none. It is the margin the solver's in-loop test keeps between the phalanx axis and
/// the object, and the tip_radius of defaultTipExclusion.
double linkRadius(const Link& link);

/// The fingertip region excluded from the non-interpenetration checks, one rule for the
/// solver's in-loop test (KinestaticProblem's phalanx samples) and for ClearanceChecker:
/// the part of the tip link closer than this to the contact point, along the phalanx, is
/// the fingertip pad, which touches (at q_t) or is pushed in (at q_g) by design.
/// It is max(2 * tip_radius, 0.25 * tip_length): at least one phalanx diameter, so that the
/// rim of a flat-ended phalanx whose contact point is the centre of its end face does not
/// count when the finger meets the surface at an angle, and a quarter of the phalanx (joint
/// to contact point), so that a phalanx approaching at an angle may graze the object close
/// to its tip, as in the paper's Example 1.
/// @param tip_length Distance from the tip link's joint (its origin) to the contact point.
/// @param tip_radius linkRadius of the tip link.
double defaultTipExclusion(double tip_length, double tip_radius);

/// Options of a clearance query.
struct ClearanceRequest {
  /// Contact point of each finger in its tip link frame (hand.fingers order). Geometry of the
  /// tip link closer than `tip_exclusion_radius` to that point is not counted: the fingertip
  /// is meant to touch. Empty: each finger's FingertipContact::p_T.
  std::vector<Eigen::Vector3d> p_T_contacts;
  /// Per finger (hand.fingers order): whether it touches the object. A finger without a
  /// contact keeps its whole tip link. Empty: every finger has one.
  std::vector<bool> in_contact;
  /// Length (hand unit). Negative: defaultTipExclusion(|p_T|, linkRadius(tip link)), the
  /// same region the solver's in-loop test leaves out.
  double tip_exclusion_radius = -1.0;
  bool include_palm = true;
  /// Per finger (hand.fingers order; empty or zero: none): the outward normal, tip frame, of a
  /// contact on a rounded pad. That tip link is cut by the plane normal to it `pad_cut` below
  /// the contact point instead of across the phalanx: a pad touches tangentially, so the rest
  /// of it must stay outside too (a concave object can meet it away from the contact).
  std::vector<Eigen::Vector3d> pad_normals;
  double pad_cut = 0.0;
  /// Links left out of the hand-vs-object distances whole (hand pairs still count them): the
  /// solver passes the phalanges that touch at a contact site when it measures the grasping
  /// hand, whose contact springs push them in.
  std::vector<int> site_links;
  /// Also measure finger-finger and finger-palm pairs (ClearanceResult::hand_pairs).
  bool include_hand_pairs = true;
};

/// Distance of one link to the object.
struct LinkClearance {
  int link = -1;
  /// Hand length unit; when colliding, minus the penetration depth (exact for the planar
  /// ellipse and for primitive objects; an estimate, or -1, for tessellated objects).
  double distance = 0.0;
  Eigen::Vector3d p_W_link = Eigen::Vector3d::Zero();    ///< Nearest point on the link.
  Eigen::Vector3d p_W_object = Eigen::Vector3d::Zero();  ///< Nearest point on the object.
};

/// Distance between two links of the hand (whole links: no tip exclusion).
struct LinkPairClearance {
  enum class Kind { kFingerFinger, kFingerPalm };
  Kind kind = Kind::kFingerFinger;
  int link_a = -1, link_b = -1;  ///< link_b is the palm (0) for kFingerPalm.
  /// Hand length unit; when colliding, minus the penetration depth (exact for the convex
  /// primitives the hands use, from their support functions).
  double distance = 0.0;
  Eigen::Vector3d p_W_a = Eigen::Vector3d::Zero(), p_W_b = Eigen::Vector3d::Zero();
};

/// Result of a clearance query.
struct ClearanceResult {
  double min_distance = 0.0;  ///< Smallest LinkClearance::distance (hand vs object).
  int closest_link = -1;
  std::vector<LinkClearance> links;  ///< Every link that has collision geometry.
  /// Hand self-clearance (request.include_hand_pairs): smallest distance between links of
  /// different fingers, and between a finger link and the palm; +infinity when none.
  double min_finger_finger = 0.0;
  double min_finger_palm = 0.0;
  std::vector<LinkPairClearance> hand_pairs;  ///< Every pair measured.
};

/// Caches the FCL geometry of one hand and one object; queries are const and thread-safe.
///
/// Geometry. Link collision shapes of kind box, cylinder, sphere and capsule become FCL
/// primitives; kMesh shapes are unsupported for now and ignored (they arrive with mesh
/// loading). The object:
/// - the planar ellipse is the infinite elliptic prism over its curve (its insideOutside
///   ignores z), and the signed distance of each convex link shape to it is computed in
///   2-D without FCL, exactly (to about 1e-9): max over in-plane unit directions u of
///   min_{x in shape} u.x - max_{e in ellipse} u.e, from the support functions. Positive is
///   the distance, negative minus the penetration depth (the smallest in-plane translation
///   that separates them). For a planar hand this is the true 2-D geometry: a cylinder
///   lying in the plane is its rectangle, a capsule its stadium.
/// - sphere, ellipsoid and capped cylinder are FCL primitives: exact distances when apart;
///   when colliding, the penetration depth is computed exactly from the support functions
///   (the same maximum over the unit sphere of directions), not taken from FCL.
/// - other objects (superquadric) are a BVHModel<OBBRSSd> of tessellate(96), an inscribed
///   mesh, so distances to them are slightly too large (by the tessellation's sagitta); a
///   planar one's band is stretched to +-100 bounding radii in z so that it acts as its
///   prism whatever the link radius.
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
/// Mesh objects (MeshSurface) use the mesh's own box tree (MeshDistanceField, built once with
/// the object and shared): a branch and bound over it, each shape bounded by its core capsule
/// (sphere centre, capsule or cylinder axis, box long axis, with a radius that holds the
/// shape), and FCL's GJK (the narrow phase of fcl::distance) on the triangles that may still
/// be nearest: exact distances when apart, stopping at the first contact. The sign and the
/// depth come from the mesh's own signed distance, not from FCL: a shape in contact, or whose
/// centre is inside, gets minus max over points of its core (sphere centre, capsule or
/// cylinder axis, box interior grid) of (core radius - signed distance), an estimate of the
/// depth that is exact for a sphere or capsule against a locally flat surface.
///
/// Hand pairs. Links of different fingers are measured against each other, and finger links
/// against the palm except those mounted on it (one revolute joint from the palm or a
/// link fixed to it: adjacent in the tree). Pairs already overlapping at the hand's zero
/// configuration (clamped to its limits) are skipped: they overlap by construction, not by the
/// grasp.
///
/// Penetration with a tessellated object. FCL is run without signed distance (Debian's
/// libfcl asserts with it on mesh pairs); a colliding pair is then measured with
/// fcl::collide and reported as minus the penetration depth of its first contact (the
/// deepest triangle, an estimate), or -1 if collide gives no depth; both nearest points are
/// then the contact position. A shape wholly inside a tessellated object (no triangle
/// touched) is detected with the object's insideOutside at the shape's centre and reported
/// as minus its distance to the surface.
class ClearanceChecker {
 public:
  /// Builds the geometry once. The object is copied (through makeParametricSurface) where
  /// the checker needs it later, so it need not outlive the checker.
  /// @throws std::invalid_argument if the object cannot be copied by makeParametricSurface.
  /// A MeshSurface shares its mesh with the checker instead of being copied.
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
