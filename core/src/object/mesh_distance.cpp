// Exact signed distance to a triangle mesh: box trees per shell, closest point on triangles
// (Ericson, Real-Time Collision Detection, 5.1.5), sign from angle-weighted pseudo-normals.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <mutex>
#include <numeric>
#include <utility>

#include "prehensile/core/object/mesh_distance_grid.hpp"
#include "prehensile/core/object/mesh_surface.hpp"

namespace prehensile {
namespace {

constexpr int kLeafSize = 4;

struct Node {
  Eigen::AlignedBox3d box;
  int first = 0;  ///< Leaf: first index into the shell's triangle list; inner: left child.
  int count = 0;  ///< Leaf: number of triangles; 0 for inner nodes (right child = first + 1).
};

/// Feature of a triangle a closest point lies on.
enum class Feature { kFace, kVertexA, kVertexB, kVertexC, kEdgeAB, kEdgeBC, kEdgeCA };

/// Closest point to p on triangle abc and the feature it is on.
Eigen::Vector3d closestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                  Feature& feature) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) {
    feature = Feature::kVertexA;
    return a;
  }
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) {
    feature = Feature::kVertexB;
    return b;
  }
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    feature = Feature::kEdgeAB;
    return a + (d1 / (d1 - d3)) * ab;
  }
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) {
    feature = Feature::kVertexC;
    return c;
  }
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    feature = Feature::kEdgeCA;
    return a + (d2 / (d2 - d6)) * ac;
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    feature = Feature::kEdgeBC;
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  }
  feature = Feature::kFace;
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

double boxSquaredDistance(const Eigen::AlignedBox3d& box, const Eigen::Vector3d& p) {
  return (box.min() - p).cwiseMax(p - box.max()).cwiseMax(0.0).squaredNorm();
}

}  // namespace

struct MeshDistanceField::Impl {
  Mesh mesh;
  MeshStats stats;
  std::vector<Eigen::Vector3i> neighbours;
  std::vector<Eigen::Vector3d> face_normals;
  std::vector<Eigen::Vector3d> vertex_normals;  ///< Angle-weighted pseudo-normals.
  struct Shell {
    std::vector<int> triangles;
    std::vector<Node> nodes;
  };
  std::vector<Shell> shells;
  struct Grid {
    double spacing, padding;
    std::unique_ptr<MeshDistanceGrid> grid;
  };
  mutable std::mutex grids_mutex;
  mutable std::vector<Grid> grids;

  /// Builds the subtree of triangles [first, first + count) at node `slot`; children are
  /// appended as a consecutive pair so one index names both.
  void buildInto(Shell& s, int slot, int first, int count) {
    Eigen::AlignedBox3d box, centroids;
    for (int i = first; i < first + count; ++i) {
      const Eigen::Vector3i& t =
          mesh.triangles[static_cast<std::size_t>(s.triangles[static_cast<std::size_t>(i)])];
      Eigen::Vector3d c = Eigen::Vector3d::Zero();
      for (int k = 0; k < 3; ++k) {
        box.extend(mesh.vertices[static_cast<std::size_t>(t[k])]);
        c += mesh.vertices[static_cast<std::size_t>(t[k])];
      }
      centroids.extend(c / 3.0);
    }
    s.nodes[static_cast<std::size_t>(slot)].box = box;
    if (count <= kLeafSize) {
      s.nodes[static_cast<std::size_t>(slot)].first = first;
      s.nodes[static_cast<std::size_t>(slot)].count = count;
      return;
    }
    int axis = 0;
    centroids.diagonal().maxCoeff(&axis);
    const int half = count / 2;
    auto begin = s.triangles.begin() + first;
    auto centroid = [&](int t) {
      const Eigen::Vector3i& v = mesh.triangles[static_cast<std::size_t>(t)];
      return mesh.vertices[static_cast<std::size_t>(v[0])][axis] +
             mesh.vertices[static_cast<std::size_t>(v[1])][axis] +
             mesh.vertices[static_cast<std::size_t>(v[2])][axis];
    };
    std::nth_element(begin, begin + half, begin + count,
                     [&](int a, int b) { return centroid(a) < centroid(b); });
    const int left = static_cast<int>(s.nodes.size());
    s.nodes.resize(s.nodes.size() + 2);
    s.nodes[static_cast<std::size_t>(slot)].first = left;
    s.nodes[static_cast<std::size_t>(slot)].count = 0;
    buildInto(s, left, first, half);
    buildInto(s, left + 1, first + half, count - half);
  }

  /// Closest point of one shell, if closer than sqrt(best_sq).
  void query(const Shell& s, const Eigen::Vector3d& p, double& best_sq, int& best_t,
             Feature& best_f, Eigen::Vector3d& best_p) const {
    int stack[128];
    int top = 0;
    stack[top++] = 0;
    while (top > 0) {
      const Node& n = s.nodes[static_cast<std::size_t>(stack[--top])];
      if (boxSquaredDistance(n.box, p) >= best_sq) continue;
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count; ++i) {
          const int t = s.triangles[static_cast<std::size_t>(i)];
          const Eigen::Vector3i& v = mesh.triangles[static_cast<std::size_t>(t)];
          Feature f;
          const Eigen::Vector3d c =
              closestOnTriangle(p, mesh.vertices[static_cast<std::size_t>(v[0])],
                                mesh.vertices[static_cast<std::size_t>(v[1])],
                                mesh.vertices[static_cast<std::size_t>(v[2])], f);
          const double d = (p - c).squaredNorm();
          if (d < best_sq) {
            best_sq = d;
            best_t = t;
            best_f = f;
            best_p = c;
          }
        }
        continue;
      }
      // Nearer child last, so it is popped first.
      const int l = n.first, r = n.first + 1;
      const double dl = boxSquaredDistance(s.nodes[static_cast<std::size_t>(l)].box, p);
      const double dr = boxSquaredDistance(s.nodes[static_cast<std::size_t>(r)].box, p);
      if (top + 2 > 128) continue;  // depth is ~log2(n / 4); never reached
      if (dl < dr) {
        stack[top++] = r;
        stack[top++] = l;
      } else {
        stack[top++] = l;
        stack[top++] = r;
      }
    }
  }

  Eigen::Vector3d pseudoNormal(int t, Feature f) const {
    const Eigen::Vector3i& v = mesh.triangles[static_cast<std::size_t>(t)];
    auto edge = [&](int k) {
      const int g = neighbours[static_cast<std::size_t>(t)][k];
      if (g < 0) return face_normals[static_cast<std::size_t>(t)];
      return Eigen::Vector3d(
          (face_normals[static_cast<std::size_t>(t)] + face_normals[static_cast<std::size_t>(g)])
              .normalized());
    };
    switch (f) {
      case Feature::kFace:
        return face_normals[static_cast<std::size_t>(t)];
      case Feature::kVertexA:
        return vertex_normals[static_cast<std::size_t>(v[0])];
      case Feature::kVertexB:
        return vertex_normals[static_cast<std::size_t>(v[1])];
      case Feature::kVertexC:
        return vertex_normals[static_cast<std::size_t>(v[2])];
      case Feature::kEdgeAB:
        return edge(0);
      case Feature::kEdgeBC:
        return edge(1);
      case Feature::kEdgeCA:
        return edge(2);
    }
    return face_normals[static_cast<std::size_t>(t)];
  }
};

MeshDistanceField::MeshDistanceField(Mesh mesh) : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.mesh = std::move(mesh);
  I.stats = meshStats(I.mesh);
  I.neighbours = faceNeighbours(I.mesh);
  const std::size_t nf = I.mesh.triangles.size();
  I.face_normals.resize(nf);
  I.vertex_normals.assign(I.mesh.vertices.size(), Eigen::Vector3d::Zero());
  for (std::size_t f = 0; f < nf; ++f) {
    const Eigen::Vector3i& t = I.mesh.triangles[f];
    const Eigen::Vector3d a = I.mesh.vertices[static_cast<std::size_t>(t[0])],
                          b = I.mesh.vertices[static_cast<std::size_t>(t[1])],
                          c = I.mesh.vertices[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    I.face_normals[f] = n;
    const std::array<Eigen::Vector3d, 3> p{a, b, c};
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d e1 =
          (p[static_cast<std::size_t>((k + 1) % 3)] - p[static_cast<std::size_t>(k)]).normalized();
      const Eigen::Vector3d e2 =
          (p[static_cast<std::size_t>((k + 2) % 3)] - p[static_cast<std::size_t>(k)]).normalized();
      const double angle = std::acos(std::clamp(e1.dot(e2), -1.0, 1.0));
      I.vertex_normals[static_cast<std::size_t>(t[k])] += angle * n;
    }
  }
  for (Eigen::Vector3d& n : I.vertex_normals) {
    const double len = n.norm();
    if (len > 0.0) n /= len;
  }
  // Shells: triangles connected through shared vertices.
  std::vector<int> parent(I.mesh.vertices.size());
  std::iota(parent.begin(), parent.end(), 0);
  auto find = [&](int x) {
    while (parent[static_cast<std::size_t>(x)] != x) {
      x = parent[static_cast<std::size_t>(x)] =
          parent[static_cast<std::size_t>(parent[static_cast<std::size_t>(x)])];
    }
    return x;
  };
  for (const Eigen::Vector3i& t : I.mesh.triangles) {
    parent[static_cast<std::size_t>(find(t[0]))] = find(t[1]);
    parent[static_cast<std::size_t>(find(t[1]))] = find(t[2]);
  }
  std::vector<int> shell_of(I.mesh.vertices.size(), -1);
  for (std::size_t f = 0; f < nf; ++f) {
    const int root = find(I.mesh.triangles[f][0]);
    int& s = shell_of[static_cast<std::size_t>(root)];
    if (s < 0) {
      s = static_cast<int>(I.shells.size());
      I.shells.emplace_back();
    }
    I.shells[static_cast<std::size_t>(s)].triangles.push_back(static_cast<int>(f));
  }
  for (Impl::Shell& s : I.shells) {
    s.nodes.reserve(2 * s.triangles.size() / kLeafSize + 2);
    s.nodes.resize(1);
    I.buildInto(s, 0, 0, static_cast<int>(s.triangles.size()));
    s.nodes.shrink_to_fit();
  }
}

MeshDistanceField::~MeshDistanceField() = default;

const Mesh& MeshDistanceField::mesh() const { return impl_->mesh; }
const MeshStats& MeshDistanceField::stats() const { return impl_->stats; }
const std::vector<Eigen::Vector3i>& MeshDistanceField::neighbours() const {
  return impl_->neighbours;
}
const MeshDistanceGrid& MeshDistanceField::grid(double spacing, double padding) const {
  const std::lock_guard<std::mutex> lock(impl_->grids_mutex);
  for (const Impl::Grid& g : impl_->grids)
    if (g.spacing == spacing && g.padding == padding) return *g.grid;
  impl_->grids.push_back(
      {spacing, padding, std::make_unique<MeshDistanceGrid>(*this, spacing, padding)});
  return *impl_->grids.back().grid;
}

Eigen::Vector3d MeshDistanceField::faceNormal(int t) const {
  return impl_->face_normals[static_cast<std::size_t>(t)];
}

double MeshDistanceField::minimumOverTriangles(TriangleSearch& search, double best,
                                               double stop_at) const {
  const Impl& I = *impl_;
  for (const Impl::Shell& s : I.shells) {
    if (best <= stop_at) break;
    // Each stack entry keeps the bound its parent computed, so a box is bounded once.
    std::pair<int, double> stack[128];
    int top = 0;
    stack[top++] = {0, search.bound(s.nodes.front().box)};
    while (top > 0 && best > stop_at) {
      const auto [index, node_bound] = stack[--top];
      if (node_bound >= best) continue;
      const Node& n = s.nodes[static_cast<std::size_t>(index)];
      if (n.count > 0) {
        for (int i = n.first; i < n.first + n.count && best > stop_at; ++i)
          best = std::min(best, search.exact(s.triangles[static_cast<std::size_t>(i)], best));
        continue;
      }
      const int l = n.first, r = n.first + 1;
      const double bl = search.bound(s.nodes[static_cast<std::size_t>(l)].box);
      const double br = search.bound(s.nodes[static_cast<std::size_t>(r)].box);
      if (top + 2 > 128) continue;  // depth is ~log2(n / 4); never reached
      // Nearer child last, so it is popped first.
      if (bl < br) {
        stack[top++] = {r, br};
        stack[top++] = {l, bl};
      } else {
        stack[top++] = {l, bl};
        stack[top++] = {r, br};
      }
    }
  }
  return best;
}

Eigen::Vector3d closestPointOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                       const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  Feature f;
  return closestOnTriangle(p, a, b, c, f);
}

MeshClosestPoint MeshDistanceField::closest(const Eigen::Vector3d& x) const {
  const Impl& I = *impl_;
  MeshClosestPoint best;
  best.distance = std::numeric_limits<double>::infinity();
  for (const Impl::Shell& s : I.shells) {
    // A shell can lower the minimum of signed distances only if x is nearer to it than |best|,
    // or, when best is already inside, if x is inside that shell's box.
    const double box_sq = boxSquaredDistance(s.nodes.front().box, x);
    if (best.distance >= 0.0 ? box_sq >= best.distance * best.distance : box_sq > 0.0) continue;
    double d_sq = std::numeric_limits<double>::infinity();
    int t = -1;
    Feature f = Feature::kFace;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();  // set by query() whenever t >= 0
    I.query(s, x, d_sq, t, f, c);
    if (t < 0) continue;
    const Eigen::Vector3d n = I.pseudoNormal(t, f);
    const double d = std::sqrt(d_sq);
    const double signed_d = (x - c).dot(n) < 0.0 ? -d : d;
    if (signed_d < best.distance) {
      best.distance = signed_d;
      best.point = c;
      best.normal = n;
      best.triangle = t;
    }
  }
  return best;
}

InsideOutside MeshDistanceField::signedDistance(const Eigen::Vector3d& x) const {
  const MeshClosestPoint c = closest(x);
  InsideOutside io;
  io.value = c.distance;
  const double scale = impl_->stats.bounds.diagonal().norm();
  io.gradient =
      std::abs(c.distance) > 1e-12 * scale ? Eigen::Vector3d((x - c.point) / c.distance) : c.normal;
  return io;
}

}  // namespace prehensile
