#pragma once
// Pure geometry for picking contact regions in the 3D view: the first hit of a pixel's ray on
// an object (mesh triangles, or a parametric surface found on a parameter grid
// and refined by Newton's method on the surface itself), and the region a hit stands for.
// No Qt and no GL, so tests call it directly.

#include <Eigen/Core>
#include <optional>
#include <vector>

#include "prehensile/core/object/parametric_surface.hpp"
#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/render/camera.hpp"
#include "prehensile/render/raycast.hpp"
#include "prehensile/render/scene.hpp"

namespace prehensile::gui {

// The pixel ray and the triangle test are the render library's (render/raycast.hpp).
using render::intersectTriangles;
using render::pixelRay;
using render::Ray;
using render::TriangleHit;

/// Where a ray meets an object.
struct SurfaceHit {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  ///< Outward.
  double t = 0.0;
  /// Parametric objects: the patch and the surface parameters of the point. Meshes: -1.
  int patch = -1;
  Eigen::Vector2d gamma = Eigen::Vector2d::Zero();
};

/// The first hit of the ray on the object. Meshes (type "mesh"): the exact triangle hit.
/// Spatial parametric objects: a triangle of a parameter grid of each patch, then Newton on
/// o + t d = s(gamma). Planar objects (a curve in z = 0): the point of the curve nearest to
/// where the ray crosses z = 0, if within 15 % of the object's size.
std::optional<SurfaceHit> pickSurface(const ParametricSurface& object, const Ray& ray);

/// Where a ray meets a hand link of a scene.
struct LinkHit {
  int link = -1;  ///< MeshInstance::link of the instance hit.
  double t = 0.0;
};

/// The first hit of the ray on the scene's instances that draw a hand link (any
/// configuration, or the hand at rest), or nullopt.
std::optional<LinkHit> pickLink(const render::Scene& scene, const Ray& ray);

/// The parameter box of `patch` around `gamma` whose half-width along each parameter is
/// `radius` (length unit) divided by |ds/dgamma_i| there, clipped to the patch's domain.
ParameterBox regionAround(const ParametricSurface& object, int patch, const Eigen::Vector2d& gamma,
                          double radius);

/// True when `box` is the whole domain of `patch` (to within 1e-9).
bool isWholePatch(const ParametricSurface& object, int patch, const ParameterBox& box);

/// Adds, for a mesh object, each contact's whole patch (the scene builder draws only narrowed
/// regions) as a chart-shaped sheet in the contact's region colour, with a legend entry.
void addMeshPatchRegions(render::Scene& scene, const GraspProblem& problem, float alpha = 0.85f);

}  // namespace prehensile::gui
