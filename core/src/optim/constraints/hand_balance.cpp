// (13) Hand equilibrium at every joint: K_q (q_r - q_g) = J(q_g)^T f, with the moment of a
// soft-finger contact. A finger without a contact has J^T f = 0, so it carries no torque
// (q_r = q_g), nor does it move between touching and grasping (q_t = q_g, PassiveFingers). It
// is passive: held at the rest posture (the bounds fix it), or with passive_fingers "free" in
// any posture its limits and the collision rows allow.

#include "optim/constraints/constraint_block.hpp"
#include "optim/kinestatic_workspace.hpp"

namespace prehensile::internal {
namespace {

class HandBalance final : public ConstraintBlock {
 public:
  explicit HandBalance(const KinestaticModel& model)
      : ConstraintBlock(RowSense::kEquality, /*touching_only=*/false) {
    for (int k = 0; k < model.m; ++k)
      addRow(ConstraintGroup::kHandBalance, model.S.torque, "N " + model.hand->length_unit,
             "joint " + model.hand->dof_names[k] + (model.dof_active[k] ? "" : " (no contact)"));
  }
  EvaluationNeeds needs() const override { return {.grasping = true, .forces = true}; }

  void evaluate(const KinestaticModel& model, KinestaticWorkspace& ws,
                Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> J,
                bool grad) const override {
    using Eigen::Vector3d;
    const VariableLayout& L = model.L;
    const int m = model.m;
    const Eigen::Matrix3d& R = ws.palm.R;
    const int rot0 = model.rotationColumn();
    // J^T f per dof, accumulated into c (then turned into the residual).
    c.setZero();
    for (std::size_t ci = 0; ci < model.contacts.size(); ++ci) {
      const ContactData& cd = model.contacts[ci];
      const ContactState& cs = ws.contacts[ci];
      const HandState& st = ws.grasping;
      // Column c_j = a_j x (p - o_j) of J(q_g), in the palm frame.
      const Vector3d f_P = R.transpose() * cs.force;
      const Vector3d m_P = R.transpose() * cs.moment;
      const int np = static_cast<int>(cd.path.size());
      std::vector<Vector3d>& cj = ws.scratch_c;
      std::vector<Vector3d>& aj = ws.scratch_a;
      for (int j = 0; j < np; ++j) {
        aj[j] = st.axis_P[cd.path[j].joint];
        cj[j] = aj[j].cross(cs.grasping.p_P - st.origin_P[cd.path[j].joint]);
        c(cd.path[j].dof) += cd.path[j].multiplier * (cj[j].dot(f_P) + aj[j].dot(m_P));
      }
      if (!grad) continue;
      // d f_P = R^T df + dR^T f (palm rotation).
      Eigen::MatrixXd& dfP = ws.scratch_3n_a;
      Eigen::MatrixXd& dmP = ws.scratch_3n_b;
      dfP.noalias() = R.transpose() * cs.dforce;
      dmP.noalias() = R.transpose() * cs.dmoment;
      for (int i = 0; i < model.n_rot; ++i) {
        dfP.col(rot0 + i) += ws.palm.dR[i].transpose() * cs.force;
        dmP.col(rot0 + i) += ws.palm.dR[i].transpose() * cs.moment;
      }
      const int bo = L.beta_offset[ci], nb = L.beta_size[ci];
      for (int j = 0; j < np; ++j) {
        const PathJoint& pj = cd.path[j];
        auto row = J.row(pj.dof);  // one row per dof
        // Two products, each straight into the row: a sum of products would need a temporary.
        row.noalias() += (pj.multiplier * cj[j].transpose()) * dfP;
        row.noalias() += (pj.multiplier * aj[j].transpose()) * dmP;
        // Second-order kinematics: dc_j/dq_i = a_i x c_j (i up to j), a_j x c_i (i after j);
        // da_j/dq_i = a_i x a_j (i before j).
        for (int i = 0; i < np; ++i) {
          const PathJoint& pi = cd.path[i];
          const Vector3d dc = i <= j ? aj[i].cross(cj[j]) : aj[j].cross(cj[i]);
          double v = dc.dot(f_P);
          if (i < j) v += aj[i].cross(aj[j]).dot(m_P);
          row(L.q_grasping + pi.dof) += pj.multiplier * pi.multiplier * v;
        }
        // The pad point moves along the phalanx surface: dc_j/dbeta = a_j x (R_PL dp).
        for (int b = 0; b < nb; ++b) {
          const Vector3d dp_P = st.X_PL[cd.tip_link].linear() * cs.tip.dp.col(b);
          row(bo + b) += pj.multiplier * aj[j].cross(dp_P).dot(f_P);
        }
      }
    }
    const double ts = model.S.torque;
    for (int k = 0; k < m; ++k) {
      c(k) = (model.kq(k) * (ws.qr(k) - ws.qg(k)) - c(k)) / ts;
      if (!grad) continue;
      J.row(k) *= -1.0 / ts;
      model.addReferenceDerivative(k, model.kq(k) / ts, J.row(k));
      J(k, L.q_grasping + k) -= model.kq(k) / ts;
    }
  }
};

/// A finger without a contact does not move between touching and grasping: q_t = q_g.
class PassiveFingers final : public ConstraintBlock {
 public:
  explicit PassiveFingers(const KinestaticModel& model)
      : ConstraintBlock(RowSense::kEquality, /*touching_only=*/false) {
    for (int k = 0; k < model.m; ++k)
      if (!model.dof_active[k]) {
        dofs_.push_back(k);
        addRow(ConstraintGroup::kHandBalance, 1.0, "rad",
               "joint " + model.hand->dof_names[k] + " (no contact): touching = grasping");
      }
  }
  EvaluationNeeds needs() const override { return {}; }

  void evaluate(const KinestaticModel& model, KinestaticWorkspace& ws,
                Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> J,
                bool grad) const override {
    for (std::size_t r = 0; r < dofs_.size(); ++r) {
      const int k = dofs_[r];
      c(r) = ws.qt(k) - ws.qg(k);
      if (!grad) continue;
      J(r, model.L.q_touching + k) = 1.0;
      J(r, model.L.q_grasping + k) = -1.0;
    }
  }

 private:
  std::vector<int> dofs_;
};

}  // namespace

std::unique_ptr<ConstraintBlock> makeHandBalance(const KinestaticModel& model) {
  if (model.m == 0) return nullptr;
  return std::make_unique<HandBalance>(model);
}

std::unique_ptr<ConstraintBlock> makePassiveFingers(const KinestaticModel& model) {
  for (int k = 0; k < model.m; ++k)
    if (!model.dof_active[k]) return std::make_unique<PassiveFingers>(model);
  return nullptr;
}

}  // namespace prehensile::internal
