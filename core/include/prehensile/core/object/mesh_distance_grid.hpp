#pragma once
// A far-field shortcut for a mesh's signed distance inside the solver's loop: a regular grid
// of exact vertex values, used only where it proves the distance larger than what the caller
// tests against. See docs/objects.md ("Inside/outside").

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <atomic>
#include <cstddef>
#include <memory>

#include "prehensile/core/object/parametric_surface.hpp"

namespace prehensile {

class MeshDistanceField;

/// A regular grid over the mesh's bounding box grown by `padding`, whose vertex values are the
/// exact signed distance (MeshDistanceField::closest), each computed on first use and kept.
///
/// query(x, threshold) is the exact signed distance wherever it may be at or below `threshold`.
/// Elsewhere it is the grid's trilinear interpolation, which is then also above `threshold`:
/// the signed distance d is 1-Lipschitz, so with weights w_i and vertices v_i of x's cell,
/// d(x) >= sum w_i (d(v_i) - |x - v_i|) = interpolation - sum w_i |x - v_i|, and the
/// interpolation is used only when that bound exceeds the threshold. Beyond the grid,
/// d(x) >= the distance to the mesh's bounding box bounds it the same way. A constraint
/// "d(x) >= threshold" thus has the same value wherever it can be active or violated, and
/// the same sign everywhere.
///
/// Memory: one double per vertex, at most `max_vertices` (the spacing grows to fit). Queries
/// are thread-safe; values do not depend on the order of queries.
class MeshDistanceGrid {
 public:
  /// @param field Must outlive the grid.
  MeshDistanceGrid(const MeshDistanceField& field, double spacing, double padding,
                   std::size_t max_vertices = std::size_t{1} << 21);
  ~MeshDistanceGrid();
  MeshDistanceGrid(const MeshDistanceGrid&) = delete;
  MeshDistanceGrid& operator=(const MeshDistanceGrid&) = delete;

  /// Signed distance at x and its gradient: exact unless provably above `threshold` (above).
  InsideOutside query(const Eigen::Vector3d& x, double threshold) const;

  double spacing() const { return spacing_; }
  const Eigen::AlignedBox3d& bounds() const { return box_; }
  Eigen::Vector3i size() const { return n_; }
  /// Vertices whose value has been computed so far.
  std::size_t computedVertices() const;

 private:
  double vertexValue(int i, int j, int k) const;
  /// Trilinear interpolation at x (inside the box), its gradient, and sum w_i |x - v_i|.
  double interpolate(const Eigen::Vector3d& x, Eigen::Vector3d& gradient, double& spread) const;

  const MeshDistanceField& field_;
  Eigen::AlignedBox3d mesh_box_;  ///< The mesh's bounding box.
  Eigen::AlignedBox3d box_;       ///< The grid's: mesh_box_ grown by the padding.
  double spacing_ = 0.0;
  Eigen::Vector3i n_ = Eigen::Vector3i::Zero();    ///< Vertices per axis.
  std::unique_ptr<std::atomic<double>[]> values_;  ///< NaN until computed.
};

}  // namespace prehensile
