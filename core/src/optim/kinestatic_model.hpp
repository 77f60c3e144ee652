#pragma once
// The kinestatic program's formulation, fixed once a problem is set up and shared by every
// thread that solves it (as Pinocchio's Model): the layout of the unknowns, the scales, the
// contacts with their springs and fingertip geometry, the bounds, the collision rows' set-up
// and the constraint blocks. What an evaluation computes lives in KinestaticWorkspace, one per
// thread (kinestatic_workspace.hpp).

#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "optim/constraints/constraint_block.hpp"
#include "optim/penetration_constraints.hpp"
#include "prehensile/core/optim/kinestatic_problem.hpp"

namespace prehensile::internal {

/// Smallest normal force of a contact, in force-scale units: (10) asks f_n > 0.
constexpr double kMinNormalForce = 1e-3;

/// The tangent-plane test of the paper's (3): joint origin on the outer side of the
/// tangent plane at its finger's contact.
struct PlaneTest {
  int contact = -1;
  int link = -1;  ///< the joint's child link; its origin is the joint origin
  std::string name;
};

/// One contact of the problem as the program uses it: finger, springs, friction, fingertip.
struct ContactData {
  std::string name;  ///< contactName(): the finger's, or the contact site's
  int finger = -1;   ///< -1 for a palm site
  int site = -1;     ///< -1 for a fingertip
  /// The link that touches: the fingertip link, or the site's link.
  int tip_link = -1;
  /// A palm site: its link moves with no joint, so x_g = x_t and the contact force is an
  /// unknown of its own (VariableLayout::force_offset) instead of a spring's.
  bool rigid = false;
  int patch = 0;
  Eigen::Vector3d p_T, n_T;
  std::array<Eigen::Vector3d, 2> u_T;  ///< tip tangent axes, perpendicular to n_T
  ContactModel model = ContactModel::kPCWF;
  double kn = 1, kt = 1, ktheta = 0, mu = 0.5, nu = 0.1;
  bool align = false;
  bool use_pad = false;
  FingertipPad pad;
  ContactSlide slide;           ///< A site's sliding stretch (count 0: a fixed point).
  std::vector<PathJoint> path;  ///< revolute joints root -> tip
};

/// The contact point, outward normal and tangents on the fingertip, in the tip frame, with
/// their derivatives with respect to the pad parameters beta (zero for a fixed point).
struct TipGeometry {
  Eigen::Vector3d p, n;
  std::array<Eigen::Vector3d, 2> t;  ///< span the tangent plane at p (not unit in general)
  Eigen::Matrix<double, 3, 2> dp = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Matrix<double, 3, 2> dn = Eigen::Matrix<double, 3, 2>::Zero();
  std::array<Eigen::Matrix<double, 3, 2>, 2> dt{Eigen::Matrix<double, 3, 2>::Zero(),
                                                Eigen::Matrix<double, 3, 2>::Zero()};
};

/// The blocks one evaluation stacks, and what they need computed first.
struct BlockSet {
  std::vector<const ConstraintBlock*> equalities, inequalities;
  std::vector<ConstraintRow> equality_rows, inequality_rows;
  EvaluationNeeds needs;
};

struct KinestaticModel {
  std::shared_ptr<const GraspProblem> problem;
  const HandModel* hand = nullptr;
  const ParametricSurface* object = nullptr;
  /// The problem's synergy basis, or nullptr when q_r is free.
  const SynergyBasis* synergies = nullptr;
  bool planar = false;
  int D = 3;      ///< positional rows per vector constraint (2 planar)
  int m = 0;      ///< dofs
  int n_rot = 0;  ///< palm rotation parameters: 1 planar, 3 spatial
  VariableLayout L;
  ProblemScales S;
  std::vector<ContactData> contacts;
  std::vector<std::vector<PathJoint>> link_path;  ///< revolute joints root -> link
  std::vector<PlaneTest> plane_tests;
  /// (3) for the whole hand and the hand's self-collision (penetration_constraints.hpp).
  PenetrationConstraints penetration;
  std::vector<bool> dof_active;  ///< dof moves a contact's finger
  Eigen::VectorXd kq, tau_min, tau_max;
  Eigen::VectorXd lb, ub;
  double finger_reach = 0;  ///< Longest palm-to-fingertip chain length at q = 0.

  std::vector<std::unique_ptr<ConstraintBlock>> blocks;
  /// Every block, and the blocks of the touching configuration only.
  std::array<BlockSet, 2> sets;

  explicit KinestaticModel(std::shared_ptr<const GraspProblem> p);
  KinestaticModel(const KinestaticModel&) = delete;
  KinestaticModel& operator=(const KinestaticModel&) = delete;

  const BlockSet& set(ConstraintSelection selection) const {
    return sets[selection == ConstraintSelection::kAll ? 0 : 1];
  }
  /// First column of the palm rotation parameters in y.
  int rotationColumn() const { return L.palm + L.palm_size - n_rot; }
  TipGeometry tipGeometry(std::size_t contact, const Eigen::VectorXd& y) const;
  /// Adds coef * d q_r(dof) / dy into v: column q_r(dof), or the synergy coordinates' columns
  /// weighted by the basis (q_r = mean + S z).
  template <class Vector>
  void addReferenceDerivative(int dof, double coef, Vector&& v) const {
    if (!synergies) {
      v(L.q_reference + dof) += coef;
      return;
    }
    for (int j = 0; j < L.reference_size; ++j)
      v(L.q_reference + j) += coef * synergies->columns(dof, j);
  }

 private:
  void buildLayout();
  void buildPlaneTests();
  void buildPenetration();
  void buildBounds();
  void buildBlocks();
};

}  // namespace prehensile::internal
