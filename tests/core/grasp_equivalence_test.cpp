// When two grasps are one (grasp_equivalence.hpp): joint values that move no link are the same
// grasp, a grasp turned by a symmetry of the object and load is a marked copy, and a run's
// list holds neither twice.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/object/cylinder.hpp"
#include "prehensile/core/object/ellipsoid.hpp"
#include "prehensile/core/object/mesh_surface.hpp"
#include "prehensile/core/object/superquadric.hpp"
#include "prehensile/core/optim/grasp_equivalence.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "support/untimed_problem.hpp"

namespace prehensile {
namespace {

const std::filesystem::path kRoot = PREHENSILE_DATA_DIR;
constexpr double kPi = std::numbers::pi;

Eigen::Matrix3d turn(double angle, const Eigen::Vector3d& axis) {
  return Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
}

struct Example2 {
  GraspProblem problem;
  GraspSolution best;
};

const Example2& example2() {
  static const Example2 e = [] {
    Example2 x;
    x.problem = test_support::untimed(readProblemFile(kRoot / "resources/problems/example2.json",
                                                      plugin::defaultHandRegistry(), {{kRoot}}));
    x.problem.solver.starts = 4;
    SynthesisOptions options;
    options.diagnose_infeasible = false;
    const SynthesisResult r = synthesizeGrasps(x.problem, options);
    if (!r.solutions.empty()) x.best = r.solutions.front();
    return x;
  }();
  return e;
}

int dof(const HandModel& hand, const std::string& name) {
  for (int i = 0; i < hand.dofCount(); ++i)
    if (hand.dof_names[static_cast<std::size_t>(i)] == name) return i;
  return -1;
}

GraspSolution withJoints(GraspSolution s, int j, double dj, int k = -1, double dk = 0.0) {
  for (Eigen::VectorXd* q : {&s.q_touching, &s.q_grasping, &s.q_reference}) {
    (*q)(j) += dj;
    if (k >= 0) (*q)(k) += dk;
  }
  return s;
}

TEST(ObjectSymmetry, RotationsThatMapEachShapeOntoItself) {
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                        z = Eigen::Vector3d::UnitZ();
  const double tol = 1e-6;
  const Ellipsoid ellipsoid(30, 20, 10);
  EXPECT_TRUE(ellipsoid.isSymmetry(turn(kPi, x), tol));
  EXPECT_TRUE(ellipsoid.isSymmetry(turn(kPi, z), tol));
  EXPECT_FALSE(ellipsoid.isSymmetry(turn(kPi / 2, x), tol));
  EXPECT_FALSE(ellipsoid.isSymmetry(turn(0.3, z), tol));
  EXPECT_FALSE(ellipsoid.isSymmetry(turn(kPi, x + y), tol));
  const Ellipsoid spheroid(20, 20, 35);  // axis of revolution z
  EXPECT_TRUE(spheroid.isSymmetry(turn(0.3, z), tol));
  EXPECT_FALSE(spheroid.isSymmetry(turn(0.3, x), tol));
  EXPECT_TRUE(Ellipsoid::makeSphere(5)->isSymmetry(turn(1.1, x + 2 * y - z), tol));
  const Cylinder cylinder(10, 40);
  EXPECT_TRUE(cylinder.isSymmetry(turn(0.7, z), tol));
  EXPECT_TRUE(cylinder.isSymmetry(turn(kPi, x + y), tol));
  EXPECT_FALSE(cylinder.isSymmetry(turn(kPi / 2, x), tol));
  const Superquadric box_like(Eigen::Vector3d(30, 20, 10), 0.3, 0.3);
  EXPECT_TRUE(box_like.isSymmetry(turn(kPi, y), tol));
  EXPECT_FALSE(box_like.isSymmetry(turn(kPi / 2, z), tol));
  const Ellipse ellipse(0.8, 0.7);
  EXPECT_TRUE(ellipse.isSymmetry(turn(kPi, z), tol));
  EXPECT_FALSE(ellipse.isSymmetry(turn(kPi / 2, z), tol));
  EXPECT_FALSE(ellipse.isSymmetry(turn(kPi, x), tol));  // out of the plane
  EXPECT_TRUE(Ellipse(0.5, 0.5).isSymmetry(turn(0.4, z), tol));
  // A mesh knows no symmetry, even of a box.
  const std::filesystem::path box = kRoot / "objects/box/box.obj";
  const auto mesh =
      loadMeshSurface(MeshObjectSpec{box, box.string(), 1.0, {MeshRegion{"side", {0, 25, 0}, 15}}});
  EXPECT_FALSE(mesh->isSymmetry(turn(kPi, z), tol));
}

TEST(GraspEquivalence, JointMotionThatMovesNoLinkIsTheSameGrasp) {
  const Example2& e = example2();
  ASSERT_FALSE(e.best.q_touching.size() == 0) << "example 2 found no grasp";
  const HandModel& hand = *e.problem.hand;
  const int j0 = dof(hand, "thumb_j0"), j1 = dof(hand, "thumb_j1"), j2 = dof(hand, "thumb_j2");
  ASSERT_GE(j0, 0);
  ASSERT_GE(j1, 0);
  ASSERT_GE(j2, 0);
  // The premise, checked: the SAH thumb's first two axes coincide, opposed, so raising both
  // leaves the thumb tip where it was.
  const GraspSolution shifted = withJoints(e.best, j0, 0.05, j1, 0.05);
  HandState before(hand), after(hand);
  forwardKinematics(hand, e.best.q_grasping, before);
  forwardKinematics(hand, shifted.q_grasping, after);
  const int tip = hand.fingers[static_cast<std::size_t>(hand.findFinger("thumb"))].tip_link;
  ASSERT_LT((before.X_PL[tip].translation() - after.X_PL[tip].translation()).norm(), 1e-9);
  EXPECT_TRUE(sameGrasp(e.problem, e.best, shifted));
  // Joint motions that do move links are other grasps.
  EXPECT_FALSE(sameGrasp(e.problem, e.best, withJoints(e.best, j0, 0.05)));
  EXPECT_FALSE(sameGrasp(e.problem, e.best, withJoints(e.best, j2, 0.01)));
  GraspSolution moved = e.best;
  moved.X_WP.translation().x() += 0.5;
  EXPECT_FALSE(sameGrasp(e.problem, e.best, moved));
}

TEST(GraspEquivalence, AGraspTurnedByASymmetryOfObjectAndLoadIsACopy) {
  const Example2& e = example2();
  ASSERT_FALSE(e.best.q_touching.size() == 0) << "example 2 found no grasp";
  // The example's ellipsoid has distinct semi-axes: a half turn about x maps it onto itself.
  const Eigen::Matrix3d S = turn(kPi, Eigen::Vector3d::UnitX());
  GraspSolution turned = e.best;
  turned.X_WP = Eigen::Isometry3d(S) * e.best.X_WP;
  for (SolvedContact& c : turned.contacts) c.point = S * c.point;
  const HandPlacement a = handPlacement(e.problem, e.best), b = handPlacement(e.problem, turned);
  EXPECT_TRUE(symmetricCopy(e.problem, a, b));
  EXPECT_FALSE(sameGrasp(e.problem, a, b));
  EXPECT_FALSE(symmetricCopy(e.problem, a, a)) << "a grasp is not its own copy";
  // A load that the half turn does not keep: the copy would resist another wrench.
  GraspProblem loaded = e.problem;
  loaded.external_wrench << 0, 0.3, 0, 0, 0, 0;
  EXPECT_FALSE(symmetricCopy(loaded, a, b));
  loaded.external_wrench << 0.3, 0, 0, 0, 0, 0;  // along the turn's axis: kept
  EXPECT_TRUE(symmetricCopy(loaded, a, b));
  // A quarter turn is no symmetry of this ellipsoid.
  const Eigen::Matrix3d Q = turn(kPi / 2, Eigen::Vector3d::UnitX());
  GraspSolution quarter = e.best;
  quarter.X_WP = Eigen::Isometry3d(Q) * e.best.X_WP;
  for (SolvedContact& c : quarter.contacts) c.point = Q * c.point;
  EXPECT_FALSE(symmetricCopy(e.problem, a, handPlacement(e.problem, quarter)));
}

TEST(GraspEquivalence, ARunListsNoGraspTwice) {
  // Example 2 with its own 32 starts. Checked from the contacts alone: no two listed grasps
  // have the same energy and the same contact points, and every marked copy equals its
  // original turned by the rotation between their palms.
  GraspProblem p = test_support::untimed(readProblemFile(kRoot / "resources/problems/example2.json",
                                                         plugin::defaultHandRegistry(), {{kRoot}}));
  SynthesisOptions options;
  options.diagnose_infeasible = false;
  const SynthesisResult r = synthesizeGrasps(p, options);
  ASSERT_GT(r.solutions.size(), 1u);
  const double length = p.object->boundingRadius();
  int copies = 0;
  for (std::size_t i = 0; i < r.solutions.size(); ++i) {
    const GraspSolution& b = r.solutions[i];
    for (std::size_t k = 0; k < i; ++k) {
      const GraspSolution& a = r.solutions[k];
      if (std::abs(a.energy - b.energy) > 1e-7 * a.energy) continue;
      double apart = 0.0;
      for (std::size_t c = 0; c < a.contacts.size(); ++c)
        apart = std::max(apart, (a.contacts[c].point - b.contacts[c].point).norm());
      EXPECT_GT(apart, 1e-3 * length) << "grasps " << k << " and " << i << " are one";
    }
    if (b.symmetric_copy_of < 0) continue;
    ++copies;
    ASSERT_LT(b.symmetric_copy_of, static_cast<int>(i));
    const GraspSolution& a = r.solutions[static_cast<std::size_t>(b.symmetric_copy_of)];
    EXPECT_NEAR(a.energy, b.energy, 1e-6 * a.energy);
    const Eigen::Matrix3d S = b.X_WP.linear() * a.X_WP.linear().transpose();
    EXPECT_TRUE(p.object->isSymmetry(S, 1e-3));
    for (std::size_t c = 0; c < a.contacts.size(); ++c)
      EXPECT_LT((S * a.contacts[c].point - b.contacts[c].point).norm(), 1e-3 * length);
  }
  EXPECT_EQ(copies, r.stats.symmetric_copies);
}

}  // namespace
}  // namespace prehensile
