#include "prehensile/core/optim/grasp_synthesis.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "prehensile/core/clearance/clearance.hpp"
#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/optim/grasp_equivalence.hpp"
#include "prehensile/core/optim/optimizer.hpp"

namespace prehensile {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

std::uint64_t startSeed(std::uint64_t seed, int index) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * static_cast<std::uint64_t>(index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

namespace {

/// The full kinestatic problem as a SmoothProgram.
class FullProgram final : public SmoothProgram {
 public:
  explicit FullProgram(KinestaticProblem& p) : p_(p) {}
  int variableCount() const override { return p_.variableCount(); }
  int equalityCount() const override { return p_.equalityCount(); }
  int inequalityCount() const override { return p_.inequalityCount(); }
  const VectorXd& lowerBounds() const override { return p_.lowerBounds(); }
  const VectorXd& upperBounds() const override { return p_.upperBounds(); }
  double objective(const VectorXd& y, VectorXd* g) override { return p_.objective(y, g); }
  void equalities(const VectorXd& y, VectorXd& c, MatrixXd* j) override { p_.equalities(y, c, j); }
  void inequalities(const VectorXd& y, VectorXd& c, MatrixXd* j) override {
    p_.inequalities(y, c, j);
  }

 private:
  KinestaticProblem& p_;
};

/// Stage 1 of the initialisation: the touching configuration, palm and contact points
/// alone, under reachability (1), alignment (2) and the touching part of (3), with contact
/// points chosen so that pure normal forces of relative magnitudes lambda (also unknown)
/// balance the object. Friction is left to the full problem.
class KinematicStage final : public SmoothProgram {
 public:
  KinematicStage(KinestaticProblem& p, const VectorXd& y_template) : p_(p), y_(y_template) {
    const VariableLayout& L = p_.layout();
    m_ = L.dofs;
    nc_ = static_cast<int>(L.gamma_offset.size());
    for (int k = 0; k < m_; ++k) cols_.push_back(L.q_touching + k);
    for (int k = L.palm; k < L.size; ++k) cols_.push_back(k);  // palm and gamma
    nz_ = static_cast<int>(cols_.size()) + nc_;
    lb_.resize(nz_);
    ub_.resize(nz_);
    for (std::size_t i = 0; i < cols_.size(); ++i) {
      lb_(i) = p_.lowerBounds()(cols_[i]);
      ub_(i) = p_.upperBounds()(cols_[i]);
    }
    lb_.tail(nc_).setConstant(0.25);
    ub_.tail(nc_).setConstant(1.0);
  }

  VectorXd toZ(const VectorXd& y) const {
    VectorXd z(nz_);
    for (std::size_t i = 0; i < cols_.size(); ++i) z(i) = y(cols_[i]);
    z.tail(nc_).setConstant(0.6);
    return z;
  }
  const VectorXd& toY(const VectorXd& z) {
    for (std::size_t i = 0; i < cols_.size(); ++i) y_(cols_[i]) = z(i);
    const VariableLayout& L = p_.layout();
    y_.segment(L.q_grasping, m_) = y_.segment(L.q_touching, m_);
    p_.setReferenceConfiguration(y_.segment(L.q_touching, m_), y_);
    return y_;
  }
  VectorXd lambdas(const VectorXd& z) const { return z.tail(nc_); }

  int variableCount() const override { return nz_; }
  int equalityCount() const override { return p_.equalityCount(kRows); }
  int inequalityCount() const override { return p_.inequalityCount(kRows); }
  const VectorXd& lowerBounds() const override { return lb_; }
  const VectorXd& upperBounds() const override { return ub_; }

  double objective(const VectorXd& z, VectorXd* grad) override {
    // Normal-force balance: |sum l_c n_c|^2 + |sum l_c s_c x n_c|^2 / L^2.
    const GraspProblem& P = p_.problem();
    const VariableLayout& L = p_.layout();
    const double len = p_.scales().length;
    Vector3d F = Vector3d::Zero(), M = Vector3d::Zero();
    std::vector<SurfacePoint> sp(nc_);
    for (int c = 0; c < nc_; ++c) {
      Eigen::Vector2d g = Eigen::Vector2d::Zero();
      for (int a = 0; a < L.gamma_size[c]; ++a) g(a) = z(zGamma(c) + a);
      sp[c] = P.object->evaluate(P.contacts[c].patch, g);
      const double l = z(nz_ - nc_ + c);
      F += l * sp[c].n;
      M += l * sp[c].p.cross(sp[c].n) / len;
    }
    if (grad) {
      grad->setZero(nz_);
      for (int c = 0; c < nc_; ++c) {
        const double l = z(nz_ - nc_ + c);
        (*grad)(nz_ - nc_ + c) = 2 * F.dot(sp[c].n) + 2 * M.dot(sp[c].p.cross(sp[c].n) / len);
        for (int a = 0; a < L.gamma_size[c]; ++a) {
          const Vector3d dn = sp[c].dn.col(a), dp = sp[c].dp.col(a);
          (*grad)(zGamma(c) + a) =
              2 * F.dot(l * dn) + 2 * M.dot(l * (dp.cross(sp[c].n) + sp[c].p.cross(dn)) / len);
        }
      }
    }
    return F.squaredNorm() + M.squaredNorm();
  }

  void equalities(const VectorXd& z, VectorXd& c, MatrixXd* jac) override {
    p_.equalities(toY(z), c, jac ? &full_j_ : nullptr, kRows);
    if (jac) extractColumns(*jac);
  }
  void inequalities(const VectorXd& z, VectorXd& c, MatrixXd* jac) override {
    p_.inequalities(toY(z), c, jac ? &full_j_ : nullptr, kRows);
    if (jac) extractColumns(*jac);
  }

 private:
  int zGamma(int c) const {
    const VariableLayout& L = p_.layout();
    return m_ + (L.gamma_offset[c] - L.palm);
  }
  void extractColumns(MatrixXd& jac) const {
    jac.setZero(full_j_.rows(), nz_);
    for (std::size_t i = 0; i < cols_.size(); ++i) jac.col(i) = full_j_.col(cols_[i]);
  }

  KinestaticProblem& p_;
  VectorXd y_;
  int m_ = 0, nc_ = 0, nz_ = 0;
  /// The rows of the touching configuration only: they alone depend on what this stage moves.
  static constexpr ConstraintSelection kRows = ConstraintSelection::kTouching;
  std::vector<int> cols_;
  VectorXd lb_, ub_;
  MatrixXd full_j_;
};

/// Stage 1a: Levenberg-Marquardt on the kinematic stage's constraints as least squares
/// (equalities, and inequalities as hinges max(0, c)), bounds by projection. Brings a random
/// guess onto the object before SLSQP sees the constraints, the way the paper introduces
/// them one at a time. Stops once `cancel` is set, checked before every step. Returns the final
/// residual norm.
double leastSquaresProjection(SmoothProgram& stage, VectorXd& z, int max_iterations,
                              const std::atomic<bool>* cancel, int& evaluations) {
  VectorXd ce, ci;
  MatrixXd Je, Ji;
  auto residual = [&](const VectorXd& x, VectorXd& r, MatrixXd* J) {
    stage.equalities(x, ce, J ? &Je : nullptr);
    stage.inequalities(x, ci, J ? &Ji : nullptr);
    ++evaluations;
    r.resize(ce.size() + ci.size());
    r.head(ce.size()) = ce;
    for (int i = 0; i < ci.size(); ++i) r(ce.size() + i) = std::max(0.0, ci(i));
    if (J) {
      J->resize(r.size(), x.size());
      J->topRows(ce.size()) = Je;
      for (int i = 0; i < ci.size(); ++i)
        J->row(ce.size() + i) =
            ci(i) > 0 ? Eigen::RowVectorXd(Ji.row(i)) : Eigen::RowVectorXd::Zero(x.size());
    }
  };
  const VectorXd& lb = stage.lowerBounds();
  const VectorXd& ub = stage.upperBounds();
  VectorXd r, r_new;
  MatrixXd J;
  residual(z, r, &J);
  double cost = r.squaredNorm();
  double mu = 1e-3;
  // Loose on purpose: SLSQP takes over from here, so a residual of 1e-5 (scaled) is enough.
  for (int it = 0; it < max_iterations && cost > 1e-10; ++it) {
    if (cancel && cancel->load()) break;
    const double previous = cost;
    const MatrixXd H = J.transpose() * J;
    const VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 8 && !improved; ++tries) {
      MatrixXd A = H;
      A.diagonal() += mu * (H.diagonal().array() + 1e-6).matrix();
      const VectorXd step = -A.ldlt().solve(g);
      const VectorXd z_new = (z + step).cwiseMax(lb).cwiseMin(ub);
      residual(z_new, r_new, nullptr);
      const double c_new = r_new.squaredNorm();
      if (c_new < cost) {
        z = z_new;
        cost = c_new;
        mu = std::max(mu / 3, 1e-9);
        improved = true;
      } else {
        mu *= 4;
      }
    }
    if (!improved || cost > (1 - 1e-4) * previous) break;
    residual(z, r, &J);
  }
  return std::sqrt(cost);
}

/// Largest violation of equality values ce and inequality values ci (<= 0 holds).
double largestViolation(const VectorXd& ce, const VectorXd& ci) {
  return std::max(ce.size() ? ce.cwiseAbs().maxCoeff() : 0.0, ci.size() ? ci.maxCoeff() : 0.0);
}

/// Gauss-Newton projection onto the constraints: minimum-norm steps
///   dz = -J^T (J J^T + mu I)^-1 r
/// on the equalities and on the inequalities that are violated or close to it (held where
/// they are), with a backtracking line search on the largest violation. Quadratic near a regular
/// point of the constraint manifold, where SLSQP, busy with the objective, can stall a hair's
/// breadth off it. z ends at the least violating point it reached (bounds kept). Stops at the
/// deadline or once `cancel` is set, checked before every evaluation as the optimisers do.
void projectOntoConstraints(SmoothProgram& program, VectorXd& z, int max_iterations, double target,
                            std::chrono::steady_clock::time_point deadline,
                            const std::atomic<bool>* cancel, int& evaluations) {
  auto stop = [&] {
    return (cancel && cancel->load()) || std::chrono::steady_clock::now() > deadline;
  };
  VectorXd ce, ci, ce_new, ci_new;
  MatrixXd Je, Ji;
  const VectorXd& lb = program.lowerBounds();
  const VectorXd& ub = program.upperBounds();
  program.equalities(z, ce, &Je);
  program.inequalities(z, ci, &Ji);
  ++evaluations;
  double v = largestViolation(ce, ci);
  for (int it = 0; it < max_iterations && v > target; ++it) {
    if (stop()) break;
    const double margin = 10.0 * v;
    std::vector<int> working;
    for (int i = 0; i < ci.size(); ++i)
      if (ci(i) > -margin) working.push_back(i);
    const int ne = static_cast<int>(ce.size()), nw = static_cast<int>(working.size());
    MatrixXd J(ne + nw, z.size());
    VectorXd r(ne + nw);
    J.topRows(ne) = Je;
    r.head(ne) = ce;
    for (int k = 0; k < nw; ++k) {
      J.row(ne + k) = Ji.row(working[k]);
      r(ne + k) = std::max(0.0, ci(working[k]));
    }
    // Variables at a bound move only inwards: freeze them (their column out of J).
    for (int k = 0; k < z.size(); ++k)
      if (z(k) <= lb(k) || z(k) >= ub(k)) J.col(k).setZero();
    MatrixXd A = J * J.transpose();
    A.diagonal().array() += 1e-12 * (1.0 + A.diagonal().maxCoeff());
    const VectorXd step = -J.transpose() * A.ldlt().solve(r);
    bool improved = false;
    for (double alpha = 1.0; alpha > 1e-3 && !improved && !stop(); alpha *= 0.5) {
      const VectorXd z_new = (z + alpha * step).cwiseMax(lb).cwiseMin(ub);
      program.equalities(z_new, ce_new, nullptr);
      program.inequalities(z_new, ci_new, nullptr);
      ++evaluations;
      const double v_new = largestViolation(ce_new, ci_new);
      if (v_new < v) {
        z = z_new;
        v = v_new;
        improved = true;
      }
    }
    if (!improved || stop()) break;
    program.equalities(z, ce, &Je);
    program.inequalities(z, ci, &Ji);
    ++evaluations;
  }
}

/// Largest violation of a program's constraints at z (bounds aside).
double constraintViolation(SmoothProgram& program, const VectorXd& z) {
  VectorXd ce, ci;
  program.equalities(z, ce, nullptr);
  program.inequalities(z, ci, nullptr);
  return largestViolation(ce, ci);
}

/// A number in [lo, hi] biased towards the middle (triangular), as the paper's guesses are.
double middleBiased(std::mt19937_64& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  return lo + (hi - lo) * 0.5 * (u(rng) + u(rng));
}

Matrix3d randomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  q.normalize();
  return q.toRotationMatrix();
}

/// A random initial guess: touching configuration biased to mid-range, random palm
/// orientation, palm placed so that the fingertips surround the object centre, and each
/// contact at the region point nearest its fingertip.
VectorXd randomGuess(KinestaticProblem& p, std::mt19937_64& rng) {
  const GraspProblem& P = p.problem();
  const HandModel& hand = *P.hand;
  const VariableLayout& L = p.layout();
  const VectorXd& lb = p.lowerBounds();
  const VectorXd& ub = p.upperBounds();
  VectorXd y = 0.5 * (lb + ub);
  InitialGuess hook;
  // A hook's guess is used only when it is complete and finite; anything else falls back to
  // the generic guess rather than seeding the optimiser with NaN.
  auto usable = [&](const InitialGuess& g) {
    if (g.q_touching.size() != L.dofs || !g.q_touching.allFinite()) return false;
    if (!g.X_WP.matrix().allFinite()) return false;
    for (const Eigen::Vector2d& gamma : g.gamma)
      if (!gamma.allFinite()) return false;
    return true;
  };
  bool hooked = false;
  if (P.initial_guess) {
    // The hook is a plugin's code: what it throws is reported as the hook's, not the solver's.
    try {
      hooked = P.initial_guess(P, rng, hook) && usable(hook);
    } catch (const std::exception& e) {
      throw std::runtime_error(std::string("the hand's initial-guess hook failed: ") + e.what());
    } catch (...) {
      throw std::runtime_error(
          "the hand's initial-guess hook failed with a non-standard exception");
    }
  }
  for (int k = 0; k < L.dofs; ++k)
    y(L.q_touching + k) =
        hooked ? hook.q_touching(k) : middleBiased(rng, lb(L.q_touching + k), ub(L.q_touching + k));
  HandState st(hand);
  forwardKinematics(hand, y.segment(L.q_touching, L.dofs), st);
  Vector3d centroid = Vector3d::Zero();
  for (const ContactSpec& c : P.contacts)
    centroid += st.X_PL[contactLink(hand, c)] * contactGeometry(hand, c).p_T;
  centroid /= std::max<std::size_t>(P.contacts.size(), 1);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  if (hand.planar) {
    X.linear() = Eigen::AngleAxisd(std::numbers::pi * u(rng), Vector3d::UnitZ()).toRotationMatrix();
  } else {
    X.linear() = randomRotation(rng);
  }
  const double jitter = 0.2 * P.object->boundingRadius();
  Vector3d noise(u(rng), u(rng), hand.planar ? 0.0 : u(rng));
  X.translation() = -(X.linear() * centroid) + jitter * noise;
  if (hooked) X = hook.X_WP;
  // A palm site touches the object flat: the palm goes where that contact is (its point on a
  // random point of its region, its normal against the surface's, turned at random about
  // it), and the fingers reach from there. Drawn only for such problems, so that the others
  // keep their guesses.
  int palm_contact = -1;
  Eigen::Vector2d palm_gamma = Eigen::Vector2d::Zero();
  for (std::size_t c = 0; c < P.contacts.size() && !hooked && palm_contact < 0; ++c)
    if (isRigidContact(hand, P.contacts[c])) palm_contact = static_cast<int>(c);
  if (palm_contact >= 0) {
    const ContactSpec& cs = P.contacts[static_cast<std::size_t>(palm_contact)];
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (int i = 0; i < L.gamma_size[static_cast<std::size_t>(palm_contact)]; ++i)
      palm_gamma(i) = cs.region.lower(i) + (cs.region.upper(i) - cs.region.lower(i)) * u01(rng);
    const SurfacePoint sp = P.object->evaluate(cs.patch, palm_gamma);
    const Eigen::Isometry3d& X_PL = st.X_PL[contactLink(hand, cs)];
    const FingertipContact& at = contactGeometry(hand, cs);
    Matrix3d R =
        Eigen::Quaterniond::FromTwoVectors(X_PL.linear() * at.n_T, -sp.n).toRotationMatrix();
    if (!hand.planar) R = Eigen::AngleAxisd(2.0 * std::numbers::pi * u01(rng), sp.n) * R;
    X.linear() = R;
    X.translation() = sp.p - R * (X_PL * at.p_T);
  }
  if (!hand.planar) p.setPalmBaseRotation(X.linear());
  p.setPalmPose(X, y);
  // Contact parameters: nearest of a few samples of the region.
  for (std::size_t c = 0; c < P.contacts.size(); ++c) {
    const Vector3d tip =
        X * (st.X_PL[contactLink(hand, P.contacts[c])] * contactGeometry(hand, P.contacts[c]).p_T);
    const ParameterBox& box = P.contacts[c].region;
    const int a = L.gamma_size[c];
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector2d best_g = 0.5 * (box.lower + box.upper);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (int s = 0; s < 48; ++s) {
      Eigen::Vector2d g = Eigen::Vector2d::Zero();
      for (int i = 0; i < a; ++i) g(i) = box.lower(i) + (box.upper(i) - box.lower(i)) * u01(rng);
      const double d = (P.object->evaluate(P.contacts[c].patch, g).p - tip).squaredNorm();
      if (d < best) {
        best = d;
        best_g = g;
      }
    }
    if (hooked && c < hook.gamma.size()) best_g = hook.gamma[c];
    if (static_cast<int>(c) == palm_contact) best_g = palm_gamma;
    for (int i = 0; i < a; ++i) y(L.gamma_offset[c] + i) = best_g(i);
  }
  // Pad parameters last, and only for pads of some extent, so that a problem without pads
  // draws exactly the same guesses.
  for (std::size_t c = 0; c < P.contacts.size(); ++c)
    for (int b = 0; b < L.beta_size[c]; ++b) {
      const int k = L.beta_offset[c] + b;
      if (ub(k) > lb(k)) y(k) = middleBiased(rng, lb(k), ub(k));
    }
  y.segment(L.q_grasping, L.dofs) = y.segment(L.q_touching, L.dofs);
  p.setReferenceConfiguration(y.segment(L.q_touching, L.dofs), y);
  // A hook may place joints or surface parameters outside their bounds, which the optimiser
  // refuses as a starting point: start from the nearest point inside them.
  if (hooked) return y.cwiseMax(lb).cwiseMin(ub);
  return y;
}

/// Stage 2 of the initialisation: contact forces at the stage-1 geometry, treating the hand
/// as rigid (q_g = q_t). Unknowns: per contact the force in its contact frame (normal, then
/// tangents; normal only for PC). Object balance (9), friction cones (10) and torque limits
/// (15), (16) with tau = J(q_t)^T f; objective tau^T K_q^-1 tau / 2, the energy (19) the
/// full problem will minimise. Everything is linear in f but the cones and (16).
class StaticsStage final : public SmoothProgram {
 public:
  StaticsStage(KinestaticProblem& p, const VectorXd& y) : p_(p) {
    const GraspProblem& P = p.problem();
    const HandModel& hand = *P.hand;
    const VariableLayout& L = p.layout();
    planar_ = hand.planar;
    m_ = L.dofs;
    nc_ = static_cast<int>(P.contacts.size());
    HandState st(hand);
    forwardKinematics(hand, y.segment(L.q_touching, m_), st);
    const Eigen::Isometry3d X = p.palmPose(y);
    for (int k = 0; k < m_; ++k) active_.push_back(false);
    int off = 0;
    for (int c = 0; c < nc_; ++c) {
      const ContactSpec& cs = P.contacts[c];
      const int link = contactLink(hand, cs);
      Contact ct;
      ct.offset = off;
      ct.h = cs.model == ContactModel::kPC ? 1 : (planar_ ? 2 : 3);
      ct.mu = cs.friction;
      ct.model = cs.model;
      Eigen::Vector2d g = Eigen::Vector2d::Zero();
      for (int a = 0; a < L.gamma_size[c]; ++a) g(a) = y(L.gamma_offset[c] + a);
      const Vector3d n_in = -P.object->evaluate(cs.patch, g).n;
      Vector3d t1 =
          planar_ ? Vector3d(Vector3d::UnitZ().cross(n_in)) : Vector3d(n_in.unitOrthogonal());
      ct.B.resize(3, ct.h);
      ct.B.col(0) = n_in;
      if (ct.h > 1) ct.B.col(1) = t1.normalized();
      if (ct.h > 2) ct.B.col(2) = n_in.cross(t1).normalized();
      const Vector3d p_T = p.contactPointInTip(y, c);
      ct.x = X * (st.X_PL[link] * p_T);
      MatrixXd J(3, m_);
      pointJacobian(hand, st, link, p_T, J);
      ct.J = X.linear() * J;
      for (int k = 0; k < m_; ++k)
        if (ct.J.col(k).squaredNorm() > 0) active_[k] = true;
      contacts_.push_back(ct);
      off += ct.h;
    }
    n_ = off;
    A_.setZero(m_, n_);  // tau = A lambda
    W_.setZero(6, n_);   // wrench = W lambda
    for (const Contact& ct : contacts_) {
      A_.middleCols(ct.offset, ct.h) = ct.J.transpose() * ct.B;
      W_.block(0, ct.offset, 3, ct.h) = ct.B;
      for (int j = 0; j < ct.h; ++j)
        W_.block<3, 1>(3, ct.offset + j) = ct.x.cross(Vector3d(ct.B.col(j)));
    }
    const ProblemScales& S = p.scales();
    lb_.setConstant(n_, -1e3 * S.force);
    ub_.setConstant(n_, 1e3 * S.force);
    for (const Contact& ct : contacts_) lb_(ct.offset) = 0;
    for (int k = 0; k < m_; ++k)
      if (active_[k]) torque_rows_.push_back(k);
  }

  /// Forces from a normal-force guess (magnitudes lambda per contact), scaled so that the
  /// joint torques fall between their limits.
  VectorXd initial(const VectorXd& magnitudes) const {
    VectorXd z = VectorXd::Zero(n_);
    for (int c = 0; c < nc_; ++c) z(contacts_[c].offset) = magnitudes(c);
    const VectorXd tau = A_ * z;
    const GraspProblem& P = p_.problem();
    double s_min = 0, s_max = std::numeric_limits<double>::infinity();
    const double tmax_abs = tau.cwiseAbs().maxCoeff();
    for (int k : torque_rows_) {
      const double a = std::abs(tau(k));
      if (a < 1e-3 * tmax_abs) continue;
      s_min = std::max(s_min, P.torque_min(k) / a);
      s_max = std::min(s_max, P.torque_max(k) / a);
    }
    double s = s_min > 0 ? 1.5 * s_min : 0.3 * s_max;
    if (std::isfinite(s_max)) s = std::min(s, 0.8 * s_max);
    if (!std::isfinite(s) || s <= 0) s = 1.0;
    return s * z;
  }

  /// World force of every contact.
  std::vector<Vector3d> forces(const VectorXd& z) const {
    std::vector<Vector3d> f;
    for (const Contact& ct : contacts_) f.push_back(ct.B * z.segment(ct.offset, ct.h));
    return f;
  }

  int variableCount() const override { return n_; }
  int equalityCount() const override { return planar_ ? 3 : 6; }
  int inequalityCount() const override {
    int rows = 0;
    for (const Contact& ct : contacts_) rows += ct.h > 1 ? 1 : 0;
    for (int k : torque_rows_) rows += p_.problem().torque_min(k) > 0 ? 3 : 2;
    return rows;
  }
  const VectorXd& lowerBounds() const override { return lb_; }
  const VectorXd& upperBounds() const override { return ub_; }

  double objective(const VectorXd& z, VectorXd* grad) override {
    const VectorXd& kq = p_.problem().joint_stiffness;
    const VectorXd tau = A_ * z;
    double e = 0;
    VectorXd g = VectorXd::Zero(m_);
    for (int k : torque_rows_) {
      e += 0.5 * tau(k) * tau(k) / kq(k);
      g(k) = tau(k) / kq(k);
    }
    const double scale = p_.scales().energy;
    if (grad) *grad = A_.transpose() * g / scale;
    return e / scale;
  }

  void equalities(const VectorXd& z, VectorXd& c, MatrixXd* jac) override {
    const ProblemScales& S = p_.scales();
    const Eigen::Matrix<double, 6, 1> w = W_ * z + p_.problem().external_wrench;
    std::vector<int> rows =
        planar_ ? std::vector<int>{0, 1, 5} : std::vector<int>{0, 1, 2, 3, 4, 5};
    c.resize(rows.size());
    if (jac) jac->resize(rows.size(), n_);
    for (std::size_t r = 0; r < rows.size(); ++r) {
      const double scale = rows[r] < 3 ? S.force : S.force * S.length;
      c(r) = w(rows[r]) / scale;
      if (jac) jac->row(r) = W_.row(rows[r]) / scale;
    }
  }

  void inequalities(const VectorXd& z, VectorXd& c, MatrixXd* jac) override {
    const GraspProblem& P = p_.problem();
    const ProblemScales& S = p_.scales();
    c.resize(inequalityCount());
    if (jac) jac->setZero(inequalityCount(), n_);
    int r = 0;
    for (std::size_t ci = 0; ci < contacts_.size(); ++ci) {
      const Contact& ct = contacts_[ci];
      if (ct.h == 1) continue;
      const auto ft = z.segment(ct.offset + 1, ct.h - 1);
      const double eps = 1e-6 * S.force;
      const double norm = std::sqrt(ft.squaredNorm() + eps * eps);
      // SF: the torsional part is left to the full problem; the force cone is the same.
      c(r) = (norm - ct.mu * z(ct.offset)) / S.force;
      if (jac) {
        (*jac)(r, ct.offset) = -ct.mu / S.force;
        jac->row(r).segment(ct.offset + 1, ct.h - 1) = ft.transpose() / norm / S.force;
      }
      ++r;
    }
    const VectorXd tau = A_ * z;
    for (int k : torque_rows_) {
      c(r) = (tau(k) - P.torque_max(k)) / S.torque;
      if (jac) jac->row(r) = A_.row(k) / S.torque;
      ++r;
      c(r) = (-tau(k) - P.torque_max(k)) / S.torque;
      if (jac) jac->row(r) = -A_.row(k) / S.torque;
      ++r;
      const double tmin = P.torque_min(k);
      if (tmin > 0) {
        c(r) = (tmin * tmin - tau(k) * tau(k)) / (2 * tmin) / S.torque;
        if (jac) jac->row(r) = -tau(k) / tmin / S.torque * A_.row(k);
        ++r;
      }
    }
  }

 private:
  struct Contact {
    int offset = 0;
    int h = 1;
    double mu = 0.5;
    ContactModel model = ContactModel::kPCWF;
    MatrixXd B;  ///< 3 x h: inward normal, tangents
    Vector3d x;
    MatrixXd J;  ///< 3 x m, world
  };
  KinestaticProblem& p_;
  bool planar_ = false;
  int m_ = 0, nc_ = 0, n_ = 0;
  std::vector<Contact> contacts_;
  std::vector<bool> active_;
  std::vector<int> torque_rows_;
  MatrixXd A_, W_;
  VectorXd lb_, ub_;
};

/// Stage 3 guess: grasping and reference configurations from the stage-2 forces. Each
/// fingertip moves in by K_c^-1 f (q_g from the Jacobian's damped pseudo-inverse), and the
/// reference configuration supplies the torques J^T f through the joint springs.
void configurationsFromForces(KinestaticProblem& p, const std::vector<Vector3d>& forces,
                              VectorXd& y) {
  const GraspProblem& P = p.problem();
  const HandModel& hand = *P.hand;
  const VariableLayout& L = p.layout();
  const int m = L.dofs;
  const VectorXd qt = y.segment(L.q_touching, m);
  HandState st(hand);
  forwardKinematics(hand, qt, st);
  const Eigen::Isometry3d X = p.palmPose(y);
  VectorXd qg = qt;
  VectorXd tau = VectorXd::Zero(m);
  MatrixXd J(3, m);
  for (std::size_t c = 0; c < P.contacts.size(); ++c) {
    const ContactSpec& cs = P.contacts[c];
    Eigen::Vector2d g = Eigen::Vector2d::Zero();
    for (int a = 0; a < L.gamma_size[c]; ++a) g(a) = y(L.gamma_offset[c] + a);
    const Vector3d n = -P.object->evaluate(cs.patch, g).n;  // inward
    if (L.force_size[c] > 0) {
      // A palm site: its force is an unknown of its own, in force-scale units (a frictionless
      // one's, the magnitude along the inward normal).
      if (cs.model == ContactModel::kPC)
        y(L.force_offset[c]) = n.dot(forces[c]) / p.scales().force;
      else
        for (int k = 0; k < L.force_size[c]; ++k)
          y(L.force_offset[c] + k) = forces[c](k) / p.scales().force;
      continue;
    }
    pointJacobian(hand, st, contactLink(hand, cs), p.contactPointInTip(y, static_cast<int>(c)), J);
    J = X.linear() * J;
    const double kn = cs.stiffness(0);
    const double kt = cs.model == ContactModel::kPC ? 0.0 : cs.stiffness(1);
    // K_c^-1 f: normal part over k_n, tangential part over k_t.
    const Vector3d fn = n.dot(forces[c]) * n;
    const Vector3d dx = fn / kn + (kt > 0 ? Vector3d((forces[c] - fn) / kt) : Vector3d::Zero());
    const double damping = 1e-6 * (1.0 + J.squaredNorm());
    const Matrix3d A = J * J.transpose() + damping * Matrix3d::Identity();
    qg += J.transpose() * A.ldlt().solve(dx);
    tau += J.transpose() * forces[c];
  }
  qg = qg.cwiseMax(p.lowerBounds().segment(L.q_grasping, m))
           .cwiseMin(p.upperBounds().segment(L.q_grasping, m));
  y.segment(L.q_grasping, m) = qg;
  p.setReferenceConfiguration(qg + tau.cwiseQuotient(P.joint_stiffness), y);
}

}  // namespace

namespace {

/// Stages 1 and 2 from the guess in y; on return y holds the stage-3 guess. True when both
/// stages met their constraints.
bool stagedGuess(KinestaticProblem& formulation, GraspOptimizer& optimizer,
                 const OptimizeOptions& opt, int index, int attempt, VectorXd& y,
                 StartOutcome& out) {
  const GraspProblem& P = formulation.problem();
  const double tol = 1e-6;
  KinematicStage stage(formulation, y);
  VectorXd z = stage.toZ(y);
  const int e0 = out.evaluations;
  leastSquaresProjection(stage, z, 60, opt.cancel, out.evaluations);
  const int e_lm = out.evaluations - e0;
  if (opt.cancel && opt.cancel->load()) {
    out.cancelled = true;
    return false;
  }
  OptimizeOptions o1 = opt;
  o1.constraint_tolerance = 1e-9;
  // The stage's objective is a sum of squares that reaches zero for a balanced geometry.
  o1.stop_value = 1e-14;
  const OptimizeResult r1 = optimizer.minimize(stage, z, o1);
  out.evaluations += r1.evaluations;
  out.cancelled = r1.cancelled;
  const double v1 = constraintViolation(stage, r1.y);
  y = stage.toY(r1.y);
  if (!P.hand->planar) {
    // Re-centre the rotation parameters on the stage's palm orientation.
    const Eigen::Isometry3d X = formulation.palmPose(y);
    formulation.setPalmBaseRotation(X.linear());
    formulation.setPalmPose(X, y);
  }
  StaticsStage statics(formulation, y);
  const OptimizeResult r2 = optimizer.minimize(statics, statics.initial(stage.lambdas(r1.y)), opt);
  out.evaluations += r2.evaluations;
  const double v2 = constraintViolation(statics, r2.y);
  configurationsFromForces(formulation, statics.forces(r2.y), y);
  if (std::getenv("PREHENSILE_DEBUG_STAGES"))
    std::fprintf(stderr,
                 "start %d attempt %d: kinematic %.2e (obj %.3g), statics %.2e; evaluations: "
                 "least squares %d, kinematic %d, statics %d\n",
                 index, attempt, v1, r1.objective, v2, e_lm, r1.evaluations, r2.evaluations);
  return v1 < tol && v2 < tol;
}

}  // namespace

StartOutcome runStart(KinestaticProblem& formulation, int index, const std::atomic<bool>* cancel) {
  const auto t0 = std::chrono::steady_clock::now();
  const GraspProblem& P = formulation.problem();
  const SolverSettings& S = P.solver;
  std::mt19937_64 rng(startSeed(S.seed, index));
  auto optimizer = makeNloptOptimizer(S.method);
  OptimizeOptions opt;
  opt.max_evaluations = iterationBudget(S, formulation.variableCount());
  opt.max_seconds = S.max_seconds_per_start;
  opt.constraint_tolerance = 0.1 * S.feasibility_tolerance;
  opt.cancel = cancel;
  StartOutcome out;
  FullProgram full(formulation);
  bool have = false;
  double best_violation = std::numeric_limits<double>::infinity();
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  const auto deadline = t0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>(S.max_seconds_per_start));
  // A start is a sequence of attempts from fresh guesses (staged initialisation only): cheap
  // stages that fail, or a full solve that does not land, move on to the next guess.
  const int attempts = S.staged_initialisation ? attemptBudget(P) : 1;
  bool out_of_time = false;  // attempts were left when the start's time ran out
  for (int attempt = 0; attempt < attempts && !out.cancelled; ++attempt) {
    if (attempt > 0 && elapsed() > S.max_seconds_per_start) {
      out_of_time = true;
      break;
    }
    // The time budget is the start's, not each stage's: every optimiser run gets what is left.
    auto remaining = [&] { return std::max(1e-3, S.max_seconds_per_start - elapsed()); };
    opt.max_seconds = remaining();
    VectorXd y = randomGuess(formulation, rng);
    if (S.staged_initialisation) {
      const bool staged = stagedGuess(formulation, *optimizer, opt, index, attempt, y, out);
      if (out.cancelled) break;
      if (!staged && attempt + 1 < attempts) continue;
    }
    if (formulation.layout().synergies > 0) {
      // The stages' guess knows nothing of the synergies: its reference, projected onto them,
      // leaves (13) far off, where SLSQP stalls within a few steps. Gauss-Newton on the
      // constraints first brings the hand's configurations to the synergy reference.
      projectOntoConstraints(full, y, 30, 0.1 * S.feasibility_tolerance, deadline, cancel,
                             out.evaluations);
    }
    opt.max_seconds = remaining();
    OptimizeResult r = optimizer->minimize(full, y, opt);
    out.evaluations += r.evaluations;
    out.cancelled = r.cancelled;
    y = r.y;
    double v = formulation.maxScaledViolation(y);
    StopReason stop = r.stop;
    // SLSQP, busy with the energy, often ends a hair off the constraints (on hands of many
    // joints it can circle there until its budget runs out): Gauss-Newton lands it in a few
    // steps. If that fails, one more SLSQP run from there, and the projection again.
    auto project = [&] {
      if (out.cancelled || v <= S.feasibility_tolerance || v >= 1e-1) return;
      VectorXd z = y;
      projectOntoConstraints(full, z, 20, 0.1 * S.feasibility_tolerance, deadline, cancel,
                             out.evaluations);
      out.cancelled = cancel && cancel->load();
      // The problem's own measure decides: it counts bounds, and a NaN as infinite.
      const double v_projected = formulation.maxScaledViolation(z);
      if (v_projected < v) {
        y = z;
        v = v_projected;
      }
      // A point the projection lands is the optimiser's answer whatever stopped SLSQP; one it
      // cannot land keeps SLSQP's reason, unless the start's time ran out meanwhile.
      if (v <= S.feasibility_tolerance)
        stop = StopReason::kConverged;
      else if (std::chrono::steady_clock::now() >= deadline)
        stop = StopReason::kTimeLimit;
    };
    project();
    if (!out.cancelled && v > S.feasibility_tolerance && v < 1e-2) {
      OptimizeOptions o2 = opt;
      o2.max_evaluations = std::max(50, opt.max_evaluations / 2);
      o2.max_seconds = remaining();
      r = optimizer->minimize(full, y, o2);
      out.evaluations += r.evaluations;
      out.cancelled = r.cancelled;
      const double v2 = formulation.maxScaledViolation(r.y);
      if (v2 < v) {
        y = r.y;
        v = v2;
        stop = r.stop;
      }
      project();
    }
    if (std::getenv("PREHENSILE_DEBUG_STAGES")) {
      const GraspSolution d = formulation.decode(y);
      std::fprintf(stderr, "start %d attempt %d: full %.2e (%s), energy %.4g, %d evaluations, %s\n",
                   index, attempt, v,
                   d.violations.empty() ? "-" : d.violations.front().group.c_str(), d.energy,
                   r.evaluations, r.status.c_str());
    }
    if (!have || v < best_violation) {
      // Decode now: the palm's base rotation belongs to this attempt.
      out.solution = formulation.decode(y);
      out.solution.stop_reason = stop;
      best_violation = v;
      have = true;
    }
    if (out.solution.feasible) break;
  }
  if (!have) out.solution = formulation.decode(randomGuess(formulation, rng));
  if (out.cancelled)
    out.solution.stop_reason = StopReason::kCancelled;
  else if (!out.solution.feasible && (out_of_time || !have))
    out.solution.stop_reason = StopReason::kTimeLimit;
  out.solution.iterations = out.evaluations;
  out.solution.start_index = index;
  out.time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out.solution.solve_time_ms = out.time_ms;
  return out;
}

double clearanceTolerance(const HandModel& hand) {
  HandState st(hand);
  forwardKinematics(hand, Eigen::VectorXd::Zero(hand.dofCount()), st);
  double reach = 0.0;
  for (const Finger& f : hand.fingers)
    reach = std::max(reach, (st.X_PL[f.tip_link] * f.contact.p_T).norm());
  for (std::size_t l = 0; l < hand.links.size(); ++l)
    for (const LinkShape& s : hand.links[l].collisions)
      reach = std::max(reach, (st.X_PL[l] * s.X_LS.translation()).norm());  // palm frame
  return 1e-3 * reach;
}

namespace {

// The solution's clearances at the touching and grasping hands, each fingertip excluded around
// its actual contact point (the pad point for pads). A feasible solution that the exact check
// finds deeper than the tolerance inside the object or itself becomes infeasible; returns
// true then.
bool fillClearance(const GraspProblem& problem, const ClearanceChecker& checker, HandState& state,
                   GraspSolution& s) {
  ClearanceRequest request;
  for (const Finger& f : problem.hand->fingers) request.p_T_contacts.push_back(f.contact.p_T);
  // Only the fingers in contact have a tip region left out; a free finger counts whole.
  request.in_contact.assign(problem.hand->fingers.size(), false);
  // A site's link (an inner phalanx, the palm) touches with its side, tangent to the object:
  // at touching it counts whole, and the exact distance must read about zero; at grasping a
  // phalanx's contact spring pushes it in, as a fingertip's.
  std::vector<int> site_links;
  for (const SolvedContact& c : s.contacts) {
    if (c.site >= 0) {
      if (problem.hand->movesOnPalm(c.link)) site_links.push_back(c.link);
      continue;
    }
    // A pad of some extent touches tangentially: only a thin cap at the contact point is left
    // out, so that a concave object cannot meet the rest of the pad unseen.
    request.p_T_contacts[c.finger] = c.p_T;
    if (c.beta_size > 0) {
      request.pad_normals.resize(problem.hand->fingers.size(), Eigen::Vector3d::Zero());
      request.pad_normals[static_cast<std::size_t>(c.finger)] = c.n_T;
    }
    request.in_contact[static_cast<std::size_t>(c.finger)] = true;
  }
  const double tol = clearanceTolerance(*problem.hand);
  request.pad_cut = tol;
  forwardKinematics(*problem.hand, s.q_touching, state);
  const ClearanceResult touching = checker.compute(state, s.X_WP, request);
  forwardKinematics(*problem.hand, s.q_grasping, state);
  // At grasping the contact springs push the tip links in (kinestatic-model.md, (3)): only the
  // other links count.
  request.tip_exclusion_radius = 1e30;
  request.site_links = std::move(site_links);
  const ClearanceResult grasping = checker.compute(state, s.X_WP, request);
  s.clearance = touching.min_distance;
  s.clearance_grasping = grasping.min_distance;
  s.clearance_finger_finger = std::min(touching.min_finger_finger, grasping.min_finger_finger);
  s.clearance_finger_palm = std::min(touching.min_finger_palm, grasping.min_finger_palm);
  if (!s.feasible) return false;
  auto reject = [&](const ClearanceResult* r, double value, const char* group, const char* what) {
    if (!(value < -tol)) return;
    ConstraintViolation v;
    v.group = group;
    v.value = -value;
    std::string link;
    if (r && r->closest_link >= 0) link = problem.hand->links[r->closest_link].name + " ";
    v.detail = std::string("exact post-check: ") + link + what + " by " + std::to_string(-value) +
               " " + problem.hand->length_unit + " (tolerance " + std::to_string(tol) + ")";
    s.violations.push_back(v);
    s.max_violation = std::max(s.max_violation, -value);
    s.feasible = false;
  };
  const std::string object_group = toString(ConstraintGroup::kPenetration);
  const std::string self_group = toString(ConstraintGroup::kSelfCollision);
  reject(&touching, s.clearance, object_group.c_str(), "inside the object at touching");
  reject(&grasping, s.clearance_grasping, object_group.c_str(), "inside the object at grasping");
  reject(nullptr, s.clearance_finger_finger, self_group.c_str(), "fingers overlap");
  reject(nullptr, s.clearance_finger_palm, self_group.c_str(), "a finger overlaps the palm");
  return !s.feasible;
}

}  // namespace

SynthesisResult synthesizeGrasps(const GraspProblem& problem, const SynthesisOptions& options) {
  validate(problem);
  const auto t0 = std::chrono::steady_clock::now();
  auto shared = std::make_shared<const GraspProblem>(problem);
  const int starts = std::max(problem.solver.starts, 0);
  int threads = problem.solver.threads;
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min(threads, std::max(starts, 1)));

  std::vector<StartOutcome> outcomes(starts);
  std::vector<bool> done(starts, false);
  std::atomic<int> next{0};
  std::mutex mutex;
  int finished = 0, feasible = 0, rejected_for_clearance = 0;
  GraspSolution best;
  bool has_best = false;
  std::exception_ptr error;
  std::atomic<bool> failed{false};  // once a start throws, the other workers stop too

  // The formulation is set up once (collision geometry, distance grids); each thread adds its
  // own workspace.
  const KinestaticProblem prototype(shared);
  auto worker = [&]() {
    try {
      KinestaticProblem formulation = prototype.forAnotherThread();
      // Clearance is measured as each feasible start ends, in parallel and while the search
      // runs, so that a Cancel returns at once and a best-so-far grasp carries it.
      std::optional<ClearanceChecker> checker;
      std::optional<HandState> state;
      for (;;) {
        if (options.cancel && options.cancel->load()) return;
        if (failed.load()) return;
        const int i = next.fetch_add(1);
        if (i >= starts) return;
        StartOutcome o = runStart(formulation, i, options.cancel);
        bool rejected = false;
        if (options.compute_clearance && !o.cancelled && o.solution.feasible) {
          if (!checker) {
            checker.emplace(*problem.hand, *problem.object);
            state.emplace(*problem.hand);
          }
          rejected = fillClearance(problem, *checker, *state, o.solution);
        }
        std::lock_guard<std::mutex> lock(mutex);
        if (o.cancelled) return;  // an interrupted start says nothing
        if (rejected) ++rejected_for_clearance;
        outcomes[i] = std::move(o);
        done[i] = true;
        ++finished;
        const GraspSolution& s = outcomes[i].solution;
        if (s.feasible) {
          ++feasible;
          if (!has_best || s.energy < best.energy) {
            best = s;
            has_best = true;
          }
        }
        if (options.progress) {
          SynthesisProgress pr;
          pr.starts_done = finished;
          pr.starts_total = starts;
          pr.feasible = feasible;
          pr.best_energy = has_best ? best.energy : std::numeric_limits<double>::quiet_NaN();
          pr.latest_best = has_best ? &best : nullptr;
          options.progress(pr);
        }
      }
    } catch (...) {
      failed = true;
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);

  SynthesisResult result;
  result.stats.starts = finished;
  result.stats.feasible = feasible;
  result.stats.rejected_for_clearance = rejected_for_clearance;
  for (int i = 0; i < starts; ++i) {
    const GraspSolution& s = outcomes[i].solution;
    if (done[i] && !s.feasible && stoppedByBudget(s.stop_reason)) ++result.stats.stopped_by_budget;
  }
  result.stats.threads = threads;
  result.stats.seed = problem.solver.seed;
  result.stats.cancelled = options.cancel && options.cancel->load();

  std::vector<GraspSolution> feasible_solutions;
  const GraspSolution* best_infeasible = nullptr;
  double best_violation = std::numeric_limits<double>::infinity();
  for (int i = 0; i < starts; ++i) {
    if (!done[i]) continue;
    GraspSolution& s = outcomes[i].solution;
    if (s.feasible) {
      feasible_solutions.push_back(s);
    } else {
      const double v = s.max_violation;
      if (v < best_violation) {
        best_violation = v;
        best_infeasible = &s;
      }
    }
  }
  std::stable_sort(
      feasible_solutions.begin(), feasible_solutions.end(),
      [](const GraspSolution& a, const GraspSolution& b) { return a.energy < b.energy; });
  // De-duplication by where the hand is (grasp_equivalence.hpp); the lowest-energy grasp of
  // each class is kept, and one that equals an earlier kept grasp turned by a symmetry of the
  // object and load is kept too, marked as its copy.
  std::vector<HandPlacement> kept;
  for (GraspSolution& s : feasible_solutions) {
    const HandPlacement placement = handPlacement(problem, s);
    bool duplicate = false;
    for (const HandPlacement& k : kept)
      if (sameGrasp(problem, placement, k)) {
        duplicate = true;
        break;
      }
    if (duplicate) continue;
    for (std::size_t k = 0; k < kept.size() && s.symmetric_copy_of < 0; ++k)
      if (result.solutions[k].symmetric_copy_of < 0 && symmetricCopy(problem, kept[k], placement))
        s.symmetric_copy_of = static_cast<int>(k);
    if (s.symmetric_copy_of >= 0) ++result.stats.symmetric_copies;
    kept.push_back(placement);
    result.solutions.push_back(std::move(s));
  }
  result.stats.distinct = static_cast<int>(result.solutions.size());
  if (static_cast<int>(result.solutions.size()) > problem.solver.max_solutions)
    result.solutions.resize(std::max(problem.solver.max_solutions, 0));
  if (result.solutions.empty() && best_infeasible) {
    result.has_best_infeasible = true;
    result.best_infeasible = *best_infeasible;
  }

  if (result.solutions.empty() && !result.stats.cancelled && options.diagnose_infeasible &&
      starts > 0) {
    SynthesisOptions bounded = options;
    if (bounded.diagnosis_max_seconds < 0)
      bounded.diagnosis_max_seconds = std::max(
          1.0, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    result.diagnosis = diagnoseInfeasibility(problem, bounded);
  }

  // Feasible starts got theirs in the workers; the best attempt of an infeasible search is
  // reported with its clearance too.
  if (options.compute_clearance && result.has_best_infeasible) {
    const ClearanceChecker checker(*problem.hand, *problem.object);
    HandState state(*problem.hand);
    fillClearance(problem, checker, state, result.best_infeasible);
  }
  result.stats.wall_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace prehensile

namespace prehensile {

InfeasibilityDiagnosis diagnoseInfeasibility(const GraspProblem& problem,
                                             const SynthesisOptions& options) {
  InfeasibilityDiagnosis d;
  d.ran = true;
  SynthesisOptions quiet;
  quiet.cancel = options.cancel;
  // The relaxed re-solves keep the clearance gate: a relaxation "works" only with a grasp that
  // is really one (a candidate the gate rejects is not feasible).
  quiet.compute_clearance = true;
  quiet.diagnose_infeasible = false;
  GraspProblem base = problem;
  base.solver.starts = std::min(std::max(problem.solver.starts, 1), 8);
  base.solver.max_solutions = 1;
  // The time bound: no re-solve starts after it, and none runs a start past it.
  const auto t0 = std::chrono::steady_clock::now();
  const double budget = options.diagnosis_max_seconds < 0 ? std::numeric_limits<double>::infinity()
                                                          : options.diagnosis_max_seconds;
  auto remaining = [&] {
    return budget - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  bool out_of_time = false;
  auto feasible = [&](const GraspProblem& p, GraspSolution* best) {
    GraspProblem bounded = p;
    if (std::isfinite(budget))
      bounded.solver.max_seconds_per_start =
          std::min(bounded.solver.max_seconds_per_start, std::max(remaining(), 1e-3));
    const SynthesisResult r = synthesizeGrasps(bounded, quiet);
    if (best && !r.solutions.empty()) *best = r.solutions.front();
    return !r.solutions.empty();
  };
  auto cancelled = [&] {
    if (options.cancel && options.cancel->load()) return true;
    if (remaining() <= 0) out_of_time = true;
    return out_of_time;
  };

  // Minimum torque (16): bisect the largest fraction of tau_min that can be met.
  if (problem.torque_min.size() && problem.torque_min.maxCoeff() > 0 && !cancelled()) {
    d.torque_min_tested = true;
    GraspProblem p = base;
    GraspSolution best;
    p.torque_min.setZero();
    if (feasible(p, &best)) {
      d.blocking.push_back("torque min (16)");
      double lo = 0, hi = 1;
      GraspSolution at_lo = best;
      for (int it = 0; it < 6 && !cancelled(); ++it) {
        const double mid = 0.5 * (lo + hi);
        p.torque_min = mid * problem.torque_min;
        if (feasible(p, &best)) {
          lo = mid;
          at_lo = best;
        } else {
          hi = mid;
        }
      }
      d.torque_min_fraction = lo;
      // The joint furthest below its minimum, among those the minimum binds (16): the
      // fingers in contact (a finger without one carries no torque).
      std::vector<bool> in_contact(static_cast<std::size_t>(problem.hand->dofCount()), false);
      const HandModel& hand = *problem.hand;
      for (const ContactSpec& c : problem.contacts)
        for (int l = contactLink(hand, c); l > 0;) {  // the joints between palm and contact
          const Joint& j = hand.joints[static_cast<std::size_t>(hand.links[l].parent_joint)];
          if (j.dof >= 0) in_contact[static_cast<std::size_t>(j.dof)] = true;
          l = j.parent_link;
        }
      double worst = std::numeric_limits<double>::infinity();
      for (Eigen::Index k = 0; k < at_lo.torques.size(); ++k) {
        const double tmin = problem.torque_min(k);
        if (!in_contact[static_cast<std::size_t>(k)] || !(tmin > 0)) continue;
        if (std::abs(at_lo.torques(k)) / tmin < worst) {
          worst = std::abs(at_lo.torques(k)) / tmin;
          d.smallest_torque = std::abs(at_lo.torques(k));
          d.smallest_torque_min = tmin;
        }
      }
      // The relaxed search's grasp may meet the whole minimum after all (the search's own
      // starts missed it): then the minimum does not block.
      if (worst >= 1.0 - 1e-9) {
        d.blocking.erase(d.blocking.begin());
        d.torque_min_fraction = 1.0;
        d.missed_feasible = true;
      }
    }
  }
  char buffer[256];
  // A grasp that meets the whole problem was found: nothing blocks, so no other relaxation
  // is tried (each would only "work" too, and name a group that does not block).
  if (d.missed_feasible) {
    d.summary =
        "a relaxed re-solve found a grasp that meets every constraint, torque minimum included: "
        "the search's starts missed feasible grasps; run more starts";
    return d;
  }
  // Friction (10), torque max (15), alignment (2): relaxed one at a time.
  if (!cancelled()) {
    GraspProblem p = base;
    for (ContactSpec& c : p.contacts) c.friction *= 4;
    if (feasible(p, nullptr)) d.blocking.push_back("friction cone (10)");
  }
  if (!cancelled()) {
    GraspProblem p = base;
    p.torque_max *= 10;
    if (feasible(p, nullptr)) d.blocking.push_back("torque max (15)");
  }
  bool any_aligned = false;
  for (const ContactSpec& c : problem.contacts) any_aligned |= c.align_normal;
  if (any_aligned && !cancelled()) {
    GraspProblem p = base;
    for (ContactSpec& c : p.contacts) c.align_normal = false;
    if (feasible(p, nullptr)) d.blocking.push_back("normal alignment (2)");
  }

  if (out_of_time && d.blocking.empty()) {
    std::snprintf(buffer, sizeof buffer,
                  "the diagnosis reached its time bound (%.3g s) before any relaxation made the "
                  "problem feasible; run it longer (diagnosis_max_seconds) or check "
                  "reachability of the regions and the joint limits",
                  budget);
    d.summary = buffer;
  } else if (d.blocking.empty()) {
    d.summary =
        "no single relaxation (torque min, 4x friction, 10x torque max, no alignment) made the "
        "problem feasible: check reachability of the regions and the joint limits";
  } else {
    d.summary = "feasible once relaxed: ";
    for (std::size_t i = 0; i < d.blocking.size(); ++i)
      d.summary += (i ? ", " : "") + d.blocking[i];
    if (d.torque_min_tested && !d.blocking.empty() && d.blocking.front() == "torque min (16)") {
      std::snprintf(buffer, sizeof buffer,
                    "; the largest minimum torque met is %.3g of torque_min (its weakest joint "
                    "then carries %.4g against a minimum of %.4g)",
                    d.torque_min_fraction, d.smallest_torque, d.smallest_torque_min);
      d.summary += buffer;
    }
    if (out_of_time) {
      std::snprintf(buffer, sizeof buffer,
                    "; the diagnosis reached its time bound (%.3g s) before trying every "
                    "relaxation",
                    budget);
      d.summary += buffer;
    }
  }
  return d;
}

}  // namespace prehensile
