#include "prehensile/render/primitives.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace prehensile::render {

namespace {

constexpr double kPi = 3.14159265358979323846;

void addVertex(Mesh& mesh, const Eigen::Vector3d& p, const Eigen::Vector3d& n) {
  mesh.positions.push_back(p.cast<float>());
  mesh.normals.push_back(n.cast<float>());
}

void addTriangle(Mesh& mesh, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  mesh.indices.insert(mesh.indices.end(), {a, b, c});
}

// A flat disc at height z facing +z (up) or -z, as a fan.
void addDisc(Mesh& mesh, double radius, double z, bool up, int segments) {
  const Eigen::Vector3d n(0, 0, up ? 1.0 : -1.0);
  const auto centre = static_cast<std::uint32_t>(mesh.positions.size());
  addVertex(mesh, Eigen::Vector3d(0, 0, z), n);
  for (int i = 0; i <= segments; ++i) {
    const double t = 2.0 * kPi * i / segments;
    addVertex(mesh, Eigen::Vector3d(radius * std::cos(t), radius * std::sin(t), z), n);
  }
  for (int i = 0; i < segments; ++i) {
    const std::uint32_t a = centre + 1 + i, b = centre + 2 + i;
    if (up) {
      addTriangle(mesh, centre, a, b);
    } else {
      addTriangle(mesh, centre, b, a);
    }
  }
}

// A grid of (rows + 1) x (columns + 1) vertices from a surface function, stitched into quads.
template <typename F>
void addGrid(Mesh& mesh, int rows, int columns, F&& point_and_normal) {
  const auto base = static_cast<std::uint32_t>(mesh.positions.size());
  for (int i = 0; i <= rows; ++i) {
    for (int j = 0; j <= columns; ++j) {
      Eigen::Vector3d p, n;
      point_and_normal(i, j, p, n);
      addVertex(mesh, p, n);
    }
  }
  const auto stride = static_cast<std::uint32_t>(columns + 1);
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < columns; ++j) {
      const std::uint32_t a = base + i * stride + j, b = a + 1, c = a + stride, d = c + 1;
      addTriangle(mesh, a, b, d);
      addTriangle(mesh, a, d, c);
    }
  }
}

}  // namespace

Mesh makeBox(const Eigen::Vector3d& size) {
  Mesh mesh;
  const Eigen::Vector3d h = 0.5 * size;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign = -1; sign <= 1; sign += 2) {
      Eigen::Vector3d n = Eigen::Vector3d::Zero();
      n[axis] = sign;
      // Two in-face directions with u x v = n, so the quad winds counter-clockwise outside.
      Eigen::Vector3d u = Eigen::Vector3d::Zero(), v;
      u[(axis + 1) % 3] = 1.0;
      v = n.cross(u);
      const auto base = static_cast<std::uint32_t>(mesh.positions.size());
      const double su = h[(axis + 1) % 3], sv = h[(axis + 2) % 3];
      for (int k = 0; k < 4; ++k) {
        const double a = (k == 1 || k == 2) ? 1.0 : -1.0, b = (k >= 2) ? 1.0 : -1.0;
        addVertex(mesh, (n.array() * h.array()).matrix() + a * su * u + b * sv * v, n);
      }
      addTriangle(mesh, base, base + 1, base + 2);
      addTriangle(mesh, base, base + 2, base + 3);
    }
  }
  return mesh;
}

Mesh makeCylinder(double radius, double length, int segments) {
  Mesh mesh;
  const double h = 0.5 * length;
  addGrid(mesh, 1, segments, [&](int i, int j, Eigen::Vector3d& p, Eigen::Vector3d& n) {
    const double t = 2.0 * kPi * j / segments;
    n = Eigen::Vector3d(std::cos(t), std::sin(t), 0.0);
    p = radius * n + Eigen::Vector3d(0, 0, i == 0 ? -h : h);
  });
  addDisc(mesh, radius, h, true, segments);
  addDisc(mesh, radius, -h, false, segments);
  return mesh;
}

Mesh makeSphere(double radius, int segments) {
  Mesh mesh;
  const int rings = std::max(2, segments / 2);
  addGrid(mesh, rings, segments, [&](int i, int j, Eigen::Vector3d& p, Eigen::Vector3d& n) {
    const double polar = kPi * i / rings, t = 2.0 * kPi * j / segments;
    n = Eigen::Vector3d(std::sin(polar) * std::cos(t), std::sin(polar) * std::sin(t),
                        -std::cos(polar));
    p = radius * n;
  });
  return mesh;
}

Mesh makeCapsule(double radius, double length, int segments) {
  Mesh mesh;
  // One grid from the bottom pole to the top pole; the equator ring is doubled and the two
  // copies moved apart by the cylinder length, so normals stay smooth everywhere.
  const int half_rings = std::max(2, segments / 4);
  const int rows = 2 * half_rings + 1;
  addGrid(mesh, rows, segments, [&](int i, int j, Eigen::Vector3d& p, Eigen::Vector3d& n) {
    const bool top = i > half_rings;
    const int ring = top ? i - 1 : i;
    const double polar = kPi * ring / (2 * half_rings), t = 2.0 * kPi * j / segments;
    n = Eigen::Vector3d(std::sin(polar) * std::cos(t), std::sin(polar) * std::sin(t),
                        -std::cos(polar));
    p = radius * n + Eigen::Vector3d(0, 0, top ? 0.5 * length : -0.5 * length);
  });
  return mesh;
}

Mesh makeCone(double radius, double height, int segments) {
  Mesh mesh;
  const double slant = std::hypot(radius, height);
  // Side normals tilt up by the half-angle; the apex is repeated per segment so each keeps
  // its own normal.
  addGrid(mesh, 1, segments, [&](int i, int j, Eigen::Vector3d& p, Eigen::Vector3d& n) {
    const double t = 2.0 * kPi * (j + (i == 1 ? 0.5 : 0.0)) / segments;
    n = Eigen::Vector3d(height * std::cos(t), height * std::sin(t), radius) / slant;
    p = i == 0 ? Eigen::Vector3d(radius * std::cos(t), radius * std::sin(t), 0.0)
               : Eigen::Vector3d(0, 0, height);
  });
  addDisc(mesh, radius, 0.0, false, segments);
  return mesh;
}

Mesh toMesh(const TriangleMesh& in) {
  Mesh mesh;
  mesh.positions.reserve(in.vertices.size());
  for (const auto& v : in.vertices) mesh.positions.push_back(v.cast<float>());
  mesh.indices.reserve(3 * in.triangles.size());
  for (const auto& t : in.triangles) {
    mesh.indices.insert(mesh.indices.end(),
                        {static_cast<std::uint32_t>(t[0]), static_cast<std::uint32_t>(t[1]),
                         static_cast<std::uint32_t>(t[2])});
  }
  if (in.normals.size() == in.vertices.size()) {
    for (const auto& n : in.normals) mesh.normals.push_back(n.normalized().cast<float>());
    return mesh;
  }
  // Area-weighted: the unnormalised cross product is twice the triangle's area.
  std::vector<Eigen::Vector3d> sum(in.vertices.size(), Eigen::Vector3d::Zero());
  for (const auto& t : in.triangles) {
    const Eigen::Vector3d n =
        (in.vertices[t[1]] - in.vertices[t[0]]).cross(in.vertices[t[2]] - in.vertices[t[0]]);
    for (int k = 0; k < 3; ++k) sum[t[k]] += n;
  }
  for (const auto& n : sum) {
    mesh.normals.push_back(n.norm() > 0 ? Eigen::Vector3f(n.normalized().cast<float>())
                                        : Eigen::Vector3f::UnitZ());
  }
  return mesh;
}

Mesh coarseMesh(const Mesh& mesh, std::size_t target_triangles) {
  if (mesh.positions.empty() || mesh.normals.size() != mesh.positions.size()) return mesh;
  Eigen::Vector3f lo = mesh.positions.front(), hi = lo;
  for (const auto& p : mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  // A closed surface has about twice as many faces as vertices, and crosses about 4 g^2 of
  // the g^3 cells.
  const int g = std::max(4, static_cast<int>(std::sqrt(target_triangles / 8.0)));
  const Eigen::Vector3f cell = ((hi - lo) / static_cast<float>(g)).cwiseMax(1e-20f);
  std::vector<std::int64_t> keys(mesh.positions.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const Eigen::Vector3f q = (mesh.positions[i] - lo).cwiseQuotient(cell);
    const auto c = [&](float v) { return std::clamp<std::int64_t>(std::int64_t(v), 0, g - 1); };
    keys[i] = (c(q.x()) * g + c(q.y())) * g + c(q.z());
  }
  std::vector<std::int64_t> sorted = keys;
  std::sort(sorted.begin(), sorted.end());
  sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
  Mesh out;
  out.positions.assign(sorted.size(), Eigen::Vector3f::Zero());
  out.normals.assign(sorted.size(), Eigen::Vector3f::Zero());
  std::vector<int> count(sorted.size(), 0);
  std::vector<std::uint32_t> cluster(keys.size());
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const auto k = static_cast<std::uint32_t>(
        std::lower_bound(sorted.begin(), sorted.end(), keys[i]) - sorted.begin());
    cluster[i] = k;
    out.positions[k] += mesh.positions[i];
    out.normals[k] += mesh.normals[i];
    ++count[k];
  }
  for (std::size_t k = 0; k < sorted.size(); ++k) {
    out.positions[k] /= static_cast<float>(count[k]);
    const float n = out.normals[k].norm();
    out.normals[k] = n > 0.0f ? Eigen::Vector3f(out.normals[k] / n) : Eigen::Vector3f::UnitZ();
  }
  for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
    const std::uint32_t a = cluster[mesh.indices[t]], b = cluster[mesh.indices[t + 1]],
                        c = cluster[mesh.indices[t + 2]];
    if (a != b && b != c && a != c) out.indices.insert(out.indices.end(), {a, b, c});
  }
  return out;
}

}  // namespace prehensile::render
