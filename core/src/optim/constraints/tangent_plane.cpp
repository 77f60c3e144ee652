// (3) The paper's tangent-plane test at touching: every joint origin of a contact's finger
// lies on the outer side of the tangent plane at that finger's contact, (r - s_c) . n >= 0.

#include "optim/constraints/constraint_block.hpp"
#include "optim/kinestatic_workspace.hpp"

namespace prehensile::internal {
namespace {

class TangentPlaneTest final : public ConstraintBlock {
 public:
  explicit TangentPlaneTest(const KinestaticModel& model)
      : ConstraintBlock(RowSense::kInequality, /*touching_only=*/true) {
    for (const PlaneTest& p : model.plane_tests)
      addRow(ConstraintGroup::kPenetration, model.S.length, model.hand->length_unit,
             p.name + " behind the tangent plane (touching)");
  }
  EvaluationNeeds needs() const override { return {}; }

  void evaluate(const KinestaticModel& model, KinestaticWorkspace& ws,
                Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> J,
                bool grad) const override {
    const VariableLayout& L = model.L;
    const double len = model.S.length;
    PointEval& origin = ws.scratch_point;
    for (std::size_t r = 0; r < model.plane_tests.size(); ++r) {
      const PlaneTest& p = model.plane_tests[r];
      const SurfacePoint& sp = ws.contacts[p.contact].object;
      ws.pointEval(model, ws.touching, p.link, Eigen::Vector3d::Zero(), grad, origin);
      // Written -(r - s) . n <= 0.
      c(r) = -(origin.x - sp.p).dot(sp.n) / len;
      if (!grad) continue;
      auto row = J.row(r);
      row.segment(L.q_touching, model.m).noalias() = (-sp.n.transpose() / len) * origin.J;
      row.segment(L.palm, L.palm_size).noalias() =
          (-sp.n.transpose() / len) * origin.P.leftCols(L.palm_size);
      const int go = L.gamma_offset[p.contact];
      for (int a = 0; a < L.gamma_size[p.contact]; ++a)
        row(go + a) = -((-sp.dp.col(a)).dot(sp.n) + (origin.x - sp.p).dot(sp.dn.col(a))) / len;
    }
  }
};

}  // namespace

std::unique_ptr<ConstraintBlock> makeTangentPlaneTest(const KinestaticModel& model) {
  if (model.plane_tests.empty()) return nullptr;
  return std::make_unique<TangentPlaneTest>(model);
}

}  // namespace prehensile::internal
