#pragma once
// A closed cylinder (side and two flat caps), axis along z, centred on the origin.

#include "prehensile/core/object/parametric_surface.hpp"

namespace prehensile {

/// Capped cylinder of radius R and length L. Type "cylinder", dimensions "radius": [R],
/// "length": [L]. Three patches:
/// - 0 "side": gamma = (angle, z), angle in [0, 2 pi], z in [-L/2, L/2],
///   s = (R cos angle, R sin angle, z);
/// - 1 "top" (z = L/2, normal +z) and 2 "bottom" (z = -L/2, normal -z): gamma = (u, v) in
///   [-1, 1]^2 through the elliptical square-to-disc map
///   s = (R u sqrt(1 - v^2/2), R v sqrt(1 - u^2/2), +-L/2).
///   Chosen over polar (rho, angle) because polar coordinates are singular at the cap centre
///   (ds/dangle = 0), which is exactly where an axial pinch puts the contact; this map is
///   smooth with a full-rank Jacobian everywhere except the four corners of the square,
///   which lie on the rim, and its domain is a box as the solver needs.
/// The normal is discontinuous across the rim, as the solid is.
class Cylinder final : public ParametricSurface {
 public:
  /// @throws std::invalid_argument if radius or length is not positive and finite.
  Cylinder(double radius, double length);

  std::string type() const override { return "cylinder"; }
  std::vector<std::pair<std::string, std::vector<double>>> parameters() const override;
  bool planar() const override { return false; }
  int parameterCount() const override { return 2; }
  int patchCount() const override { return 3; }
  std::string patchName(int patch) const override;
  ParameterBox domain(int patch) const override;
  /// @pre 0 <= patch < 3 (not checked: hot path).
  SurfacePoint evaluate(int patch, const Eigen::Vector2d& gamma) const override;
  /// Rvachev intersection of a radial and an axial term, g = f_r + f_z + sqrt(f_r^2 + f_z^2),
  /// f_r, f_z the normalised quadric functions of the infinite cylinder and of the slab
  /// |z| <= L/2. g is exactly 0 on every point of the surface, rim included, its gradient is
  /// the unit face normal on the side and the caps, and it is C-infinity everywhere except
  /// on the two rim circles, where it is only Lipschitz (the solid has an edge there, and
  /// no C1 function can vanish on both faces with a non-zero gradient); there the returned
  /// gradient is the unit bisector of the two face normals.
  InsideOutside insideOutside(const Eigen::Vector3d& x) const override;
  double boundingRadius() const override;
  /// Rotations that map the axis z onto itself or onto -z (turns about the axis, half
  /// turns about a diameter).
  bool isSymmetry(const Eigen::Matrix3d& R, double tolerance) const override;
  /// Side grid plus two fan caps; rim vertices are duplicated per face (sharp normals), so
  /// the mesh is closed by position, not by index.
  TriangleMesh tessellate(int resolution) const override;

  double radius() const { return radius_; }
  double length() const { return length_; }

 private:
  double radius_, length_;
};

}  // namespace prehensile
