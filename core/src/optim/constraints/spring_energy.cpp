// (19) The objective: the joint springs' energy (q_r - q_g)^T K_q (q_r - q_g) / 2, scaled.

#include "optim/constraints/constraint_block.hpp"
#include "optim/kinestatic_model.hpp"
#include "optim/kinestatic_workspace.hpp"

namespace prehensile::internal {

double springEnergy(const KinestaticModel& model, const KinestaticWorkspace& ws,
                    Eigen::VectorXd* grad) {
  const VariableLayout& L = model.L;
  const double scale = model.S.energy;
  double e = 0;
  if (grad) grad->setZero();
  for (int k = 0; k < model.m; ++k) {
    const double dq = ws.qr(k) - ws.qg(k);
    e += 0.5 * model.kq(k) * dq * dq;
    if (!grad) continue;
    model.addReferenceDerivative(k, model.kq(k) * dq / scale, *grad);
    (*grad)(L.q_grasping + k) = -model.kq(k) * dq / scale;
  }
  return e / scale;
}

}  // namespace prehensile::internal
