#pragma once
// A triangle mesh as a graspable object: exact signed distance through a bounding-volume
// hierarchy, and smooth local charts (one patch per contact region) fitted to the mesh.
// See docs/objects.md for why.

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "prehensile/core/object/mesh.hpp"
#include "prehensile/core/object/parametric_surface.hpp"

namespace prehensile {

class MeshDistanceGrid;

/// Closest point on a mesh and the feature it lies on.
struct MeshClosestPoint {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  /// Angle-weighted pseudo-normal of the feature (face, edge or vertex) holding `point`, unit:
  /// (x - point) . normal > 0 exactly when x is outside a closed, outward-oriented mesh.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  int triangle = -1;
  double distance = 0.0;  ///< Signed: negative inside.
};

/// Exact signed distance to a repaired mesh: an axis-aligned box tree per connected shell
/// for the closest point, the sign from the angle-weighted pseudo-normal there (Baerentzen
/// and Aanaes 2005), the minimum over shells, so that overlapping closed shells (a handle
/// sunk into a mug) act as their union. Immutable, thread-safe.
class MeshDistanceField {
 public:
  explicit MeshDistanceField(Mesh mesh);
  ~MeshDistanceField();
  MeshDistanceField(const MeshDistanceField&) = delete;
  MeshDistanceField& operator=(const MeshDistanceField&) = delete;

  const Mesh& mesh() const;
  const MeshStats& stats() const;
  /// Closest mesh point to x, over every shell, with the sign rule above.
  MeshClosestPoint closest(const Eigen::Vector3d& x) const;
  /// Signed distance and its gradient (x - c) / d, or the pseudo-normal on the surface. The
  /// exact distance is C1 outside the object except on its medial axis (only near concave
  /// edges, where the gradient turns by the small dihedral angle of a fine mesh).
  InsideOutside signedDistance(const Eigen::Vector3d& x) const;
  /// Unit normal of triangle t (counter-clockwise, outward).
  Eigen::Vector3d faceNormal(int t) const;
  /// Triangles across each edge (faceNeighbours of the mesh).
  const std::vector<Eigen::Vector3i>& neighbours() const;
  /// The far-field grid (MeshDistanceGrid) of this mesh for a spacing and a padding, made on
  /// first request and kept with the field, one per distinct pair: every thread and every
  /// solve on the object shares the vertices it has computed. Thread-safe.
  const MeshDistanceGrid& grid(double spacing, double padding) const;

  /// A quantity minimised over the mesh's triangles by minimumOverTriangles, e.g. the distance
  /// from a shape. Not shared between threads (it may keep the best witness).
  class TriangleSearch {
   public:
    virtual ~TriangleSearch() = default;
    /// A lower bound of exact(t) for every triangle t inside `box`.
    virtual double bound(const Eigen::AlignedBox3d& box) const = 0;
    /// The quantity for triangle t; may return any value >= best when it can tell early that
    /// t does not beat `best`.
    virtual double exact(int triangle, double best) = 0;
  };
  /// Branch and bound over the box trees: boxes nearest first (by `search.bound`), skipped
  /// once their bound reaches the best value so far; stops as soon as the best value is at or
  /// below `stop_at` (contact found, say). Returns the smallest exact() met, or `best` if
  /// none is smaller.
  double minimumOverTriangles(TriangleSearch& search, double best, double stop_at) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Closest point to p on triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c);

/// A contact region: the part of the mesh within `radius` of `center` (projected onto the
/// mesh), edge-connected to the projected point.
struct MeshRegion {
  std::string name;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0.0;
};

/// How a mesh object was made, as the problem file says it (for writing it back).
struct MeshObjectSpec {
  std::filesystem::path file;  ///< As resolved (absolute).
  std::string file_text;       ///< As written in the problem file.
  double scale = 1.0;          ///< File coordinates times this = hand length unit.
  std::vector<MeshRegion> regions;
};

/// Fit quality of one chart, measured when it is built.
struct ChartFit {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();     ///< Centre projected on the mesh.
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();  ///< Columns t1, t2, n (outward).
  int samples = 0;                ///< Mesh points the height field was fitted to.
  double max_deviation = 0.0;     ///< Largest |chart point - mesh| over a grid of the domain.
  double max_normal_angle = 0.0;  ///< Largest angle (rad) chart normal vs mesh pseudo-normal.
};

/// A mesh object. Patch i is region i: s(gamma) = o + gamma_1 t1 + gamma_2 t2 + h(gamma) n,
/// gamma in [-r, r]^2 (length units), h a degree-4 polynomial least-squares fit of the mesh
/// over the region's tangent plane, so s, n, ds and dn are exact derivatives of one smooth
/// surface. insideOutside is the mesh's exact signed distance (MeshDistanceField).
class MeshSurface final : public ParametricSurface {
 public:
  /// @throws std::invalid_argument naming the region if it misses the mesh, is not a height
  /// field over its tangent plane, or the fit deviates from the mesh by more than 2% of r.
  MeshSurface(std::shared_ptr<const MeshDistanceField> field, MeshObjectSpec spec);
  ~MeshSurface() override;

  std::string type() const override { return "mesh"; }
  std::vector<std::pair<std::string, std::vector<double>>> parameters() const override;
  bool planar() const override { return false; }
  int parameterCount() const override { return 2; }
  int patchCount() const override;
  std::string patchName(int patch) const override;
  ParameterBox domain(int patch) const override;
  SurfacePoint evaluate(int patch, const Eigen::Vector2d& gamma) const override;
  InsideOutside insideOutside(const Eigen::Vector3d& x) const override;
  double boundingRadius() const override;
  /// The mesh itself (resolution is ignored).
  TriangleMesh tessellate(int resolution) const override;

  const std::shared_ptr<const MeshDistanceField>& field() const { return field_; }
  const MeshObjectSpec& spec() const { return spec_; }
  const ChartFit& chartFit(int patch) const;

 private:
  struct Chart;
  std::shared_ptr<const MeshDistanceField> field_;
  MeshObjectSpec spec_;
  std::vector<Chart> charts_;
  double bounding_radius_ = 0.0;
};

/// Loads `spec.file` scaled by spec.scale and builds the object.
/// @throws MeshError (file problems) or std::invalid_argument (regions).
std::shared_ptr<const MeshSurface> loadMeshSurface(const MeshObjectSpec& spec);

/// How far a contact point is from the mesh and how its normal agrees with the mesh's.
struct MeshContactCheck {
  double distance = 0.0;      ///< |point - closest mesh point|
  double normal_angle = 0.0;  ///< rad, between `normal` and the mesh pseudo-normal there
  bool ok = false;            ///< distance <= tolerance and normal_angle <= max_angle
};

/// Checks that a contact point lies on the mesh (within `tolerance`, length units) with a
/// normal within `max_angle` of the mesh's outward pseudo-normal at the closest point.
MeshContactCheck checkMeshContact(const MeshDistanceField& field, const Eigen::Vector3d& point,
                                  const Eigen::Vector3d& normal, double tolerance,
                                  double max_angle);

/// Clearance of a capsule (segment a-b, radius r) from an object: min over the segment of
/// insideOutside, minus r, found by sampling then golden-section refinement, with its
/// gradients with respect to a and b (envelope theorem: (1 - t*) g and t* g, g the gradient
/// at the minimiser). One smooth-enough row per phalanx for an in-loop constraint.
struct SegmentClearance {
  double value = 0.0;
  double t = 0.0;  ///< Minimiser along the segment, in [0, 1].
  Eigen::Vector3d d_a = Eigen::Vector3d::Zero(), d_b = Eigen::Vector3d::Zero();
};
SegmentClearance segmentClearance(const ParametricSurface& object, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, double radius, int samples = 16);

}  // namespace prehensile
