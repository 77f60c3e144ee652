#include "prehensile/core/object/superquadric.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "object/surface_util.hpp"

namespace prehensile {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
/// Smallest base fed to a negative power: keeps values finite at the singular lines.
constexpr double kPowFloor = 1e-100;
constexpr double kDerivativeFloor = 1e-12;

double spow(double t, double e) { return std::copysign(std::pow(std::abs(t), e), t); }

/// d spow(t, e) / dt = e |t|^(e - 1).
double dspow(double t, double e) {
  const double base = e < 1.0 ? std::max(std::abs(t), kDerivativeFloor) : std::abs(t);
  return e * std::pow(base, e - 1.0);
}

double betaFunction(double x, double y) {
  return std::exp(std::lgamma(x) + std::lgamma(y) - std::lgamma(x + y));
}

}  // namespace

Superquadric::Superquadric(const Eigen::Vector3d& semi_axes, double e1, double e2)
    : semi_axes_(semi_axes), e1_(e1), e2_(e2) {
  for (int i = 0; i < 3; ++i) internal::requirePositive(type(), "semi_axes", i, semi_axes[i]);
  const double e[2] = {e1, e2};
  for (int i = 0; i < 2; ++i) {
    if (!(e[i] >= kMinExponent && e[i] <= kMaxExponent)) {
      std::ostringstream msg;
      msg << "superquadric: exponents[" << i << "] must be in [" << kMinExponent << ", "
          << kMaxExponent << "], got " << e[i];
      throw std::invalid_argument(msg.str());
    }
  }
}

std::vector<std::pair<std::string, std::vector<double>>> Superquadric::parameters() const {
  return {{"semi_axes", {semi_axes_.x(), semi_axes_.y(), semi_axes_.z()}},
          {"exponents", {e1_, e2_}}};
}

ParameterBox Superquadric::domain(int patch) const {
  internal::requirePatch(type(), patch, 1);
  ParameterBox box;
  box.upper = Eigen::Vector2d(kTwoPi, std::numbers::pi);
  return box;
}

double Superquadric::implicit(const Eigen::Vector3d& x, Eigen::Vector3d& grad,
                              Eigen::Matrix3d& hess) const {
  const double p = 2.0 / e2_, m = e2_ / e1_, r = 2.0 / e1_;
  const double a = semi_axes_.x(), b = semi_axes_.y(), c = semi_axes_.z();
  const double X = std::abs(x.x()) / a, Y = std::abs(x.y()) / b, Z = std::abs(x.z()) / c;
  const double sx = std::copysign(1.0, x.x()), sy = std::copysign(1.0, x.y());
  const double sz = std::copysign(1.0, x.z());
  // u = |x/a|^p + |y/b|^p and its derivatives (p - 1 > 0, so ux is finite at X = 0).
  const double u = std::pow(X, p) + std::pow(Y, p);
  const double ux = p * std::pow(X, p - 1.0) * sx / a;
  const double uy = p * std::pow(Y, p - 1.0) * sy / b;
  const double uxx = p * (p - 1.0) * std::pow(std::max(X, kPowFloor), p - 2.0) / (a * a);
  const double uyy = p * (p - 1.0) * std::pow(std::max(Y, kPowFloor), p - 2.0) / (b * b);
  // The floor makes the pole (u = 0) finite; with m = 1 it is exact (ellipsoid-like pole).
  const double uf = std::max(u, kPowFloor);
  const double um1 = m * std::pow(uf, m - 1.0);
  const double um2 = m == 1.0 ? 0.0 : m * (m - 1.0) * std::pow(uf, m - 2.0);
  grad = Eigen::Vector3d(um1 * ux, um1 * uy, r * std::pow(Z, r - 1.0) * sz / c);
  hess.setZero();
  hess(0, 0) = um2 * ux * ux + um1 * uxx;
  hess(1, 1) = um2 * uy * uy + um1 * uyy;
  hess(0, 1) = hess(1, 0) = um2 * ux * uy;
  hess(2, 2) = r * (r - 1.0) * std::pow(std::max(Z, kPowFloor), r - 2.0) / (c * c);
  return std::pow(u, m) + std::pow(Z, r);
}

SurfacePoint Superquadric::evaluate(int /*patch*/, const Eigen::Vector2d& gamma) const {
  const double c1 = std::cos(gamma.x()), s1 = std::sin(gamma.x());
  const double c2 = std::cos(gamma.y()), s2 = std::sin(gamma.y());
  const double a = semi_axes_.x(), b = semi_axes_.y(), c = semi_axes_.z();
  const double P = spow(s2, e1_), Q = spow(c2, e1_);
  const double A = spow(c1, e2_), B = spow(s1, e2_);
  const double dP = dspow(s2, e1_) * c2, dQ = -dspow(c2, e1_) * s2;
  const double dA = -dspow(c1, e2_) * s1, dB = dspow(s1, e2_) * c1;
  SurfacePoint sp;
  sp.p = Eigen::Vector3d(a * P * A, b * P * B, c * Q);
  sp.dp.col(0) = Eigen::Vector3d(a * P * dA, b * P * dB, 0.0);
  sp.dp.col(1) = Eigen::Vector3d(a * dP * A, b * dP * B, c * dQ);
  Eigen::Vector3d grad;
  Eigen::Matrix3d hess;
  implicit(sp.p, grad, hess);
  internal::normalFromImplicit(grad, hess, sp);
  return sp;
}

InsideOutside Superquadric::insideOutside(const Eigen::Vector3d& x) const {
  // q = F^e1 is homogeneous of degree 2, so evaluate it at x / t with t = |D x| (every
  // coordinate ratio <= 1: no overflow in the powers 2/e) and scale back:
  // q(x) = t^2 q(x/t), grad q(x) = t grad q(x/t), hess q(x) = hess q(x/t).
  const double t = x.cwiseQuotient(semi_axes_).norm();
  if (t == 0.0) {
    return internal::normalisedInsideOutside(0.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero(),
                                             semi_axes_.minCoeff());
  }
  Eigen::Vector3d grad_f;
  Eigen::Matrix3d hess_f;
  const double f = implicit(x / t, grad_f, hess_f);
  const double fe = std::pow(f, e1_ - 1.0);
  const Eigen::Vector3d grad_q = e1_ * fe * grad_f;
  const Eigen::Matrix3d hess_q =
      e1_ * fe * hess_f + (e1_ * (e1_ - 1.0) * fe / f) * grad_f * grad_f.transpose();
  return internal::normalisedInsideOutside(t * t * f * fe, t * grad_q, hess_q,
                                           semi_axes_.minCoeff());
}

double Superquadric::boundingRadius() const { return semi_axes_.norm(); }

bool Superquadric::isSymmetry(const Eigen::Matrix3d& R, double tolerance) const {
  // F depends on |x|, |y|, |z| only: a diagonal of signs with determinant +1. (Equal
  // semi-axes add quarter turns; they are not needed to mark copies and are left out.)
  const Eigen::Vector3d signs = R.diagonal().array().sign();
  if (signs.prod() < 0.5) return false;
  return (R - Eigen::Matrix3d(signs.asDiagonal())).cwiseAbs().maxCoeff() <= tolerance;
}

double Superquadric::volume() const {
  return 2.0 * semi_axes_.prod() * e1_ * e2_ * betaFunction(0.5 * e1_ + 1.0, e1_) *
         betaFunction(0.5 * e2_, 0.5 * e2_);
}

TriangleMesh Superquadric::tessellate(int resolution) const {
  return internal::tessellateSphereLike(*this, resolution);
}

}  // namespace prehensile
