#include "prehensile/render/raycast.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace prehensile::render {

namespace {

// Moller-Trumbore: the distance and barycentric weights where the ray crosses triangle
// (a, b, c), either side, with 0 < t < t_max.
std::optional<TriangleHit> rayTriangle(const Ray& ray, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                       double t_max) {
  const Eigen::Vector3d& d = ray.direction;
  const Eigen::Vector3d e1 = b - a;
  const Eigen::Vector3d e2 = c - a;
  const Eigen::Vector3d p = d.cross(e2);
  const double det = e1.dot(p);
  const double scale = e1.squaredNorm() * e2.squaredNorm();
  if (!(det * det > 1e-24 * scale)) return std::nullopt;  // parallel or degenerate
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = ray.origin - a;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return std::nullopt;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return std::nullopt;
  const double t = e2.dot(q) * inv;
  if (t <= 0.0 || t >= t_max) return std::nullopt;
  return TriangleHit{t, -1, Eigen::Vector2d(u, v)};
}

// Where the ray enters and leaves the box, clipped to [0, t_max]; false when it misses.
bool rayBox(const Ray& ray, const Eigen::Vector3d& inverse, const Eigen::Vector3d& lower,
            const Eigen::Vector3d& upper, double t_max) {
  double t0 = 0.0, t1 = t_max;
  for (int k = 0; k < 3; ++k) {
    double near = (lower[k] - ray.origin[k]) * inverse[k];
    double far = (upper[k] - ray.origin[k]) * inverse[k];
    if (near > far) std::swap(near, far);
    // NaN (0 * inf, a ray in the box's plane) keeps the interval as it is.
    if (near > t0) t0 = near;
    if (far < t1) t1 = far;
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

Ray pixelRay(const Camera& camera, int width, int height, const Eigen::Vector2d& pixel) {
  const double aspect = static_cast<double>(std::max(1, width)) / std::max(1, height);
  const double f = 1.0 / std::tan(0.5 * camera.fov_y_deg * std::numbers::pi / 180.0);
  const double x_ndc = 2.0 * pixel.x() / std::max(1, width) - 1.0;
  const double y_ndc = 1.0 - 2.0 * pixel.y() / std::max(1, height);
  const Eigen::Vector3d d_C((x_ndc - camera.lens_shift.x()) * aspect / f,
                            (y_ndc - camera.lens_shift.y()) / f, -1.0);
  const Eigen::Matrix3d R = viewMatrix(camera).topLeftCorner<3, 3>();
  Ray ray;
  ray.origin = camera.eye;
  ray.direction = (R.transpose() * d_C).normalized();
  return ray;
}

std::optional<TriangleHit> intersectTriangles(const Ray& ray,
                                              const std::vector<Eigen::Vector3d>& vertices,
                                              const std::vector<Eigen::Vector3i>& triangles) {
  std::optional<TriangleHit> best;
  double t_max = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Eigen::Vector3i& tri = triangles[i];
    auto hit = rayTriangle(ray, vertices[static_cast<std::size_t>(tri[0])],
                           vertices[static_cast<std::size_t>(tri[1])],
                           vertices[static_cast<std::size_t>(tri[2])], t_max);
    if (!hit) continue;
    hit->triangle = static_cast<int>(i);
    t_max = hit->t;
    best = hit;
  }
  return best;
}

TriangleTree::TriangleTree(std::vector<Eigen::Vector3d> vertices,
                           std::vector<Eigen::Vector3i> triangles)
    : vertices_(std::move(vertices)), triangles_(std::move(triangles)) {
  if (triangles_.empty()) return;
  BuildData data;
  data.items.resize(triangles_.size());
  data.boxes.resize(triangles_.size());
  for (std::size_t i = 0; i < triangles_.size(); ++i) {
    const Eigen::Vector3i& t = triangles_[i];
    Bounds& box = data.boxes[i];
    for (int k = 0; k < 3; ++k) box.extend(vertices_[static_cast<std::size_t>(t[k])]);
    data.items[i] = {box.center(), static_cast<int>(i)};
  }
  nodes_.reserve(triangles_.size());
  build(0, static_cast<int>(triangles_.size()), data);
  order_.resize(triangles_.size());
  for (std::size_t i = 0; i < triangles_.size(); ++i) order_[i] = data.items[i].triangle;
}

int TriangleTree::build(int first, int count, BuildData& data) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.push_back(Node{});
  constexpr int kLeafSize = 4;
  const auto items = data.items.begin() + first;
  Bounds box;
  if (count <= kLeafSize) {
    for (int i = 0; i < count; ++i) {
      box.extend(data.boxes[static_cast<std::size_t>(items[i].triangle)]);
    }
    Node& leaf = nodes_[static_cast<std::size_t>(index)];
    leaf.lower = box.lower;
    leaf.upper = box.upper;
    leaf.first = first;
    leaf.count = count;
    return index;
  }
  // Split at the median centre along the longest side of the centres' box (the items carry
  // their centres, so the partition reads them in place); the node's box is its children's.
  Bounds centre_box;
  for (int i = 0; i < count; ++i) centre_box.extend(items[i].centre);
  int axis = 0;
  (centre_box.upper - centre_box.lower).maxCoeff(&axis);
  const int half = count / 2;
  std::nth_element(
      items, items + half, items + count,
      [axis](const BuildItem& a, const BuildItem& b) { return a.centre[axis] < b.centre[axis]; });
  const int left = build(first, half, data);
  const int right = build(first + half, count - half, data);
  for (int child : {left, right}) {
    box.extend(nodes_[static_cast<std::size_t>(child)].lower);
    box.extend(nodes_[static_cast<std::size_t>(child)].upper);
  }
  Node& node = nodes_[static_cast<std::size_t>(index)];
  node.lower = box.lower;
  node.upper = box.upper;
  node.right = right;
  return index;
}

TriangleTree TriangleTree::fromInstances(const Scene& scene, const std::vector<int>& instances) {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;
  for (int i : instances) {
    if (i < 0 || i >= static_cast<int>(scene.instances.size())) continue;
    const MeshInstance& instance = scene.instances[static_cast<std::size_t>(i)];
    if (instance.mesh < 0 || instance.mesh >= static_cast<int>(scene.meshes.size())) continue;
    const Mesh& mesh = scene.meshes[static_cast<std::size_t>(instance.mesh)];
    const int offset = static_cast<int>(vertices.size());
    for (const Eigen::Vector3f& p : mesh.positions) {
      vertices.push_back(instance.X_WM * p.cast<double>());
    }
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
      triangles.emplace_back(offset + static_cast<int>(mesh.indices[t]),
                             offset + static_cast<int>(mesh.indices[t + 1]),
                             offset + static_cast<int>(mesh.indices[t + 2]));
    }
  }
  return TriangleTree(std::move(vertices), std::move(triangles));
}

std::optional<TriangleHit> TriangleTree::firstHit(const Ray& ray, double t_max) const {
  return search(ray, t_max, false);
}

bool TriangleTree::anyHit(const Ray& ray, double t_max) const {
  return search(ray, t_max, true).has_value();
}

std::optional<TriangleHit> TriangleTree::search(const Ray& ray, double t_max, bool any) const {
  std::optional<TriangleHit> best;
  if (nodes_.empty()) return best;
  const Eigen::Vector3d inverse = ray.direction.cwiseInverse();
  std::vector<int> stack = {0};
  while (!stack.empty()) {
    const Node& node = nodes_[static_cast<std::size_t>(stack.back())];
    const int node_index = stack.back();
    stack.pop_back();
    if (!rayBox(ray, inverse, node.lower, node.upper, t_max)) continue;
    if (node.right < 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const int triangle = order_[static_cast<std::size_t>(i)];
        const Eigen::Vector3i& t = triangles_[static_cast<std::size_t>(triangle)];
        auto hit = rayTriangle(ray, vertices_[static_cast<std::size_t>(t[0])],
                               vertices_[static_cast<std::size_t>(t[1])],
                               vertices_[static_cast<std::size_t>(t[2])], t_max);
        if (!hit) continue;
        hit->triangle = triangle;
        t_max = hit->t;
        best = hit;
        if (any) return best;
      }
    } else {
      stack.push_back(node.right);
      stack.push_back(node_index + 1);
    }
  }
  return best;
}

}  // namespace prehensile::render
