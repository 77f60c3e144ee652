#pragma once
// Signed distances of the convex primitives of link collision geometry, in the shape's own
// frame (box centred, cylinder and capsule along z, centred), with their gradients. Positive
// outside, negative inside: the depth below the nearest face. Exact both ways.

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

namespace prehensile::internal {

/// Box of half extents `half`.
inline double boxSignedDistance(const Eigen::Vector3d& x, const Eigen::Vector3d& half,
                                Eigen::Vector3d& grad) {
  const Eigen::Vector3d d = x.cwiseAbs() - half;
  if ((d.array() <= 0).all()) {
    int k = 0;
    const double v = d.maxCoeff(&k);
    grad.setZero();
    grad(k) = x(k) >= 0 ? 1.0 : -1.0;
    return v;
  }
  const Eigen::Vector3d out = d.cwiseMax(0.0);
  const double v = out.norm();
  for (int k = 0; k < 3; ++k) grad(k) = (x(k) >= 0 ? 1.0 : -1.0) * out(k) / v;
  return v;
}

/// Cylinder of radius r and half length h.
inline double cylinderSignedDistance(const Eigen::Vector3d& x, double r, double h,
                                     Eigen::Vector3d& grad) {
  const double rho = std::sqrt(x.x() * x.x() + x.y() * x.y());
  const double dr = rho - r, dz = std::abs(x.z()) - h;
  const Eigen::Vector3d radial =
      rho > 1e-12 ? Eigen::Vector3d(x.x() / rho, x.y() / rho, 0) : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d axial(0, 0, x.z() >= 0 ? 1.0 : -1.0);
  if (dr <= 0 && dz <= 0) {
    grad = dr > dz ? radial : axial;
    return std::max(dr, dz);
  }
  const double a = std::max(dr, 0.0), b = std::max(dz, 0.0);
  const double v = std::sqrt(a * a + b * b);
  grad = (a * radial + b * axial) / v;
  return v;
}

/// Capsule of radius r around the segment z in [-h, h].
inline double capsuleSignedDistance(const Eigen::Vector3d& x, double r, double h,
                                    Eigen::Vector3d& grad) {
  const Eigen::Vector3d u = x - Eigen::Vector3d(0, 0, std::clamp(x.z(), -h, h));
  const double len = u.norm();
  grad = len > 1e-12 ? Eigen::Vector3d(u / len) : Eigen::Vector3d::UnitX();
  return len - r;
}

/// Parameters s, t in [0, 1] of the closest points p1 + s (q1 - p1) and p2 + t (q2 - p2) of
/// two segments (Ericson, Real-Time Collision Detection, 5.1.9): the clamped normal equations,
/// each clamp re-solving the other parameter.
inline void closestSegmentParameters(const Eigen::Vector3d& p1, const Eigen::Vector3d& q1,
                                     const Eigen::Vector3d& p2, const Eigen::Vector3d& q2,
                                     double& s, double& t) {
  const Eigen::Vector3d d1 = q1 - p1, d2 = q2 - p2, r = p1 - p2;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kTiny = 1e-300;
  s = t = 0.0;
  if (a <= kTiny && e <= kTiny) return;  // two points
  if (a <= kTiny) {
    t = std::clamp(f / e, 0.0, 1.0);
    return;
  }
  const double c = d1.dot(r);
  if (e <= kTiny) {
    s = std::clamp(-c / a, 0.0, 1.0);
    return;
  }
  const double b = d1.dot(d2), denom = a * e - b * b;
  s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;
  t = (b * s + f) / e;
  if (t < 0.0) {
    t = 0.0;
    s = std::clamp(-c / a, 0.0, 1.0);
  } else if (t > 1.0) {
    t = 1.0;
    s = std::clamp((b - c) / a, 0.0, 1.0);
  }
}

}  // namespace prehensile::internal
