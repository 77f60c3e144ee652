// Far-field grid of exact signed distances, filled on first use (see the header).

#include "prehensile/core/object/mesh_distance_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "prehensile/core/object/mesh_surface.hpp"

namespace prehensile {

MeshDistanceGrid::MeshDistanceGrid(const MeshDistanceField& field, double spacing, double padding,
                                   std::size_t max_vertices)
    : field_(field) {
  if (!(spacing > 0.0) || !(padding >= 0.0))
    throw std::invalid_argument("MeshDistanceGrid: spacing must be positive, padding >= 0");
  mesh_box_ = field.stats().bounds;
  box_ = mesh_box_;
  box_.min().array() -= padding;
  box_.max().array() += padding;
  const Eigen::Vector3d extent = box_.diagonal();
  auto count = [&](double h) {
    return Eigen::Vector3i(static_cast<int>(std::ceil(extent.x() / h)) + 1,
                           static_cast<int>(std::ceil(extent.y() / h)) + 1,
                           static_cast<int>(std::ceil(extent.z() / h)) + 1);
  };
  auto total = [](const Eigen::Vector3i& n) {
    return static_cast<double>(n.x()) * static_cast<double>(n.y()) * static_cast<double>(n.z());
  };
  // Coarsen until the grid fits its memory bound.
  max_vertices = std::max<std::size_t>(max_vertices, 8);
  while (total(count(spacing)) > static_cast<double>(max_vertices)) spacing *= 1.1;
  spacing_ = spacing;
  n_ = count(spacing_);
  box_.max() = box_.min() + spacing_ * (n_ - Eigen::Vector3i::Ones()).cast<double>();
  const auto size = static_cast<std::size_t>(total(n_));
  values_ = std::make_unique<std::atomic<double>[]>(size);
  for (std::size_t i = 0; i < size; ++i)
    values_[i].store(std::numeric_limits<double>::quiet_NaN(), std::memory_order_relaxed);
}

MeshDistanceGrid::~MeshDistanceGrid() = default;

std::size_t MeshDistanceGrid::computedVertices() const {
  const auto size = static_cast<std::size_t>(n_.x()) * static_cast<std::size_t>(n_.y()) *
                    static_cast<std::size_t>(n_.z());
  std::size_t done = 0;
  for (std::size_t i = 0; i < size; ++i)
    done += !std::isnan(values_[i].load(std::memory_order_relaxed));
  return done;
}

double MeshDistanceGrid::vertexValue(int i, int j, int k) const {
  const std::size_t index = (static_cast<std::size_t>(k) * static_cast<std::size_t>(n_.y()) +
                             static_cast<std::size_t>(j)) *
                                static_cast<std::size_t>(n_.x()) +
                            static_cast<std::size_t>(i);
  std::atomic<double>& slot = values_[index];
  double v = slot.load(std::memory_order_relaxed);
  if (std::isnan(v)) {
    // Two threads may both compute it: the same value either way.
    v = field_.closest(box_.min() + spacing_ * Eigen::Vector3d(i, j, k)).distance;
    slot.store(v, std::memory_order_relaxed);
  }
  return v;
}

double MeshDistanceGrid::interpolate(const Eigen::Vector3d& x, Eigen::Vector3d& gradient,
                                     double& spread) const {
  const Eigen::Vector3d u = (x - box_.min()) / spacing_;
  int c[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    c[a] = std::clamp(static_cast<int>(std::floor(u[a])), 0, n_[a] - 2);
    f[a] = std::clamp(u[a] - c[a], 0.0, 1.0);
  }
  double value = 0.0;
  gradient.setZero();
  spread = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const int b[3] = {corner & 1, (corner >> 1) & 1, (corner >> 2) & 1};
    double w = 1.0;
    double dw[3] = {1.0, 1.0, 1.0};  // derivative of w along each axis (in cell units)
    for (int a = 0; a < 3; ++a) {
      const double wa = b[a] ? f[a] : 1.0 - f[a];
      const double da = b[a] ? 1.0 : -1.0;
      w *= wa;
      for (int e = 0; e < 3; ++e) dw[e] *= e == a ? da : wa;
    }
    const double g = vertexValue(c[0] + b[0], c[1] + b[1], c[2] + b[2]);
    value += w * g;
    for (int e = 0; e < 3; ++e) gradient[e] += dw[e] * g / spacing_;
    const Eigen::Vector3d v =
        box_.min() + spacing_ * Eigen::Vector3d(c[0] + b[0], c[1] + b[1], c[2] + b[2]);
    spread += w * (x - v).norm();
  }
  return value;
}

InsideOutside MeshDistanceGrid::query(const Eigen::Vector3d& x, double threshold) const {
  if (box_.contains(x)) {
    InsideOutside io;
    double spread = 0.0;
    io.value = interpolate(x, io.gradient, spread);
    if (io.value - spread > threshold) return io;
    return field_.signedDistance(x);
  }
  // Beyond the grid: the mesh lies in its bounding box, so d(x) >= the distance to that box.
  const Eigen::Vector3d q = x.cwiseMax(mesh_box_.min()).cwiseMin(mesh_box_.max());
  const double lower = (x - q).norm();
  if (!(lower > threshold)) return field_.signedDistance(x);
  // Continued from the grid's face: interpolation at the nearest grid point plus the way out,
  // differentiated along the clamped axes as the way out.
  const Eigen::Vector3d p = x.cwiseMax(box_.min()).cwiseMin(box_.max());
  InsideOutside io;
  double spread = 0.0;
  io.value = interpolate(p, io.gradient, spread);
  const Eigen::Vector3d out = x - p;
  const double len = out.norm();
  io.value += len;
  for (int a = 0; a < 3; ++a)
    if (out[a] != 0.0) io.gradient[a] = out[a] / len;
  if (io.value <= lower) {
    // Keep the value above the threshold, as promised.
    io.value = lower;
    io.gradient = (x - q) / lower;
  }
  return io;
}

}  // namespace prehensile
