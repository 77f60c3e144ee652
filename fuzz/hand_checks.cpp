#include "hand_checks.hpp"

#include <cmath>
#include <string>

#include "fuzz_support.hpp"
#include "prehensile/core/kinematics/forward_kinematics.hpp"

namespace prehensile::fuzz {

void checkHand(const HandModel& hand) {
  const int links = static_cast<int>(hand.links.size());
  const int joints = static_cast<int>(hand.joints.size());
  const int m = hand.dofCount();
  require(links == joints + 1, "one link per joint plus the palm");
  require(hand.links[0].parent_joint == -1, "links[0] is the root");
  for (int j = 0; j < joints; ++j) {
    const Joint& joint = hand.joints[static_cast<std::size_t>(j)];
    require(joint.parent_link >= 0 && joint.parent_link <= j,
            "joint " + joint.name + ": its parent link comes first");
    require(joint.child_link == j + 1, "joint " + joint.name + ": child link follows it");
    require(hand.links[static_cast<std::size_t>(j + 1)].parent_joint == j,
            "link parent_joint matches");
    if (joint.type == JointType::kRevolute) {
      require(joint.dof >= 0 && joint.dof < m, "joint " + joint.name + ": dof in range");
      require(std::abs(joint.axis.norm() - 1.0) < 1e-9, "joint " + joint.name + ": unit axis");
      require(
          std::isfinite(joint.lower) && std::isfinite(joint.upper) && joint.lower <= joint.upper,
          "joint " + joint.name + ": limits");
      require(std::isfinite(joint.multiplier) && std::isfinite(joint.offset),
              "joint " + joint.name + ": mimic rule finite");
    } else {
      require(joint.dof == -1, "fixed joint " + joint.name + " has no dof");
    }
    require(joint.X_PJ.matrix().allFinite(), "joint " + joint.name + ": finite origin");
  }
  require(hand.dof_lower.size() == m && hand.dof_upper.size() == m, "dof limit sizes");
  require(hand.default_joint_stiffness.size() == m && hand.default_torque_min.size() == m &&
              hand.default_torque_max.size() == m,
          "per-dof defaults sized");
  require(hand.default_joint_stiffness.allFinite() && hand.default_torque_min.allFinite() &&
              hand.default_torque_max.allFinite(),
          "per-dof defaults finite");
  require(hand.fingerCount() > 0, "at least one finger");
  for (const Finger& f : hand.fingers) {
    require(f.tip_link > 0 && f.tip_link < links, "finger " + f.name + ": tip link in range");
    require(f.joints.size() == f.links.size(), "finger " + f.name + ": chain sizes");
    for (int j : f.joints) require(j >= 0 && j < joints, "finger " + f.name + ": joint index");
    for (int d : f.dofs) require(d >= 0 && d < m, "finger " + f.name + ": dof index");
    require(f.contact.p_T.allFinite() && std::abs(f.contact.n_T.norm() - 1.0) < 1e-9,
            "finger " + f.name + ": contact point and unit normal");
  }
  HandState state(hand);
  const Eigen::VectorXd q = 0.5 * (hand.dof_lower + hand.dof_upper);
  forwardKinematics(hand, q, state);
  for (const Eigen::Isometry3d& X : state.X_PL) {
    require(X.matrix().allFinite(), "forward kinematics is finite");
  }
}

}  // namespace prehensile::fuzz
