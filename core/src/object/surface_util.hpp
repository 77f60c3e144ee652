#pragma once
// Helpers shared by the object surfaces: the normalised inside/outside function, the
// implicit-gradient normal and tessellation of sphere-like parametrisations. Internal.

#include <Eigen/Core>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "prehensile/core/object/parametric_surface.hpp"

namespace prehensile::internal {

/// Normalised inside/outside function of a star-shaped body written as q(x) = 1, q >= 0,
/// q homogeneous of degree 2 about the origin (q = |D x|^2 for an ellipsoid):
///   g = (q - 1) / sqrt(|grad q|^2 + w^2 / r0^2),  w = (1 - q) / (1 + q).
/// On the surface w = 0 and grad g = grad q / |grad q|, a unit normal, so g is a signed
/// distance to first order there. w (zero on the surface to second order) keeps the
/// denominator positive at the centre, where g = -r0, and the function smooth everywhere
/// (plain (q - 1) / |grad q| is undefined at the centre). Far outside g grows like half
/// the distance; deep inside it is within a factor of about 1.5 of the true distance.
/// @pre hess_q is the Hessian of q at x, r0 > 0.
inline InsideOutside normalisedInsideOutside(double q, const Eigen::Vector3d& grad_q,
                                             const Eigen::Matrix3d& hess_q, double r0) {
  const double inv_r0_sq = 1.0 / (r0 * r0);
  const double one_plus_q = 1.0 + q;
  const double w = (1.0 - q) / one_plus_q;
  const double s = grad_q.squaredNorm() + w * w * inv_r0_sq;
  const double inv_sqrt_s = 1.0 / std::sqrt(s);
  const Eigen::Vector3d grad_w = (-2.0 / (one_plus_q * one_plus_q)) * grad_q;
  const Eigen::Vector3d grad_s = 2.0 * (hess_q * grad_q) + (2.0 * w * inv_r0_sq) * grad_w;
  InsideOutside r;
  r.value = (q - 1.0) * inv_sqrt_s;
  r.gradient = inv_sqrt_s * grad_q - (0.5 * (q - 1.0) * inv_sqrt_s / s) * grad_s;
  return r;
}

/// Fills n and dn of `sp` from the implicit function's gradient and Hessian at sp.p:
/// n = grad F / |grad F|, dn = (I - n n^T) H dp / |grad F|. Exact and independent of how
/// degenerate the parametrisation is at that point (poles).
/// @pre grad_f != 0 (true on the surface of every object here).
inline void normalFromImplicit(const Eigen::Vector3d& grad_f, const Eigen::Matrix3d& hess_f,
                               SurfacePoint& sp) {
  const double inv_norm = 1.0 / grad_f.norm();
  sp.n = grad_f * inv_norm;
  const Eigen::Matrix<double, 3, 2> h_dp = hess_f * sp.dp;
  sp.dn = (h_dp - sp.n * (sp.n.transpose() * h_dp)) * inv_norm;
}

/// Tessellates a surface parametrised like the paper's ellipsoid: g1 in [0, 2 pi] the
/// azimuth, g2 in [0, pi] from the +z pole to the -z pole, both poles single points.
/// Rings share their seam vertex and each pole is one vertex, so the mesh is closed with
/// shared indices; triangles are wound counter-clockwise seen from outside.
template <class Surface>
TriangleMesh tessellateSphereLike(const Surface& surface, int resolution) {
  const int n1 = std::max(resolution, 3);
  const int n2 = std::max(resolution / 2, 2);
  TriangleMesh mesh;
  mesh.vertices.reserve(static_cast<std::size_t>(n1 * (n2 - 1) + 2));
  mesh.normals.reserve(mesh.vertices.capacity());
  auto add = [&](double g1, double g2) {
    const SurfacePoint sp = surface.evaluate(0, Eigen::Vector2d(g1, g2));
    mesh.vertices.push_back(sp.p);
    mesh.normals.push_back(sp.n);
  };
  constexpr double kPi = std::numbers::pi;
  add(0.0, 0.0);  // north pole, index 0
  for (int j = 1; j < n2; ++j) {
    for (int i = 0; i < n1; ++i) add(2.0 * kPi * i / n1, kPi * j / n2);
  }
  add(0.0, kPi);  // south pole, last index
  const int south = static_cast<int>(mesh.vertices.size()) - 1;
  auto ring = [&](int i, int j) { return 1 + (j - 1) * n1 + (i % n1); };
  // g1 grows eastwards and g2 southwards; south x east points outwards.
  for (int i = 0; i < n1; ++i) mesh.triangles.emplace_back(0, ring(i, 1), ring(i + 1, 1));
  for (int j = 1; j + 1 < n2; ++j) {
    for (int i = 0; i < n1; ++i) {
      const int a = ring(i, j), b = ring(i + 1, j), c = ring(i + 1, j + 1), d = ring(i, j + 1);
      mesh.triangles.emplace_back(a, d, b);
      mesh.triangles.emplace_back(b, d, c);
    }
  }
  for (int i = 0; i < n1; ++i) {
    mesh.triangles.emplace_back(ring(i, n2 - 1), south, ring(i + 1, n2 - 1));
  }
  return mesh;
}

/// Checks one dimension value: finite and > 0. index < 0 for a scalar dimension.
/// @throws std::invalid_argument "<type>: <name>[i] must be a positive finite number, got v".
void requirePositive(const std::string& type, const std::string& name, int index, double v);

/// Rejects a patch index out of range (cold paths only: domain, patchName).
/// @throws std::out_of_range naming the type and the patch.
void requirePatch(const std::string& type, int patch, int patch_count);

}  // namespace prehensile::internal
