#pragma once
// Quadric objects: the planar ellipse, the ellipsoid and the sphere, in the paper's
// parametrisation. Prefer makeParametricSurface(); these are public so that code that
// knows the concrete type can call evaluate() without a virtual dispatch.

#include "prehensile/core/object/parametric_surface.hpp"

namespace prehensile {

/// Planar ellipse s(g) = (a cos g, b sin g, 0), g in [0, 2 pi], in the z = 0 plane.
/// insideOutside ignores z. Type "ellipse", dimension "semi_axes": [a, b].
class Ellipse final : public ParametricSurface {
 public:
  /// @throws std::invalid_argument if a or b is not positive and finite.
  Ellipse(double a, double b);

  std::string type() const override { return "ellipse"; }
  std::vector<std::pair<std::string, std::vector<double>>> parameters() const override;
  bool planar() const override { return true; }
  int parameterCount() const override { return 1; }
  ParameterBox domain(int patch) const override;
  /// Uses gamma[0]; only column 0 of dp and dn is filled. z components are 0.
  SurfacePoint evaluate(int patch, const Eigen::Vector2d& gamma) const override;
  /// Normalised 2-D quadric function (see the .cpp): unit gradient on the curve, -min(a, b)
  /// at the centre, C-infinity. The z component of the gradient is 0.
  InsideOutside insideOutside(const Eigen::Vector3d& x) const override;
  InsideOutside signedDistance(const Eigen::Vector3d& x) const override;
  double boundingRadius() const override;
  /// Rotations about z that keep R^T D R = D in the plane (D = diag(1/a^2, 1/b^2)): the
  /// half turn, any turn for a circle.
  bool isSymmetry(const Eigen::Matrix3d& R, double tolerance) const override;
  /// An elliptic band of thickness 0.05 * boundingRadius() centred on z = 0.
  TriangleMesh tessellate(int resolution) const override;

  double a() const { return a_; }
  double b() const { return b_; }

 private:
  double a_, b_;
};

/// Ellipsoid s(g1, g2) = (a cos g1 sin g2, b sin g1 sin g2, c cos g2), g1 in [0, 2 pi],
/// g2 in [0, pi] (the paper's parametrisation: g2 = 0 is the +z pole). The normal comes
/// from the implicit gradient, so it is defined at the poles too, where ds/dg1 = 0.
/// Type "ellipsoid" ("semi_axes": [a, b, c]) or, built with makeSphere, "sphere" ("radius").
class Ellipsoid final : public ParametricSurface {
 public:
  /// @throws std::invalid_argument if a semi-axis is not positive and finite.
  Ellipsoid(double a, double b, double c);
  /// A sphere: reports type "sphere" and the dimension "radius".
  /// @throws std::invalid_argument if radius is not positive and finite.
  static std::shared_ptr<const Ellipsoid> makeSphere(double radius);

  std::string type() const override { return sphere_ ? "sphere" : "ellipsoid"; }
  std::vector<std::pair<std::string, std::vector<double>>> parameters() const override;
  bool planar() const override { return false; }
  int parameterCount() const override { return 2; }
  ParameterBox domain(int patch) const override;
  SurfacePoint evaluate(int patch, const Eigen::Vector2d& gamma) const override;
  /// Normalised quadric function (see the .cpp): unit gradient on the surface, -min(a, b, c)
  /// at the centre, C-infinity.
  InsideOutside insideOutside(const Eigen::Vector3d& x) const override;
  InsideOutside signedDistance(const Eigen::Vector3d& x) const override;
  double boundingRadius() const override;
  /// R^T D R = D, D = diag(1/a^2, 1/b^2, 1/c^2): half turns about the axes, any rotation
  /// about an axis of revolution (two equal semi-axes), any rotation for a sphere.
  bool isSymmetry(const Eigen::Matrix3d& R, double tolerance) const override;
  TriangleMesh tessellate(int resolution) const override;

  const Eigen::Vector3d& semiAxes() const { return semi_axes_; }
  bool isSphere() const { return sphere_; }

 private:
  Ellipsoid(double a, double b, double c, bool sphere);

  Eigen::Vector3d semi_axes_;
  Eigen::Vector3d inv_sq_;  ///< 1 / semi_axes^2, the Hessian of q / 2.
  bool sphere_ = false;
};

}  // namespace prehensile
