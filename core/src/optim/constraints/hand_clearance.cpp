// (3) for the whole hand, and no self-collision: every link's collision geometry stays out of
// the object, and no finger enters another or the palm, at touching or at grasping. Each row
// is a soft-minimum signed distance >= 0 (penetration_constraints.hpp, docs/collision.md).

#include "optim/constraints/constraint_block.hpp"
#include "optim/kinestatic_workspace.hpp"

namespace prehensile::internal {
namespace {

class HandClearance final : public ConstraintBlock {
 public:
  HandClearance(const KinestaticModel& model, bool touching)
      : ConstraintBlock(RowSense::kInequality, /*touching_only=*/touching), touching_(touching) {
    const std::vector<PenetrationRow>& rows = model.penetration.rows();
    for (std::size_t r = 0; r < rows.size(); ++r) {
      if (rows[r].touching != touching) continue;
      const bool object = rows[r].kind == PenetrationRow::Kind::kObject;
      rows_.push_back(static_cast<int>(r));
      addRow(object ? ConstraintGroup::kPenetration : ConstraintGroup::kSelfCollision,
             model.S.length, model.hand->length_unit,
             rows[r].name + (object ? " inside the object" : " overlap"));
    }
  }
  EvaluationNeeds needs() const override { return {.grasping = !touching_, .forces = false}; }

  void evaluate(const KinestaticModel& model, KinestaticWorkspace& ws,
                Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> J,
                bool grad) const override {
    const VariableLayout& L = model.L;
    PoseContext pose;
    pose.R = ws.palm.R;
    pose.t = ws.palm.t;
    pose.dR = &ws.palm.dR;
    pose.n_rot = model.n_rot;
    pose.planar = model.planar;
    pose.state = touching_ ? &ws.touching : &ws.grasping;
    const RowColumns cols{touching_ ? L.q_touching : L.q_grasping, L.palm, L.palm_size};
    const double len = model.S.length;
    for (std::size_t r = 0; r < rows_.size(); ++r) {
      const double clearance =
          model.penetration.evaluate(rows_[r], pose, cols, J.row(r), grad, ws.penetration);
      c(r) = -clearance / len;
      if (grad) J.row(r) /= -len;
    }
  }

 private:
  bool touching_;
  std::vector<int> rows_;  ///< into model.penetration.rows()
};

}  // namespace

std::unique_ptr<ConstraintBlock> makeHandClearance(const KinestaticModel& model, bool touching) {
  for (const PenetrationRow& row : model.penetration.rows())
    if (row.touching == touching) return std::make_unique<HandClearance>(model, touching);
  return nullptr;
}

}  // namespace prehensile::internal
