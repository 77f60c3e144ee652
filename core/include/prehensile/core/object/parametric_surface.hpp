#pragma once
// Objects the hand grasps, as parametric surfaces s(gamma) with outward normals, their
// derivatives, an inside/outside function and parameter domains. The object frame is the
// world frame. Planar objects lie in the z = 0 plane and have one parameter.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace prehensile {

/// A box of surface parameters, [lower, upper] per parameter (unused entries are 0).
struct ParameterBox {
  Eigen::Vector2d lower = Eigen::Vector2d::Zero();
  Eigen::Vector2d upper = Eigen::Vector2d::Zero();
  bool contains(const ParameterBox& inner, int dims, double tol = 1e-12) const;
};

/// A point of the surface and its first derivatives. Columns beyond parameterCount() are 0.
struct SurfacePoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();   ///< s(gamma)
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();  ///< Outward unit normal at s(gamma).
  Eigen::Matrix<double, 3, 2> dp = Eigen::Matrix<double, 3, 2>::Zero();  ///< ds/dgamma
  Eigen::Matrix<double, 3, 2> dn = Eigen::Matrix<double, 3, 2>::Zero();  ///< dn/dgamma
};

/// A triangle mesh (for drawing and for clearance queries).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3d> normals;  ///< Per vertex, may be empty.
  std::vector<Eigen::Vector3i> triangles;
};

/// Value and gradient of the inside/outside function.
struct InsideOutside {
  double value = 0.0;  ///< < 0 inside, 0 on the surface, > 0 outside.
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
};

/// A smooth object surface made of one or more patches (a capped cylinder has three).
/// Implementations are immutable and thread-safe.
class ParametricSurface {
 public:
  virtual ~ParametricSurface() = default;
  ParametricSurface(const ParametricSurface&) = delete;
  ParametricSurface& operator=(const ParametricSurface&) = delete;

  /// "ellipse", "ellipsoid", "sphere", "cylinder", "superquadric", ...
  virtual std::string type() const = 0;
  /// Named dimensions, e.g. {"semi_axes", {0.8, 0.7}}, as the problem and solution files
  /// write them.
  virtual std::vector<std::pair<std::string, std::vector<double>>> parameters() const = 0;
  virtual bool planar() const = 0;
  /// 1 for planar curves, 2 for surfaces.
  virtual int parameterCount() const = 0;
  virtual int patchCount() const { return 1; }
  virtual std::string patchName(int patch) const;
  /// The whole parameter domain of a patch.
  virtual ParameterBox domain(int patch) const = 0;
  /// s(gamma), its normal and derivatives. @pre gamma inside domain(patch) (or close to it).
  virtual SurfacePoint evaluate(int patch, const Eigen::Vector2d& gamma) const = 0;
  /// Smooth inside/outside function, with |gradient| close to 1 near the surface (so its value
  /// approximates a signed distance in length units there).
  virtual InsideOutside insideOutside(const Eigen::Vector3d& x) const = 0;
  /// The signed distance to the surface and its gradient where the object can give it
  /// exactly (ellipse, ellipsoid, sphere, meshes); elsewhere insideOutside. The solver's
  /// non-penetration rows measure the hand with it.
  virtual InsideOutside signedDistance(const Eigen::Vector3d& x) const { return insideOutside(x); }
  /// Radius of a ball about the origin that contains the object.
  virtual double boundingRadius() const = 0;
  /// Whether the rotation R about the origin maps the surface onto itself, to `tolerance`
  /// (relative to the object's size). False where no symmetry is known (meshes, the default).
  /// Grasp synthesis marks a grasp that another turned by such a rotation equals.
  virtual bool isSymmetry(const Eigen::Matrix3d& R, double tolerance) const;
  /// A closed triangle mesh of the surface (a polyline fan for planar objects is not
  /// needed: planar objects give a thin extruded band of the given thickness).
  virtual TriangleMesh tessellate(int resolution) const = 0;

 protected:
  ParametricSurface() = default;
};

/// Makes a parametric object from its type and named dimensions.
/// @throws std::invalid_argument naming the type or the missing/invalid dimension.
std::shared_ptr<const ParametricSurface> makeParametricSurface(
    const std::string& type,
    const std::vector<std::pair<std::string, std::vector<double>>>& parameters);

}  // namespace prehensile
