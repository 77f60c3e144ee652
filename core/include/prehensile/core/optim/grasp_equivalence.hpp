#pragma once
// When two feasible grasps are one: the metric that de-duplicates a run's results, and the
// test that marks a grasp as a symmetric copy of another (the same grasp turned by a rotation
// that maps the object and the external wrench onto themselves).
//
// Grasps are compared by where the hand is, not by joint angles: joint values can differ
// along motions that move nothing (the paper's SAH thumb has two coincident, opposed axes, so
// only the difference of its first two joints matters), and such rows are one grasp.

#include <Eigen/Core>
#include <vector>

#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/optim/grasp_solution.hpp"

namespace prehensile {

/// The metric's tolerances: translations in units of the object's bounding radius, rotations
/// in radians.
struct GraspEquivalenceTolerance {
  double length = 1e-3;  ///< Of the object's bounding radius.
  double angle = 1e-3;   ///< rad.
};

/// Where a solution's hand is, as the metric reads it: for each of the touching, grasping and
/// reference configurations, the palm-frame pose of every link that has geometry (collision
/// or visual) and of every fingertip link; other links are invisible to the comparison.
struct HandPlacement {
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Isometry3d> X_PL;      ///< Touching, then grasping, then reference links.
  std::vector<Eigen::Vector3d> p_contacts;  ///< Each contact's point on the object.
};

/// The placement of `s`'s hand (forward kinematics of its three configurations).
HandPlacement handPlacement(const GraspProblem& problem, const GraspSolution& s);

/// Whether two feasible solutions of `problem` are the same grasp: palm poses, the pose of
/// every link with geometry in all three configurations, and every contact point on the
/// object agree within `tol`.
bool sameGrasp(const GraspProblem& problem, const HandPlacement& a, const HandPlacement& b,
               const GraspEquivalenceTolerance& tol = {});
bool sameGrasp(const GraspProblem& problem, const GraspSolution& a, const GraspSolution& b,
               const GraspEquivalenceTolerance& tol = {});

/// Whether `b` is `a` turned about the object's origin by a rotation S other than the
/// identity that maps the object onto itself (ParametricSurface::isSymmetry) and leaves the
/// external wrench unchanged: b's palm pose is S times a's, the hands agree link by link in
/// the palm frame, and b's contact points are S times a's. Such a grasp is as good as `a` in
/// every respect; a run lists it, marked (GraspSolution::symmetric_copy_of).
bool symmetricCopy(const GraspProblem& problem, const HandPlacement& a, const HandPlacement& b,
                   const GraspEquivalenceTolerance& tol = {});

}  // namespace prehensile
