#pragma once
// Forward kinematics and Jacobians of a HandModel, in the palm frame. The palm pose in the
// world is applied by the caller (the kinestatic problem), so these functions stay free of
// world placement.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "prehensile/core/kinematics/hand_model.hpp"

namespace prehensile {

/// Per-evaluation buffers for one HandModel. Cheap to keep one per thread.
struct HandState {
  HandState() = default;
  explicit HandState(const HandModel& model);

  Eigen::VectorXd q;                      ///< Independent dof values the state was computed at.
  std::vector<Eigen::Isometry3d> X_PL;    ///< Pose of every link in the palm frame.
  std::vector<Eigen::Vector3d> axis_P;    ///< Each joint's unit axis in the palm frame.
  std::vector<Eigen::Vector3d> origin_P;  ///< Each joint's origin in the palm frame.
};

/// Computes every link pose, joint axis and joint origin at dof values q.
/// @pre q.size() == model.dofCount(), state built from model.
void forwardKinematics(const HandModel& model, const Eigen::VectorXd& q, HandState& state);

/// Positional Jacobian d p_P / d q (3 x dofCount) of the point p_L fixed in `link`, in the
/// palm frame. Mimic joints add multiplier * their column to the dof they follow.
/// @pre forwardKinematics(model, q, state) was called.
void pointJacobian(const HandModel& model, const HandState& state, int link,
                   const Eigen::Vector3d& p_L, Eigen::Ref<Eigen::MatrixXd> J);

/// Rotational Jacobian (3 x dofCount): angular velocity of `link` in the palm frame per dof.
/// @pre forwardKinematics(model, q, state) was called.
void rotationalJacobian(const HandModel& model, const HandState& state, int link,
                        Eigen::Ref<Eigen::MatrixXd> Jw);

/// The joint value of joint j implied by dof values q (mimic rule applied).
double jointValue(const Joint& joint, const Eigen::VectorXd& q);

}  // namespace prehensile
