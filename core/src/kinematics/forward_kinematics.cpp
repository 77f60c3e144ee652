// Forward kinematics and Jacobians. Everything here runs inside the solver's inner loop, so
// after HandState's constructor nothing allocates: fixed-size Eigen types only.

#include "prehensile/core/kinematics/forward_kinematics.hpp"

#include <stdexcept>
#include <string>

namespace prehensile {

HandState::HandState(const HandModel& model)
    : q(Eigen::VectorXd::Zero(model.dofCount())),
      X_PL(model.links.size(), Eigen::Isometry3d::Identity()),
      axis_P(model.joints.size(), Eigen::Vector3d::UnitZ()),
      origin_P(model.joints.size(), Eigen::Vector3d::Zero()) {}

double jointValue(const Joint& joint, const Eigen::VectorXd& q) {
  if (joint.type == JointType::kFixed || joint.dof < 0) return 0.0;
  return joint.multiplier * q[joint.dof] + joint.offset;
}

void forwardKinematics(const HandModel& model, const Eigen::VectorXd& q, HandState& state) {
  if (q.size() != model.dofCount() || state.X_PL.size() != model.links.size() ||
      state.axis_P.size() != model.joints.size()) {
    throw std::invalid_argument("forwardKinematics: q has " + std::to_string(q.size()) +
                                " entries for a hand of " + std::to_string(model.dofCount()) +
                                " dofs, or the state was built for another model");
  }
  state.q = q;  // same size, so no reallocation
  state.X_PL[0].setIdentity();
  // Joints are ordered parent first (HandModel invariant), so one pass suffices.
  for (std::size_t j = 0; j < model.joints.size(); ++j) {
    const Joint& joint = model.joints[j];
    const Eigen::Isometry3d X_PJ = state.X_PL[joint.parent_link] * joint.X_PJ;
    state.origin_P[j] = X_PJ.translation();
    state.axis_P[j] = X_PJ.linear() * joint.axis;
    Eigen::Isometry3d& X_PC = state.X_PL[joint.child_link];
    if (joint.type == JointType::kRevolute) {
      X_PC = X_PJ * Eigen::AngleAxisd(jointValue(joint, q), joint.axis);
    } else {
      X_PC = X_PJ;
    }
  }
}

namespace {

void checkJacobianArgs(const char* fn, const HandModel& model, const HandState& state, int link,
                       const Eigen::Ref<Eigen::MatrixXd>& J) {
  if (link < 0 || link >= static_cast<int>(model.links.size()) ||
      state.X_PL.size() != model.links.size()) {
    throw std::invalid_argument(std::string(fn) + ": link index " + std::to_string(link) +
                                " out of range, or the state was built for another model");
  }
  if (J.rows() != 3 || J.cols() != model.dofCount()) {
    throw std::invalid_argument(std::string(fn) + ": J must be 3 x " +
                                std::to_string(model.dofCount()));
  }
}

/// The joint one step closer to the palm than joint j, or -1.
int parentJoint(const HandModel& model, int j) {
  return model.links[model.joints[j].parent_link].parent_joint;
}

}  // namespace

void pointJacobian(const HandModel& model, const HandState& state, int link,
                   const Eigen::Vector3d& p_L, Eigen::Ref<Eigen::MatrixXd> J) {
  checkJacobianArgs("pointJacobian", model, state, link, J);
  J.setZero();
  const Eigen::Vector3d p_P = state.X_PL[link] * p_L;
  // Walking from the link to the palm visits exactly the joints that move it.
  for (int j = model.links[link].parent_joint; j >= 0; j = parentJoint(model, j)) {
    const Joint& joint = model.joints[j];
    if (joint.type != JointType::kRevolute || joint.dof < 0) continue;
    J.col(joint.dof).noalias() += joint.multiplier * state.axis_P[j].cross(p_P - state.origin_P[j]);
  }
}

void rotationalJacobian(const HandModel& model, const HandState& state, int link,
                        Eigen::Ref<Eigen::MatrixXd> Jw) {
  checkJacobianArgs("rotationalJacobian", model, state, link, Jw);
  Jw.setZero();
  for (int j = model.links[link].parent_joint; j >= 0; j = parentJoint(model, j)) {
    const Joint& joint = model.joints[j];
    if (joint.type != JointType::kRevolute || joint.dof < 0) continue;
    Jw.col(joint.dof).noalias() += joint.multiplier * state.axis_P[j];
  }
}

}  // namespace prehensile
