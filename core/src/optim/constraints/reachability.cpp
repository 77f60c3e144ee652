// (1) Reachability: at touching, each fingertip contact point is on the object at s_c(gamma).

#include "optim/constraints/constraint_block.hpp"
#include "optim/kinestatic_workspace.hpp"

namespace prehensile::internal {
namespace {

class Reachability final : public ConstraintBlock {
 public:
  explicit Reachability(const KinestaticModel& model)
      : ConstraintBlock(RowSense::kEquality, /*touching_only=*/true) {
    const char* axes[] = {"x", "y", "z"};
    for (const ContactData& c : model.contacts)
      for (int d = 0; d < model.D; ++d)
        addRow(ConstraintGroup::kReachability, model.S.length, model.hand->length_unit,
               "contact " + c.name + ", " + axes[d]);
  }
  EvaluationNeeds needs() const override { return {}; }

  void evaluate(const KinestaticModel& model, KinestaticWorkspace& ws,
                Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> J,
                bool grad) const override {
    const VariableLayout& L = model.L;
    const double len = model.S.length;
    int r = 0;
    for (std::size_t ci = 0; ci < model.contacts.size(); ++ci) {
      const ContactState& cs = ws.contacts[ci];
      const PointEval& et = cs.touching;
      for (int d = 0; d < model.D; ++d, ++r) {
        c(r) = (et.x(d) - cs.object.p(d)) / len;
        if (!grad) continue;
        auto row = J.row(r);
        row.segment(L.q_touching, model.m) = et.J.row(d) / len;
        row.segment(L.palm, L.palm_size) = et.P.row(d).head(L.palm_size) / len;
        for (int a = 0; a < L.gamma_size[ci]; ++a)
          row(L.gamma_offset[ci] + a) = -cs.object.dp(d, a) / len;
        for (int b = 0; b < L.beta_size[ci]; ++b)
          row(L.beta_offset[ci] + b) = cs.B_touching(d, b) / len;
      }
    }
  }
};

}  // namespace

std::unique_ptr<ConstraintBlock> makeReachability(const KinestaticModel& model) {
  if (model.contacts.empty()) return nullptr;
  return std::make_unique<Reachability>(model);
}

}  // namespace prehensile::internal
