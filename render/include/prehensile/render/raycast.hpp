#pragma once
// Rays against triangles, for picking in a view and for visibility tests on a scene: the ray
// through a pixel of a camera, the first triangle a ray meets (brute force for a single ray,
// or through a bounding volume hierarchy for many rays on the same triangles). No GL.

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "prehensile/render/camera.hpp"
#include "prehensile/render/scene.hpp"

namespace prehensile::render {

struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  ///< Unit.
};

/// The ray from the camera's eye through pixel (x, y) of a width x height picture (x right,
/// y down from the top-left corner, pixel centres at +0.5), the inverse of projectToPixel()
/// for the same camera (lens shift included).
Ray pixelRay(const Camera& camera, int width, int height, const Eigen::Vector2d& pixel);

struct TriangleHit {
  double t = 0.0;  ///< Distance along the ray.
  int triangle = -1;
  Eigen::Vector2d barycentric = Eigen::Vector2d::Zero();  ///< Weights of vertices 1 and 2.
};

/// The nearest triangle the ray crosses in front of its origin (both sides count), or nullopt.
/// Brute force: about a millisecond for 100k triangles.
std::optional<TriangleHit> intersectTriangles(const Ray& ray,
                                              const std::vector<Eigen::Vector3d>& vertices,
                                              const std::vector<Eigen::Vector3i>& triangles);

/// Triangles in a bounding volume hierarchy, for many rays against the same triangles.
class TriangleTree {
 public:
  TriangleTree() = default;
  /// @pre every index of `triangles` is a valid index of `vertices`.
  TriangleTree(std::vector<Eigen::Vector3d> vertices, std::vector<Eigen::Vector3i> triangles);
  /// The triangles of the given instances of `scene` (indices into scene.instances; invalid
  /// ones are skipped), placed in the world by their transforms.
  static TriangleTree fromInstances(const Scene& scene, const std::vector<int>& instances);

  /// The nearest triangle the ray crosses with 0 < t < t_max, or nullopt. Its `triangle` is
  /// an index into the triangles given (for fromInstances(): in instance order).
  std::optional<TriangleHit> firstHit(const Ray& ray,
                                      double t_max = std::numeric_limits<double>::infinity()) const;

  /// Whether the ray crosses any triangle with 0 < t < t_max (stops at the first found).
  bool anyHit(const Ray& ray, double t_max = std::numeric_limits<double>::infinity()) const;

  std::size_t triangleCount() const { return triangles_.size(); }

 private:
  struct Node {
    Eigen::Vector3d lower = Eigen::Vector3d::Zero(), upper = Eigen::Vector3d::Zero();
    int first = 0, count = 0;  ///< Leaves: triangles order_[first, first + count).
    int right = -1;            ///< Inner nodes: the left child is the next node.
  };
  struct BuildItem {
    Eigen::Vector3d centre;  ///< Of the triangle's box.
    int triangle = -1;
  };
  struct BuildData {
    std::vector<BuildItem> items;  ///< Reordered into the leaves' order.
    std::vector<Bounds> boxes;     ///< By triangle.
  };
  int build(int first, int count, BuildData& data);
  std::optional<TriangleHit> search(const Ray& ray, double t_max, bool any) const;

  std::vector<Eigen::Vector3d> vertices_;
  std::vector<Eigen::Vector3i> triangles_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

}  // namespace prehensile::render
