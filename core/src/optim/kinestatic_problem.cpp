#include "prehensile/core/optim/kinestatic_problem.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "internal/rotation.hpp"
#include "optim/kinestatic_model.hpp"
#include "optim/kinestatic_workspace.hpp"

namespace prehensile {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using internal::BlockSet;
using internal::ConstraintBlock;
using internal::ContactData;
using internal::KinestaticModel;
using internal::KinestaticWorkspace;
using internal::StackedRows;
using internal::TipGeometry;

std::string toString(ConstraintGroup group) {
  switch (group) {
    case ConstraintGroup::kReachability:
      return "reachability (1)";
    case ConstraintGroup::kAlignment:
      return "normal alignment (2)";
    case ConstraintGroup::kPenetration:
      return "no interpenetration (3)";
    case ConstraintGroup::kSelfCollision:
      return "no self-collision";
    case ConstraintGroup::kObjectBalance:
      return "object equilibrium (9)";
    case ConstraintGroup::kFrictionCone:
      return "friction cone (10)";
    case ConstraintGroup::kHandBalance:
      return "hand equilibrium (13)";
    case ConstraintGroup::kTorqueMax:
      return "torque max (15)";
    case ConstraintGroup::kTorqueMin:
      return "torque min (16)";
    case ConstraintGroup::kJointLimits:
      return "joint limits (4, 14)";
    case ConstraintGroup::kSurfaceRegion:
      return "contact region";
  }
  return "unknown";
}

struct KinestaticProblem::Impl {
  std::shared_ptr<const KinestaticModel> model;
  KinestaticWorkspace ws;

  explicit Impl(std::shared_ptr<const KinestaticModel> m) : model(std::move(m)), ws(*model) {}

  /// Evaluates the blocks of `selection` at y (cached: the optimisers ask for the objective,
  /// equalities and inequalities at the same point in turn).
  const StackedRows& evaluate(const VectorXd& y, bool grad, ConstraintSelection selection) {
    const KinestaticModel& M = *model;
    const int s = selection == ConstraintSelection::kAll ? 0 : 1;
    StackedRows& out = ws.stacked[s];
    if (out.valid && (out.grad || !grad) && y.size() == out.y.size() && y == out.y) return out;
    const BlockSet& set = M.sets[s];
    ws.prepare(M, y, grad, set.needs);
    if (grad) {
      out.eq_jac.setZero();
      out.in_jac.setZero();
    }
    // The workspace serves both selections: what an evaluation returns is kept with its rows.
    out.objective = internal::springEnergy(M, ws, grad ? &out.objective_grad : nullptr);
    stack(M, set.equalities, out.eq, out.eq_jac, grad);
    stack(M, set.inequalities, out.in, out.in_jac, grad);
    out.y = y;
    out.grad = grad;
    out.valid = true;
    return out;
  }

  void stack(const KinestaticModel& M, const std::vector<const ConstraintBlock*>& blocks,
             VectorXd& c, MatrixXd& J, bool grad) {
    int row = 0;
    for (const ConstraintBlock* b : blocks) {
      const int n = b->rowCount();
      b->evaluate(M, ws, c.segment(row, n), J.middleRows(row, n), grad);
      row += n;
    }
  }
};

// ---------------------------------------------------------------------------------------

KinestaticProblem::KinestaticProblem(std::shared_ptr<const GraspProblem> problem)
    : impl_(std::make_unique<Impl>(std::make_shared<const KinestaticModel>(std::move(problem)))) {}
KinestaticProblem::KinestaticProblem(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
KinestaticProblem::~KinestaticProblem() = default;
KinestaticProblem::KinestaticProblem(KinestaticProblem&&) noexcept = default;
KinestaticProblem& KinestaticProblem::operator=(KinestaticProblem&&) noexcept = default;

KinestaticProblem KinestaticProblem::forAnotherThread() const {
  return KinestaticProblem(std::make_unique<Impl>(impl_->model));
}

const GraspProblem& KinestaticProblem::problem() const { return *impl_->model->problem; }
const VariableLayout& KinestaticProblem::layout() const { return impl_->model->L; }
const ProblemScales& KinestaticProblem::scales() const { return impl_->model->S; }
int KinestaticProblem::variableCount() const { return impl_->model->L.size; }
int KinestaticProblem::equalityCount(ConstraintSelection selection) const {
  return static_cast<int>(impl_->model->set(selection).equality_rows.size());
}
int KinestaticProblem::inequalityCount(ConstraintSelection selection) const {
  return static_cast<int>(impl_->model->set(selection).inequality_rows.size());
}
const std::vector<ConstraintRow>& KinestaticProblem::equalityRows(
    ConstraintSelection selection) const {
  return impl_->model->set(selection).equality_rows;
}
const std::vector<ConstraintRow>& KinestaticProblem::inequalityRows(
    ConstraintSelection selection) const {
  return impl_->model->set(selection).inequality_rows;
}
const VectorXd& KinestaticProblem::lowerBounds() const { return impl_->model->lb; }
const VectorXd& KinestaticProblem::upperBounds() const { return impl_->model->ub; }

void KinestaticProblem::setPalmBaseRotation(const Matrix3d& R_base) {
  impl_->ws.R_base = R_base;
  impl_->ws.invalidate();
}
const Matrix3d& KinestaticProblem::palmBaseRotation() const { return impl_->ws.R_base; }

Eigen::Isometry3d KinestaticProblem::palmPose(const VectorXd& y) const {
  const KinestaticModel& M = *impl_->model;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (M.planar) {
    X.linear() = Eigen::AngleAxisd(y(M.L.palm + 2), Vector3d::UnitZ()).toRotationMatrix();
    X.translation() = Vector3d(y(M.L.palm), y(M.L.palm + 1), 0);
  } else {
    X.linear() = impl_->ws.R_base * internal::expSO3(y.segment<3>(M.L.palm + 3));
    X.translation() = y.segment<3>(M.L.palm);
  }
  return X;
}

void KinestaticProblem::setPalmPose(const Eigen::Isometry3d& X_WP, VectorXd& y) const {
  const KinestaticModel& M = *impl_->model;
  if (M.planar) {
    const Matrix3d Rm = X_WP.linear();
    y(M.L.palm) = X_WP.translation().x();
    y(M.L.palm + 1) = X_WP.translation().y();
    y(M.L.palm + 2) = std::atan2(Rm(1, 0), Rm(0, 0));
  } else {
    y.segment<3>(M.L.palm) = X_WP.translation();
    y.segment<3>(M.L.palm + 3) = internal::logSO3(impl_->ws.R_base.transpose() * X_WP.linear());
  }
}

VectorXd KinestaticProblem::referenceConfiguration(const VectorXd& y) const {
  const KinestaticModel& M = *impl_->model;
  const VectorXd q = y.segment(M.L.q_reference, M.L.reference_size);
  return M.synergies ? M.synergies->reference(q) : q;
}

void KinestaticProblem::setReferenceConfiguration(const VectorXd& q_r, VectorXd& y) const {
  const KinestaticModel& M = *impl_->model;
  y.segment(M.L.q_reference, M.L.reference_size) =
      M.synergies ? M.synergies->coordinates(q_r) : q_r;
}

double KinestaticProblem::objective(const VectorXd& y, VectorXd* grad,
                                    ConstraintSelection selection) {
  const StackedRows& r = impl_->evaluate(y, grad != nullptr, selection);
  if (grad) *grad = r.objective_grad;
  return r.objective;
}

void KinestaticProblem::equalities(const VectorXd& y, VectorXd& c, MatrixXd* jac,
                                   ConstraintSelection selection) {
  const StackedRows& r = impl_->evaluate(y, jac != nullptr, selection);
  c = r.eq;
  if (jac) *jac = r.eq_jac;
}

void KinestaticProblem::inequalities(const VectorXd& y, VectorXd& c, MatrixXd* jac,
                                     ConstraintSelection selection) {
  const StackedRows& r = impl_->evaluate(y, jac != nullptr, selection);
  c = r.in;
  if (jac) *jac = r.in_jac;
}

double KinestaticProblem::maxScaledViolation(const VectorXd& y) {
  const KinestaticModel& M = *impl_->model;
  // std::max drops NaN operands, so a point with a NaN anywhere would look feasible: treat it
  // as infinitely violated instead.
  constexpr double kNotANumberPoint = std::numeric_limits<double>::infinity();
  if (!y.allFinite()) return kNotANumberPoint;
  const StackedRows& r = impl_->evaluate(y, false, ConstraintSelection::kAll);
  if (!r.eq.allFinite() || !r.in.allFinite()) return kNotANumberPoint;
  double v = 0;
  if (r.eq.size()) v = std::max(v, r.eq.cwiseAbs().maxCoeff());
  if (r.in.size()) v = std::max(v, r.in.maxCoeff());
  for (int k = 0; k < M.L.size; ++k) {
    // Bounds in scaled units: angles are already O(1); palm and gamma by length.
    const double s = (k >= M.L.palm && k < M.L.palm + (M.planar ? 2 : 3)) ? M.S.length : 1.0;
    v = std::max(v, (M.lb(k) - y(k)) / s);
    v = std::max(v, (y(k) - M.ub(k)) / s);
  }
  return v;
}

std::vector<ConstraintViolation> KinestaticProblem::violations(const VectorXd& y,
                                                               double tolerance) {
  const KinestaticModel& M = *impl_->model;
  const BlockSet& set = M.set(ConstraintSelection::kAll);
  const StackedRows& rows = impl_->evaluate(y, false, ConstraintSelection::kAll);
  // Worst row per group.
  std::map<ConstraintGroup, std::pair<double, ConstraintViolation>> worst;
  auto consider = [&](ConstraintGroup g, double scaled, double own, const std::string& detail) {
    if (scaled <= tolerance) return;
    auto it = worst.find(g);
    if (it == worst.end() || scaled > it->second.first)
      worst[g] = {scaled, ConstraintViolation{toString(g), own, detail}};
  };
  for (int r = 0; r < rows.eq.size(); ++r) {
    const ConstraintRow& row = set.equality_rows[r];
    consider(row.group, std::abs(rows.eq(r)), std::abs(rows.eq(r)) * row.scale,
             row.detail + (row.unit.empty() ? "" : " [" + row.unit + "]"));
  }
  for (int r = 0; r < rows.in.size(); ++r) {
    const ConstraintRow& row = set.inequality_rows[r];
    consider(row.group, rows.in(r), rows.in(r)*row.scale,
             row.detail + (row.unit.empty() ? "" : " [" + row.unit + "]"));
  }
  for (int k = 0; k < M.L.size; ++k) {
    const double lo = M.lb(k) - y(k), hi = y(k) - M.ub(k);
    const double v = std::max(lo, hi);
    const bool is_q = k < M.L.palm;
    const bool is_gamma = k >= M.L.gamma;
    const ConstraintGroup g =
        is_gamma ? ConstraintGroup::kSurfaceRegion
                 : (is_q ? ConstraintGroup::kJointLimits : ConstraintGroup::kReachability);
    std::string name = "variable " + std::to_string(k);
    if (k < M.L.q_grasping && M.synergies) {
      name = "synergy " + M.synergies->names[static_cast<std::size_t>(k - M.L.q_reference)];
    } else if (is_q) {
      const bool reference = k < M.L.q_grasping, grasping = !reference && k < M.L.q_touching;
      const int dof = k - (reference  ? M.L.q_reference
                           : grasping ? M.L.q_grasping
                                      : M.L.q_touching);
      name = std::string(reference  ? "reference"
                         : grasping ? "grasping"
                                    : "touching") +
             " " + M.hand->dof_names[dof];
    }
    consider(g, v, v, name + " outside its bounds");
  }
  std::vector<ConstraintViolation> out;
  std::vector<std::pair<double, ConstraintViolation>> sorted;
  for (auto& [g, p] : worst) sorted.push_back(p);
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  for (auto& p : sorted) out.push_back(p.second);
  return out;
}

Vector3d KinestaticProblem::contactPointInTip(const VectorXd& y, int contact) const {
  return impl_->model->tipGeometry(static_cast<std::size_t>(contact), y).p;
}

GraspSolution KinestaticProblem::decode(const VectorXd& y) {
  const KinestaticModel& M = *impl_->model;
  const BlockSet& set = M.set(ConstraintSelection::kAll);
  const StackedRows& rows = impl_->evaluate(y, false, ConstraintSelection::kAll);
  // The rows may come from the cache while the workspace last served the other selection at
  // another point: the contact states read below are computed afresh.
  impl_->ws.prepare(M, y, false, set.needs);
  const KinestaticWorkspace& ws = impl_->ws;
  GraspSolution s;
  s.y = y;
  s.y_palm_base = ws.R_base;
  s.X_WP = palmPose(y);
  s.q_reference = ws.qr;
  if (M.synergies) s.synergy_z = y.segment(M.L.q_reference, M.L.synergies);
  s.q_grasping = y.segment(M.L.q_grasping, M.m);
  s.q_touching = y.segment(M.L.q_touching, M.m);
  const VectorXd dq = s.q_reference - s.q_grasping;
  s.torques = M.kq.cwiseProduct(dq);
  s.energy = 0.5 * dq.dot(s.torques);
  const double tol = M.problem->solver.feasibility_tolerance;
  s.max_violation = 0;
  s.violations = violations(y, tol);
  // max_violation in the constraint's own unit: the worst row's own value.
  const double worst_scaled = maxScaledViolation(y);
  for (const ConstraintViolation& v : s.violations)
    s.max_violation = std::max(s.max_violation, v.value);
  if (s.violations.empty()) {
    // Report the largest residual even below tolerance, in own units.
    double v = 0;
    for (int r = 0; r < rows.eq.size(); ++r)
      v = std::max(v, std::abs(rows.eq(r)) * set.equality_rows[r].scale);
    for (int r = 0; r < rows.in.size(); ++r)
      v = std::max(v, rows.in(r)*set.inequality_rows[r].scale);
    s.max_violation = v;
  }
  s.feasible = worst_scaled <= tol && std::isfinite(s.energy);

  for (std::size_t ci = 0; ci < M.contacts.size(); ++ci) {
    const ContactData& c = M.contacts[ci];
    const internal::ContactState& cs = ws.contacts[ci];
    SolvedContact sc;
    sc.finger = c.finger;
    sc.site = c.site;
    sc.link = c.tip_link;
    sc.p_T = cs.tip.p;
    sc.n_T = cs.tip.n;
    sc.beta_size = M.L.beta_size[ci];
    for (int b = 0; b < sc.beta_size; ++b) sc.beta(b) = y(M.L.beta_offset[ci] + b);
    sc.gamma_size = M.L.gamma_size[ci];
    for (int a = 0; a < sc.gamma_size; ++a) sc.gamma(a) = y(M.L.gamma_offset[ci] + a);
    sc.point = cs.object.p;
    sc.normal = cs.object.n;
    sc.point_touching = cs.touching.x;
    sc.point_grasping = cs.grasping.x;
    sc.force = cs.force;
    sc.moment = cs.moment;
    s.contacts.push_back(sc);
  }
  return s;
}

}  // namespace prehensile
