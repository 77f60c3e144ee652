#include "prehensile/core/optim/grasp_equivalence.hpp"

#include <Eigen/Geometry>

#include "prehensile/core/kinematics/forward_kinematics.hpp"

namespace prehensile {

namespace {

double rotationAngle(const Eigen::Matrix3d& R) {
  // Robust near 0 and pi, unlike acos of the trace alone.
  return Eigen::AngleAxisd(Eigen::Quaterniond(R).normalized()).angle();
}

bool sameLinks(const HandPlacement& a, const HandPlacement& b, double length,
               const GraspEquivalenceTolerance& tol) {
  if (a.X_PL.size() != b.X_PL.size() || a.p_contacts.size() != b.p_contacts.size()) return false;
  for (std::size_t i = 0; i < a.X_PL.size(); ++i) {
    if ((a.X_PL[i].translation() - b.X_PL[i].translation()).norm() > tol.length * length)
      return false;
    if (rotationAngle(a.X_PL[i].linear().transpose() * b.X_PL[i].linear()) > tol.angle)
      return false;
  }
  return true;
}

// b's palm pose and contact points are S times a's.
bool placedBy(const Eigen::Matrix3d& S, const HandPlacement& a, const HandPlacement& b,
              double length, const GraspEquivalenceTolerance& tol) {
  if ((S * a.X_WP.translation() - b.X_WP.translation()).norm() > tol.length * length) return false;
  if (rotationAngle((S * a.X_WP.linear()).transpose() * b.X_WP.linear()) > tol.angle) return false;
  for (std::size_t c = 0; c < a.p_contacts.size(); ++c)
    if ((S * a.p_contacts[c] - b.p_contacts[c]).norm() > tol.length * length) return false;
  return true;
}

}  // namespace

HandPlacement handPlacement(const GraspProblem& problem, const GraspSolution& s) {
  const HandModel& hand = *problem.hand;
  HandPlacement p;
  p.X_WP = s.X_WP;
  // Links with geometry, and every fingertip link (where the contacts are, even on a hand
  // drawn without geometry). Link 0 is the palm, the identity in its own frame.
  std::vector<bool> compared(hand.links.size(), false);
  for (std::size_t l = 1; l < hand.links.size(); ++l)
    compared[l] = !hand.links[l].collisions.empty() || !hand.links[l].visuals.empty();
  for (const Finger& f : hand.fingers)
    if (f.tip_link > 0) compared[static_cast<std::size_t>(f.tip_link)] = true;
  HandState state(hand);
  for (const Eigen::VectorXd* q : {&s.q_touching, &s.q_grasping, &s.q_reference}) {
    forwardKinematics(hand, *q, state);
    for (std::size_t l = 1; l < hand.links.size(); ++l)
      if (compared[l]) p.X_PL.push_back(state.X_PL[l]);
  }
  for (const SolvedContact& c : s.contacts) p.p_contacts.push_back(c.point);
  return p;
}

bool sameGrasp(const GraspProblem& problem, const HandPlacement& a, const HandPlacement& b,
               const GraspEquivalenceTolerance& tol) {
  const double length = problem.object->boundingRadius();
  return sameLinks(a, b, length, tol) && placedBy(Eigen::Matrix3d::Identity(), a, b, length, tol);
}

bool sameGrasp(const GraspProblem& problem, const GraspSolution& a, const GraspSolution& b,
               const GraspEquivalenceTolerance& tol) {
  return sameGrasp(problem, handPlacement(problem, a), handPlacement(problem, b), tol);
}

bool symmetricCopy(const GraspProblem& problem, const HandPlacement& a, const HandPlacement& b,
                   const GraspEquivalenceTolerance& tol) {
  const double length = problem.object->boundingRadius();
  if (!sameLinks(a, b, length, tol)) return false;
  // The only rotation that can carry a's palm onto b's.
  const Eigen::Matrix3d S = b.X_WP.linear() * a.X_WP.linear().transpose();
  if (rotationAngle(S) <= tol.angle) return false;  // the same grasp, not a copy
  if (!problem.object->isSymmetry(S, tol.angle)) return false;
  // The load must turn onto itself too, or the copy resists another wrench.
  const Eigen::Matrix<double, 6, 1>& w = problem.external_wrench;
  if ((S * w.head<3>() - w.head<3>()).norm() > tol.angle * w.head<3>().norm() ||
      (S * w.tail<3>() - w.tail<3>()).norm() > tol.angle * w.tail<3>().norm())
    return false;
  return placedBy(S, a, b, length, tol);
}

}  // namespace prehensile
