#pragma once
// Per-contact geometry shared by the analysis files: the contact frame from the object normal,
// which springs the model has, and the hand Jacobian in the world frame. Never installed.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/optim/grasp_solution.hpp"

namespace prehensile::analysis {

/// One contact as the analysis sees it.
struct ContactFrame {
  ContactModel model = ContactModel::kPCWF;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< Where the force acts (x_g).
  Eigen::Vector3d n_in = Eigen::Vector3d::UnitX();  ///< Inward object normal (unit).
  Eigen::Vector3d t1 = Eigen::Vector3d::UnitY();    ///< Tangents; planar: t1 in the plane.
  Eigen::Vector3d t2 = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d torsion_axis = Eigen::Vector3d::UnitZ();  ///< SF: outward normal, or z.
  double mu = 0.5, nu = 0.1;
  double kn = 1, kt = 0, ktheta = 0;
  /// Force directions of the springs present: n_in, then t1 (, t2) unless PC.
  std::vector<Eigen::Vector3d> force_dirs;
  bool torsion = false;  ///< SF: one more (moment) coordinate about torsion_axis.
  int size() const { return static_cast<int>(force_dirs.size()) + (torsion ? 1 : 0); }
};

/// Frames of every contact of `solution`. @throws std::invalid_argument when the solution
/// does not match the problem.
std::vector<ContactFrame> contactFrames(const GraspProblem& problem, const GraspSolution& solution);

/// Rows of a wrench: 6 spatial, 3 planar (fx, fy, mz).
inline int wrenchDim(const GraspProblem& problem) { return problem.hand->planar ? 3 : 6; }

/// (force, moment) as a wrench of the problem's dimension.
inline Eigen::VectorXd wrenchOf(bool planar, const Eigen::Vector3d& f, const Eigen::Vector3d& m) {
  Eigen::VectorXd w(planar ? 3 : 6);
  if (planar) {
    w << f.x(), f.y(), m.z();
  } else {
    w << f, m;
  }
  return w;
}

/// World-frame positional (3 x m) and rotational (3 x m) Jacobians of the point p_T of
/// `link` at q; also its world position.
void worldJacobians(const HandModel& hand, HandState& state, const Eigen::Isometry3d& X_WP,
                    const Eigen::VectorXd& q, int link, const Eigen::Vector3d& p_T,
                    Eigen::Vector3d& x_W, Eigen::MatrixXd& Jp_W, Eigen::MatrixXd& Jw_W);

}  // namespace prehensile::analysis
