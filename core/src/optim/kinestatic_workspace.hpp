#pragma once
// One thread's evaluation of the kinestatic program (as Pinocchio's Data beside its Model):
// the palm base rotation of the current attempt, the quantities every constraint block reads
// (palm pose, forward kinematics at touching and grasping, each contact's object point,
// fingertip point and spring force, with derivatives), the stacked residuals and Jacobians,
// and the buffers behind them. Sized once from a KinestaticModel; evaluating allocates nothing.

#include <Eigen/Core>
#include <array>
#include <vector>

#include "optim/kinestatic_model.hpp"
#include "prehensile/core/kinematics/forward_kinematics.hpp"

namespace prehensile::internal {

/// World position of a link point and its derivatives.
struct PointEval {
  Eigen::Vector3d p_P;            ///< palm frame
  Eigen::Vector3d x;              ///< world
  Eigen::MatrixXd J;              ///< 3 x m, world, dof level
  Eigen::Matrix<double, 3, 6> P;  ///< 3 x palm_size (first columns used)
};

/// The palm pose T_H encoded in y: R = R_base exp([r]) spatial, R(theta) planar.
struct PalmState {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  std::array<Eigen::Matrix3d, 3> dR;  ///< dR / d rotation parameter i
};

/// What the blocks read about one contact.
struct ContactState {
  SurfacePoint object;           ///< s_c(gamma) with normal and derivatives
  TipGeometry tip;               ///< fingertip point p(beta), normal, tangents (tip frame)
  PointEval touching, grasping;  ///< the tip point at q_t and q_g
  Eigen::Matrix3d R_touching, R_grasping;  ///< tip frame, world
  /// World motion of the pad point per beta at touching and grasping.
  Eigen::Matrix<double, 3, 2> B_touching, B_grasping;
  Eigen::MatrixXd Jw_touching;  ///< 3 x m angular Jacobian of the tip at q_t (grad only)
  /// Spring law: f = K(n_in)(x_g - x_t), K = kt I + (kn - kt) n n^T; SF torsion moment.
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  Eigen::MatrixXd dforce, dmoment;  ///< 3 x n (grad only)
};

/// The residuals and Jacobians of one block set.
struct StackedRows {
  double objective = 0;
  Eigen::VectorXd objective_grad;
  Eigen::VectorXd eq, in;
  Eigen::MatrixXd eq_jac, in_jac;
  Eigen::VectorXd y;  ///< where they were evaluated
  bool grad = false;
  bool valid = false;
};

struct KinestaticWorkspace {
  explicit KinestaticWorkspace(const KinestaticModel& model);

  Eigen::Matrix3d R_base = Eigen::Matrix3d::Identity();
  PalmState palm;
  Eigen::VectorXd qr, qg, qt;
  HandState touching, grasping;
  std::vector<ContactState> contacts;
  std::array<StackedRows, 2> stacked;  ///< per ConstraintSelection, as KinestaticModel::sets
  PenetrationConstraints::Buffers penetration;
  /// Scratch matrices of the blocks (sized n or m once, then reused).
  Eigen::MatrixXd scratch_3n_a, scratch_3n_b, scratch_mn;
  Eigen::RowVectorXd scratch_row_a, scratch_row_b, scratch_row_c;
  std::vector<Eigen::Vector3d> scratch_c, scratch_a;
  PointEval scratch_point;

  /// Computes what `needs` asks for at y (palm pose, kinematics, contact states).
  void prepare(const KinestaticModel& model, const Eigen::VectorXd& y, bool grad,
               const EvaluationNeeds& needs);
  /// The world position of a point of `link` in `state` and, with grad, its derivatives.
  void pointEval(const KinestaticModel& model, const HandState& state, int link,
                 const Eigen::Vector3d& p_L, bool grad, PointEval& out) const;
  /// d(R v_P)/d palm rotation columns for a palm-frame vector v_P.
  void palmRotationColumns(const KinestaticModel& model, const Eigen::Vector3d& v_P,
                           Eigen::Matrix<double, 3, 6>& P) const;
  /// Invalidates every cached evaluation (after the base rotation changes).
  void invalidate() {
    for (StackedRows& s : stacked) s.valid = false;
  }

 private:
  void palmFromY(const KinestaticModel& model, const Eigen::VectorXd& y);
  void contactGeometry(const KinestaticModel& model, std::size_t ci, const Eigen::VectorXd& y,
                       bool grad);
  void contactForces(const KinestaticModel& model, std::size_t ci, const Eigen::VectorXd& y,
                     bool grad);
};

}  // namespace prehensile::internal
