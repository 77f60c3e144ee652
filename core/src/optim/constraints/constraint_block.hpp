#pragma once
// One group of constraint rows of the kinestatic program: how many rows, what each is
// called and in which unit (fixed at set-up), and their scaled values and Jacobian (at each
// evaluation), in one place, as Drake's constraints in a MathematicalProgram. The program
// (kinestatic_problem.cpp) stacks the blocks a stage selects. docs/constraint-groups.md says
// how to add one.

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "prehensile/core/optim/kinestatic_problem.hpp"

namespace prehensile::internal {

struct KinestaticModel;
struct KinestaticWorkspace;

/// c(y) = 0 or c(y) <= 0, both scaled (ConstraintRow::scale gives the own unit).
enum class RowSense { kEquality, kInequality };

/// What a block reads from the workspace beyond the palm pose, the touching configuration's
/// kinematics and each contact's object point and fingertip geometry (always computed).
struct EvaluationNeeds {
  bool grasping = false;  ///< forward kinematics at q_g and each contact point there
  bool forces = false;    ///< contact spring forces and moments (implies grasping)

  EvaluationNeeds& operator|=(const EvaluationNeeds& o) {
    grasping = grasping || o.grasping || o.forces;
    forces = forces || o.forces;
    return *this;
  }
};

class ConstraintBlock {
 public:
  virtual ~ConstraintBlock() = default;
  ConstraintBlock(const ConstraintBlock&) = delete;
  ConstraintBlock& operator=(const ConstraintBlock&) = delete;

  RowSense sense() const { return sense_; }
  const std::vector<ConstraintRow>& rows() const { return rows_; }
  int rowCount() const { return static_cast<int>(rows_.size()); }
  /// Every row depends on the touching configuration, palm pose, gamma and beta only: the
  /// kinematic stage of the initialisation evaluates these blocks alone.
  bool touchingOnly() const { return touching_only_; }
  virtual EvaluationNeeds needs() const = 0;

  /// Writes the block's scaled residuals into c (rowCount() entries) and, with grad, their
  /// derivatives with respect to y into J (rowCount() x y.size(), zero on entry). The
  /// workspace has been prepared for needs() at y.
  virtual void evaluate(const KinestaticModel& model, KinestaticWorkspace& ws,
                        Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> J,
                        bool grad) const = 0;

 protected:
  ConstraintBlock(RowSense sense, bool touching_only)
      : sense_(sense), touching_only_(touching_only) {}
  void addRow(ConstraintGroup group, double scale, std::string unit, std::string detail) {
    rows_.push_back({group, scale, std::move(unit), std::move(detail), touching_only_});
  }

 private:
  RowSense sense_;
  bool touching_only_;
  std::vector<ConstraintRow> rows_;
};

/// The blocks of the program, in the order they are stacked (constraint_blocks.cpp).
std::vector<std::unique_ptr<ConstraintBlock>> makeConstraintBlocks(const KinestaticModel& model);

// One factory per group; each returns nullptr when the problem has no such rows.
std::unique_ptr<ConstraintBlock> makeReachability(const KinestaticModel& model);      // (1)
std::unique_ptr<ConstraintBlock> makeNormalAlignment(const KinestaticModel& model);   // (2)
std::unique_ptr<ConstraintBlock> makeNormalOpposition(const KinestaticModel& model);  // (2)
std::unique_ptr<ConstraintBlock> makeObjectBalance(const KinestaticModel& model);     // (9)
std::unique_ptr<ConstraintBlock> makeHandBalance(const KinestaticModel& model);       // (13)
std::unique_ptr<ConstraintBlock> makePassiveFingers(const KinestaticModel& model);    // (13)
std::unique_ptr<ConstraintBlock> makeFrictionCone(const KinestaticModel& model);      // (10)
std::unique_ptr<ConstraintBlock> makeTorqueLimits(const KinestaticModel& model);      // (15, 16)
std::unique_ptr<ConstraintBlock> makeTangentPlaneTest(const KinestaticModel& model);  // (3)
/// (3) for the whole hand and the hand's self-collision, at touching or at grasping.
std::unique_ptr<ConstraintBlock> makeHandClearance(const KinestaticModel& model, bool touching);

/// The objective (19): joint spring energy, scaled; its gradient into grad when given.
double springEnergy(const KinestaticModel& model, const KinestaticWorkspace& ws,
                    Eigen::VectorXd* grad);

}  // namespace prehensile::internal
