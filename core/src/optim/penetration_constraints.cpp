#include "optim/penetration_constraints.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "internal/shape_distance.hpp"
#include "prehensile/core/object/mesh_distance_grid.hpp"

namespace prehensile::internal {

using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

// Points along [a, b] at most `spacing` apart, both ends included.
void pointsAlong(const Vector3d& a, const Vector3d& b, double spacing, double radius, int link,
                 std::vector<HandSphere>& out, bool include_ends = true) {
  const double len = (b - a).norm();
  // At most kMaxPoints intervals: a thin part on a large hand would otherwise get thousands.
  constexpr double kMaxPoints = 48.0;
  const int n = std::max(
      1, static_cast<int>(std::ceil(std::min(len / std::max(spacing, 1e-12), kMaxPoints))));
  for (int i = include_ends ? 0 : 1; i <= (include_ends ? n : n - 1); ++i)
    out.push_back({link, a + (b - a) * (static_cast<double>(i) / n), radius});
}

// Spheres of radius r along [a, b], half a radius apart, at most kMaxChain of them. Returns
// true when the cap made them sparser than that (a thin, long part): its solid is then needed.
constexpr int kMaxChain = 48;
bool sphereChain(const Vector3d& a, const Vector3d& b, double r, int link,
                 std::vector<HandSphere>& out) {
  const double len = (b - a).norm();
  const double spacing = std::max(0.5 * r, len / kMaxChain);
  pointsAlong(a, b, spacing, r, link, out);
  return spacing > 0.5 * r * (1.0 + 1e-9);
}

void addShape(const LinkShape& s, int link, double edge_spacing, LinkCollision& lc) {
  const Eigen::Isometry3d& X = s.X_LS;
  switch (s.kind) {
    case LinkShape::Kind::kSphere:
      lc.spheres.push_back({link, X.translation(), s.size.x()});
      lc.capsules.push_back({link, X.translation(), X.translation(), s.size.x()});
      break;
    case LinkShape::Kind::kCapsule: {
      const double r = s.size.x(), h = 0.5 * s.size.y();
      if (sphereChain(X * Vector3d(0, 0, -h), X * Vector3d(0, 0, h), r, link, lc.spheres)) {
        ConvexPiece p;  // spheres too sparse to stop an object edge between them
        p.kind = ConvexPiece::Kind::kCapsule;
        p.link = link;
        p.X_LS = X;
        p.size = Vector3d(r, h, 0);
        p.bound_radius = h + r;
        lc.pieces.push_back(p);
      }
      lc.capsules.push_back({link, X * Vector3d(0, 0, -h), X * Vector3d(0, 0, h), r});
      break;
    }
    case LinkShape::Kind::kCylinder: {
      // Spheres of the full radius where they fit inside, the two rims as points, and the
      // solid for object points that reach past the spheres' rounded ends.
      const double r = s.size.x(), h = 0.5 * s.size.y();
      const double inner = std::max(0.0, h - r);
      const double rs = std::min(r, h);
      const bool sparse =
          sphereChain(X * Vector3d(0, 0, -inner), X * Vector3d(0, 0, inner), rs, link, lc.spheres);
      // For the hand's own pairs the whole cylinder is inside this capsule (its caps reach
      // past the flat ends, a conservative margin where two fingers' ends meet); the inner
      // spheres alone would leave the corners of both ends unseen.
      lc.capsules.push_back({link, X * Vector3d(0, 0, -h), X * Vector3d(0, 0, h), r});
      const double circumference = 2.0 * std::numbers::pi * r;
      const int n = std::clamp(
          static_cast<int>(std::ceil(circumference / std::max(edge_spacing, 0.5 * r))), 8, 48);
      // Rims, rings on the side next to each end, and two rings and the centre of each end
      // face: the last sphere leaves the corner between end face and side uncovered.
      for (const double side : {-1.0, 1.0}) {
        const double z = side * h;
        for (int i = 0; i < n; ++i) {
          const double a = 2.0 * std::numbers::pi * i / n;
          const Vector3d u(std::cos(a), std::sin(a), 0.0);
          lc.spheres.push_back({link, X * Vector3d(r * u + Vector3d(0, 0, z)), 0.0});
          for (const double f : {1.0 / 3.0, 2.0 / 3.0})
            if (f * r < h)
              lc.spheres.push_back(
                  {link, X * Vector3d(r * u + Vector3d(0, 0, z - side * f * r)), 0.0});
          if (i % 2 == 0)
            lc.spheres.push_back({link, X * Vector3d(0.6 * r * u + Vector3d(0, 0, z)), 0.0});
        }
        lc.spheres.push_back({link, X * Vector3d(0, 0, z), 0.0});
      }
      // Object points inside: the whole solid of a short (a disk) or sparse one; of a long one
      // the end zones only, where its spheres leave the corners.
      if (!(h < r || sparse)) {
        for (const double side : {-1.0, 1.0}) {
          ConvexPiece p;
          p.kind = ConvexPiece::Kind::kCylinder;
          p.link = link;
          p.X_LS = X * Eigen::Translation3d(0, 0, side * (h - 0.5 * r));
          p.size = Vector3d(r, 0.5 * r, 0);
          p.bound_radius = std::hypot(r, 0.5 * r);
          p.end_zone = true;
          lc.pieces.push_back(p);
        }
      } else {
        ConvexPiece p;
        p.kind = ConvexPiece::Kind::kCylinder;
        p.link = link;
        p.X_LS = X;
        p.size = Vector3d(r, h, 0);
        p.bound_radius = std::hypot(r, h);
        lc.pieces.push_back(p);
      }
      break;
    }
    case LinkShape::Kind::kBox: {
      const Vector3d e = 0.5 * s.size;
      // The 12 edges (corners included), each from a corner along one axis.
      for (int axis = 0; axis < 3; ++axis)
        for (int s1 = -1; s1 <= 1; s1 += 2)
          for (int s2 = -1; s2 <= 1; s2 += 2) {
            Vector3d a, b;
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            a(axis) = -e(axis);
            b(axis) = e(axis);
            a(u) = b(u) = s1 * e(u);
            a(v) = b(v) = s2 * e(v);
            pointsAlong(X * a, X * b, edge_spacing, 0.0, link, lc.spheres, axis == 0);
          }
      ConvexPiece p;
      p.kind = ConvexPiece::Kind::kBox;
      p.link = link;
      p.X_LS = X;
      p.size = e;
      p.bound_radius = e.norm();
      lc.pieces.push_back(p);
      break;
    }
    case LinkShape::Kind::kMesh: {
      if (s.hull_vertices.size() < 4) break;
      ConvexPiece p;
      p.kind = ConvexPiece::Kind::kPolytope;
      p.link = link;
      p.X_LS = X;
      p.planes = s.hull_planes;
      Eigen::AlignedBox3d box;
      for (const Vector3d& v : s.hull_vertices) box.extend(v);
      p.center_S = box.center();
      p.size = 0.5 * box.sizes();
      for (const Vector3d& v : s.hull_vertices) {
        p.bound_radius = std::max(p.bound_radius, (v - p.center_S).norm());
        lc.spheres.push_back({link, X * v, 0.0});
      }
      for (const auto& [i, j] : s.hull_edges)
        pointsAlong(X * s.hull_vertices[i], X * s.hull_vertices[j], edge_spacing, 0.0, link,
                    lc.spheres, false);
      lc.pieces.push_back(std::move(p));
      break;
    }
  }
}

}  // namespace

double ConvexPiece::signedDistance(const Vector3d& x, Vector3d& grad) const {
  switch (kind) {
    case Kind::kBox:
      return boxSignedDistance(x, size, grad);
    case Kind::kCylinder:
      return cylinderSignedDistance(x, size.x(), size.y(), grad);
    case Kind::kCapsule:
      return capsuleSignedDistance(x, size.x(), size.y(), grad);
    case Kind::kPolytope: {
      double best = -std::numeric_limits<double>::infinity();
      for (const Eigen::Vector4d& pl : planes) {
        const double v = pl.head<3>().dot(x) - pl(3);
        if (v > best) {
          best = v;
          grad = pl.head<3>();
        }
      }
      return best;
    }
  }
  return 0.0;
}

LinkCollision buildLinkCollision(const std::vector<LinkShape>& shapes, int link,
                                 double edge_spacing) {
  LinkCollision lc;
  for (const LinkShape& s : shapes) addShape(s, link, edge_spacing, lc);
  if (lc.empty()) return lc;
  Eigen::AlignedBox3d box;
  for (const HandSphere& s : lc.spheres) box.extend(s.p_L);
  for (const ConvexPiece& p : lc.pieces) box.extend(p.X_LS * p.center_S);
  lc.center_L = box.center();
  for (const HandSphere& s : lc.spheres)
    lc.bound_radius = std::max(lc.bound_radius, (s.p_L - lc.center_L).norm() + s.radius);
  for (const ConvexPiece& p : lc.pieces)
    lc.bound_radius =
        std::max(lc.bound_radius, (p.X_LS * p.center_S - lc.center_L).norm() + p.bound_radius);
  return lc;
}

std::vector<LinkCollision> buildLinkCollisions(const HandModel& hand, double edge_spacing) {
  std::vector<LinkCollision> out(hand.links.size());
  for (std::size_t l = 0; l < hand.links.size(); ++l)
    out[l] = buildLinkCollision(hand.links[l].collisions, static_cast<int>(l), edge_spacing);
  return out;
}

ObjectSamples::ObjectSamples(const ParametricSurface& object, double spacing) {
  const double R = object.boundingRadius();
  // A tessellation whose edges are about `spacing` long, then points on its triangles.
  const int resolution = std::clamp(
      static_cast<int>(std::ceil(2.0 * std::numbers::pi * R / std::max(spacing, 1e-12))), 16, 256);
  const TriangleMesh mesh = object.tessellate(resolution);
  const bool planar = object.planar();
  std::vector<Vector3d> pts;
  pts.reserve(mesh.vertices.size() * 2);
  for (const Vector3d& v : mesh.vertices) pts.push_back(v);
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vector3d a = mesh.vertices[t(0)], b = mesh.vertices[t(1)], c = mesh.vertices[t(2)];
    const double longest = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    const int n = static_cast<int>(std::ceil(longest / spacing));
    if (n <= 1) continue;
    for (int i = 0; i <= n; ++i)
      for (int j = 0; i + j <= n; ++j) {
        const int k = n - i - j;
        if ((i == n) || (j == n) || (k == n)) continue;  // the vertices, already in
        pts.push_back((i * a + j * b + k * c) / n);
      }
    if (pts.size() > 400000) break;  // a bound on memory; the vertices are all in
  }
  if (planar)
    for (Vector3d& p : pts) p.z() = 0.0;  // the planar object is its curve's prism
  if (pts.empty()) return;
  Eigen::AlignedBox3d box;
  for (const Vector3d& p : pts) box.extend(p);
  cell_ = std::max(spacing * 4.0, 1e-9);
  origin_ = box.min();
  for (int k = 0; k < 3; ++k)
    cells_(k) = std::max(1, static_cast<int>(std::floor((box.max()(k) - origin_(k)) / cell_)) + 1);
  const long total = static_cast<long>(cells_.x()) * cells_.y() * cells_.z();
  if (total > 4'000'000) {
    // Coarser cells for very large or thin objects.
    const double f = std::cbrt(static_cast<double>(total) / 4'000'000.0);
    cell_ *= f * 1.01;
    for (int k = 0; k < 3; ++k)
      cells_(k) =
          std::max(1, static_cast<int>(std::floor((box.max()(k) - origin_(k)) / cell_)) + 1);
  }
  auto cellOf = [&](const Vector3d& p) {
    Eigen::Vector3i c;
    for (int k = 0; k < 3; ++k)
      c(k) =
          std::clamp(static_cast<int>(std::floor((p(k) - origin_(k)) / cell_)), 0, cells_(k) - 1);
    return (c.x() * cells_.y() + c.y()) * cells_.z() + c.z();
  };
  const int ncell = cells_.x() * cells_.y() * cells_.z();
  cell_start_.assign(static_cast<std::size_t>(ncell) + 1, 0);
  for (const Vector3d& p : pts) ++cell_start_[cellOf(p) + 1];
  for (int c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  points_.resize(pts.size());
  std::vector<int> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (const Vector3d& p : pts) points_[fill[cellOf(p)]++] = p;
}

std::vector<SphereCluster> clusterSpheres(const std::vector<HandSphere>& spheres,
                                          std::size_t size) {
  std::vector<SphereCluster> clusters;
  for (std::size_t i0 = 0; i0 < spheres.size();) {
    std::size_t i1 = i0;
    while (i1 < spheres.size() && i1 - i0 < size && spheres[i1].link == spheres[i0].link) ++i1;
    SphereCluster c;
    c.begin = i0;
    c.end = i1;
    for (std::size_t i = i0; i < i1; ++i) c.center_L += spheres[i].p_L;
    c.center_L /= static_cast<double>(i1 - i0);
    for (std::size_t i = i0; i < i1; ++i)
      c.radius = std::max(c.radius, (spheres[i].p_L - c.center_L).norm() + spheres[i].radius);
    clusters.push_back(c);
    i0 = i1;
  }
  return clusters;
}

PenetrationConstraints::PenetrationConstraints(
    const HandModel& hand, const ParametricSurface& object, const MeshDistanceGrid* grid,
    std::vector<std::vector<PathJoint>> link_path, std::vector<LinkCollision> links,
    std::vector<LinkCollision> extra, std::vector<PenetrationRow> rows, ObjectSamples samples,
    Settings settings)
    : object_(&object),
      grid_(grid),
      link_path_(std::move(link_path)),
      links_(std::move(links)),
      extra_(std::move(extra)),
      rows_(std::move(rows)),
      samples_(std::move(samples)),
      settings_(settings),
      object_radius_(object.boundingRadius()) {
  // Eight spheres a cluster: a link's edge points and core spheres come in runs along its
  // rims and axis, so a run is compact, and most of a neighbouring finger's runs are far.
  for (PenetrationRow& row : rows_) {
    if (row.kind != PenetrationRow::Kind::kSelf) continue;
    row.clusters_a = clusterSpheres(row.spheres_a, 8);
    row.clusters_b = clusterSpheres(row.spheres_b, 8);
  }
  link_count_ = hand.links.size();
}

PenetrationConstraints::Buffers PenetrationConstraints::makeBuffers() const {
  Buffers b;
  b.force.assign(link_count_, Vector3d::Zero());
  b.moment.assign(link_count_, Vector3d::Zero());
  b.terms.reserve(1024);
  b.touched.reserve(link_count_);
  return b;
}

InsideOutside PenetrationConstraints::objectDistance(const Vector3d& x, double threshold) const {
  if (grid_) return grid_->query(x, threshold);
  return object_->signedDistance(x);
}

void PenetrationConstraints::objectTerms(const PenetrationRow& row, const PoseContext& pose,
                                         std::vector<Term>& terms) const {
  const HandState& st = *pose.state;
  const double B = settings_.band;
  // A link whose bounding sphere is further than B from the object's is skipped whole.
  auto farFromObject = [&](int link) {
    const LinkCollision& lc = links_[link];
    Vector3d c = pose.R * (st.X_PL[link] * lc.center_L) + pose.t;
    if (pose.planar) c.z() = 0.0;  // a planar object is the prism over its curve
    if (c.norm() - lc.bound_radius - object_radius_ > B) return true;
    // The inside/outside value never exceeds the distance outside (mesh: it is the distance).
    return objectDistance(c, lc.bound_radius + B).value - lc.bound_radius > B;
  };
  int last_link = -1;
  bool skip = false;
  for (const HandSphere& s : row.spheres_a) {
    if (s.link != last_link) {
      last_link = s.link;
      skip = farFromObject(s.link);
    }
    if (skip) continue;
    const Vector3d p_P = st.X_PL[s.link] * s.p_L;
    const Vector3d x = pose.R * p_P + pose.t;
    // The inside/outside value never exceeds the distance outside: a cheap proof of "far".
    if (!grid_ && object_->insideOutside(x).value - s.radius > B) continue;
    const InsideOutside io = objectDistance(x, s.radius + B);
    const double d = io.value - s.radius;
    if (d > B) continue;
    terms.push_back({d, s.link, -1, pose.R.transpose() * io.gradient, p_P, p_P});
  }
  // Object points inside the hand's convex pieces.
  for (const ConvexPiece* piece : row.pieces_a) {
    if (farFromObject(piece->link)) continue;
    const Eigen::Isometry3d X_PS = st.X_PL[piece->link] * piece->X_LS;
    const Matrix3d R_WS = pose.R * X_PS.linear();
    const Vector3d t_WS = pose.R * X_PS.translation() + pose.t;
    const Vector3d c = R_WS * piece->center_S + t_WS;
    // The world box around the piece's own extents (boxes and cylinders), or its sphere.
    Vector3d reach = Vector3d::Constant(piece->bound_radius + B);
    if (piece->kind == ConvexPiece::Kind::kBox || piece->kind == ConvexPiece::Kind::kPolytope)
      reach = R_WS.cwiseAbs() * piece->size + Vector3d::Constant(B);
    else if (piece->kind == ConvexPiece::Kind::kCylinder)
      reach = R_WS.cwiseAbs() * Vector3d(piece->size.x(), piece->size.x(), piece->size.y()) +
              Vector3d::Constant(B);
    samples_.forEachInBox(c - reach, c + reach, [&](const Vector3d& p_W) {
      const Vector3d x_S = R_WS.transpose() * (p_W - t_WS);
      if ((x_S - piece->center_S).norm() - piece->bound_radius > B) return;
      Vector3d g_S;
      const double d = piece->signedDistance(x_S, g_S);
      if (d > B) return;
      // The piece moves, the object point does not: d falls as the piece moves along g.
      const Vector3d p_P = pose.R.transpose() * (p_W - pose.t);
      terms.push_back({d, piece->link, -1, -(X_PS.linear() * g_S), p_P, p_P});
    });
  }
}

void PenetrationConstraints::selfTerms(const PenetrationRow& row, const PoseContext& pose,
                                       std::vector<Term>& terms) const {
  const HandState& st = *pose.state;
  const double B = settings_.band;
  auto excluded = [&](int a, int b) {
    for (const auto& [x, y] : row.excluded_pairs)
      if ((x == a && y == b) || (x == b && y == a)) return true;
    return false;
  };
  auto spheresVsPieces = [&](const std::vector<HandSphere>& spheres,
                             const std::vector<SphereCluster>& clusters,
                             const std::vector<const ConvexPiece*>& pieces) {
    for (const ConvexPiece* piece : pieces) {
      const Eigen::Isometry3d X_PS = st.X_PL[piece->link] * piece->X_LS;
      const Eigen::Isometry3d X_SP = X_PS.inverse();
      const Vector3d c = X_PS * piece->center_S;
      // Spheres come grouped by link (clusters in the same order): one bounding test per link.
      std::size_t k = 0;
      for (std::size_t i0 = 0; i0 < spheres.size();) {
        const int link = spheres[i0].link;
        std::size_t i1 = i0;
        while (i1 < spheres.size() && spheres[i1].link == link) ++i1;
        const std::size_t k0 = k;
        while (k < clusters.size() && clusters[k].begin < i1) ++k;
        const Vector3d cl = st.X_PL[link] * links_[link].center_L;
        if (excluded(link, piece->link) ||
            (cl - c).norm() - links_[link].bound_radius - piece->bound_radius > B) {
          i0 = i1;
          continue;
        }
        // The piece's bounding sphere first (a mesh hull has tens of planes), tested in the
        // link's frame against each cluster, then its spheres: one transform per link instead
        // of two per sphere, since most of a neighbouring finger's spheres fail it. A cluster
        // that fails holds only spheres that would. Squared distances, as no root is needed.
        const Eigen::Isometry3d& X_PLk = st.X_PL[link];
        const Vector3d c_L = X_PLk.linear().transpose() * (c - X_PLk.translation());
        for (std::size_t kc = k0; kc < k; ++kc) {
          const SphereCluster& cluster = clusters[kc];
          const double reach_c = B + piece->bound_radius + cluster.radius;
          if ((cluster.center_L - c_L).squaredNorm() > reach_c * reach_c) continue;
          for (std::size_t i = cluster.begin; i < cluster.end; ++i) {
            const HandSphere& s = spheres[i];
            const double reach = B + piece->bound_radius + s.radius;
            if ((s.p_L - c_L).squaredNorm() > reach * reach) continue;
            const Vector3d p_P = X_PLk * s.p_L;
            const Vector3d p_S = X_SP * p_P;
            Vector3d g_S;
            const double d = piece->signedDistance(p_S, g_S) - s.radius;
            if (d > B) continue;
            // The sphere's point belongs to its link; the piece's coincident point to the other.
            terms.push_back({d, link, piece->link, X_PS.linear() * g_S, p_P, p_P});
          }
        }
        i0 = i1;
      }
    }
  };
  // Capsule pairs, with a bounding-sphere test per pair of links first.
  for (const HandCapsule& ca : row.capsules_a) {
    const Vector3d a0 = st.X_PL[ca.link] * ca.a_L, a1 = st.X_PL[ca.link] * ca.b_L;
    const Vector3d ma = 0.5 * (a0 + a1);
    const double ra = 0.5 * (a1 - a0).norm() + ca.radius;
    for (const HandCapsule& cb : row.capsules_b) {
      if (excluded(ca.link, cb.link)) continue;
      const Vector3d b0 = st.X_PL[cb.link] * cb.a_L, b1 = st.X_PL[cb.link] * cb.b_L;
      const double rb = 0.5 * (b1 - b0).norm() + cb.radius;
      if ((ma - 0.5 * (b0 + b1)).norm() - ra - rb > B) continue;
      double u = 0, v = 0;
      closestSegmentParameters(a0, a1, b0, b1, u, v);
      const Vector3d pa = a0 + u * (a1 - a0), pb = b0 + v * (b1 - b0);
      const Vector3d diff = pa - pb;
      const double len = diff.norm();
      const double d = len - ca.radius - cb.radius;
      if (d > B || len < 1e-12) continue;
      terms.push_back({d, ca.link, cb.link, diff / len, pa, pb});
    }
  }
  spheresVsPieces(row.spheres_a, row.clusters_a, row.pieces_b);
  spheresVsPieces(row.spheres_b, row.clusters_b, row.pieces_a);
}

void PenetrationConstraints::excludeOverlapping(const HandState& state) {
  PoseContext pose;
  pose.state = &state;
  std::vector<Term> terms;
  for (PenetrationRow& row : rows_) {
    if (row.kind != PenetrationRow::Kind::kSelf) continue;
    terms.clear();
    selfTerms(row, pose, terms);
    for (const Term& term : terms)
      if (term.d < 0.0)
        row.excluded_pairs.emplace_back(std::min(term.link_a, term.link_b),
                                        std::max(term.link_a, term.link_b));
    std::sort(row.excluded_pairs.begin(), row.excluded_pairs.end());
    row.excluded_pairs.erase(std::unique(row.excluded_pairs.begin(), row.excluded_pairs.end()),
                             row.excluded_pairs.end());
  }
}

double PenetrationConstraints::evaluate(
    int r, const PoseContext& pose, const RowColumns& cols,
    Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> grad, bool with_grad,
    Buffers& buffers) const {
  const PenetrationRow& row = rows_[r];
  std::vector<Term>& terms = buffers.terms;
  std::vector<Vector3d>& force = buffers.force;
  std::vector<Vector3d>& moment = buffers.moment;
  std::vector<int>& touched = buffers.touched;
  terms.clear();
  if (row.kind == PenetrationRow::Kind::kObject)
    objectTerms(row, pose, terms);
  else
    selfTerms(row, pose, terms);
  const double t = settings_.temperature, B = settings_.band;
  // Soft minimum over the terms and the cap B.
  double dmin = B;
  for (const Term& term : terms) dmin = std::min(dmin, term.d);
  double Z = std::exp(-(B - dmin) / t);
  for (const Term& term : terms) Z += std::exp(-(term.d - dmin) / t);
  const double value = dmin - t * std::log(Z);
  if (!with_grad) return value;

  const bool object_row = row.kind == PenetrationRow::Kind::kObject;
  touched.clear();
  Vector3d f_world = Vector3d::Zero();
  std::array<double, 3> rot{0.0, 0.0, 0.0};
  auto add = [&](int link, double w, const Vector3d& g_P, const Vector3d& p_P, bool object) {
    if (force[link].isZero(0.0) && moment[link].isZero(0.0)) touched.push_back(link);
    force[link] += w * g_P;
    moment[link] += w * p_P.cross(g_P);
    if (object) {
      const Vector3d g_W = pose.R * g_P;
      f_world += w * g_W;
      for (int i = 0; i < pose.n_rot; ++i) rot[i] += w * g_W.dot((*pose.dR)[i] * p_P);
    }
  };
  for (const Term& term : terms) {
    const double excess = term.d - dmin;
    if (excess > 40.0 * t) continue;
    const double w = std::exp(-excess / t) / Z;
    add(term.link_a, w, term.g_P, term.p_P, object_row);
    if (term.link_b >= 0) add(term.link_b, w, -term.g_P, term.p_Pb, false);
  }
  // d softmin / dq_j = sum_i w_i g_i . (a_j x (p_i - o_j)) = a_j . (M - o_j x F), per link.
  for (const int link : touched) {
    const Vector3d F = force[link], M = moment[link];
    for (const PathJoint& pj : link_path_[link]) {
      const Vector3d& a = pose.state->axis_P[pj.joint];
      const Vector3d& o = pose.state->origin_P[pj.joint];
      grad(cols.q + pj.dof) += pj.multiplier * a.dot(M - o.cross(F));
    }
    force[link].setZero();
    moment[link].setZero();
  }
  if (row.kind == PenetrationRow::Kind::kObject) {
    const int n_trans = pose.planar ? 2 : 3;
    for (int k = 0; k < n_trans; ++k) grad(cols.palm + k) += f_world(k);
    for (int i = 0; i < pose.n_rot; ++i)
      grad(cols.palm + cols.palm_size - pose.n_rot + i) += rot[i];
  }
  return value;
}

}  // namespace prehensile::internal
