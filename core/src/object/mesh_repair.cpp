// Welding, cleaning, orientation and statistics of triangle meshes.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>

#include "prehensile/core/object/mesh.hpp"

namespace prehensile {
namespace {

/// One directed edge of a face: sorted by (lo, hi) so that a face's neighbours are adjacent.
struct HalfEdge {
  int lo, hi;
  int face;
  std::int8_t corner;  ///< Edge k of the face, from vertex k to k+1.
  bool forward;        ///< The face runs lo -> hi.
  bool operator<(const HalfEdge& o) const { return lo != o.lo ? lo < o.lo : hi < o.hi; }
};

std::vector<HalfEdge> halfEdges(const Mesh& mesh) {
  std::vector<HalfEdge> edges;
  edges.reserve(3 * mesh.triangles.size());
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Eigen::Vector3i& t = mesh.triangles[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3];
      edges.push_back({std::min(a, b), std::max(a, b), static_cast<int>(f),
                       static_cast<std::int8_t>(k), a < b});
    }
  }
  std::sort(edges.begin(), edges.end());
  return edges;
}

/// Calls fn(begin, end) for each run of half-edges on the same undirected edge.
template <class Fn>
void forEachEdge(const std::vector<HalfEdge>& edges, Fn fn) {
  for (std::size_t i = 0; i < edges.size();) {
    std::size_t j = i + 1;
    while (j < edges.size() && edges[j].lo == edges[i].lo && edges[j].hi == edges[i].hi) ++j;
    fn(i, j);
    i = j;
  }
}

struct UnionFind {
  std::vector<int> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  int find(int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(int a, int b) { parent[find(a)] = find(b); }
};

double signedVolumeTerm(const Mesh& m, const Eigen::Vector3i& t) {
  return m.vertices[t[0]].dot(m.vertices[t[1]].cross(m.vertices[t[2]])) / 6.0;
}

}  // namespace

MeshRepairReport repairMesh(Mesh& mesh, double weld_distance) {
  MeshRepairReport r;
  r.input_triangles = mesh.triangles.size();
  const std::size_t nv = mesh.vertices.size();
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    for (int k = 0; k < 3; ++k) {
      const int v = mesh.triangles[f][k];
      if (v < 0 || static_cast<std::size_t>(v) >= nv) {
        throw MeshError("repairMesh: triangle " + std::to_string(f) + " refers to vertex " +
                        std::to_string(v) + ", but the mesh has " + std::to_string(nv));
      }
    }
  }

  // Weld: vertices in the same cell of a grid of weld_distance merge (exactly equal positions
  // always do; two near ones straddling a cell boundary stay apart and show as a crack).
  std::vector<int> remap(nv);
  {
    double largest = 0.0;
    for (const Eigen::Vector3d& v : mesh.vertices) {
      largest = v.allFinite() ? std::max(largest, v.cwiseAbs().maxCoeff())
                              : std::numeric_limits<double>::infinity();
    }
    // Cell numbers must fit in 64 bits; when they would not (a tolerance far below the
    // coordinates, or non-finite input) positions must match exactly instead.
    double inv = weld_distance > 0.0 ? 1.0 / weld_distance : 0.0;
    if (!(largest * inv < 0x1p62)) inv = 0.0;
    std::vector<std::array<std::int64_t, 3>> keys(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      for (int k = 0; k < 3; ++k) {
        keys[i][k] = inv > 0.0 ? std::llround(mesh.vertices[i][k] * inv)
                               : static_cast<std::int64_t>(
                                     std::bit_cast<std::uint64_t>(mesh.vertices[i][k] + 0.0));
      }
    }
    std::vector<int> order(nv);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return keys[a] < keys[b]; });
    std::vector<Eigen::Vector3d> welded;
    welded.reserve(nv / 2 + 1);
    for (std::size_t i = 0; i < nv; ++i) {
      if (i == 0 || keys[order[i]] != keys[order[i - 1]]) {
        welded.push_back(mesh.vertices[order[i]]);
      } else {
        ++r.merged_vertices;
      }
      remap[order[i]] = static_cast<int>(welded.size()) - 1;
    }
    mesh.vertices = std::move(welded);
  }

  // Degenerate faces: repeated vertex or (numerically) zero area.
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : mesh.vertices) box.extend(v);
  const double min_double_area = 1e-14 * box.diagonal().squaredNorm();
  std::vector<Eigen::Vector3i> kept;
  kept.reserve(mesh.triangles.size());
  for (Eigen::Vector3i t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) t[k] = remap[t[k]];
    const Eigen::Vector3d& a = mesh.vertices[t[0]];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2] ||
        (mesh.vertices[t[1]] - a).cross(mesh.vertices[t[2]] - a).norm() <= min_double_area) {
      ++r.degenerate_faces;
      continue;
    }
    kept.push_back(t);
  }
  std::vector<int>().swap(remap);

  // Duplicate faces (either orientation): keep the first.
  {
    std::vector<std::pair<std::array<int, 3>, int>> sorted(kept.size());
    for (std::size_t f = 0; f < kept.size(); ++f) {
      std::array<int, 3> s{kept[f][0], kept[f][1], kept[f][2]};
      std::sort(s.begin(), s.end());
      sorted[f] = {s, static_cast<int>(f)};
    }
    std::sort(sorted.begin(), sorted.end());
    std::vector<bool> drop(kept.size(), false);
    for (std::size_t i = 1; i < sorted.size(); ++i) {
      if (sorted[i].first == sorted[i - 1].first) {
        drop[static_cast<std::size_t>(sorted[i].second)] = true;
        ++r.duplicate_faces;
      }
    }
    std::size_t w = 0;
    for (std::size_t f = 0; f < kept.size(); ++f) {
      if (!drop[f]) kept[w++] = kept[f];
    }
    kept.resize(w);
  }
  mesh.triangles = std::move(kept);

  // Unreferenced vertices.
  {
    std::vector<int> index(mesh.vertices.size(), -1);
    std::vector<Eigen::Vector3d> used;
    used.reserve(mesh.vertices.size());
    for (Eigen::Vector3i& t : mesh.triangles) {
      for (int k = 0; k < 3; ++k) {
        int& i = index[static_cast<std::size_t>(t[k])];
        if (i < 0) {
          i = static_cast<int>(used.size());
          used.push_back(mesh.vertices[static_cast<std::size_t>(t[k])]);
        }
        t[k] = i;
      }
    }
    mesh.vertices = std::move(used);
  }

  // Orientation: flood each component across its manifold edges; a neighbour must run the
  // shared edge the other way.
  const std::size_t nf = mesh.triangles.size();
  const std::vector<HalfEdge> edges = halfEdges(mesh);
  std::vector<std::array<std::pair<int, bool>, 3>> adj(nf);
  for (auto& a : adj) a.fill({-1, false});
  UnionFind components(nf);
  forEachEdge(edges, [&](std::size_t i, std::size_t j) {
    if (j - i == 1) ++r.boundary_edges;
    if (j - i > 2) ++r.non_manifold_edges;
    for (std::size_t k = i + 1; k < j; ++k) components.unite(edges[i].face, edges[k].face);
    if (j - i == 2) {
      const HalfEdge &a = edges[i], &b = edges[i + 1];
      const bool same = a.forward == b.forward;
      adj[static_cast<std::size_t>(a.face)][static_cast<std::size_t>(a.corner)] = {b.face, same};
      adj[static_cast<std::size_t>(b.face)][static_cast<std::size_t>(b.corner)] = {a.face, same};
    }
  });
  std::vector<std::int8_t> flip(nf, -1);  // -1 unvisited, 0 keep, 1 flip
  std::vector<int> stack;
  for (std::size_t seed = 0; seed < nf; ++seed) {
    if (flip[seed] >= 0) continue;
    flip[seed] = 0;
    stack.push_back(static_cast<int>(seed));
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      for (const auto& [g, same] : adj[static_cast<std::size_t>(f)]) {
        if (g < 0) continue;
        const std::int8_t want =
            static_cast<std::int8_t>(flip[static_cast<std::size_t>(f)] ^ (same ? 1 : 0));
        std::int8_t& fg = flip[static_cast<std::size_t>(g)];
        if (fg < 0) {
          fg = want;
          stack.push_back(g);
        } else if (fg != want) {
          r.orientable = false;
        }
      }
    }
  }
  for (std::size_t f = 0; f < nf; ++f) {
    if (flip[f] == 1) std::swap(mesh.triangles[f][1], mesh.triangles[f][2]);
  }
  // Outwards: a component of negative volume is inside out.
  std::vector<double> volume(nf, 0.0);
  for (std::size_t f = 0; f < nf; ++f) {
    volume[static_cast<std::size_t>(components.find(static_cast<int>(f)))] +=
        signedVolumeTerm(mesh, mesh.triangles[f]);
  }
  for (std::size_t f = 0; f < nf; ++f) {
    const bool inverted =
        volume[static_cast<std::size_t>(components.find(static_cast<int>(f)))] < 0.0;
    if (inverted) std::swap(mesh.triangles[f][1], mesh.triangles[f][2]);
    if (inverted != (flip[f] == 1)) ++r.flipped_faces;
  }
  return r;
}

MeshStats meshStats(const Mesh& mesh) {
  MeshStats s;
  s.vertices = mesh.vertices.size();
  s.triangles = mesh.triangles.size();
  for (const Eigen::Vector3d& v : mesh.vertices) s.bounds.extend(v);
  UnionFind components(mesh.triangles.size());
  bool consistent = true;
  const std::vector<HalfEdge> edges = halfEdges(mesh);
  forEachEdge(edges, [&](std::size_t i, std::size_t j) {
    if (j - i == 1) ++s.boundary_edges;
    if (j - i > 2) ++s.non_manifold_edges;
    if (j - i == 2 && edges[i].forward == edges[i + 1].forward) consistent = false;
    for (std::size_t k = i + 1; k < j; ++k) components.unite(edges[i].face, edges[k].face);
  });
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    if (components.find(static_cast<int>(f)) == static_cast<int>(f)) ++s.components;
    const Eigen::Vector3i& t = mesh.triangles[f];
    const Eigen::Vector3d& a = mesh.vertices[static_cast<std::size_t>(t[0])];
    s.area += 0.5 * (mesh.vertices[static_cast<std::size_t>(t[1])] - a)
                        .cross(mesh.vertices[static_cast<std::size_t>(t[2])] - a)
                        .norm();
    s.volume += signedVolumeTerm(mesh, t);
  }
  s.watertight =
      !mesh.triangles.empty() && s.boundary_edges == 0 && s.non_manifold_edges == 0 && consistent;
  return s;
}

std::vector<Eigen::Vector3i> faceNeighbours(const Mesh& mesh) {
  std::vector<Eigen::Vector3i> n(mesh.triangles.size(), Eigen::Vector3i::Constant(-1));
  const std::vector<HalfEdge> edges = halfEdges(mesh);
  forEachEdge(edges, [&](std::size_t i, std::size_t j) {
    if (j - i != 2) return;
    n[static_cast<std::size_t>(edges[i].face)][edges[i].corner] = edges[i + 1].face;
    n[static_cast<std::size_t>(edges[i + 1].face)][edges[i + 1].corner] = edges[i].face;
  });
  return n;
}

}  // namespace prehensile
