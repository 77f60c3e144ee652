// (15), (16) Joint torque limits at every joint that moves a contact's finger: |tau| <= tau_max,
// and |tau| >= tau_min where a minimum is set, with tau = K_q (q_r - q_g).

#include "optim/constraints/constraint_block.hpp"
#include "optim/kinestatic_workspace.hpp"

namespace prehensile::internal {
namespace {

class TorqueLimits final : public ConstraintBlock {
 public:
  explicit TorqueLimits(const KinestaticModel& model)
      : ConstraintBlock(RowSense::kInequality, /*touching_only=*/false) {
    const std::string unit = "N " + model.hand->length_unit;
    const double ts = model.S.torque;
    for (int k = 0; k < model.m; ++k) {
      if (!model.dof_active[k]) continue;
      const std::string joint = "joint " + model.hand->dof_names[k];
      dofs_.push_back(k);
      addRow(ConstraintGroup::kTorqueMax, ts, unit, joint + ": tau above max");
      addRow(ConstraintGroup::kTorqueMax, ts, unit, joint + ": -tau above max");
      if (model.tau_min(k) > 0)
        addRow(ConstraintGroup::kTorqueMin, ts, unit, joint + ": |tau| below min");
    }
  }
  EvaluationNeeds needs() const override { return {}; }

  void evaluate(const KinestaticModel& model, KinestaticWorkspace& ws,
                Eigen::Ref<Eigen::VectorXd> c, Eigen::Ref<Eigen::MatrixXd> J,
                bool grad) const override {
    const VariableLayout& L = model.L;
    const double ts = model.S.torque;
    int r = 0;
    for (const int k : dofs_) {
      const double kq = model.kq(k);
      const double tau = kq * (ws.qr(k) - ws.qg(k));
      const double tmax = model.tau_max(k), tmin = model.tau_min(k);
      // d tau / d q_r = kq, d tau / d q_g = -kq.
      auto put = [&](double value, double dvalue_dtau) {
        c(r) = value / ts;
        if (grad) {
          model.addReferenceDerivative(k, dvalue_dtau * kq / ts, J.row(r));
          J(r, L.q_grasping + k) = -dvalue_dtau * kq / ts;
        }
        ++r;
      };
      put(tau - tmax, 1.0);  // (15)
      put(-tau - tmax, -1.0);
      // (16) as (tau_min^2 - tau^2) / (2 tau_min): smooth, and equal to tau_min - |tau| at the
      // boundary, so its scale is a torque.
      if (tmin > 0) put((tmin * tmin - tau * tau) / (2 * tmin), -tau / tmin);
    }
  }

 private:
  std::vector<int> dofs_;
};

}  // namespace

std::unique_ptr<ConstraintBlock> makeTorqueLimits(const KinestaticModel& model) {
  for (int k = 0; k < model.m; ++k)
    if (model.dof_active[k]) return std::make_unique<TorqueLimits>(model);
  return nullptr;
}

}  // namespace prehensile::internal
