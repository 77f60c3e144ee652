#pragma once
// The kinestatic grasp synthesis problem of the paper as a smooth nonlinear program:
// unknowns y = (q_r, q_g, q_t, T_H, gamma) (with synergies, z in place of q_r = mean + S z),
// equalities (1), (2), (9), (13), inequalities (2, branch), (3), (10), (15), (16), bounds (4),
// (14), objective (19). Every function comes with its analytic gradient. Rows are scaled by the
// problem's length, force and torque scales so that one tolerance fits all; violations are reported
// back in their own units. The formulation (layout, scales, bounds, constraint blocks:
// core/src/optim/constraints/) is built once and shared; each KinestaticProblem adds one thread's
// workspace to it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <memory>
#include <string>
#include <vector>

#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/optim/grasp_solution.hpp"

namespace prehensile {

/// Where each block of unknowns sits in y.
struct VariableLayout {
  int dofs = 0;                   ///< m
  int q_reference = 0;            ///< offset of q_r, or of z with synergies
  int reference_size = 0;         ///< m, or k with synergies (GraspProblem::synergies)
  int synergies = 0;              ///< k; 0: q_r free
  int q_grasping = 0;             ///< offset of q_g
  int q_touching = 0;             ///< offset of q_t
  int palm = 0;                   ///< offset of the palm pose: (x, y, theta) planar, (t, r) spatial
  int palm_size = 0;              ///< 3 planar, 6 spatial
  int gamma = 0;                  ///< offset of the surface parameters
  std::vector<int> gamma_offset;  ///< per contact, into y
  std::vector<int> gamma_size;    ///< per contact
  int beta = 0;                   ///< offset of the fingertip pad parameters
  std::vector<int> beta_offset;   ///< per contact, into y
  std::vector<int> beta_size;     ///< per contact: 0 (fixed point), 1 planar or 2 spatial pad
  /// Per contact: the force of a palm site (rigid: no spring stands for it), in force-scale
  /// units, world frame (2 planar, 3 spatial), or for a frictionless (PC) site its magnitude
  /// along the object's inward normal (1); size 0 for every other contact.
  std::vector<int> force_offset;
  std::vector<int> force_size;
  int size = 0;
};

/// Scales that make rows dimensionless: length (object size), force, torque.
struct ProblemScales {
  double length = 1.0;
  double force = 1.0;
  double torque = 1.0;
  double energy = 1.0;
};

/// Which constraint a row belongs to (for diagnosis).
enum class ConstraintGroup {
  kReachability,   // (1)
  kAlignment,      // (2)
  kPenetration,    // (3), the whole hand against the object
  kSelfCollision,  // finger against finger or palm
  kObjectBalance,  // (9)
  kFrictionCone,   // (10)
  kHandBalance,    // (13)
  kTorqueMax,      // (15)
  kTorqueMin,      // (16)
  kJointLimits,    // (4), (14): bounds, reported by violations()
  kSurfaceRegion,  // gamma inside its region: bounds
};
std::string toString(ConstraintGroup group);

/// Which rows an evaluation computes: all of them, or only those that depend on the touching
/// configuration, palm pose and contact parameters (the kinematic stage of the
/// initialisation), which skips the grasping kinematics and the contact forces.
enum class ConstraintSelection { kAll, kTouching };

/// Description of one constraint row.
struct ConstraintRow {
  ConstraintGroup group;
  double scale = 1.0;  ///< row value in own unit = scaled value * scale
  std::string unit;
  std::string detail;  ///< e.g. "contact thumb, x"
  /// Depends on the touching configuration, palm pose and gamma only (the kinematic stage).
  bool touching_only = false;
};

/// The nonlinear program. With fingertip pads, y also holds each pad contact's parameters
/// beta (after gamma): (1), (2), the spring law, (9) and (13) use the pad point p(beta).
/// Evaluation keeps buffers and the palm base rotation, so an instance serves one thread;
/// forAnotherThread() gives the next thread its own, over the same formulation.
class KinestaticProblem {
 public:
  /// Sets up the formulation of `problem` (collision geometry, mesh distance grids included).
  explicit KinestaticProblem(std::shared_ptr<const GraspProblem> problem);
  ~KinestaticProblem();
  KinestaticProblem(const KinestaticProblem&) = delete;
  KinestaticProblem& operator=(const KinestaticProblem&) = delete;
  KinestaticProblem(KinestaticProblem&&) noexcept;
  KinestaticProblem& operator=(KinestaticProblem&&) noexcept;
  /// The same formulation with a fresh workspace (identity palm base rotation): cheap, and
  /// safe to use on another thread alongside this one.
  KinestaticProblem forAnotherThread() const;

  const GraspProblem& problem() const;
  const VariableLayout& layout() const;
  const ProblemScales& scales() const;
  int variableCount() const;
  int equalityCount(ConstraintSelection selection = ConstraintSelection::kAll) const;
  int inequalityCount(ConstraintSelection selection = ConstraintSelection::kAll) const;
  const std::vector<ConstraintRow>& equalityRows(
      ConstraintSelection selection = ConstraintSelection::kAll) const;
  const std::vector<ConstraintRow>& inequalityRows(
      ConstraintSelection selection = ConstraintSelection::kAll) const;

  const Eigen::VectorXd& lowerBounds() const;
  const Eigen::VectorXd& upperBounds() const;

  /// The palm rotation is R_H = R_base * exp([r]) with r in y: the base rotation is chosen per
  /// start (near the start's guess) so that r stays small and away from the exp map's cut.
  /// Spatial hands only.
  void setPalmBaseRotation(const Eigen::Matrix3d& R_base);
  const Eigen::Matrix3d& palmBaseRotation() const;
  /// The palm pose T_H encoded in y.
  Eigen::Isometry3d palmPose(const Eigen::VectorXd& y) const;
  /// Writes a palm pose into y (rotation relative to the base rotation).
  void setPalmPose(const Eigen::Isometry3d& X_WP, Eigen::VectorXd& y) const;

  /// The reference configuration encoded in y (q_r itself, or mean + S z with synergies).
  Eigen::VectorXd referenceConfiguration(const Eigen::VectorXd& y) const;
  /// Writes a reference configuration into y: with synergies, the coordinates within range
  /// whose reference is nearest (least squares).
  void setReferenceConfiguration(const Eigen::VectorXd& q_r, Eigen::VectorXd& y) const;

  /// Scaled objective (19) and its gradient (if grad != nullptr).
  double objective(const Eigen::VectorXd& y, Eigen::VectorXd* grad,
                   ConstraintSelection selection = ConstraintSelection::kAll);
  /// Scaled equality residuals c(y) = 0 and their Jacobian (rows x variables), if jac.
  void equalities(const Eigen::VectorXd& y, Eigen::VectorXd& c, Eigen::MatrixXd* jac,
                  ConstraintSelection selection = ConstraintSelection::kAll);
  /// Scaled inequality residuals c(y) <= 0 and their Jacobian, if jac.
  void inequalities(const Eigen::VectorXd& y, Eigen::VectorXd& c, Eigen::MatrixXd* jac,
                    ConstraintSelection selection = ConstraintSelection::kAll);

  /// Largest scaled violation of any constraint or bound (0 when feasible).
  double maxScaledViolation(const Eigen::VectorXd& y);
  /// Every violated group (scaled violation > tolerance), worst first, in own units.
  std::vector<ConstraintViolation> violations(const Eigen::VectorXd& y, double tolerance);
  /// The contact point of `contact` in its tip link frame (the pad point p(beta) for pads).
  Eigen::Vector3d contactPointInTip(const Eigen::VectorXd& y, int contact) const;

  /// Decodes y into a solution: configurations, palm pose, contacts, forces, torques, energy,
  /// feasibility (against problem().solver.feasibility_tolerance). Clearance is left at 0.
  GraspSolution decode(const Eigen::VectorXd& y);

 private:
  struct Impl;
  explicit KinestaticProblem(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace prehensile
