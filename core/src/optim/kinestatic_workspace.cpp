#include "optim/kinestatic_workspace.hpp"

#include "internal/rotation.hpp"

namespace prehensile::internal {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

KinestaticWorkspace::KinestaticWorkspace(const KinestaticModel& model)
    : touching(*model.hand), grasping(*model.hand) {
  const int m = model.m, n = model.L.size;
  qr.setZero(m);
  qg.setZero(m);
  qt.setZero(m);
  contacts.resize(model.contacts.size());
  for (ContactState& c : contacts) {
    for (PointEval* e : {&c.touching, &c.grasping}) e->J.setZero(3, m);
    c.Jw_touching.setZero(3, m);
    c.dforce.setZero(3, n);
    c.dmoment.setZero(3, n);
  }
  for (int s = 0; s < 2; ++s) {
    const BlockSet& set = model.sets[s];
    StackedRows& rows = stacked[s];
    rows.eq.setZero(static_cast<int>(set.equality_rows.size()));
    rows.in.setZero(static_cast<int>(set.inequality_rows.size()));
    rows.eq_jac.setZero(rows.eq.size(), n);
    rows.in_jac.setZero(rows.in.size(), n);
    rows.y.setZero(n);
    rows.objective_grad.setZero(n);
  }
  penetration = model.penetration.makeBuffers();
  scratch_3n_a.setZero(3, n);
  scratch_3n_b.setZero(3, n);
  scratch_mn.setZero(m, n);
  scratch_row_a.setZero(n);
  scratch_row_b.setZero(n);
  scratch_row_c.setZero(n);
  std::size_t longest = 0;
  for (const ContactData& c : model.contacts) longest = std::max(longest, c.path.size());
  scratch_c.resize(longest);
  scratch_point.J.setZero(3, m);
  scratch_a.resize(longest);
}

void KinestaticWorkspace::prepare(const KinestaticModel& model, const VectorXd& y, bool grad,
                                  const EvaluationNeeds& needs) {
  const int m = model.m;
  const VariableLayout& L = model.L;
  palmFromY(model, y);
  if (model.synergies) {
    qr.noalias() = model.synergies->columns * y.segment(L.q_reference, L.reference_size);
    qr += model.synergies->mean;
  } else {
    qr = y.segment(L.q_reference, m);
  }
  qg = y.segment(L.q_grasping, m);
  qt = y.segment(L.q_touching, m);
  forwardKinematics(*model.hand, qt, touching);
  if (needs.grasping) forwardKinematics(*model.hand, qg, grasping);
  for (std::size_t ci = 0; ci < contacts.size(); ++ci) {
    contactGeometry(model, ci, y, grad);
    if (needs.grasping) {
      ContactState& c = contacts[ci];
      const int tip = model.contacts[ci].tip_link;
      pointEval(model, grasping, tip, c.tip.p, grad, c.grasping);
      c.R_grasping = palm.R * grasping.X_PL[tip].linear();
      c.B_grasping = c.R_grasping * c.tip.dp;
    }
    if (needs.forces) contactForces(model, ci, y, grad);
  }
}

void KinestaticWorkspace::palmFromY(const KinestaticModel& model, const VectorXd& y) {
  const VariableLayout& L = model.L;
  if (model.planar) {
    const double th = y(L.palm + 2);
    palm.R = Eigen::AngleAxisd(th, Vector3d::UnitZ()).toRotationMatrix();
    palm.t = Vector3d(y(L.palm), y(L.palm + 1), 0);
    palm.dR[0] = skew(Vector3d::UnitZ()) * palm.R;
  } else {
    const Vector3d r = y.segment<3>(L.palm + 3);
    const Matrix3d E = expSO3(r);
    palm.R = R_base * E;
    palm.t = y.segment<3>(L.palm);
    const auto dE = expSO3Derivatives(r, E);
    for (int i = 0; i < 3; ++i) palm.dR[i] = R_base * dE[i];
  }
}

void KinestaticWorkspace::palmRotationColumns(const KinestaticModel& model, const Vector3d& v_P,
                                              Eigen::Matrix<double, 3, 6>& P) const {
  const int rot0 = model.L.palm_size - model.n_rot;
  for (int i = 0; i < model.n_rot; ++i) P.col(rot0 + i) = palm.dR[i] * v_P;
}

void KinestaticWorkspace::pointEval(const KinestaticModel& model, const HandState& st, int link,
                                    const Vector3d& p_L, bool grad, PointEval& out) const {
  out.p_P = st.X_PL[link] * p_L;
  out.x = palm.R * out.p_P + palm.t;
  if (!grad) return;
  out.J.setZero();
  for (const PathJoint& pj : model.link_path[link]) {
    const Vector3d c = st.axis_P[pj.joint].cross(out.p_P - st.origin_P[pj.joint]);
    out.J.col(pj.dof) += pj.multiplier * (palm.R * c);
  }
  out.P.setZero();
  if (model.planar) {
    out.P(0, 0) = 1;
    out.P(1, 1) = 1;
  } else {
    out.P.leftCols<3>().setIdentity();
  }
  palmRotationColumns(model, out.p_P, out.P);
}

void KinestaticWorkspace::contactGeometry(const KinestaticModel& model, std::size_t ci,
                                          const VectorXd& y, bool grad) {
  const ContactData& cd = model.contacts[ci];
  ContactState& c = contacts[ci];
  Eigen::Vector2d gamma = Eigen::Vector2d::Zero();
  for (int a = 0; a < model.L.gamma_size[ci]; ++a) gamma(a) = y(model.L.gamma_offset[ci] + a);
  c.object = model.object->evaluate(cd.patch, gamma);
  c.tip = model.tipGeometry(ci, y);
  pointEval(model, touching, cd.tip_link, c.tip.p, grad, c.touching);
  c.R_touching = palm.R * touching.X_PL[cd.tip_link].linear();
  c.B_touching = c.R_touching * c.tip.dp;
  if (grad) {
    c.Jw_touching.setZero();
    for (const PathJoint& pj : cd.path)
      c.Jw_touching.col(pj.dof) += pj.multiplier * (palm.R * touching.axis_P[pj.joint]);
  }
}

void KinestaticWorkspace::contactForces(const KinestaticModel& model, std::size_t ci,
                                        const VectorXd& y, bool grad) {
  const ContactData& cd = model.contacts[ci];
  ContactState& c = contacts[ci];
  const VariableLayout& L = model.L;
  const int m = model.m;
  const int go = L.gamma_offset[ci], ga = L.gamma_size[ci];
  const int bo = L.beta_offset[ci], nb = L.beta_size[ci];
  const SurfacePoint& sp = c.object;
  const PointEval& et = c.touching;
  const PointEval& eg = c.grasping;

  if (cd.rigid) {
    // A palm site: the wrist holds the palm, so its force is an unknown (no spring, no torque).
    // A frictionless one pushes along the object's inward normal: f = lambda n_in(gamma).
    const int fo = L.force_offset[ci], fs = L.force_size[ci];
    const bool normal_only = cd.model == ContactModel::kPC;
    if (normal_only) {
      c.force = model.S.force * y(fo) * -sp.n;
    } else {
      c.force.setZero();  // a planar hand's force has no z
      for (int k = 0; k < fs; ++k) c.force(k) = model.S.force * y(fo + k);
    }
    c.moment.setZero();
    if (grad) {
      c.dforce.setZero();
      c.dmoment.setZero();
      if (normal_only) {
        c.dforce.col(fo) = model.S.force * -sp.n;
        for (int a = 0; a < ga; ++a) c.dforce.col(go + a) = model.S.force * y(fo) * -sp.dn.col(a);
      } else {
        for (int k = 0; k < fs; ++k) c.dforce(k, fo + k) = model.S.force;
      }
    }
    return;
  }
  // Spring law: f = K(n_in) (x_g - x_t), K = kt I + (kn - kt) n n^T (kinestatic-model.md).
  const Vector3d n_in = -sp.n;
  const Vector3d d = eg.x - et.x;
  const double nd = n_in.dot(d);
  c.force = cd.kt * d + (cd.kn - cd.kt) * nd * n_in;
  if (grad) {
    const Matrix3d K = cd.kt * Matrix3d::Identity() + (cd.kn - cd.kt) * n_in * n_in.transpose();
    MatrixXd& df = c.dforce;
    df.setZero();
    df.middleCols(L.q_grasping, m).noalias() = K * eg.J;
    df.middleCols(L.q_touching, m).noalias() = -K * et.J;
    df.middleCols(L.palm, L.palm_size).noalias() =
        K * (eg.P.leftCols(L.palm_size) - et.P.leftCols(L.palm_size));
    const Matrix3d dfdn = (cd.kn - cd.kt) * (n_in * d.transpose() + nd * Matrix3d::Identity());
    for (int a = 0; a < ga; ++a) df.col(go + a) = dfdn * (-sp.dn.col(a));
    for (int b = 0; b < nb; ++b) df.col(bo + b) = K * (c.B_grasping.col(b) - c.B_touching.col(b));
  }

  // SF torsion: m = ktheta * s * axis, s = axis . (u_t x u_g) ~ sin(twist).
  c.moment.setZero();
  if (grad) c.dmoment.setZero();
  if (cd.model != ContactModel::kSF) return;
  const bool planar = model.planar;
  const Vector3d axis = planar ? Vector3d::UnitZ() : Vector3d(sp.n);
  const Vector3d uT = planar ? cd.n_T : cd.u_T[0];
  const Vector3d ut = c.R_touching * uT, ug = c.R_grasping * uT;
  const Vector3d cr = ut.cross(ug);
  const double s = axis.dot(cr);
  c.moment = cd.ktheta * s * axis;
  if (!grad) return;
  Eigen::RowVectorXd& ds = scratch_row_a;
  ds.setZero();
  for (const PathJoint& pj : cd.path) {
    const Vector3d wt = pj.multiplier * (palm.R * touching.axis_P[pj.joint]);
    const Vector3d wg = pj.multiplier * (palm.R * grasping.axis_P[pj.joint]);
    ds(L.q_touching + pj.dof) += axis.dot(wt.cross(ut).cross(ug));
    ds(L.q_grasping + pj.dof) += axis.dot(ut.cross(wg.cross(ug)));
  }
  const Vector3d ut_P = touching.X_PL[cd.tip_link].linear() * uT;
  const Vector3d ug_P = grasping.X_PL[cd.tip_link].linear() * uT;
  const int rot0 = model.rotationColumn();
  for (int i = 0; i < model.n_rot; ++i)
    ds(rot0 + i) = axis.dot((palm.dR[i] * ut_P).cross(ug) + ut.cross(palm.dR[i] * ug_P));
  if (!planar)
    for (int a = 0; a < ga; ++a) ds(go + a) = sp.dn.col(a).dot(cr);
  c.dmoment.noalias() = cd.ktheta * axis * ds;
  if (!planar)
    for (int a = 0; a < ga; ++a) c.dmoment.col(go + a) += cd.ktheta * s * sp.dn.col(a);
}

}  // namespace prehensile::internal
