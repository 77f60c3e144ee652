#include "prehensile/render/scene.hpp"

#include <stdexcept>

namespace prehensile::render {

InterleavedVertices interleavedVertices(const Mesh& mesh) {
  InterleavedVertices v;
  if (mesh.positions.empty() || mesh.normals.size() != mesh.positions.size()) return v;
  v.data.reserve(6 * mesh.positions.size());
  Eigen::Vector3f lo = mesh.positions.front(), hi = lo;
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    const auto& p = mesh.positions[i];
    const auto& n = mesh.normals[i];
    v.data.insert(v.data.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z()});
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  v.centre = 0.5f * (lo + hi);
  return v;
}

int Scene::addMesh(Mesh mesh) {
  meshes.push_back(std::move(mesh));
  return static_cast<int>(meshes.size()) - 1;
}

namespace {

template <typename F>
void forEachPoint(const Scene& scene, bool framing_only, F&& visit) {
  for (const auto& instance : scene.instances) {
    if (instance.mesh < 0 || instance.mesh >= static_cast<int>(scene.meshes.size())) continue;
    for (const auto& p : scene.meshes[instance.mesh].positions) {
      visit(instance.X_WM * p.cast<double>());
    }
  }
  for (const auto& arrow : scene.arrows) {
    visit(arrow.from);
    visit(arrow.to);
  }
  for (const auto& point : scene.points) {
    visit(point.position - Eigen::Vector3d::Constant(point.radius));
    visit(point.position + Eigen::Vector3d::Constant(point.radius));
  }
  for (const auto& lines : scene.lines) {
    if (framing_only && !lines.affects_framing) continue;
    for (const auto& p : lines.points) visit(p);
  }
}

}  // namespace

std::vector<Eigen::Vector3d> framingPoints(const Scene& scene) {
  std::vector<Eigen::Vector3d> points;
  forEachPoint(scene, true, [&](const Eigen::Vector3d& p) { points.push_back(p); });
  return points;
}

Bounds sceneBounds(const Scene& scene) {
  Bounds bounds;
  forEachPoint(scene, false, [&](const Eigen::Vector3d& p) { bounds.extend(p); });
  return bounds;
}

Camera sceneCamera(const Scene& scene, int width, int height) {
  const double aspect = static_cast<double>(width) / height;
  const Bounds bounds = sceneBounds(scene);
  if (scene.camera.pose) return resolveCamera(scene.camera, {}, bounds, aspect);
  const std::vector<Eigen::Vector3d> points = framingPoints(scene);
  const Camera full = resolveCamera(scene.camera, points, bounds, aspect);
  const PixelBox legend = legendBox(scene, width, height);
  if (legend.width == 0 || points.empty()) return full;

  // Does the whole-picture framing put any of the subject under the legend?
  const int gap = legend.height / 12 + 2;
  const int right = legend.x + legend.width + gap, bottom = legend.y + legend.height + gap;
  bool covered = false;
  for (const auto& p : points) {
    const auto px = projectToPixel(full, width, height, p);
    if (px && px->x() < right && px->y() < bottom) {
      covered = true;
      break;
    }
  }
  if (!covered) return full;
  // Otherwise frame beside or below the legend; the closer camera shows the subject larger.
  const PictureRegion beside{-1.0 + 2.0 * right / width, -1.0, 1.0, 1.0};
  const PictureRegion below{-1.0, -1.0, 1.0, 1.0 - 2.0 * bottom / height};
  const bool can_beside = right < width - width / 4, can_below = bottom < height - height / 4;
  if (!can_beside && !can_below) return full;
  const Camera a = can_beside ? resolveCamera(scene.camera, points, bounds, aspect, beside) : full;
  const Camera b = can_below ? resolveCamera(scene.camera, points, bounds, aspect, below) : full;
  if (!can_beside) return b;
  if (!can_below) return a;
  return (a.eye - a.target).norm() <= (b.eye - b.target).norm() ? a : b;
}

}  // namespace prehensile::render
