#pragma once
// Barr's superquadric (superellipsoid), in the same angle convention as the ellipsoid.

#include "prehensile/core/object/parametric_surface.hpp"

namespace prehensile {

/// Superellipsoid with semi-axes (a, b, c) and exponents (e1, e2), type "superquadric",
/// dimensions "semi_axes": [a, b, c], "exponents": [e1, e2]. Barr's parametrisation with
/// signed powers spow(t, e) = sign(t) |t|^e, written with g1 the azimuth in [0, 2 pi] and
/// g2 the polar angle from +z in [0, pi] (Barr's latitude is pi/2 - g2), so that
/// e1 = e2 = 1 is exactly the Ellipsoid parametrisation:
///   s = (a spow(sin g2, e1) spow(cos g1, e2), b spow(sin g2, e1) spow(sin g1, e2),
///        c spow(cos g2, e1)).
/// Implicit function F = (|x/a|^(2/e2) + |y/b|^(2/e2))^(e2/e1) + |z/c|^(2/e1); normals
/// come from its gradient, so they are defined at the poles.
///
/// Exponents are restricted to [kMinExponent, kMaxExponent] = [0.1, 1.9]: below 0.1 the
/// powers 2/e overflow easily and the shape is a box for every practical purpose; at 2 the
/// surface has creases (an octahedron) where the normal is undefined. Inherent to the
/// shape and to Barr's parametrisation, and not hidden:
/// - e < 1: ds/dgamma is unbounded where a sine or cosine of the parametrisation vanishes
///   (the parameter lines through the axes); evaluate() clamps the base of the negative
///   power to 1e-12 there, so values stay finite but are huge. Do not start a solver on
///   those lines.
/// - e > 1: the curvature is unbounded where the surface crosses a coordinate plane, so dn
///   is large near those lines, and insideOutside is C1 only for exponents up to 4/3.
class Superquadric final : public ParametricSurface {
 public:
  static constexpr double kMinExponent = 0.1;
  static constexpr double kMaxExponent = 1.9;

  /// @throws std::invalid_argument if a semi-axis is not positive and finite or an exponent
  /// is outside [kMinExponent, kMaxExponent].
  Superquadric(const Eigen::Vector3d& semi_axes, double e1, double e2);

  std::string type() const override { return "superquadric"; }
  std::vector<std::pair<std::string, std::vector<double>>> parameters() const override;
  bool planar() const override { return false; }
  int parameterCount() const override { return 2; }
  ParameterBox domain(int patch) const override;
  SurfacePoint evaluate(int patch, const Eigen::Vector2d& gamma) const override;
  /// Normalised function of q = F^e1 (homogeneous of degree 2, like |D x|^2 for the
  /// ellipsoid): unit gradient on the surface, -min(a, b, c) at the centre.
  InsideOutside insideOutside(const Eigen::Vector3d& x) const override;
  /// sqrt(a^2 + b^2 + c^2): |x| <= a, |y| <= b, |z| <= c on every superquadric.
  double boundingRadius() const override;
  /// Half turns about the axes (the shape is symmetric in each coordinate).
  bool isSymmetry(const Eigen::Matrix3d& R, double tolerance) const override;
  TriangleMesh tessellate(int resolution) const override;

  const Eigen::Vector3d& semiAxes() const { return semi_axes_; }
  double e1() const { return e1_; }
  double e2() const { return e2_; }
  /// Volume, 2 a b c e1 e2 B(e1/2 + 1, e1) B(e2/2, e2/2) (Jaklic et al.).
  double volume() const;

 private:
  /// F, its gradient and Hessian at x.
  double implicit(const Eigen::Vector3d& x, Eigen::Vector3d& grad, Eigen::Matrix3d& hess) const;

  Eigen::Vector3d semi_axes_;
  double e1_, e2_;
};

}  // namespace prehensile
