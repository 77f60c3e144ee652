// Hand equilibrium after an object pose error, and the robustness estimate built on it.
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "analysis/contact_frames.hpp"
#include "prehensile/core/analysis/grasp_quality.hpp"
#include "prehensile/core/contact/contact_model.hpp"

namespace prehensile {
namespace {

using analysis::ContactFrame;
using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

// The tip axis whose twist about the normal the SF spring measures (as the solver does).
Vector3d torsionProbe(bool planar, const Vector3d& n_T) {
  if (planar) return n_T.normalized();
  const Vector3d n = n_T.normalized();
  const Vector3d a = std::abs(n.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
  return n.cross(a).normalized();
}

// Everything the residual needs that does not depend on q_g.
struct Setup {
  const HandModel* hand = nullptr;
  std::vector<ContactFrame> frames;  ///< Moved with the object.
  std::vector<Vector3d> anchor;      ///< Object end of each spring: x_t moved with the object.
  std::vector<Vector3d> probe_t;     ///< SF: tip probe axis at touching, moved with the object.
  std::vector<int> link;
  std::vector<Vector3d> p_T, u_T;
  Eigen::Isometry3d X_WP;
  VectorXd kq, q_r;
};

struct Eval {
  VectorXd residual;  ///< K_q (q_r - q) - J^T f
  std::vector<Vector3d> x, f, m;
};

Eval evaluate(const Setup& s, HandState& state, const VectorXd& q) {
  Eval e;
  e.residual = s.kq.cwiseProduct(s.q_r - q);
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    const ContactFrame& c = s.frames[i];
    Vector3d x;
    MatrixXd Jp, Jw;
    analysis::worldJacobians(*s.hand, state, s.X_WP, q, s.link[i], s.p_T[i], x, Jp, Jw);
    const Vector3d d = x - s.anchor[i];
    const Matrix3d K = c.kt * Matrix3d::Identity() + (c.kn - c.kt) * c.n_in * c.n_in.transpose();
    const Vector3d f = K * d;
    Vector3d m = Vector3d::Zero();
    if (c.torsion) {
      const Vector3d ug = s.X_WP.linear() * state.X_PL[s.link[i]].linear() * s.u_T[i];
      m = c.ktheta * c.torsion_axis.dot(s.probe_t[i].cross(ug)) * c.torsion_axis;
    }
    // Hand equilibrium (13): the finger feels -f; K_q (q_r - q) balances J^T f.
    e.residual -= Jp.transpose() * f + Jw.transpose() * m;
    e.x.push_back(x);
    e.f.push_back(f);
    e.m.push_back(m);
  }
  return e;
}

}  // namespace

PerturbedEquilibrium solveHandEquilibrium(const GraspProblem& problem,
                                          const GraspSolution& solution, const Matrix3d& R_WO,
                                          const Vector3d& p_WO) {
  const HandModel& hand = *problem.hand;
  const int m = hand.dofCount();
  Setup s;
  s.hand = &hand;
  s.frames = analysis::contactFrames(problem, solution);
  s.X_WP = solution.X_WP;
  s.kq = problem.joint_stiffness;
  s.q_r = solution.q_reference;
  HandState state(hand);
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    ContactFrame& c = s.frames[i];
    const SolvedContact& sc = solution.contacts[i];
    // The spring's object end is the material point touched at q_t: it moves with the object.
    forwardKinematics(hand, solution.q_touching, state);
    const Vector3d x_t = solution.X_WP * (state.X_PL[sc.link] * sc.p_T);
    const Vector3d u = torsionProbe(hand.planar, sc.n_T);
    const Vector3d probe = solution.X_WP.linear() * state.X_PL[sc.link].linear() * u;
    s.anchor.push_back(R_WO * x_t + p_WO);
    s.probe_t.push_back(R_WO * probe);
    c.n_in = R_WO * c.n_in;
    c.torsion_axis = R_WO * c.torsion_axis;
    s.link.push_back(sc.link);
    s.p_T.push_back(sc.p_T);
    s.u_T.push_back(u);
  }

  // Dofs no contact moves only feel their own spring: they stay at q_r.
  std::vector<int> active;
  {
    Vector3d x;
    MatrixXd Jp, Jw;
    std::vector<bool> used(static_cast<std::size_t>(m), false);
    for (std::size_t i = 0; i < s.frames.size(); ++i) {
      analysis::worldJacobians(hand, state, s.X_WP, solution.q_grasping, s.link[i], s.p_T[i], x, Jp,
                               Jw);
      for (int k = 0; k < m; ++k)
        used[static_cast<std::size_t>(k)] =
            used[static_cast<std::size_t>(k)] || Jp.col(k).norm() > 0 || Jw.col(k).norm() > 0;
    }
    for (int k = 0; k < m; ++k)
      if (used[static_cast<std::size_t>(k)]) active.push_back(k);
  }

  PerturbedEquilibrium out;
  VectorXd q = solution.q_grasping;
  for (int k = 0; k < m; ++k)
    if (std::find(active.begin(), active.end(), k) == active.end()) q(k) = s.q_r(k);
  const double torque_scale =
      std::max({1e-12, s.kq.cwiseProduct(s.q_r - solution.q_grasping).cwiseAbs().maxCoeff(),
                problem.torque_max.size() ? problem.torque_max.cwiseAbs().maxCoeff() : 0.0});
  const auto restrictTo = [&](const VectorXd& v) {
    VectorXd r(static_cast<Eigen::Index>(active.size()));
    for (std::size_t a = 0; a < active.size(); ++a) r(static_cast<Eigen::Index>(a)) = v(active[a]);
    return r;
  };
  Eval e = evaluate(s, state, q);
  double norm = restrictTo(e.residual).lpNorm<Eigen::Infinity>();
  const int na = static_cast<int>(active.size());
  for (int it = 0; it < 40 && norm > 1e-11 * torque_scale; ++it) {
    out.iterations = it + 1;
    // Central differences for the Jacobian: it carries the dJ/dq f terms a hand-written
    // Gauss-Newton matrix would drop, and m is small.
    MatrixXd H(na, na);
    const double h = 1e-6;
    for (int a = 0; a < na; ++a) {
      VectorXd qp = q, qm = q;
      qp(active[a]) += h;
      qm(active[a]) -= h;
      H.col(a) = (restrictTo(evaluate(s, state, qp).residual) -
                  restrictTo(evaluate(s, state, qm).residual)) /
                 (2 * h);
    }
    const VectorXd step = H.partialPivLu().solve(-restrictTo(e.residual));
    // Backtracking keeps the residual decreasing when a big error starts far from balance.
    double t = 1.0;
    bool improved = false;
    for (int b = 0; b < 20; ++b, t *= 0.5) {
      VectorXd qn = q;
      for (int a = 0; a < na; ++a) qn(active[a]) += t * step(a);
      Eval en = evaluate(s, state, qn);
      const double nn = restrictTo(en.residual).lpNorm<Eigen::Infinity>();
      if (std::isfinite(nn) && nn < norm) {
        q = qn;
        e = std::move(en);
        norm = nn;
        improved = true;
        break;
      }
    }
    if (!improved) break;
  }
  out.converged = norm <= 1e-11 * torque_scale || (na == 0);
  out.q_grasping = q;
  out.torques = s.kq.cwiseProduct(s.q_r - q);
  out.points = e.x;
  out.forces = e.f;
  out.moments = e.m;
  for (std::size_t i = 0; i < s.frames.size(); ++i) {
    out.normals.push_back(-s.frames[i].n_in);
    out.wrench.head<3>() += e.f[i];
    out.wrench.tail<3>() += (e.x[i] - p_WO).cross(e.f[i]) + e.m[i];
  }
  return out;
}

RobustnessResult estimateRobustness(const GraspProblem& problem, const GraspSolution& solution,
                                    const RobustnessOptions& options, double torque_length) {
  RobustnessResult r;
  r.samples = std::max(options.samples, 0);
  r.position_spread = options.position_spread > 0 ? options.position_spread : 0.02 * torque_length;
  r.angle_spread = std::max(options.angle_spread, 0.0);
  r.seed = options.seed;
  const HandModel& hand = *problem.hand;
  const bool planar = hand.planar;
  std::mt19937_64 rng(options.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const std::vector<ContactFrame> frames = analysis::contactFrames(problem, solution);
  double residual_sum = 0.0;
  for (int k = 0; k < r.samples; ++k) {
    // Uniform in the ball (disc when planar) of radius position_spread.
    Vector3d dir(normal(rng), normal(rng), planar ? 0.0 : normal(rng));
    if (!(dir.norm() > 0)) dir = Vector3d::UnitX();
    const double radius = r.position_spread * std::pow(unit(rng), planar ? 0.5 : 1.0 / 3.0);
    const Vector3d p = radius * dir.normalized();
    Vector3d axis = planar ? Vector3d::UnitZ() : Vector3d(normal(rng), normal(rng), normal(rng));
    if (!(axis.norm() > 0)) axis = Vector3d::UnitZ();
    const double angle =
        planar ? r.angle_spread * (2.0 * unit(rng) - 1.0) : r.angle_spread * unit(rng);
    const Matrix3d R = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();

    const PerturbedEquilibrium eq = solveHandEquilibrium(problem, solution, R, p);
    Eigen::Matrix<double, 6, 1> w = eq.wrench;
    w.tail<3>() /= torque_length;
    w += problem.external_wrench;
    residual_sum += w.norm();
    if (!eq.converged) {
      ++r.not_converged;
      continue;
    }
    bool ok = true;
    for (std::size_t i = 0; i < frames.size() && ok; ++i) {
      const ContactFrame& c = frames[i];
      const Vector3d n_in = -eq.normals[i];
      ContactWrenchComponents cw;
      cw.normal = n_in.dot(eq.forces[i]);
      cw.tangential = eq.forces[i] - cw.normal * n_in;
      cw.torsion = eq.moments[i].norm();
      ok = cw.normal > 0 &&
           frictionConeResidual(c.model, cw, c.mu, c.nu) <= 1e-7 * std::max(cw.normal, 1e-12);
    }
    for (int j = 0; j < hand.dofCount() && ok; ++j) {
      const double tau = std::abs(eq.torques(j));
      // The same slack the solver grants (relative 1e-7), so a nominal grasp on a limit passes.
      const double tol = 1e-7 * (1.0 + std::abs(problem.torque_max(j)));
      ok = tau <= problem.torque_max(j) + tol && eq.q_grasping(j) >= hand.dof_lower(j) - 1e-7 &&
           eq.q_grasping(j) <= hand.dof_upper(j) + 1e-7;
      if (ok && options.require_torque_min && std::abs(solution.torques(j)) > 0)
        ok = tau >= problem.torque_min(j) - 1e-7 * (1.0 + problem.torque_min(j));
    }
    if (ok) ++r.prehensile;
  }
  r.fraction = r.samples ? static_cast<double>(r.prehensile) / r.samples : 0.0;
  r.mean_residual_wrench = r.samples ? residual_sum / r.samples : 0.0;
  return r;
}

}  // namespace prehensile
