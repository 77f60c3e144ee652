// Mesh objects: local height-field charts per contact region, signed distance from the mesh.

#include "prehensile/core/object/mesh_surface.hpp"

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace prehensile {
namespace {

/// Monomials u^i v^j with i + j <= kDegree. Degree 4 follows curvature and its variation
/// across a region (an ellipsoid's flank, a mug's wall) to a small fraction of a millimetre
/// while staying far from the oscillation of interpolating fits.
constexpr int kDegree = 4;
constexpr int kTerms = (kDegree + 1) * (kDegree + 2) / 2;
/// Fit data is gathered to this many region radii, beyond the domain's corners (sqrt 2).
constexpr double kSupport = 1.8;
/// Faces whose normal is more than acos(kMinCos) from the chart normal are not a height field.
constexpr double kMinCos = 0.1;
/// A chart may deviate from the mesh by at most this fraction of its radius.
constexpr double kMaxDeviation = 0.02;
constexpr int kCheckGrid = 21;

std::string vecText(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << "[" << v.x() << ", " << v.y() << ", " << v.z() << "]";
  return s.str();
}

/// Height field value and derivatives with respect to the scaled coordinates (u, v).
struct Height {
  double h = 0, hu = 0, hv = 0, huu = 0, huv = 0, hvv = 0;
};

Height evalHeight(const Eigen::Matrix<double, kTerms, 1>& c, double u, double v) {
  // Powers of u and v with their first two derivatives: d/du u^i = i u^(i-1).
  std::array<double, kDegree + 1> pu{}, pv{};
  pu[0] = pv[0] = 1.0;
  for (int i = 1; i <= kDegree; ++i) {
    pu[static_cast<std::size_t>(i)] = pu[static_cast<std::size_t>(i - 1)] * u;
    pv[static_cast<std::size_t>(i)] = pv[static_cast<std::size_t>(i - 1)] * v;
  }
  auto pw = [](const std::array<double, kDegree + 1>& p, int i) {
    return i < 0 ? 0.0 : p[static_cast<std::size_t>(i)];
  };
  Height H;
  int k = 0;
  for (int d = 0; d <= kDegree; ++d) {
    for (int i = d; i >= 0; --i, ++k) {
      const int j = d - i;
      const double ck = c(k);
      H.h += ck * pw(pu, i) * pw(pv, j);
      H.hu += ck * i * pw(pu, i - 1) * pw(pv, j);
      H.hv += ck * j * pw(pu, i) * pw(pv, j - 1);
      H.huu += ck * i * (i - 1) * pw(pu, i - 2) * pw(pv, j);
      H.huv += ck * i * j * pw(pu, i - 1) * pw(pv, j - 1);
      H.hvv += ck * j * (j - 1) * pw(pu, i) * pw(pv, j - 2);
    }
  }
  return H;
}

Eigen::Matrix<double, 1, kTerms> monomials(double u, double v) {
  Eigen::Matrix<double, 1, kTerms> row;
  int k = 0;
  for (int d = 0; d <= kDegree; ++d) {
    for (int i = d; i >= 0; --i, ++k) row(k) = std::pow(u, i) * std::pow(v, d - i);
  }
  return row;
}

}  // namespace

struct MeshSurface::Chart {
  std::string name;
  double radius = 0.0;
  Eigen::Vector3d o, t1, t2, n;
  Eigen::Matrix<double, kTerms, 1> coeffs = Eigen::Matrix<double, kTerms, 1>::Zero();
  ChartFit fit;

  SurfacePoint eval(const Eigen::Vector2d& g) const {
    const double inv_r = 1.0 / radius;
    const Height H = evalHeight(coeffs, g.x() * inv_r, g.y() * inv_r);
    // Derivatives with respect to gamma (length units): one 1/r per derivative order.
    const double h1 = H.hu * inv_r, h2 = H.hv * inv_r;
    const double h11 = H.huu * inv_r * inv_r, h12 = H.huv * inv_r * inv_r,
                 h22 = H.hvv * inv_r * inv_r;
    SurfacePoint sp;
    sp.p = o + g.x() * t1 + g.y() * t2 + H.h * n;
    sp.dp.col(0) = t1 + h1 * n;
    sp.dp.col(1) = t2 + h2 * n;
    // N = ds/dg1 x ds/dg2 for the right-handed frame (t1, t2, n).
    const Eigen::Vector3d N = n - h1 * t1 - h2 * t2;
    const double len = N.norm();
    sp.n = N / len;
    const Eigen::Matrix3d P = (Eigen::Matrix3d::Identity() - sp.n * sp.n.transpose()) / len;
    sp.dn.col(0) = P * (-h11 * t1 - h12 * t2);
    sp.dn.col(1) = P * (-h12 * t1 - h22 * t2);
    return sp;
  }
};

MeshSurface::MeshSurface(std::shared_ptr<const MeshDistanceField> field, MeshObjectSpec spec)
    : field_(std::move(field)), spec_(std::move(spec)) {
  if (!field_) throw std::invalid_argument("MeshSurface: no mesh");
  const Mesh& mesh = field_->mesh();
  for (const Eigen::Vector3d& v : mesh.vertices)
    bounding_radius_ = std::max(bounding_radius_, v.norm());
  if (spec_.regions.empty()) {
    throw std::invalid_argument(spec_.file_text +
                                ": a mesh object needs at least one contact region");
  }
  const auto& neighbours = field_->neighbours();
  for (std::size_t ri = 0; ri < spec_.regions.size(); ++ri) {
    const MeshRegion& region = spec_.regions[ri];
    const std::string label =
        "region " + (region.name.empty() ? std::to_string(ri) : "'" + region.name + "'");
    if (!(region.radius > 0.0))
      throw std::invalid_argument(label + ": the radius must be positive");
    Chart chart;
    chart.name = region.name.empty() ? "region" + std::to_string(ri) : region.name;
    chart.radius = region.radius;
    const double r = region.radius, support = kSupport * r;
    const MeshClosestPoint cp = field_->closest(region.center);
    if (std::abs(cp.distance) > r) {
      throw std::invalid_argument(label + ": its centre " + vecText(region.center) + " is " +
                                  std::to_string(std::abs(cp.distance)) +
                                  " from the mesh, more than its radius");
    }
    chart.o = cp.point;
    // Flood from the projected point through edge neighbours: faces on the far side of a thin
    // part are near in space but not connected within the support, so they stay out.
    auto vertex = [&](int t, int k) -> const Eigen::Vector3d& {
      return mesh
          .vertices[static_cast<std::size_t>(mesh.triangles[static_cast<std::size_t>(t)][k])];
    };
    auto centroid = [&](int t) -> Eigen::Vector3d {
      return (vertex(t, 0) + vertex(t, 1) + vertex(t, 2)) / 3.0;
    };
    auto near = [&](int t) {
      for (int k = 0; k < 3; ++k)
        if ((vertex(t, k) - chart.o).norm() < support) return true;
      return (centroid(t) - chart.o).norm() < support;
    };
    std::vector<int> faces{cp.triangle};
    std::vector<bool> seen(mesh.triangles.size(), false);
    seen[static_cast<std::size_t>(cp.triangle)] = true;
    for (std::size_t i = 0; i < faces.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        const int g = neighbours[static_cast<std::size_t>(faces[i])][k];
        if (g < 0 || seen[static_cast<std::size_t>(g)]) continue;
        seen[static_cast<std::size_t>(g)] = true;
        if (near(g)) faces.push_back(g);
      }
    }
    // Chart normal: area-weighted face normals within the region radius.
    Eigen::Vector3d n_sum = Eigen::Vector3d::Zero();
    for (int t : faces) {
      if ((centroid(t) - chart.o).norm() > r) continue;
      n_sum += (vertex(t, 1) - vertex(t, 0)).cross(vertex(t, 2) - vertex(t, 0));
    }
    chart.n = n_sum.norm() > 0.0 ? Eigen::Vector3d(n_sum.normalized()) : cp.normal;
    chart.t1 = chart.n.unitOrthogonal();
    chart.t2 = chart.n.cross(chart.t1);
    // Samples: vertices, centroids, and a barycentric grid on faces large against the region
    // (a box face of two triangles must still constrain a 15-term fit).
    std::vector<Eigen::Vector3d> points;
    std::vector<bool> vertex_used(mesh.vertices.size(), false);
    for (int t : faces) {
      if (field_->faceNormal(t).dot(chart.n) <= kMinCos) continue;
      for (int k = 0; k < 3; ++k) {
        const auto vi = static_cast<std::size_t>(mesh.triangles[static_cast<std::size_t>(t)][k]);
        if (!vertex_used[vi]) {
          vertex_used[vi] = true;
          points.push_back(mesh.vertices[vi]);
        }
      }
      const double edge =
          std::max({(vertex(t, 1) - vertex(t, 0)).norm(), (vertex(t, 2) - vertex(t, 1)).norm(),
                    (vertex(t, 0) - vertex(t, 2)).norm()});
      const int m = std::clamp(static_cast<int>(std::ceil(edge / (0.2 * r))), 1, 24);
      for (int i = 0; i <= m; ++i) {
        for (int j = 0; i + j <= m; ++j) {
          if ((i == 0 && j == 0) || (i == m) || (j == m)) continue;  // vertices already in
          const double a = static_cast<double>(i) / m, b = static_cast<double>(j) / m;
          points.push_back(vertex(t, 0) + a * (vertex(t, 1) - vertex(t, 0)) +
                           b * (vertex(t, 2) - vertex(t, 0)));
        }
      }
      if (m == 1) points.push_back(centroid(t));
    }
    std::vector<Eigen::Vector3d> local;
    for (const Eigen::Vector3d& p : points) {
      const Eigen::Vector3d d = p - chart.o;
      const Eigen::Vector3d l(d.dot(chart.t1), d.dot(chart.t2), d.dot(chart.n));
      if (l.head<2>().norm() < support) local.push_back(l);
    }
    if (static_cast<int>(local.size()) < kTerms) {
      throw std::invalid_argument(label + ": only " + std::to_string(local.size()) +
                                  " mesh points under it; make the radius larger");
    }
    // Weighted least squares, weights falling smoothly to 0 at the support radius, plus a
    // tiny ridge on the curvature terms so that sparse flat data gives a plane.
    const auto rows = static_cast<Eigen::Index>(local.size());
    Eigen::MatrixXd A(rows + kTerms, kTerms);
    Eigen::VectorXd b(rows + kTerms);
    double weight_sum = 0.0;
    for (Eigen::Index i = 0; i < rows; ++i) {
      const Eigen::Vector3d& l = local[static_cast<std::size_t>(i)];
      const double q = 1.0 - l.head<2>().squaredNorm() / (support * support);
      const double w = q;  // row scale: the weight is q^2
      weight_sum += w * w;
      A.row(i) = w * monomials(l.x() / r, l.y() / r);
      b(i) = w * l.z();
    }
    const double ridge = std::sqrt(1e-8 * weight_sum);
    A.bottomRows(kTerms).setZero();
    b.tail(kTerms).setZero();
    for (int k = 3; k < kTerms; ++k) A(rows + k, k) = ridge;
    chart.coeffs = A.colPivHouseholderQr().solve(b);
    chart.fit.origin = chart.o;
    chart.fit.frame << chart.t1, chart.t2, chart.n;
    chart.fit.samples = static_cast<int>(rows);
    for (int i = 0; i < kCheckGrid; ++i) {
      for (int j = 0; j < kCheckGrid; ++j) {
        const Eigen::Vector2d g(r * (2.0 * i / (kCheckGrid - 1) - 1.0),
                                r * (2.0 * j / (kCheckGrid - 1) - 1.0));
        const SurfacePoint sp = chart.eval(g);
        const MeshClosestPoint c = field_->closest(sp.p);
        chart.fit.max_deviation = std::max(chart.fit.max_deviation, std::abs(c.distance));
        chart.fit.max_normal_angle = std::max(chart.fit.max_normal_angle,
                                              std::acos(std::clamp(sp.n.dot(c.normal), -1.0, 1.0)));
      }
    }
    if (chart.fit.max_deviation > kMaxDeviation * r) {
      throw std::invalid_argument(
          label + " (centre " + vecText(region.center) + ", radius " + std::to_string(r) +
          "): a smooth height field over its tangent plane deviates from the mesh by " +
          std::to_string(chart.fit.max_deviation) +
          " (limit 2% of the radius); the region crosses an edge or folds: make it smaller or "
          "move it onto one smooth part");
    }
    charts_.push_back(std::move(chart));
  }
}

MeshSurface::~MeshSurface() = default;

std::vector<std::pair<std::string, std::vector<double>>> MeshSurface::parameters() const {
  std::vector<double> regions;
  for (const MeshRegion& r : spec_.regions) {
    regions.insert(regions.end(), {r.center.x(), r.center.y(), r.center.z(), r.radius});
  }
  return {{"scale", {spec_.scale}}, {"regions", regions}};
}

int MeshSurface::patchCount() const { return static_cast<int>(charts_.size()); }
std::string MeshSurface::patchName(int patch) const {
  return charts_.at(static_cast<std::size_t>(patch)).name;
}
ParameterBox MeshSurface::domain(int patch) const {
  const double r = charts_.at(static_cast<std::size_t>(patch)).radius;
  ParameterBox box;
  box.lower = Eigen::Vector2d::Constant(-r);
  box.upper = Eigen::Vector2d::Constant(r);
  return box;
}
SurfacePoint MeshSurface::evaluate(int patch, const Eigen::Vector2d& gamma) const {
  return charts_[static_cast<std::size_t>(patch)].eval(gamma);
}
InsideOutside MeshSurface::insideOutside(const Eigen::Vector3d& x) const {
  return field_->signedDistance(x);
}
double MeshSurface::boundingRadius() const { return bounding_radius_; }
const ChartFit& MeshSurface::chartFit(int patch) const {
  return charts_.at(static_cast<std::size_t>(patch)).fit;
}

TriangleMesh MeshSurface::tessellate(int) const {
  TriangleMesh out;
  out.vertices = field_->mesh().vertices;
  out.triangles = field_->mesh().triangles;
  return out;
}

std::shared_ptr<const MeshSurface> loadMeshSurface(const MeshObjectSpec& spec) {
  MeshImportOptions options;
  options.scale = spec.scale;
  auto field = std::make_shared<const MeshDistanceField>(loadMesh(spec.file, options));
  const MeshStats& s = field->stats();
  if (!s.watertight) {
    throw MeshError(spec.file.string() + ": not watertight after repair (" +
                    std::to_string(s.boundary_edges) + " boundary edges, " +
                    std::to_string(s.non_manifold_edges) +
                    " non-manifold edges): the inside/outside test needs closed shells; close "
                    "the holes first (e.g. MeshLab's Close Holes)");
  }
  return std::make_shared<const MeshSurface>(std::move(field), spec);
}

MeshContactCheck checkMeshContact(const MeshDistanceField& field, const Eigen::Vector3d& point,
                                  const Eigen::Vector3d& normal, double tolerance,
                                  double max_angle) {
  const MeshClosestPoint c = field.closest(point);
  MeshContactCheck r;
  r.distance = std::abs(c.distance);
  r.normal_angle = std::acos(std::clamp(normal.normalized().dot(c.normal), -1.0, 1.0));
  r.ok = r.distance <= tolerance && r.normal_angle <= max_angle;
  return r;
}

SegmentClearance segmentClearance(const ParametricSurface& object, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, double radius, int samples) {
  samples = std::max(samples, 2);
  auto f = [&](double t) { return object.insideOutside(a + t * (b - a)).value; };
  int best = 0;
  double best_f = std::numeric_limits<double>::infinity();
  for (int i = 0; i <= samples; ++i) {
    const double fi = f(static_cast<double>(i) / samples);
    if (fi < best_f) {
      best_f = fi;
      best = i;
    }
  }
  double lo = std::max(0.0, (best - 1.0) / samples), hi = std::min(1.0, (best + 1.0) / samples);
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = hi - phi * (hi - lo), x2 = lo + phi * (hi - lo);
  double f1 = f(x1), f2 = f(x2);
  for (int it = 0; it < 40 && hi - lo > 1e-9; ++it) {
    if (f1 < f2) {
      hi = x2;
      x2 = x1;
      f2 = f1;
      x1 = hi - phi * (hi - lo);
      f1 = f(x1);
    } else {
      lo = x1;
      x1 = x2;
      f1 = f2;
      x2 = lo + phi * (hi - lo);
      f2 = f(x2);
    }
  }
  double t = 0.5 * (lo + hi);
  if (f(t) > best_f) t = static_cast<double>(best) / samples;
  const InsideOutside io = object.insideOutside(a + t * (b - a));
  SegmentClearance r;
  r.t = t;
  r.value = io.value - radius;
  r.d_a = (1.0 - t) * io.gradient;
  r.d_b = t * io.gradient;
  return r;
}

}  // namespace prehensile
