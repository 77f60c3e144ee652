// (10) Friction cones: each contact's normal force pushes (at least kMinNormalForce of the
// force scale, so that a grasp with nothing pressing is not called one), and its tangential
// force (and, soft finger, torsional moment) stays inside the cone (the SF cone is the
// linearised ellipsoid |f_t| / mu + |m_n| / nu <= f_n). Norms are smoothed by a millionth of
// the scale so that the rows stay differentiable at zero.

#include "optim/constraints/constraint_block.hpp"
#include "optim/kinestatic_workspace.hpp"

namespace prehensile::internal {
namespace {

class FrictionCone final : public ConstraintBlock {
 public:
  explicit FrictionCone(const KinestaticModel& model)
      : ConstraintBlock(RowSense::kInequality, /*touching_only=*/false) {
    for (const ContactData& c : model.contacts) {
      const std::string fname = c.name;
      addRow(ConstraintGroup::kFrictionCone, model.S.force, "N",
             "contact " + fname + ": normal force must push");
      if (c.model != ContactModel::kPC)
        addRow(ConstraintGroup::kFrictionCone, model.S.force, "N",
               "contact " + fname + ": tangential force outside the cone");
    }
  }
  EvaluationNeeds needs() const override { return {.grasping = true, .forces = true}; }

  void evaluate(const KinestaticModel& model, KinestaticWorkspace& ws,
                Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> J,
                bool grad) const override {
    using Eigen::Vector3d;
    const VariableLayout& L = model.L;
    const double fs = model.S.force;
    int r = 0;
    for (std::size_t ci = 0; ci < model.contacts.size(); ++ci) {
      const ContactData& cd = model.contacts[ci];
      const ContactState& cs = ws.contacts[ci];
      const SurfacePoint& sp = cs.object;
      const int go = L.gamma_offset[ci], ga = L.gamma_size[ci];
      const Vector3d n_in = -sp.n;
      const Vector3d& f = cs.force;
      const double fn = f.dot(n_in);
      Eigen::RowVectorXd& dfn = ws.scratch_row_a;
      c(r) = kMinNormalForce - fn / fs;
      if (grad) {
        dfn.noalias() = n_in.transpose() * cs.dforce;
        for (int a = 0; a < ga; ++a) dfn(go + a) += f.dot(-sp.dn.col(a));
        J.row(r) = -dfn / fs;
      }
      ++r;
      if (cd.model == ContactModel::kPC) continue;
      const Vector3d ft = f - fn * n_in;
      const double eps = 1e-6 * fs;
      const double ftn = std::sqrt(ft.squaredNorm() + eps * eps);
      const double eps_m = 1e-6 * fs * model.S.length;
      const bool soft = cd.model == ContactModel::kSF;
      const double mn = soft ? std::sqrt(cs.moment.squaredNorm() + eps_m * eps_m) : 0.0;
      const double value = soft ? ftn / cd.mu + mn / cd.nu - fn : ftn - cd.mu * fn;
      c(r) = value / fs;
      if (grad) {
        Eigen::MatrixXd& dft = ws.scratch_3n_a;
        dft = cs.dforce;
        dft.noalias() -= n_in * dfn;
        for (int a = 0; a < ga; ++a) dft.col(go + a) -= fn * (-sp.dn.col(a));
        Eigen::RowVectorXd& dftn = ws.scratch_row_b;
        dftn.noalias() = (ft.transpose() / ftn) * dft;
        if (soft) {
          Eigen::RowVectorXd& dmn = ws.scratch_row_c;
          dmn.noalias() = (cs.moment.transpose() / mn) * cs.dmoment;
          J.row(r) = (dftn / cd.mu + dmn / cd.nu - dfn) / fs;
        } else {
          J.row(r) = (dftn - cd.mu * dfn) / fs;
        }
      }
      ++r;
    }
  }
};

}  // namespace

std::unique_ptr<ConstraintBlock> makeFrictionCone(const KinestaticModel& model) {
  if (model.contacts.empty()) return nullptr;
  return std::make_unique<FrictionCone>(model);
}

}  // namespace prehensile::internal
