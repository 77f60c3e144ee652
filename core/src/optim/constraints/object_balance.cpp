// (9) Object equilibrium: the contact forces and moments, with arms at the grasping contact
// points, balance the external wrench (moments about the world origin).

#include "optim/constraints/constraint_block.hpp"
#include "optim/kinestatic_workspace.hpp"

namespace prehensile::internal {
namespace {

class ObjectBalance final : public ConstraintBlock {
 public:
  explicit ObjectBalance(const KinestaticModel& model)
      : ConstraintBlock(RowSense::kEquality, /*touching_only=*/false) {
    const char* axes[] = {"x", "y", "z"};
    const std::string& len = model.hand->length_unit;
    for (int d = 0; d < model.D; ++d)
      addRow(ConstraintGroup::kObjectBalance, model.S.force, "N", std::string("force ") + axes[d]);
    for (int d = model.planar ? 2 : 0; d < 3; ++d)
      addRow(ConstraintGroup::kObjectBalance, model.S.force * model.S.length, "N " + len,
             std::string("moment ") + axes[d]);
  }
  EvaluationNeeds needs() const override { return {.grasping = true, .forces = true}; }

  void evaluate(const KinestaticModel& model, KinestaticWorkspace& ws,
                Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> J,
                bool grad) const override {
    const VariableLayout& L = model.L;
    const int n = L.size;
    Eigen::Vector3d sum_f = model.problem->external_wrench.head<3>();
    Eigen::Vector3d sum_m = model.problem->external_wrench.tail<3>();
    Eigen::MatrixXd& dsum_f = ws.scratch_3n_a;
    Eigen::MatrixXd& dsum_m = ws.scratch_3n_b;
    if (grad) {
      dsum_f.setZero();
      dsum_m.setZero();
    }
    for (std::size_t ci = 0; ci < model.contacts.size(); ++ci) {
      const ContactState& cs = ws.contacts[ci];
      const PointEval& eg = cs.grasping;
      const Eigen::Vector3d& f = cs.force;
      sum_f += f;
      sum_m += eg.x.cross(f) + cs.moment;
      if (!grad) continue;
      dsum_f += cs.dforce;
      // d(x_g x f) = dx_g x f + x_g x df, column by column; x_g moves with q_g, palm, beta.
      for (int col = 0; col < n; ++col)
        dsum_m.col(col) += eg.x.cross(Eigen::Vector3d(cs.dforce.col(col))) + cs.dmoment.col(col);
      for (int k = 0; k < model.m; ++k)
        dsum_m.col(L.q_grasping + k) += Eigen::Vector3d(eg.J.col(k)).cross(f);
      for (int k = 0; k < L.palm_size; ++k)
        dsum_m.col(L.palm + k) += Eigen::Vector3d(eg.P.col(k)).cross(f);
      for (int b = 0; b < L.beta_size[ci]; ++b)
        dsum_m.col(L.beta_offset[ci] + b) += Eigen::Vector3d(cs.B_grasping.col(b)).cross(f);
    }
    const double fs = model.S.force, ms = model.S.force * model.S.length;
    int r = 0;
    for (int d = 0; d < model.D; ++d, ++r) {
      c(r) = sum_f(d) / fs;
      if (grad) J.row(r) = dsum_f.row(d) / fs;
    }
    for (int d = model.planar ? 2 : 0; d < 3; ++d, ++r) {
      c(r) = sum_m(d) / ms;
      if (grad) J.row(r) = dsum_m.row(d) / ms;
    }
  }
};

}  // namespace

std::unique_ptr<ConstraintBlock> makeObjectBalance(const KinestaticModel& model) {
  return std::make_unique<ObjectBalance>(model);
}

}  // namespace prehensile::internal
