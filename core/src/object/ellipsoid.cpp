#include "prehensile/core/object/ellipsoid.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "object/surface_util.hpp"

namespace prehensile {

namespace {

// Exact signed distance to the ellipsoid sum (y_i / a_i)^2 = 1 in n = 2 or 3 dimensions. The
// closest point is y_i = a_i^2 x_i / (a_i^2 + t) with t the root of
// F(t) = sum (a_i x_i / (a_i^2 + t))^2 - 1 in (-a_min^2, inf), where F decreases; found by
// Newton steps kept inside a shrinking bracket. The gradient is the outward unit normal at y.
// Returns false when x lies on the smallest axis' plane deep inside, where no root exists in
// that interval (the caller falls back on the inside/outside function there).
bool ellipsoidDistance(const double* a, const double* x, int n, double& value, double* grad) {
  double amin2 = a[0] * a[0];
  for (int i = 1; i < n; ++i) amin2 = std::min(amin2, a[i] * a[i]);
  auto F = [&](double t, double& dF) {
    double f = -1.0;
    dF = 0.0;
    for (int i = 0; i < n; ++i) {
      const double r = a[i] * x[i] / (a[i] * a[i] + t);
      f += r * r;
      dF -= 2.0 * r * r / (a[i] * a[i] + t);
    }
    return f;
  };
  double norm = 0.0, amax = 0.0;
  for (int i = 0; i < n; ++i) {
    norm += x[i] * x[i];
    amax = std::max(amax, a[i]);
  }
  norm = std::sqrt(norm);
  double lo = -amin2 * (1.0 - 1e-12), hi = amax * norm + 1e-12 * amax * amax;
  double d = 0.0;
  if (F(lo, d) < 0.0) return false;
  // From t = 0 (x on the surface): F is convex, so after at most one step Newton approaches
  // the root from below, monotonically.
  double t = 0.0;
  for (int it = 0; it < 60; ++it) {
    const double f = F(t, d);
    if (std::abs(f) <= 1e-15) break;
    if (f > 0.0)
      lo = t;
    else
      hi = t;
    double next = d < 0.0 ? t - f / d : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::abs(next - t) <= 1e-13 * (std::abs(t) + amin2);
    t = next;
    if (done) break;
  }
  double dist2 = 0.0, q = 0.0, gn = 0.0;
  double y[3], g[3];
  for (int i = 0; i < n; ++i) {
    y[i] = a[i] * a[i] * x[i] / (a[i] * a[i] + t);
    dist2 += (x[i] - y[i]) * (x[i] - y[i]);
    q += x[i] * x[i] / (a[i] * a[i]);
    g[i] = y[i] / (a[i] * a[i]);
    gn += g[i] * g[i];
  }
  gn = std::sqrt(gn);
  value = (q >= 1.0 ? 1.0 : -1.0) * std::sqrt(dist2);
  for (int i = 0; i < n; ++i) grad[i] = g[i] / gn;
  return true;
}

}  // namespace

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}  // namespace

// ---------------------------------------------------------------------------------------
// Ellipse

Ellipse::Ellipse(double a, double b) : a_(a), b_(b) {
  internal::requirePositive("ellipse", "semi_axes", 0, a);
  internal::requirePositive("ellipse", "semi_axes", 1, b);
}

std::vector<std::pair<std::string, std::vector<double>>> Ellipse::parameters() const {
  return {{"semi_axes", {a_, b_}}};
}

ParameterBox Ellipse::domain(int patch) const {
  internal::requirePatch(type(), patch, 1);
  ParameterBox box;
  box.upper.x() = kTwoPi;
  return box;
}

SurfacePoint Ellipse::evaluate(int /*patch*/, const Eigen::Vector2d& gamma) const {
  const double c = std::cos(gamma.x()), s = std::sin(gamma.x());
  SurfacePoint sp;
  sp.p = Eigen::Vector3d(a_ * c, b_ * s, 0.0);
  sp.dp.col(0) = Eigen::Vector3d(-a_ * s, b_ * c, 0.0);
  // Implicit F = ((x/a)^2 + (y/b)^2) / 2: grad = (x/a^2, y/b^2), Hessian diag(1/a^2, 1/b^2).
  const Eigen::Vector3d grad(c / a_, s / b_, 0.0);
  const Eigen::Matrix3d hess = Eigen::Vector3d(1.0 / (a_ * a_), 1.0 / (b_ * b_), 0.0).asDiagonal();
  internal::normalFromImplicit(grad, hess, sp);
  return sp;
}

InsideOutside Ellipse::insideOutside(const Eigen::Vector3d& x) const {
  const double ia2 = 1.0 / (a_ * a_), ib2 = 1.0 / (b_ * b_);
  const double q = x.x() * x.x() * ia2 + x.y() * x.y() * ib2;
  const Eigen::Vector3d grad_q(2.0 * x.x() * ia2, 2.0 * x.y() * ib2, 0.0);
  const Eigen::Matrix3d hess_q = Eigen::Vector3d(2.0 * ia2, 2.0 * ib2, 0.0).asDiagonal();
  return internal::normalisedInsideOutside(q, grad_q, hess_q, std::min(a_, b_));
}

InsideOutside Ellipse::signedDistance(const Eigen::Vector3d& x) const {
  const double a[2] = {a_, b_}, p[2] = {x.x(), x.y()};
  double g[2];
  InsideOutside r;
  if (!ellipsoidDistance(a, p, 2, r.value, g)) return insideOutside(x);
  r.gradient = Eigen::Vector3d(g[0], g[1], 0.0);
  return r;
}

double Ellipse::boundingRadius() const { return std::max(a_, b_); }

bool Ellipse::isSymmetry(const Eigen::Matrix3d& R, double tolerance) const {
  // A planar hand turns in the plane only; the ellipse's quadratic form must be kept.
  if ((R.col(2) - Eigen::Vector3d::UnitZ()).norm() > tolerance) return false;
  const Eigen::Matrix2d D = Eigen::Vector2d(1.0 / (a_ * a_), 1.0 / (b_ * b_)).asDiagonal();
  const Eigen::Matrix2d R2 = R.topLeftCorner<2, 2>();
  return (R2.transpose() * D * R2 - D).cwiseAbs().maxCoeff() <= tolerance * D.maxCoeff();
}

TriangleMesh Ellipse::tessellate(int resolution) const {
  const int n = std::max(resolution, 8);
  const double h = 0.025 * boundingRadius();  // half of the 5 % band thickness
  TriangleMesh mesh;
  // Side rings (in-plane normals), then the two caps (normals +-z) with their own copies of
  // the rim vertices, so each face gets its own normal at the sharp rim.
  std::vector<Eigen::Vector3d> rim(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const SurfacePoint sp = evaluate(0, Eigen::Vector2d(kTwoPi * i / n, 0.0));
    rim[static_cast<std::size_t>(i)] = sp.p;
    mesh.vertices.push_back(sp.p + Eigen::Vector3d(0, 0, h));
    mesh.normals.push_back(sp.n);
    mesh.vertices.push_back(sp.p - Eigen::Vector3d(0, 0, h));
    mesh.normals.push_back(sp.n);
  }
  auto top = [&](int i) { return 2 * (i % n); };
  auto bottom = [&](int i) { return 2 * (i % n) + 1; };
  for (int i = 0; i < n; ++i) {
    mesh.triangles.emplace_back(bottom(i), bottom(i + 1), top(i + 1));
    mesh.triangles.emplace_back(bottom(i), top(i + 1), top(i));
  }
  for (const double side : {1.0, -1.0}) {
    const int centre = static_cast<int>(mesh.vertices.size());
    mesh.vertices.emplace_back(0.0, 0.0, side * h);
    mesh.normals.emplace_back(0.0, 0.0, side);
    for (const Eigen::Vector3d& p : rim) {
      mesh.vertices.push_back(p + Eigen::Vector3d(0, 0, side * h));
      mesh.normals.emplace_back(0.0, 0.0, side);
    }
    for (int i = 0; i < n; ++i) {
      const int r0 = centre + 1 + i, r1 = centre + 1 + (i + 1) % n;
      if (side > 0) {
        mesh.triangles.emplace_back(centre, r0, r1);
      } else {
        mesh.triangles.emplace_back(centre, r1, r0);
      }
    }
  }
  return mesh;
}

// ---------------------------------------------------------------------------------------
// Ellipsoid and sphere

Ellipsoid::Ellipsoid(double a, double b, double c) : Ellipsoid(a, b, c, false) {}

Ellipsoid::Ellipsoid(double a, double b, double c, bool sphere)
    : semi_axes_(a, b, c), sphere_(sphere) {
  if (sphere) {
    internal::requirePositive("sphere", "radius", -1, a);
  } else {
    internal::requirePositive("ellipsoid", "semi_axes", 0, a);
    internal::requirePositive("ellipsoid", "semi_axes", 1, b);
    internal::requirePositive("ellipsoid", "semi_axes", 2, c);
  }
  inv_sq_ = semi_axes_.cwiseProduct(semi_axes_).cwiseInverse();
}

std::shared_ptr<const Ellipsoid> Ellipsoid::makeSphere(double radius) {
  // The private constructor is not reachable from make_shared.
  return std::shared_ptr<const Ellipsoid>(new Ellipsoid(radius, radius, radius, true));
}

std::vector<std::pair<std::string, std::vector<double>>> Ellipsoid::parameters() const {
  if (sphere_) return {{"radius", {semi_axes_.x()}}};
  return {{"semi_axes", {semi_axes_.x(), semi_axes_.y(), semi_axes_.z()}}};
}

ParameterBox Ellipsoid::domain(int patch) const {
  internal::requirePatch(type(), patch, 1);
  ParameterBox box;
  box.upper = Eigen::Vector2d(kTwoPi, std::numbers::pi);
  return box;
}

SurfacePoint Ellipsoid::evaluate(int /*patch*/, const Eigen::Vector2d& gamma) const {
  const double c1 = std::cos(gamma.x()), s1 = std::sin(gamma.x());
  const double c2 = std::cos(gamma.y()), s2 = std::sin(gamma.y());
  const double a = semi_axes_.x(), b = semi_axes_.y(), c = semi_axes_.z();
  SurfacePoint sp;
  sp.p = Eigen::Vector3d(a * c1 * s2, b * s1 * s2, c * c2);
  sp.dp.col(0) = Eigen::Vector3d(-a * s1 * s2, b * c1 * s2, 0.0);
  sp.dp.col(1) = Eigen::Vector3d(a * c1 * c2, b * s1 * c2, -c * s2);
  // F = |D x|^2 / 2: grad = x / semi_axes^2 (never 0 on the surface, poles included).
  const Eigen::Vector3d grad = sp.p.cwiseProduct(inv_sq_);
  internal::normalFromImplicit(grad, inv_sq_.asDiagonal().toDenseMatrix(), sp);
  return sp;
}

InsideOutside Ellipsoid::insideOutside(const Eigen::Vector3d& x) const {
  const Eigen::Vector3d scaled = x.cwiseProduct(inv_sq_);
  const double q = x.dot(scaled);
  return internal::normalisedInsideOutside(
      q, 2.0 * scaled, (2.0 * inv_sq_).asDiagonal().toDenseMatrix(), semi_axes_.minCoeff());
}

InsideOutside Ellipsoid::signedDistance(const Eigen::Vector3d& x) const {
  double g[3];
  InsideOutside r;
  if (!ellipsoidDistance(semi_axes_.data(), x.data(), 3, r.value, g)) return insideOutside(x);
  r.gradient = Eigen::Vector3d(g[0], g[1], g[2]);
  return r;
}

double Ellipsoid::boundingRadius() const { return semi_axes_.maxCoeff(); }

bool Ellipsoid::isSymmetry(const Eigen::Matrix3d& R, double tolerance) const {
  // x^T D x = 1 is mapped onto itself exactly when R^T D R = D.
  const Eigen::Matrix3d D = inv_sq_.asDiagonal();
  return (R.transpose() * D * R - D).cwiseAbs().maxCoeff() <= tolerance * inv_sq_.maxCoeff();
}

TriangleMesh Ellipsoid::tessellate(int resolution) const {
  return internal::tessellateSphereLike(*this, resolution);
}

}  // namespace prehensile
