#pragma once
// The no-interpenetration rows (3) of the whole hand, and the hand's self-collision rows, as
// smooth inequalities with analytic gradients. See docs/collision.md.
//
// Geometry. Every collision shape of every link becomes
// - swept spheres: centres on the shape's core (a sphere's centre, a capsule's or cylinder's
//   axis, at a spacing of half the radius, so the union misses at most 3 % of the radius
//   between two spheres), each keeping its radius from the object;
// - edge points (radius 0): a box's corners and edges, a cylinder's two rims, a convex mesh
//   hull's vertices and edges;
// - convex pieces with an analytic signed distance (box, cylinder, convex hull): points
//   sampled on the object's surface must stay outside them. This catches what the first two
//   miss: an object edge or bump pressing into the flat face of a palm.
// Each term is a signed distance d_i (>= 0 is clear). A row gathers the terms of one link at
// one configuration (or of one pair of fingers, or a finger and the palm) into the soft minimum
//   softmin = -t log(sum_i exp(-d_i / t) + exp(-B / t)),
// which is smooth, never above the true minimum (so the row is conservative) and within
// t log(N) of it. Terms further than B contribute nothing and are skipped.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"
#include "prehensile/core/object/parametric_surface.hpp"

namespace prehensile {

class MeshDistanceGrid;

namespace internal {

/// A sphere (radius 0: a point) fixed in a link, part of the link's collision geometry.
struct HandSphere {
  int link = -1;
  Eigen::Vector3d p_L = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// A segment swept by a sphere, fixed in a link (a = b: a sphere): the hand's rounded parts as
/// the self-collision rows measure them, one closest-point computation per pair.
struct HandCapsule {
  int link = -1;
  Eigen::Vector3d a_L = Eigen::Vector3d::Zero(), b_L = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// A convex piece of a link's collision geometry, with its signed distance in its own frame.
struct ConvexPiece {
  enum class Kind { kBox, kCylinder, kCapsule, kPolytope };
  Kind kind = Kind::kBox;
  int link = -1;
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();
  /// Box: half extents. Cylinder and capsule: (radius, half length, 0), axis z. Polytope:
  /// half extents of its bounding box, centred on center_S.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// Polytope: outward unit normal n and offset h of each face, inside where n.x <= h.
  std::vector<Eigen::Vector4d> planes;
  Eigen::Vector3d center_S = Eigen::Vector3d::Zero();  ///< Bounding sphere, shape frame.
  double bound_radius = 0.0;
  /// The end zone of a long cylinder, where its inner spheres leave the corners: object
  /// points and the other side of a hand pair are tested against it.
  bool end_zone = false;

  /// Signed distance of x (shape frame) and its gradient. Exact inside (the depth below the
  /// nearest face) and outside for boxes and cylinders; for polytopes the largest face
  /// distance, a lower bound outside, exact inside.
  double signedDistance(const Eigen::Vector3d& x_S, Eigen::Vector3d& grad_S) const;
};

/// A link's collision geometry for the solver.
struct LinkCollision {
  std::vector<HandSphere> spheres;    ///< Swept spheres and edge points.
  std::vector<HandCapsule> capsules;  ///< The swept spheres' segments.
  std::vector<ConvexPiece> pieces;
  Eigen::Vector3d center_L = Eigen::Vector3d::Zero();  ///< Bounding sphere of all of it.
  double bound_radius = 0.0;
  bool empty() const { return spheres.empty() && pieces.empty(); }
};

/// Builds every link's collision geometry. Edge points are spaced at most `edge_spacing`.
/// Mesh shapes use their convex hull (LinkShape::hull_vertices).
std::vector<LinkCollision> buildLinkCollisions(const HandModel& hand, double edge_spacing);
/// The collision geometry of one link made of `shapes`.
LinkCollision buildLinkCollision(const std::vector<LinkShape>& shapes, int link,
                                 double edge_spacing);

/// Points on the object's surface (vertices of a tessellation and points on its triangles,
/// at most `spacing` apart), with a uniform grid to find those near a shape.
class ObjectSamples {
 public:
  ObjectSamples() = default;
  ObjectSamples(const ParametricSurface& object, double spacing);
  /// Calls f(point) for every sample inside the axis-aligned box [lo, hi].
  template <class F>
  void forEachInBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, F&& f) const;
  std::size_t size() const { return points_.size(); }

 private:
  std::vector<Eigen::Vector3d> points_;  ///< Sorted by cell.
  std::vector<int> cell_start_;          ///< Into points_, one past the end last.
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  Eigen::Vector3i cells_ = Eigen::Vector3i::Zero();
  double cell_ = 1.0;
};

/// Consecutive spheres of one link, [begin, end) in a row's list, inside a bounding sphere of
/// the link's frame: a piece is tested against the cluster before its spheres.
struct SphereCluster {
  std::size_t begin = 0, end = 0;
  Eigen::Vector3d center_L = Eigen::Vector3d::Zero();
  double radius = 0.0;  ///< Covers every sphere of the cluster, radius included.
};

/// Clusters of at most `size` consecutive spheres of the same link, in list order.
std::vector<SphereCluster> clusterSpheres(const std::vector<HandSphere>& spheres, std::size_t size);

/// One row of penetration terms.
struct PenetrationRow {
  enum class Kind { kObject, kSelf };
  Kind kind = Kind::kObject;
  bool touching = true;  ///< At q_t, else at q_g.
  std::string name;
  /// Object rows: the hand's spheres and pieces. Self rows: side A.
  std::vector<HandSphere> spheres_a;
  std::vector<const ConvexPiece*> pieces_a;
  /// Self rows: side B, and which (link a, link b) pairs of terms count.
  std::vector<HandSphere> spheres_b;
  std::vector<const ConvexPiece*> pieces_b;
  std::vector<HandCapsule> capsules_a, capsules_b;    ///< Self rows.
  std::vector<SphereCluster> clusters_a, clusters_b;  ///< Self rows; made by the constructor.
  std::vector<std::pair<int, int>> excluded_pairs;
};

/// Everything a row's evaluation needs about the current pose.
struct PoseContext {
  const HandState* state = nullptr;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();     ///< Palm rotation.
  Eigen::Vector3d t = Eigen::Vector3d::Zero();         ///< Palm translation.
  const std::array<Eigen::Matrix3d, 3>* dR = nullptr;  ///< dR / d rotation parameter.
  int n_rot = 3;
  bool planar = false;
};

/// Where a row's gradient goes in y.
struct RowColumns {
  int q = 0;     ///< Offset of the configuration's joint vector.
  int palm = 0;  ///< Offset of the palm pose: translation, then rotation parameters.
  int palm_size = 6;
};

/// A revolute joint on a link's path from the palm, with the dof that drives it.
struct PathJoint {
  int joint = -1;
  int dof = -1;
  double multiplier = 1.0;
};

/// The rows' shared set-up (immutable once built) and their evaluation, into buffers that
/// each thread keeps (Buffers).
class PenetrationConstraints {
  /// One signed distance: d grows along g_P as link_a's point p_P moves and, for a pair
  /// of links, falls along g_P as link_b's point p_Pb moves (palm frame).
  struct Term {
    double d;
    int link_a, link_b;  ///< link_b = -1: the object is the other side.
    Eigen::Vector3d g_P, p_P, p_Pb;
  };

 public:
  struct Settings {
    double temperature = 1.0;  ///< t of the soft minimum (length unit).
    double band = 1.0;         ///< B: terms further than this are left out.
  };
  /// One thread's scratch space for evaluate(): sized by makeBuffers(), then reused.
  struct Buffers {
    std::vector<Term> terms;
    std::vector<Eigen::Vector3d> force, moment;  ///< Per link, weighted gradient sums.
    std::vector<int> touched;
  };

  PenetrationConstraints() = default;
  PenetrationConstraints(const HandModel& hand, const ParametricSurface& object,
                         const MeshDistanceGrid* grid,
                         std::vector<std::vector<PathJoint>> link_path,
                         std::vector<LinkCollision> links, std::vector<LinkCollision> extra,
                         std::vector<PenetrationRow> rows, ObjectSamples samples,
                         Settings settings);

  const std::vector<PenetrationRow>& rows() const { return rows_; }
  const std::vector<LinkCollision>& links() const { return links_; }
  /// Leaves out of every self row the pairs of links that already overlap in `state` (the
  /// hand's rest pose): they overlap by construction, not by the grasp.
  void excludeOverlapping(const HandState& state);

  /// Soft-minimum clearance of row r (length unit); with `grad`, its gradient added into
  /// `grad` (zeroed by the caller) at the columns given.
  double evaluate(int r, const PoseContext& pose, const RowColumns& cols,
                  Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> grad, bool with_grad,
                  Buffers& buffers) const;
  Buffers makeBuffers() const;

 private:
  void objectTerms(const PenetrationRow& row, const PoseContext& pose,
                   std::vector<Term>& terms) const;
  void selfTerms(const PenetrationRow& row, const PoseContext& pose,
                 std::vector<Term>& terms) const;
  InsideOutside objectDistance(const Eigen::Vector3d& x, double threshold) const;

  const ParametricSurface* object_ = nullptr;
  const MeshDistanceGrid* grid_ = nullptr;
  std::vector<std::vector<PathJoint>> link_path_;
  std::vector<LinkCollision> links_;
  std::vector<LinkCollision> extra_;  ///< Geometry rows point into besides links_ (tip cuts).
  std::vector<PenetrationRow> rows_;
  ObjectSamples samples_;
  Settings settings_;
  double object_radius_ = 0.0;
  std::size_t link_count_ = 0;
};

template <class F>
void ObjectSamples::forEachInBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                                 F&& f) const {
  if (points_.empty()) return;
  Eigen::Vector3i a, b;
  for (int k = 0; k < 3; ++k) {
    // In cell units, clamped before the cast (a box far off, or not a number, meets nothing).
    const double fa = std::floor((lo(k) - origin_(k)) / cell_);
    const double fb = std::floor((hi(k) - origin_(k)) / cell_);
    if (!(fa <= cells_(k) - 1) || !(fb >= 0)) return;
    a(k) = fa > 0 ? static_cast<int>(fa) : 0;
    b(k) = fb < cells_(k) - 1 ? static_cast<int>(fb) : cells_(k) - 1;
    if (a(k) > b(k)) return;
  }
  for (int i = a.x(); i <= b.x(); ++i)
    for (int j = a.y(); j <= b.y(); ++j) {
      const int c0 = (i * cells_.y() + j) * cells_.z();
      for (int p = cell_start_[c0 + a.z()]; p < cell_start_[c0 + b.z() + 1]; ++p) {
        const Eigen::Vector3d& x = points_[p];
        if ((x.array() >= lo.array()).all() && (x.array() <= hi.array()).all()) f(x);
      }
    }
}

}  // namespace internal
}  // namespace prehensile
