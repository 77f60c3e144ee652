// FCL stays in this file (its headers cost about 7 s per file); mesh files are read by
// support/mesh_file.cpp. See
// geometry_checker.hpp for what is measured and how.

#include "support/geometry_checker.hpp"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/ellipsoid.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>

#include "support/json_access.hpp"
#include "support/mesh_file.hpp"
#include "support/urdf_model.hpp"

namespace prehensile::checker {
namespace {

namespace fs = std::filesystem;
using Eigen::AlignedBox3d;
using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;
using nlohmann::json;
using Triangles = std::vector<Eigen::Vector3i>;
using GeometryPtr = std::shared_ptr<fcl::CollisionGeometryd>;
using Bvh = fcl::BVHModel<fcl::OBBRSSd>;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

std::string num(double v) { return formatNumber(v, 4); }

// ---- JSON access (the checker reads the document itself) ----

VectorXd numbers(const json& j, const std::string& where, int size = -1) {
  if (j.is_number() && size <= 1) return VectorXd::Constant(1, j.get<double>());
  if (!j.is_array() || (size >= 0 && static_cast<int>(j.size()) != size)) {
    throw FileError(where + ": expected " +
                    (size < 0 ? std::string("an array") : std::to_string(size) + " numbers"));
  }
  VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) {
    if (!j[i].is_number()) throw FileError(where + "/" + std::to_string(i) + ": not a number");
    v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  }
  if (!v.allFinite()) throw FileError(where + ": not finite");
  return v;
}

// ---- Triangle meshes: FCL box tree for distances, own winding-number inside test ----

/// Inside test of a closed, outward-oriented triangle surface: the winding number along three
/// rays in generic directions (an exit counts +1, an entry -1), each ray's candidate triangles
/// found in a grid of the triangles projected across it. A point is inside when at least two
/// rays see a positive winding number, so one ray grazing an edge cannot flip the answer, and
/// overlapping closed shells (the mug's handle sunk into its wall) act as their union.
class WindingIndex {
 public:
  WindingIndex(const std::vector<Vector3d>& v, const Triangles& t) {
    const std::array<Vector3d, 3> dirs = {Vector3d(1.0, std::sqrt(2.0), std::sqrt(3.0)),
                                          Vector3d(-std::sqrt(5.0), 1.0, std::sqrt(7.0)),
                                          Vector3d(std::sqrt(3.0), -std::sqrt(11.0), 1.0)};
    const int g = std::clamp(static_cast<int>(std::sqrt(static_cast<double>(t.size()))), 1, 256);
    for (std::size_t k = 0; k < 3; ++k) {
      Ray& r = rays_[k];
      r.d = dirs[k].normalized();
      r.u = r.d.unitOrthogonal();
      r.w = r.d.cross(r.u);
      Eigen::AlignedBox2d box;
      for (const Vector3d& p : v) box.extend(Eigen::Vector2d(r.u.dot(p), r.w.dot(p)));
      r.u0 = box.min().x();
      r.w0 = box.min().y();
      r.u1 = box.max().x();
      r.w1 = box.max().y();
      r.cell = std::max(box.sizes().maxCoeff() / g, 1e-300);
      r.nu = static_cast<int>(box.sizes().x() / r.cell) + 1;
      r.nw = static_cast<int>(box.sizes().y() / r.cell) + 1;
      r.cells.assign(static_cast<std::size_t>(r.nu) * static_cast<std::size_t>(r.nw), {});
      for (std::size_t i = 0; i < t.size(); ++i) {
        Eigen::AlignedBox2d tb;
        for (int c = 0; c < 3; ++c) {
          const Vector3d& p = v[static_cast<std::size_t>(t[i][c])];
          tb.extend(Eigen::Vector2d(r.u.dot(p), r.w.dot(p)));
        }
        const auto [iu0, iw0] = r.index(tb.min().x(), tb.min().y());
        const auto [iu1, iw1] = r.index(tb.max().x(), tb.max().y());
        for (int a = iu0; a <= iu1; ++a) {
          for (int b = iw0; b <= iw1; ++b) r.at(a, b).push_back(static_cast<int>(i));
        }
      }
    }
  }

  bool inside(const std::vector<Vector3d>& v, const Triangles& t, const Vector3d& p) const {
    int votes = 0;
    for (const Ray& r : rays_) {
      const double pu = r.u.dot(p), pw = r.w.dot(p);
      if (pu < r.u0 || pw < r.w0 || pu > r.u1 || pw > r.w1) continue;  // the ray misses all
      const auto [iu, iw] = r.index(pu, pw);
      int winding = 0;
      for (const int i : r.cells[static_cast<std::size_t>(iu) * static_cast<std::size_t>(r.nw) +
                                 static_cast<std::size_t>(iw)]) {
        const Eigen::Vector3i& tri = t[static_cast<std::size_t>(i)];
        const Vector3d& a = v[static_cast<std::size_t>(tri[0])];
        const Vector3d e1 = v[static_cast<std::size_t>(tri[1])] - a;
        const Vector3d e2 = v[static_cast<std::size_t>(tri[2])] - a;
        // Moeller-Trumbore; det = -d . (e1 x e2), so det < 0 is an exit.
        const Vector3d pv = r.d.cross(e2);
        const double det = e1.dot(pv);
        if (det == 0.0) continue;
        const Vector3d s = p - a;
        const double bu = s.dot(pv) / det;
        if (bu < 0.0 || bu > 1.0) continue;
        const Vector3d qv = s.cross(e1);
        const double bv = r.d.dot(qv) / det;
        if (bv < 0.0 || bu + bv > 1.0) continue;
        if (e2.dot(qv) / det <= 0.0) continue;
        winding += det < 0.0 ? 1 : -1;
      }
      if (winding > 0) ++votes;
    }
    return votes >= 2;
  }

 private:
  struct Ray {
    Vector3d d, u, w;  // direction, and a basis of the plane across it
    double u0 = 0.0, w0 = 0.0, u1 = 0.0, w1 = 0.0, cell = 1.0;
    int nu = 1, nw = 1;
    std::vector<std::vector<int>> cells;
    std::pair<int, int> index(double pu, double pw) const {
      return {std::clamp(static_cast<int>((pu - u0) / cell), 0, nu - 1),
              std::clamp(static_cast<int>((pw - w0) / cell), 0, nw - 1)};
    }
    std::vector<int>& at(int a, int b) {
      return cells[static_cast<std::size_t>(a) * static_cast<std::size_t>(nw) +
                   static_cast<std::size_t>(b)];
    }
  };
  std::array<Ray, 3> rays_;
};

struct MeshData {
  std::vector<Vector3d> vertices;
  Triangles triangles;
  std::shared_ptr<Bvh> bvh;
  std::optional<WindingIndex> winding;  // closed meshes only
  bool convex = false;                  // closed, and no vertex beyond any face's plane
  // Kept placed at the origin: a CollisionObject recomputes its box over every vertex when
  // made, too slow to repeat for each sample point of the depth estimate.
  std::unique_ptr<fcl::CollisionObjectd> bvh_object, point_object;

  /// Unsigned distance from p (mesh frame) to the nearest triangle.
  double distance(const Vector3d& p) const {
    point_object->setTranslation(p);
    point_object->computeAABB();
    fcl::DistanceRequestd request;
    fcl::DistanceResultd result;
    fcl::distance(point_object.get(), bvh_object.get(), request, result);
    return result.min_distance;
  }
};

/// `closed`: a closed surface, oriented outwards here and given the winding-number index.
/// Tessellations of solids with a formula for their inside need neither.
std::shared_ptr<const MeshData> makeMesh(std::vector<Vector3d> vertices, Triangles triangles,
                                         bool closed) {
  if (triangles.empty()) throw FileError("a mesh without triangles");
  auto m = std::make_shared<MeshData>();
  if (closed) {
    // The winding signs assume outward faces: flip a mesh of negative volume.
    double volume = 0.0;
    for (const Eigen::Vector3i& t : triangles) {
      volume += vertices[static_cast<std::size_t>(t[0])].dot(
          vertices[static_cast<std::size_t>(t[1])].cross(vertices[static_cast<std::size_t>(t[2])]));
    }
    if (volume < 0.0) {
      for (Eigen::Vector3i& t : triangles) std::swap(t[1], t[2]);
    }
  }
  m->vertices = std::move(vertices);
  m->triangles = std::move(triangles);
  m->bvh = std::make_shared<Bvh>();
  std::vector<fcl::Triangle> tris;
  tris.reserve(m->triangles.size());
  for (const Eigen::Vector3i& t : m->triangles) {
    tris.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                      static_cast<std::size_t>(t[2]));
  }
  m->bvh->beginModel(static_cast<int>(tris.size()), static_cast<int>(m->vertices.size()));
  m->bvh->addSubModel(m->vertices, tris);
  m->bvh->endModel();
  m->bvh->computeLocalAABB();
  if (closed) {
    m->winding.emplace(m->vertices, m->triangles);
    // Convex meshes (boxes) get the exact depth of convex pairs. Quadratic, so only for
    // meshes small enough to test every vertex against every face.
    if (m->triangles.size() * m->vertices.size() <= 50'000'000) {
      AlignedBox3d box;
      for (const Vector3d& v : m->vertices) box.extend(v);
      const double eps = 1e-9 * box.diagonal().norm();
      m->convex = std::all_of(m->triangles.begin(), m->triangles.end(), [&](const auto& t) {
        const Vector3d& a = m->vertices[static_cast<std::size_t>(t[0])];
        const Vector3d n = (m->vertices[static_cast<std::size_t>(t[1])] - a)
                               .cross(m->vertices[static_cast<std::size_t>(t[2])] - a);
        if (n.norm() == 0.0) return true;  // a degenerate face bounds nothing
        const Vector3d u = n.normalized();
        return std::all_of(m->vertices.begin(), m->vertices.end(),
                           [&](const Vector3d& v) { return u.dot(v - a) <= eps; });
      });
    }
  }
  m->bvh_object = std::make_unique<fcl::CollisionObjectd>(m->bvh);
  m->point_object = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Sphered>(0.0));
  return m;
}

/// A mesh file (support/mesh_file.hpp) as a solid to measure against.
std::shared_ptr<const MeshData> loadMeshFile(const fs::path& path, const Vector3d& scale) {
  MeshFile file = readMeshFile(path, scale);
  if (file.triangles.empty()) throw FileError("the mesh " + path.string() + " holds no triangles");
  return makeMesh(std::move(file.vertices), std::move(file.triangles), true);
}

/// A grid surface: rings j = 1..nv-1 of nu points, one pole before and one after (the
/// tessellation of a solid whose inside has a formula).
std::shared_ptr<const MeshData> gridSurface(int nu, int nv, const auto& point) {
  std::vector<Vector3d> v{point(0.0, 0.0)};
  for (int j = 1; j < nv; ++j) {
    for (int i = 0; i < nu; ++i) v.push_back(point(2 * kPi * i / nu, kPi * j / nv));
  }
  v.push_back(point(0.0, kPi));
  const int last = static_cast<int>(v.size()) - 1;
  const auto idx = [&](int i, int j) { return 1 + (j - 1) * nu + (i % nu); };
  Triangles t;
  for (int i = 0; i < nu; ++i) t.emplace_back(0, idx(i, 1), idx(i + 1, 1));
  for (int j = 1; j < nv - 1; ++j) {
    for (int i = 0; i < nu; ++i) {
      t.emplace_back(idx(i, j), idx(i, j + 1), idx(i + 1, j + 1));
      t.emplace_back(idx(i, j), idx(i + 1, j + 1), idx(i + 1, j));
    }
  }
  for (int i = 0; i < nu; ++i) t.emplace_back(last, idx(i + 1, nv - 1), idx(i, nv - 1));
  return makeMesh(std::move(v), std::move(t), false);
}

double spow(double x, double e) { return std::copysign(std::pow(std::abs(x), e), x); }

// ---- Solids: a hand collision shape or the object, with the checker's own formulas ----

struct Solid {
  enum class Kind { kBox, kSphere, kCylinder, kEllipsoid, kPrism, kSuperquadric, kMesh };
  Kind kind = Kind::kBox;
  /// Box: half sides; sphere: (r); cylinder: (r, half length), axis z; ellipsoid and
  /// superquadric: semi-axes; prism: (a, b, half height), the ellipse in x-y.
  Vector3d dims = Vector3d::Zero();
  double e1 = 1.0, e2 = 1.0;  // superquadric exponents
  /// Meshes: the surface. Ellipsoid, prism, superquadric: a fine tessellation, for the
  /// distance of a sample point to the surface and for surface samples.
  std::shared_ptr<const MeshData> mesh;
  bool closed = true;  // false for a mesh cut by the tip exclusion: no inside test
  GeometryPtr geometry;
  Isometry3d X = Isometry3d::Identity();                  // shape frame -> world (or link) frame
  mutable std::shared_ptr<fcl::CollisionObjectd> object;  // made once, moved to X on use

  fcl::CollisionObjectd& fcl() const {
    if (!object) {
      object = std::make_shared<fcl::CollisionObjectd>(geometry, X);
    } else {
      object->setTransform(X);
      object->computeAABB();
    }
    return *object;
  }

  /// Convex, with a support function: the primitives, and closed meshes found convex.
  bool convex() const {
    if (kind == Kind::kMesh) return closed && mesh->convex;
    return kind != Kind::kSuperquadric;
  }
  /// FCL models only the surface (meshes, the tessellated superquadric).
  bool surfaceOnly() const { return kind == Kind::kMesh || kind == Kind::kSuperquadric; }

  double minDimension() const {
    switch (kind) {
      case Kind::kBox:
        return 2.0 * dims.minCoeff();
      case Kind::kSphere:
        return 2.0 * dims.x();
      case Kind::kCylinder:
        return 2.0 * std::min(dims.x(), dims.y());
      case Kind::kPrism:
        return 2.0 * std::min(dims.x(), dims.y());
      case Kind::kEllipsoid:
      case Kind::kSuperquadric:
        return 2.0 * dims.minCoeff();
      case Kind::kMesh: {
        AlignedBox3d box;
        for (const Vector3d& p : mesh->vertices) box.extend(p);
        return box.sizes().minCoeff();
      }
    }
    return 0.0;
  }

  /// A point of the solid, for the nesting test when no surfaces cross.
  Vector3d anyPoint() const {
    return kind == Kind::kMesh ? mesh->vertices.front() : Vector3d::Zero();
  }

  bool inside(const Vector3d& p) const {  // p in the shape frame
    switch (kind) {
      case Kind::kBox:
        return (p.cwiseAbs() - dims).maxCoeff() <= 0.0;
      case Kind::kSphere:
        return p.norm() <= dims.x();
      case Kind::kCylinder:
        return std::hypot(p.x(), p.y()) <= dims.x() && std::abs(p.z()) <= dims.y();
      case Kind::kEllipsoid:
        return p.cwiseQuotient(dims).squaredNorm() <= 1.0;
      case Kind::kPrism:
        return std::pow(p.x() / dims.x(), 2) + std::pow(p.y() / dims.y(), 2) <= 1.0 &&
               std::abs(p.z()) <= dims.z();
      case Kind::kSuperquadric: {
        // (|x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1) <= 1
        const Vector3d r = p.cwiseQuotient(dims).cwiseAbs();
        const double xy = std::pow(r.x(), 2.0 / e2) + std::pow(r.y(), 2.0 / e2);
        return std::pow(xy, e2 / e1) + std::pow(r.z(), 2.0 / e1) <= 1.0;
      }
      case Kind::kMesh:
        return closed && mesh->winding->inside(mesh->vertices, mesh->triangles, p);
    }
    return false;
  }

  /// Distance from an inside point (shape frame) to the surface.
  double depth(const Vector3d& p) const {
    switch (kind) {
      case Kind::kBox:
        return (dims - p.cwiseAbs()).minCoeff();
      case Kind::kSphere:
        return dims.x() - p.norm();
      case Kind::kCylinder:
        return std::min(dims.x() - std::hypot(p.x(), p.y()), dims.y() - std::abs(p.z()));
      default:
        return mesh->distance(p);
    }
  }

  /// Surface points (shape frame) within about `radius` of `c` (a superset), `h` apart.
  void samples(double h, const Vector3d& c, double radius, std::vector<Vector3d>& out) const;
};

// Points of a segment [lo, hi] split into n >= 1 steps, ends included.
template <typename F>
void steps(double lo, double hi, double h, F f) {
  const int n = std::max(1, static_cast<int>(std::ceil((hi - lo) / h)));
  for (int i = 0; i <= n; ++i) f(lo + (hi - lo) * i / n);
}

// Recursive longest-edge bisection of a triangle down to edges of h, pruned by a box.
void triangleSamples(const Vector3d& a, const Vector3d& b, const Vector3d& c, double h,
                     const AlignedBox3d& window, int depth, std::vector<Vector3d>& out) {
  AlignedBox3d box(a);
  box.extend(b);
  box.extend(c);
  if (!box.intersects(window)) return;
  const double ab = (b - a).norm(), bc = (c - b).norm(), ca = (a - c).norm();
  if (std::max({ab, bc, ca}) <= h || depth >= 48) {
    out.push_back(a);
    out.push_back(b);
    out.push_back(c);
    out.push_back((a + b + c) / 3.0);
    return;
  }
  if (ab >= bc && ab >= ca) {
    const Vector3d m = 0.5 * (a + b);
    triangleSamples(a, m, c, h, window, depth + 1, out);
    triangleSamples(m, b, c, h, window, depth + 1, out);
  } else if (bc >= ca) {
    const Vector3d m = 0.5 * (b + c);
    triangleSamples(a, b, m, h, window, depth + 1, out);
    triangleSamples(a, m, c, h, window, depth + 1, out);
  } else {
    const Vector3d m = 0.5 * (c + a);
    triangleSamples(a, b, m, h, window, depth + 1, out);
    triangleSamples(m, b, c, h, window, depth + 1, out);
  }
}

void Solid::samples(double h, const Vector3d& c, double radius, std::vector<Vector3d>& out) const {
  const double R = radius;
  switch (kind) {
    case Kind::kBox:
      for (int k = 0; k < 3; ++k) {
        for (const double side : {-1.0, 1.0}) {
          const double plane = side * dims[k];
          if (std::abs(c[k] - plane) > R) continue;
          const int i = (k + 1) % 3, j = (k + 2) % 3;
          const double lo_i = std::max(-dims[i], c[i] - R), hi_i = std::min(dims[i], c[i] + R);
          const double lo_j = std::max(-dims[j], c[j] - R), hi_j = std::min(dims[j], c[j] + R);
          if (lo_i > hi_i || lo_j > hi_j) continue;
          steps(lo_i, hi_i, h, [&](double x) {
            steps(lo_j, hi_j, h, [&](double y) {
              Vector3d p;
              p[k] = plane;
              p[i] = x;
              p[j] = y;
              out.push_back(p);
            });
          });
        }
      }
      return;
    case Kind::kCylinder: {
      const double r = dims.x(), H = dims.y();
      const double z_lo = std::max(-H, c.z() - R), z_hi = std::min(H, c.z() + R);
      const double rho = std::hypot(c.x(), c.y());
      double half = kPi;  // angular half-width of the window on the side
      if (rho > 0.0) {
        const double cos_half = (r * r + rho * rho - R * R) / (2.0 * r * rho);
        half = cos_half >= 1.0 ? -1.0 : cos_half <= -1.0 ? kPi : std::acos(cos_half);
      }
      if (z_lo <= z_hi && half >= 0.0) {
        const double t0 = std::atan2(c.y(), c.x());
        const int n = std::max(8, static_cast<int>(std::ceil(2.0 * half * r / h)));
        for (int a = 0; a <= n; ++a) {
          const double t = t0 - half + 2.0 * half * a / n;
          steps(z_lo, z_hi, h,
                [&](double z) { out.emplace_back(r * std::cos(t), r * std::sin(t), z); });
        }
      }
      for (const double side : {-1.0, 1.0}) {
        if (std::abs(c.z() - side * H) > R) continue;
        const double x_lo = std::max(-r, c.x() - R), x_hi = std::min(r, c.x() + R);
        const double y_lo = std::max(-r, c.y() - R), y_hi = std::min(r, c.y() + R);
        if (x_lo > x_hi || y_lo > y_hi) continue;
        steps(x_lo, x_hi, h, [&](double x) {
          steps(y_lo, y_hi, h, [&](double y) {
            if (x * x + y * y <= r * r) out.emplace_back(x, y, side * H);
          });
        });
      }
      return;
    }
    case Kind::kSphere: {
      const double r = dims.x(), cn = c.norm();
      double cos_a = -1.0;  // the window's angular radius on the sphere, about c
      if (cn > 0.0) cos_a = std::clamp((r * r + cn * cn - R * R) / (2.0 * r * cn), -1.0, 2.0);
      if (cos_a > 1.0) return;
      if (cos_a < 0.5) {
        // Wide window: a Fibonacci lattice over the whole sphere.
        const int n = 8 + static_cast<int>(std::ceil(4.0 * kPi * r * r / (h * h)));
        const double golden = kPi * (3.0 - std::sqrt(5.0));
        for (int i = 0; i < n; ++i) {
          const double z = 1.0 - (2.0 * i + 1.0) / n, s = std::sqrt(1.0 - z * z);
          out.emplace_back(r * s * std::cos(golden * i), r * s * std::sin(golden * i), r * z);
        }
        return;
      }
      // Narrow window: a grid on the tangent plane at c's direction, projected on the sphere.
      const Vector3d d = c / cn, t1 = d.unitOrthogonal(), t2 = d.cross(t1);
      const double tan_a = std::sqrt(1.0 - cos_a * cos_a) / cos_a;
      steps(-tan_a, tan_a, h / r, [&](double u) {
        steps(-tan_a, tan_a, h / r,
              [&](double v) { out.push_back(r * (d + u * t1 + v * t2).normalized()); });
      });
      return;
    }
    default: {
      const AlignedBox3d window(c - Vector3d::Constant(R), c + Vector3d::Constant(R));
      for (const Eigen::Vector3i& t : mesh->triangles) {
        triangleSamples(mesh->vertices[static_cast<std::size_t>(t[0])],
                        mesh->vertices[static_cast<std::size_t>(t[1])],
                        mesh->vertices[static_cast<std::size_t>(t[2])], h, window, 0, out);
      }
      return;
    }
  }
}

Solid boxSolid(const Vector3d& full) {
  Solid s;
  s.kind = Solid::Kind::kBox;
  s.dims = 0.5 * full;
  s.geometry = std::make_shared<fcl::Boxd>(full.x(), full.y(), full.z());
  return s;
}
Solid cylinderSolid(double r, double length) {
  Solid s;
  s.kind = Solid::Kind::kCylinder;
  s.dims = Vector3d(r, 0.5 * length, 0.0);
  s.geometry = std::make_shared<fcl::Cylinderd>(r, length);
  return s;
}
Solid sphereSolid(double r) {
  Solid s;
  s.kind = Solid::Kind::kSphere;
  s.dims = Vector3d(r, 0.0, 0.0);
  s.geometry = std::make_shared<fcl::Sphered>(r);
  return s;
}
Solid meshSolid(std::shared_ptr<const MeshData> mesh, bool closed) {
  Solid s;
  s.kind = Solid::Kind::kMesh;
  s.mesh = std::move(mesh);
  s.closed = closed;
  s.geometry = s.mesh->bvh;
  return s;
}

// ---- Signed distance of two placed solids ----

/// FCL's distance of two solids that do not overlap (GJK, exact for primitives and meshes).
double fclDistance(const Solid& a, const Solid& b) {
  fcl::DistanceRequestd request;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::DistanceResultd result;
  fcl::distance(&a.fcl(), &b.fcl(), request, result);
  return result.min_distance;
}

bool fclOverlap(const Solid& a, const Solid& b) {
  fcl::CollisionRequestd request(1, false);
  fcl::CollisionResultd result;
  fcl::collide(&a.fcl(), &b.fcl(), request, result);
  return result.isCollision();
}

/// Deepest sample of `from` inside `into`: the largest distance to `into`'s surface of a
/// sample of from's surface that lies inside `into`, sampled `h` apart near `c` (world).
struct Deepest {
  double depth = 0.0;
  Vector3d at = Vector3d::Zero();  // world
};
Deepest deepestSample(const Solid& from, const Solid& into, double h, const Vector3d& c,
                      double radius) {
  Deepest best;
  if (!into.closed) return best;
  std::vector<Vector3d> pts;
  from.samples(h, from.X.inverse() * c, radius, pts);
  const Isometry3d X_into_from = into.X.inverse() * from.X;
  for (const Vector3d& p : pts) {
    const Vector3d q = X_into_from * p;
    if (!into.inside(q)) continue;
    const double d = into.depth(q);
    if (d > best.depth) best = {d, from.X * p};
  }
  return best;
}

/// Penetration depth of two overlapping solids (the estimate of geometry_checker.hpp): both
/// directions over the overlap of their boxes, then each refined 8 times finer around its
/// deepest sample.
double penetrationEstimate(const Solid& a, const Solid& b, double h) {
  const fcl::AABBd& ba = a.fcl().getAABB();
  const fcl::AABBd& bb = b.fcl().getAABB();
  Vector3d lo = ba.min_.cwiseMax(bb.min_), hi = ba.max_.cwiseMin(bb.max_);
  hi = hi.cwiseMax(lo);  // touching boxes: a flat window
  const Vector3d c = 0.5 * (lo + hi);
  const double radius = 0.5 * (hi - lo).norm() + h;
  double depth = 0.0;
  for (const auto& [from, into] : {std::pair{&a, &b}, std::pair{&b, &a}}) {
    const Deepest coarse = deepestSample(*from, *into, h, c, radius);
    if (coarse.depth <= 0.0) continue;
    const Deepest fine = deepestSample(*from, *into, h / 8.0, coarse.at, 2.0 * h);
    depth = std::max({depth, coarse.depth, fine.depth});
  }
  return depth;
}

/// Support function max over the solid of u . x (world frame) of a convex primitive.
double support(const Solid& s, const Vector3d& u) {
  const Vector3d v = s.X.linear().transpose() * u;
  const double c = u.dot(s.X.translation());
  const Vector3d& d = s.dims;
  switch (s.kind) {
    case Solid::Kind::kBox:
      return c + d.dot(v.cwiseAbs());
    case Solid::Kind::kSphere:
      return c + d.x() * v.norm();
    case Solid::Kind::kCylinder:
      return c + d.y() * std::abs(v.z()) + d.x() * std::hypot(v.x(), v.y());
    case Solid::Kind::kEllipsoid:
      return c + v.cwiseProduct(d).norm();
    case Solid::Kind::kPrism:  // the exact elliptic prism, not FCL's polygon
      return c + std::hypot(d.x() * v.x(), d.y() * v.y()) + d.z() * std::abs(v.z());
    case Solid::Kind::kMesh: {  // a convex mesh: its farthest vertex
      double h = -kInf;
      for (const Vector3d& p : s.mesh->vertices) h = std::max(h, v.dot(p));
      return c + h;
    }
    default:
      throw std::logic_error("support of a non-convex solid");
  }
}

/// Penetration depth of two overlapping convex solids (primitives, convex meshes): the
/// distance from the origin to the boundary of their Minkowski difference, min over unit u
/// of h_a(u) + h_b(-u). The function has several local minima on the sphere (a box's faces),
/// so it is minimised from the best of 2000 spread directions and the shapes' own axes, each
/// refined by a compass search on the sphere down to 1e-10 rad (on the circle of the prism's
/// plane for the planar object).
double convexPenetration(const Solid& a, const Solid& b) {
  const auto F = [&](const Vector3d& u) { return support(a, u) + support(b, -u); };
  // Against the planar object's prism, far taller than the hand, the deepest way out is
  // always sideways (any vertical part of u costs the prism's height): search the prism's
  // plane only. On the sphere a compass search creeps for ever along the sharp valley the
  // height makes (|u_z| times a huge half-height).
  const Solid* prism = a.kind == Solid::Kind::kPrism   ? &a
                       : b.kind == Solid::Kind::kPrism ? &b
                                                       : nullptr;
  std::vector<std::pair<double, Vector3d>> starts;
  const auto add = [&](const Vector3d& u) {
    if (u.norm() > 1e-12) starts.emplace_back(F(u.normalized()), u.normalized());
  };
  constexpr int kSpread = 2000;
  const double golden = kPi * (3.0 - std::sqrt(5.0));
  if (prism) {
    const Vector3d e1 = prism->X.linear().col(0), e2 = prism->X.linear().col(1);
    for (int i = 0; i < kSpread; ++i) {
      const double t = 2.0 * kPi * i / kSpread;
      add(std::cos(t) * e1 + std::sin(t) * e2);
    }
  } else {
    for (int i = 0; i < kSpread; ++i) {
      const double z = 1.0 - (2.0 * i + 1.0) / kSpread, r = std::sqrt(1.0 - z * z);
      add(Vector3d(r * std::cos(golden * i), r * std::sin(golden * i), z));
    }
    for (const Solid* s : {&a, &b}) {
      for (int k = 0; k < 3; ++k) {
        add(s->X.linear().col(k));
        add(-s->X.linear().col(k));
      }
    }
    add(b.X.translation() - a.X.translation());
    add(a.X.translation() - b.X.translation());
  }
  const std::size_t keep = std::min<std::size_t>(8, starts.size());
  std::partial_sort(starts.begin(), starts.begin() + static_cast<std::ptrdiff_t>(keep),
                    starts.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  double best = kInf;
  for (std::size_t i = 0; i < keep; ++i) {
    auto [f, u] = starts[i];
    // At most this many moves at one step size: a kink (a box's edge) can otherwise make the
    // search zig-zag with ever smaller gains.
    constexpr int kMovesPerStep = 200;
    int moves = 0;
    for (double step = 0.05; step > 1e-10;) {
      bool moved = false;
      if (prism) {
        const Vector3d n = prism->X.linear().col(2), t = n.cross(u).normalized();
        for (const double sign : {1.0, -1.0}) {
          const Vector3d w = (std::cos(step) * u + sign * std::sin(step) * t).normalized();
          const double fw = F(w);
          if (fw < f) {
            f = fw;
            u = w;
            moved = true;
            break;
          }
        }
      } else {
        const Vector3d t1 = u.unitOrthogonal(), t2 = u.cross(t1);
        for (int k = 0; k < 8; ++k) {
          const double t = kPi * k / 4.0;
          const Vector3d w = (u + step * (std::cos(t) * t1 + std::sin(t) * t2)).normalized();
          const double fw = F(w);
          if (fw < f) {
            f = fw;
            u = w;
            moved = true;
          }
        }
      }
      if (!moved || ++moves >= kMovesPerStep) {
        step *= 0.5;
        moves = 0;
      }
    }
    best = std::min(best, f);
  }
  return std::max(best, 0.0);
}

/// Signed distance (negative: minus the penetration depth) of two solids placed in the world.
/// FCL says whether they overlap and how far apart they are; its own signed distance is not
/// used: Debian's libfcl 0.7 aborts on an assertion in its EPA on some primitive pairs (a
/// phalanx cylinder against a cylinder object) and is unreliable with meshes.
double signedDistance(const Solid& a, const Solid& b, double h, bool convex_meshes) {
  bool overlap = fclOverlap(a, b);
  if (!overlap && (a.surfaceOnly() || b.surfaceOnly())) {
    // FCL sees a mesh as its surface: without crossing surfaces one solid may still lie
    // wholly inside the other.
    overlap = b.inside(b.X.inverse() * (a.X * a.anyPoint())) ||
              a.inside(a.X.inverse() * (b.X * b.anyPoint()));
  }
  if (!overlap) {
    // FCL's distance reads -1 for a pair it finds in contact, which its collide may miss when
    // they barely touch (a pad tangent to the object): then it is an overlap after all.
    const double d = fclDistance(a, b);
    if (d > 0.0) return d;
  }
  const auto exact = [&](const Solid& s) {
    return s.convex() && (convex_meshes || s.kind != Solid::Kind::kMesh);
  };
  return exact(a) && exact(b) ? -convexPenetration(a, b) : -penetrationEstimate(a, b, h);
}

// ---- The object ----

std::optional<double> unitInMetres(const std::string& unit) {
  static const std::map<std::string, double> kUnits = {
      {"m", 1.0}, {"cm", 1e-2}, {"mm", 1e-3}, {"um", 1e-6}, {"in", 0.0254}, {"ft", 0.3048}};
  auto it = kUnits.find(unit);
  if (it == kUnits.end()) return std::nullopt;
  return it->second;
}

/// The object of the file, placed in the world at the origin (the object frame is the world).
Solid readObject(const json& o, const fs::path& repo_root, const fs::path& solution_dir,
                 const std::string& hand_unit) {
  const std::string type = field(o, "type", "/object").get<std::string>();
  const auto dim = [&](const std::string& key, int n) {
    const VectorXd v = numbers(field(o, key, "/object"), "/object/" + key, n);
    if (!(v.minCoeff() > 0.0)) throw FileError("/object/" + key + ": not positive");
    return v;
  };
  Solid s;
  if (type == "ellipse" || type == "circle") {
    // The planar object as a prism far taller than anything of the hand, as an FCL convex of
    // 2048 sides (its chords lie within 2e-6 of the ellipse's size of the curve).
    double a = 0.0, b = 0.0;
    if (type == "ellipse") {
      const VectorXd ab = dim("semi_axes", 2);
      a = ab[0];
      b = ab[1];
    } else {
      a = b = dim("radius", 1)[0];
    }
    const double H = 100.0 * std::max(a, b);
    s.kind = Solid::Kind::kPrism;
    s.dims = Vector3d(a, b, H);
    constexpr int kSides = 2048;
    auto verts = std::make_shared<std::vector<Vector3d>>();
    for (const double z : {-H, H}) {
      for (int i = 0; i < kSides; ++i) {
        const double t = 2.0 * kPi * i / kSides;
        verts->emplace_back(a * std::cos(t), b * std::sin(t), z);
      }
    }
    auto faces = std::make_shared<std::vector<int>>();
    for (int i = 0; i < kSides; ++i) {
      const int j = (i + 1) % kSides;
      faces->insert(faces->end(), {4, i, j, kSides + j, kSides + i});
    }
    faces->push_back(kSides);
    for (int i = kSides - 1; i >= 0; --i) faces->push_back(i);
    faces->push_back(kSides);
    for (int i = 0; i < kSides; ++i) faces->push_back(kSides + i);
    s.geometry = std::make_shared<fcl::Convexd>(verts, kSides + 2, faces);
    // Tessellation for the sample estimate (mesh links only): side quads and cap fans.
    constexpr int kRing = 1024;
    std::vector<Vector3d> v;
    for (const double z : {-H, H}) {
      for (int i = 0; i < kRing; ++i) {
        const double t = 2.0 * kPi * i / kRing;
        v.emplace_back(a * std::cos(t), b * std::sin(t), z);
      }
    }
    v.emplace_back(0.0, 0.0, -H);
    v.emplace_back(0.0, 0.0, H);
    Triangles tri;
    for (int i = 0; i < kRing; ++i) {
      const int j = (i + 1) % kRing;
      tri.emplace_back(i, j, kRing + j);
      tri.emplace_back(i, kRing + j, kRing + i);
      tri.emplace_back(2 * kRing, j, i);
      tri.emplace_back(2 * kRing + 1, kRing + i, kRing + j);
    }
    s.mesh = makeMesh(std::move(v), std::move(tri), false);
  } else if (type == "ellipsoid" || type == "sphere") {
    const Vector3d axes = type == "ellipsoid" ? Vector3d(dim("semi_axes", 3))
                                              : Vector3d::Constant(dim("radius", 1)[0]);
    if (type == "sphere") {
      s = sphereSolid(axes.x());
    } else {
      s.kind = Solid::Kind::kEllipsoid;
      s.dims = axes;
      s.geometry = std::make_shared<fcl::Ellipsoidd>(axes.x(), axes.y(), axes.z());
    }
    s.mesh = gridSurface(128, 64, [&](double u, double w) {
      return Vector3d(axes.x() * std::cos(u) * std::sin(w), axes.y() * std::sin(u) * std::sin(w),
                      axes.z() * std::cos(w));
    });
  } else if (type == "cylinder") {
    // A capped cylinder along z, centred (core/src/object/cylinder.cpp's patches).
    s = cylinderSolid(dim("radius", 1)[0], dim("length", 1)[0]);
  } else if (type == "superquadric") {
    // x = a S(sin w, e1) S(cos u, e2), y = b S(sin w, e1) S(sin u, e2), z = c S(cos w, e1),
    // S(t, e) = sign(t) |t|^e; 256 x 128 quads, FCL sees the tessellation.
    s.kind = Solid::Kind::kSuperquadric;
    s.dims = dim("semi_axes", 3);
    const VectorXd e = dim("exponents", 2);
    s.e1 = e[0];
    s.e2 = e[1];
    s.mesh = gridSurface(256, 128, [&](double u, double w) {
      const double sw = spow(std::sin(w), s.e1);
      return Vector3d(s.dims.x() * sw * spow(std::cos(u), s.e2),
                      s.dims.y() * sw * spow(std::sin(u), s.e2),
                      s.dims.z() * spow(std::cos(w), s.e1));
    });
    s.geometry = s.mesh->bvh;
  } else if (type == "mesh") {
    // The file's coordinates times the scale (or the unit's ratio to the hand's), with the
    // scene's node transforms, in the world frame as they are: core does not move the mesh
    // (core/src/object/mesh_io.cpp, collect()).
    const fs::path file = field(o, "file", "/object").get<std::string>();
    double scale = 1.0;
    if (o.contains("scale")) {
      scale = numbers(o["scale"], "/object/scale", 1)[0];
    } else if (o.contains("unit")) {
      const auto fu = unitInMetres(o["unit"].get<std::string>());
      const auto hu = unitInMetres(hand_unit);
      if (!fu || !hu) throw FileError("/object/unit: unknown unit");
      scale = *fu / *hu;
    }
    std::vector<fs::path> candidates{file};
    if (file.is_relative()) candidates = {repo_root / file, solution_dir / file, file};
    fs::path found;
    for (const fs::path& p : candidates) {
      std::error_code ec;
      if (fs::is_regular_file(p, ec)) {
        found = p;
        break;
      }
    }
    if (found.empty()) throw FileError("/object/file: " + file.string() + " not found");
    s = meshSolid(loadMeshFile(found, Vector3d::Constant(scale)), true);
  } else {
    throw FileError("object type " + type + " is not known to the geometry checker");
  }
  s.geometry->computeLocalAABB();
  return s;
}

// ---- The hand ----

fs::path resolveMeshUri(const std::string& uri, const fs::path& urdf) {
  std::string path = uri;
  if (path.rfind("file://", 0) == 0) path = path.substr(7);
  if (path.rfind("package://", 0) == 0) {
    // The checker's own, plainer lookup of package NAME: a ROS_PACKAGE_PATH folder named
    // NAME or holding one, else a folder above the URDF named NAME or holding one.
    const std::string rest = path.substr(10);
    const auto slash = rest.find('/');
    if (slash == std::string::npos || slash == 0)
      throw FileError("mesh " + uri + ": not package://NAME/path");
    const std::string name = rest.substr(0, slash), inside = rest.substr(slash + 1);
    std::vector<fs::path> roots;
    if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
      std::string list = env;
      for (std::size_t a = 0, b; a <= list.size(); a = b + 1) {
        b = list.find(':', a);
        if (b == std::string::npos) b = list.size();
        if (b > a) roots.emplace_back(list.substr(a, b - a));
      }
    }
    for (fs::path d = fs::absolute(urdf).parent_path(); !d.empty(); d = d.parent_path()) {
      roots.push_back(d);
      if (d == d.root_path()) break;
    }
    for (const fs::path& r : roots) {
      std::error_code ec;
      if (r.filename() == name) return r / inside;
      if (fs::is_directory(r / name, ec)) return r / name / inside;
    }
    throw FileError("mesh " + uri + ": package '" + name + "' not found by the checker");
  }
  fs::path p(path);
  if (p.is_relative()) p = urdf.parent_path() / p;
  return p;
}

/// Axis pieces [lo, hi] of the segment [-h, h] along e from o that lie at least R from c.
std::vector<std::pair<double, double>> keptAxis(const Vector3d& o, const Vector3d& e, double h,
                                                const Vector3d& c, double R) {
  const double m = e.dot(c - o);  // the axis point nearest to c
  const double off2 = (c - o).squaredNorm() - m * m;
  if (off2 >= R * R) return {{-h, h}};
  const double w = std::sqrt(R * R - off2);
  std::vector<std::pair<double, double>> out;
  if (m - w > -h) out.emplace_back(-h, std::min(h, m - w));
  if (m + w < h) out.emplace_back(std::max(-h, m + w), h);
  return out;
}

/// What is left of a link shape (its pose X in the link frame) once the geometry whose axis
/// lies within R of the contact point c (link frame) is left out; see geometry_checker.hpp.
void trimShape(const Solid& s, const Vector3d& c, double R, std::vector<Solid>& out) {
  const double min_piece = 1e-9 * (1.0 + s.dims.maxCoeff());
  switch (s.kind) {
    case Solid::Kind::kSphere:
      if ((s.X.translation() - c).norm() >= R) out.push_back(s);
      return;
    case Solid::Kind::kCylinder:
    case Solid::Kind::kBox: {
      // The axis: a cylinder's (z, half length dims.y), or a box's longest side.
      int k = 2;
      if (s.kind == Solid::Kind::kBox) s.dims.maxCoeff(&k);
      const double half = s.kind == Solid::Kind::kBox ? s.dims[k] : s.dims.y();
      const Vector3d e = s.X.linear().col(k);
      const auto pieces = keptAxis(s.X.translation(), e, half, c, R);
      if (pieces.size() == 1 && pieces[0].first == -half && pieces[0].second == half) {
        out.push_back(s);
        return;
      }
      for (const auto& [lo, hi] : pieces) {
        if (hi - lo < min_piece) continue;
        Solid piece;
        if (s.kind == Solid::Kind::kCylinder) {
          piece = cylinderSolid(s.dims.x(), hi - lo);
        } else {
          Vector3d full = 2.0 * s.dims;
          full[k] = hi - lo;
          piece = boxSolid(full);
        }
        piece.X = s.X;
        piece.X.translation() += 0.5 * (lo + hi) * e;
        out.push_back(piece);
      }
      return;
    }
    case Solid::Kind::kMesh: {
      Triangles kept;
      for (const Eigen::Vector3i& t : s.mesh->triangles) {
        const Vector3d centroid = (s.mesh->vertices[static_cast<std::size_t>(t[0])] +
                                   s.mesh->vertices[static_cast<std::size_t>(t[1])] +
                                   s.mesh->vertices[static_cast<std::size_t>(t[2])]) /
                                  3.0;
        if ((s.X * centroid - c).norm() >= R) kept.push_back(t);
      }
      if (kept.size() == s.mesh->triangles.size()) {
        out.push_back(s);
      } else if (!kept.empty()) {
        Solid open = meshSolid(makeMesh(s.mesh->vertices, std::move(kept), false), false);
        open.X = s.X;
        out.push_back(open);
      }
      return;
    }
    default:
      out.push_back(s);
  }
}

class Hand {
 public:
  Hand(const fs::path& urdf, const std::vector<std::string>& dofs) : kin_(urdf, dofs) {
    for (const std::string& link : kin_.links()) {
      std::vector<Solid> solids;
      for (const UShape& u : kin_.collisions(link)) {
        Solid s;
        switch (u.kind) {
          case UShape::Kind::kBox:
            s = boxSolid(u.size);
            break;
          case UShape::Kind::kCylinder:
            s = cylinderSolid(u.size.x(), u.size.y());
            break;
          case UShape::Kind::kSphere:
            s = sphereSolid(u.size.x());
            break;
          case UShape::Kind::kMesh:
            s = meshSolid(loadMeshFile(resolveMeshUri(u.mesh_uri, urdf), u.mesh_scale), true);
            break;
        }
        s.X = u.origin;
        solids.push_back(s);
      }
      if (!solids.empty()) {
        shapes_[link] = solids;
        links_.push_back(link);
      }
    }
    // Rigid bodies: links joined by fixed joints are one body, named by its top link.
    for (const std::string& link : kin_.links()) {
      std::string top = link;
      while (const UJoint* j = kin_.parentJoint(top)) {
        if (j->type != UJoint::Type::kFixed) break;
        top = j->parent;
      }
      body_[link] = top;
    }
    for (const std::string& link : kin_.links()) {
      const UJoint* j = kin_.parentJoint(body_[link]);
      parent_body_[link] = j ? body_[j->parent] : std::string();
    }
    // A link's finger: the body just below the palm's (the root's) on its way to the root.
    const std::string palm = body_[kin_.root()];
    for (const std::string& link : kin_.links()) {
      std::string f = body_[link];
      while (!f.empty() && f != palm && parent_body_.at(f) != palm) f = parent_body_.at(f);
      finger_[link] = f == palm ? std::string() : f;
    }
  }

  const Kinematics& kin() const { return kin_; }
  const std::vector<std::string>& links() const { return links_; }  // with geometry
  const std::vector<Solid>& shapes(const std::string& link) const { return shapes_.at(link); }
  const std::string& finger(const std::string& link) const { return finger_.at(link); }
  bool isPalm(const std::string& link) const { return finger_.at(link).empty(); }
  bool adjacent(const std::string& a, const std::string& b) const {
    const std::string &ba = body_.at(a), &bb = body_.at(b);
    return ba == bb || parent_body_.at(a) == bb || parent_body_.at(b) == ba;
  }

  /// Largest radius of the link's cylinders and spheres (0 when it has none).
  double tipRadius(const std::string& link) const {
    double r = 0.0;
    auto it = shapes_.find(link);
    if (it == shapes_.end()) return r;
    for (const Solid& s : it->second) {
      if (s.kind == Solid::Kind::kCylinder || s.kind == Solid::Kind::kSphere) {
        r = std::max(r, s.dims.x());
      }
    }
    return r;
  }

  /// The link's shapes placed in the world: X_WP times the link's pose at q.
  std::vector<Solid> placed(const std::string& link, const Isometry3d& X_WP, const VectorXd& q,
                            const std::vector<Solid>& shapes) const {
    const Isometry3d X_WL = X_WP * kin_.pose(link, q);
    std::vector<Solid> out = shapes;
    for (Solid& s : out) s.X = X_WL * s.X;
    return out;
  }

 private:
  Kinematics kin_;
  std::map<std::string, std::vector<Solid>> shapes_;
  std::vector<std::string> links_;
  std::map<std::string, std::string> body_, parent_body_, finger_;
};

// ---- The check ----

struct Contact {
  std::string link;
  Vector3d local_point = Vector3d::Zero();
  bool pad = false;
  bool site = false;  ///< at a contact site (inner phalanx, palm), not a fingertip
};

class Checker {
 public:
  Checker(const json& doc, const fs::path& solution, const fs::path& repo_root,
          const GeometryOptions& options)
      : doc_(doc), options_(options) {
    const json& hand = field(doc, "hand", "");
    for (const auto& d : field(hand, "dofs", "/hand")) dofs_.push_back(d.get<std::string>());
    fs::path urdf = field(hand, "description", "/hand").get<std::string>();
    if (urdf.is_relative()) urdf = repo_root / urdf;
    hand_.emplace(urdf, dofs_);
    object_ = readObject(field(doc, "object", ""), repo_root, solution.parent_path(),
                         hand.value("length_unit", std::string("mm")));

    const VectorXd zero = VectorXd::Zero(static_cast<Eigen::Index>(dofs_.size()));
    AlignedBox3d box;
    for (const std::string& link : hand_->links()) {
      for (const Solid& s :
           hand_->placed(link, Isometry3d::Identity(), zero, hand_->shapes(link))) {
        const fcl::AABBd& b = s.fcl().getAABB();
        box.extend(b.min_);
        box.extend(b.max_);
      }
    }
    report_.hand_size = box.isEmpty() ? 0.0 : box.sizes().maxCoeff();
    tol_ = options.tolerance > 0.0 ? options.tolerance : 1e-3 * report_.hand_size;
    report_.tolerance = tol_;
    choosePairs();
  }

  GeometryReport run() {
    const json& solutions = field(doc_, "solutions", "");
    for (std::size_t i = 0; i < solutions.size(); ++i) {
      const std::string at = "/solutions/" + std::to_string(i);
      if (!field(solutions[i], "feasible", at).get<bool>()) continue;
      SolutionGeometry g;
      g.solution = static_cast<int>(i);
      try {
        checkSolution(solutions[i], at, g);
      } catch (const std::exception& e) {  // FileError, UrdfError, nlohmann type errors
        g.failures.push_back({g.solution, "file", "", "", 0.0, 0.0, e.what()});
      }
      report_.failures.insert(report_.failures.end(), g.failures.begin(), g.failures.end());
      report_.solutions.push_back(std::move(g));
    }
    return report_;
  }

 private:
  double spacing(const Solid& a, const Solid& b) const {
    if (options_.sample_spacing > 0.0) return options_.sample_spacing;
    return std::max(0.05 * std::min(a.minDimension(), b.minDimension()), 0.25 * tol_);
  }

  double distance(const std::vector<Solid>& a, const std::vector<Solid>& b) const {
    double d = kInf;
    for (const Solid& x : a) {
      for (const Solid& y : b)
        d = std::min(d, signedDistance(x, y, spacing(x, y), options_.convex_meshes));
    }
    return d;
  }

  // Links of different fingers, and finger links vs the palm, minus adjacent pairs and pairs
  // that overlap (or touch within the tolerance) at the zero configuration clamped into the
  // joint limits: those touch by design.
  void choosePairs() {
    VectorXd q0 = VectorXd::Zero(static_cast<Eigen::Index>(dofs_.size()));
    for (std::size_t i = 0; i < dofs_.size(); ++i) {
      const UJoint& j = hand_->kin().joints().at(dofs_[i]);
      if (j.limited) q0[static_cast<Eigen::Index>(i)] = std::clamp(0.0, j.lower, j.upper);
    }
    const auto& links = hand_->links();
    for (std::size_t i = 0; i < links.size(); ++i) {
      for (std::size_t k = i + 1; k < links.size(); ++k) {
        const std::string &a = links[i], &b = links[k];
        if (hand_->isPalm(a) && hand_->isPalm(b)) continue;
        if (!hand_->isPalm(a) && !hand_->isPalm(b) && hand_->finger(a) == hand_->finger(b)) {
          continue;
        }
        if (hand_->adjacent(a, b)) continue;
        const double d0 = distance(place(a, Isometry3d::Identity(), q0, hand_->shapes(a)),
                                   place(b, Isometry3d::Identity(), q0, hand_->shapes(b)));
        if (d0 < tol_) continue;
        pairs_.emplace_back(a, b);
        report_.self_pairs.push_back(a + "|" + b);
      }
    }
  }

  std::vector<Solid> place(const std::string& link, const Isometry3d& X_WP, const VectorXd& q,
                           const std::vector<Solid>& shapes) const {
    return hand_->placed(link, X_WP, q, shapes);
  }

  /// The link's shapes with each contact's tip exclusion of radius R(contact) applied.
  std::vector<Solid> counted(const std::string& link, const std::vector<Contact>& contacts,
                             bool touching) const {
    std::vector<Solid> shapes = hand_->shapes(link);
    for (const Contact& c : contacts) {
      if (c.link != link) continue;
      if (c.site) {
        // A site (inner phalanx, palm) touches with its side, tangent to the object: at q_t the
        // whole link must be outside; at q_g a phalanx's spring pushes it in, the palm stays.
        if (!touching && !hand_->isPalm(link)) return {};
        continue;
      }
      // At q_g the contact spring pushes the whole tip link in: it stands for the pad's
      // deformation (kinestatic-model.md, (3): "every other phalanx stays outside").
      if (!touching) return {};
      // A pad touches tangentially at q_t: only the contact itself is left out.
      const double R = touching && c.pad
                           ? tol_
                           : std::max(2.0 * hand_->tipRadius(link), 0.25 * c.local_point.norm());
      std::vector<Solid> kept;
      for (const Solid& s : shapes) trimShape(s, c.local_point, R, kept);
      shapes = std::move(kept);
    }
    return shapes;
  }

  void checkSolution(const json& s, const std::string& at, SolutionGeometry& g) {
    const int m = static_cast<int>(dofs_.size());
    const json& P = field(s, "palm_pose", at);
    Eigen::Matrix4d T;
    for (int r = 0; r < 4; ++r) {
      T.row(r) = numbers(P.at(static_cast<std::size_t>(r)), at + "/palm_pose", 4).transpose();
    }
    Isometry3d X_WP = Isometry3d::Identity();
    X_WP.linear() = T.topLeftCorner<3, 3>();
    X_WP.translation() = T.topRightCorner<3, 1>();
    const VectorXd q_t = numbers(field(s, "q_touching", at), at + "/q_touching", m);
    const VectorXd q_g = numbers(field(s, "q_grasping", at), at + "/q_grasping", m);

    std::vector<Contact> contacts;
    const json& cs = field(s, "contacts", at);
    for (std::size_t i = 0; i < cs.size(); ++i) {
      const std::string cat = at + "/contacts/" + std::to_string(i);
      Contact c;
      c.link = field(cs[i], "link", cat).get<std::string>();
      if (!hand_->kin().hasLink(c.link)) throw FileError(cat + "/link: not a URDF link");
      c.local_point = numbers(field(cs[i], "local_point", cat), cat + "/local_point", 3);
      c.pad = cs[i].contains("beta");
      c.site = cs[i].contains("site");
      contacts.push_back(c);
    }

    const std::vector<Solid> object{object_};
    for (const std::string& link : hand_->links()) {
      LinkDistance ld;
      ld.link = link;
      for (const bool touching : {true, false}) {
        const VectorXd& q = touching ? q_t : q_g;
        const double d = distance(place(link, X_WP, q, counted(link, contacts, touching)), object);
        (touching ? ld.touching : ld.grasping) = d;
        double& best = touching ? g.min_touching : g.min_grasping;
        if (d < best) {
          best = d;
          (touching ? g.link_touching : g.link_grasping) = link;
        }
        if (-d > tol_) {
          const std::string what = touching ? "touching" : "grasping";
          g.failures.push_back({g.solution, "hand-object " + what, link, "object", -d, tol_,
                                link + " penetrates the object by " + num(-d) + " at q_" + what});
        }
      }
      g.links.push_back(ld);
    }

    for (const auto& [a, b] : pairs_) {
      for (const bool touching : {true, false}) {
        const VectorXd& q = touching ? q_t : q_g;
        const double d =
            distance(place(a, X_WP, q, hand_->shapes(a)), place(b, X_WP, q, hand_->shapes(b)));
        const std::string what = touching ? "touching" : "grasping";
        if (d < g.min_self) {
          g.min_self = d;
          g.self_link_a = a;
          g.self_link_b = b;
          g.self_configuration = what;
        }
        if (-d > tol_) {
          g.failures.push_back({g.solution, "self-collision " + what, a, b, -d, tol_,
                                a + " and " + b + " overlap by " + num(-d) + " at q_" + what});
        }
      }
    }
  }

  const json& doc_;
  GeometryOptions options_;
  std::vector<std::string> dofs_;
  std::optional<Hand> hand_;
  Solid object_;
  double tol_ = 0.0;
  std::vector<std::pair<std::string, std::string>> pairs_;
  GeometryReport report_;
};

}  // namespace

GeometryReport checkSolutionGeometry(const fs::path& solution, const fs::path& repo_root,
                                     const GeometryOptions& options) {
  try {
    std::ifstream in(solution);
    if (!in) throw FileError("cannot read " + solution.string());
    const json doc = json::parse(in);
    Checker checker(doc, solution, repo_root, options);
    return checker.run();
  } catch (const std::exception& e) {
    GeometryReport r;
    r.failures.push_back({-1, "file", "", "", 0.0, 0.0, solution.string() + ": " + e.what()});
    return r;
  }
}

std::string formatGeometryReport(const GeometryReport& report) {
  std::ostringstream out;
  out.precision(5);
  out << "hand size " << report.hand_size << ", tolerance " << report.tolerance << ", "
      << report.self_pairs.size() << " self-collision pairs\n";
  for (const SolutionGeometry& g : report.solutions) {
    out << "solution " << g.solution << ": touching " << g.min_touching << " (" << g.link_touching
        << "), grasping " << g.min_grasping << " (" << g.link_grasping << "), self " << g.min_self;
    if (!g.self_link_a.empty()) {
      out << " (" << g.self_link_a << "|" << g.self_link_b << " at " << g.self_configuration << ")";
    }
    out << "\n";
  }
  for (const GeometryFailure& f : report.failures) {
    out << "solution " << f.solution << ": " << f.check << ": " << f.detail << " (depth " << f.depth
        << ", tolerance " << f.tolerance << ")\n";
  }
  return out.str();
}

}  // namespace prehensile::checker
