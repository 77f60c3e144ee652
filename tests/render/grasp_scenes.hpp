#pragma once
// Grasp scenes with fixed, hand-written solutions (not solver output, so the pictures do not
// change when the solver does).

#include <filesystem>

#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"
#include "prehensile/core/object/parametric_surface.hpp"
#include "prehensile/core/optim/grasp_solution.hpp"

namespace prehensile::render::test {

inline HandModel loadShippedHand(const std::string& name) {
  return loadHand(std::filesystem::path(PREHENSILE_DATA_DIR) / "hands" / name /
                  (name + ".hand.json"));
}

/// Fills contact points, normals and forces from the touching configuration: each tip contact
/// point in the world, the object's outward normal taken as -(tip normal), and a force of
/// `force` N pushing along the tip normal tilted a little.
inline void addTipContacts(const HandModel& hand, GraspSolution& solution, double force) {
  HandState state(hand);
  forwardKinematics(hand, solution.q_touching, state);
  for (int f = 0; f < hand.fingerCount(); ++f) {
    const Finger& finger = hand.fingers[f];
    const Eigen::Isometry3d X_WT = solution.X_WP * state.X_PL[finger.tip_link];
    SolvedContact contact;
    contact.finger = f;
    contact.link = finger.tip_link;
    contact.p_T = finger.contact.p_T;
    contact.n_T = finger.contact.n_T;
    contact.point = X_WT * finger.contact.p_T;
    contact.normal = -(X_WT.linear() * finger.contact.n_T);
    contact.point_touching = contact.point;
    contact.point_grasping = contact.point;
    const Eigen::Vector3d tangent = contact.normal.cross(Eigen::Vector3d::UnitZ()).normalized();
    contact.force = force * (-contact.normal + 0.3 * tangent) * (1.0 + 0.5 * f);
    solution.contacts.push_back(contact);
  }
}

/// The planar two-finger hand closing on nothing in particular, three configurations apart.
inline GraspSolution planarSolution(const HandModel& hand) {
  GraspSolution solution;
  solution.feasible = true;
  solution.X_WP = Eigen::Translation3d(0.0, -1.6, 0.0) * Eigen::Isometry3d::Identity();
  solution.q_touching = Eigen::Vector4d(0.35, 0.55, 0.35, 0.55);
  solution.q_grasping = Eigen::Vector4d(0.45, 0.60, 0.45, 0.60);
  solution.q_reference = Eigen::Vector4d(0.75, 0.80, 0.75, 0.80);
  (void)hand;
  return solution;
}

/// The SAH at mid-range joint values under an ellipsoid (the paper's example 2 setting).
inline GraspSolution sahSolution(const HandModel& hand) {
  GraspSolution solution;
  solution.feasible = true;
  solution.X_WP = Eigen::Translation3d(-20.0, 0.0, -95.0) * Eigen::Isometry3d::Identity();
  const Eigen::VectorXd mid = 0.5 * (hand.dof_lower + hand.dof_upper);
  solution.q_touching = mid;
  solution.q_grasping = mid + 0.05 * Eigen::VectorXd::Ones(mid.size());
  solution.q_reference = mid + 0.2 * Eigen::VectorXd::Ones(mid.size());
  addTipContacts(hand, solution, 1.0);
  return solution;
}

}  // namespace prehensile::render::test
