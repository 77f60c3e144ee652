// (2) Normal alignment at touching, for contacts that ask for it (and every rounded pad, whose
// sphere would otherwise cut into the object beside the contact point): the object normal is
// orthogonal to the fingertip's tangent axes (equalities) and opposes the fingertip normal
// (an inequality selects that branch of the two the equalities allow).

#include "optim/constraints/constraint_block.hpp"
#include "optim/kinestatic_workspace.hpp"

namespace prehensile::internal {
namespace {

/// n_obj . v for v = R_t v_T(beta), a fingertip vector at touching, and its derivatives.
double normalDot(const KinestaticModel& model, const KinestaticWorkspace& ws, std::size_t ci,
                 const Eigen::Vector3d& v_T, const Eigen::Matrix<double, 3, 2>& dv_T, bool grad,
                 Eigen::Ref<Eigen::RowVectorXd, 0, Eigen::InnerStride<>> g) {
  const VariableLayout& L = model.L;
  const ContactState& cs = ws.contacts[ci];
  const SurfacePoint& sp = cs.object;
  const Eigen::Vector3d v = cs.R_touching * v_T;
  if (!grad) return sp.n.dot(v);
  for (int k = 0; k < model.m; ++k)
    g(L.q_touching + k) = sp.n.dot(Eigen::Vector3d(cs.Jw_touching.col(k)).cross(v));
  const Eigen::Vector3d v_P = ws.touching.X_PL[model.contacts[ci].tip_link].linear() * v_T;
  const int rot0 = model.rotationColumn();
  for (int i = 0; i < model.n_rot; ++i) g(rot0 + i) = sp.n.dot(ws.palm.dR[i] * v_P);
  for (int a = 0; a < L.gamma_size[ci]; ++a) g(L.gamma_offset[ci] + a) = sp.dn.col(a).dot(v);
  for (int b = 0; b < L.beta_size[ci]; ++b)
    g(L.beta_offset[ci] + b) = sp.n.dot(cs.R_touching * dv_T.col(b));
  return sp.n.dot(v);
}

class NormalAlignment final : public ConstraintBlock {
 public:
  explicit NormalAlignment(const KinestaticModel& model)
      : ConstraintBlock(RowSense::kEquality, /*touching_only=*/true) {
    for (const ContactData& c : model.contacts)
      if (c.align)
        for (int d = 0; d < model.D - 1; ++d)
          addRow(ConstraintGroup::kAlignment, 1.0, "",
                 "contact " + c.name + ", tangent " + std::to_string(d + 1));
  }
  EvaluationNeeds needs() const override { return {}; }

  void evaluate(const KinestaticModel& model, KinestaticWorkspace& ws,
                Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> J,
                bool grad) const override {
    int r = 0;
    for (std::size_t ci = 0; ci < model.contacts.size(); ++ci) {
      if (!model.contacts[ci].align) continue;
      const TipGeometry& tg = ws.contacts[ci].tip;
      for (int d = 0; d < model.D - 1; ++d, ++r)
        c(r) = normalDot(model, ws, ci, tg.t[d], tg.dt[d], grad, J.row(r));
    }
  }
};

class NormalOpposition final : public ConstraintBlock {
 public:
  explicit NormalOpposition(const KinestaticModel& model)
      : ConstraintBlock(RowSense::kInequality, /*touching_only=*/true) {
    for (const ContactData& c : model.contacts)
      if (c.align)
        addRow(ConstraintGroup::kAlignment, 1.0, "",
               "contact " + c.name + ": fingertip normal must oppose the object's");
  }
  EvaluationNeeds needs() const override { return {}; }

  void evaluate(const KinestaticModel& model, KinestaticWorkspace& ws,
                Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> J,
                bool grad) const override {
    int r = 0;
    for (std::size_t ci = 0; ci < model.contacts.size(); ++ci) {
      if (!model.contacts[ci].align) continue;
      const TipGeometry& tg = ws.contacts[ci].tip;
      // n_obj . n_tip <= -1/2: within 60 degrees of opposite.
      c(r) = normalDot(model, ws, ci, tg.n, tg.dn, grad, J.row(r)) + 0.5;
      ++r;
    }
  }
};

bool anyAligned(const KinestaticModel& model) {
  for (const ContactData& c : model.contacts)
    if (c.align) return true;
  return false;
}

}  // namespace

std::unique_ptr<ConstraintBlock> makeNormalAlignment(const KinestaticModel& model) {
  if (!anyAligned(model) || model.D < 2) return nullptr;
  return std::make_unique<NormalAlignment>(model);
}

std::unique_ptr<ConstraintBlock> makeNormalOpposition(const KinestaticModel& model) {
  if (!anyAligned(model)) return nullptr;
  return std::make_unique<NormalOpposition>(model);
}

}  // namespace prehensile::internal
