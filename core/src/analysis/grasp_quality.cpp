#include "prehensile/core/analysis/grasp_quality.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include "analysis/contact_frames.hpp"

namespace prehensile {
namespace analysis {

std::vector<ContactFrame> contactFrames(const GraspProblem& problem,
                                        const GraspSolution& solution) {
  if (!problem.hand || !problem.object)
    throw std::invalid_argument("grasp analysis: the problem has no hand or object");
  if (solution.contacts.size() != problem.contacts.size()) {
    throw std::invalid_argument(
        "grasp analysis: the solution has " + std::to_string(solution.contacts.size()) +
        " contacts, the problem " + std::to_string(problem.contacts.size()));
  }
  const bool planar = problem.hand->planar;
  std::vector<ContactFrame> frames;
  for (std::size_t i = 0; i < problem.contacts.size(); ++i) {
    const ContactSpec& spec = problem.contacts[i];
    const SolvedContact& sc = solution.contacts[i];
    ContactFrame c;
    c.model = spec.model;
    c.point = sc.point_grasping;
    if (planar) c.point.z() = 0.0;
    Eigen::Vector3d n = sc.normal;
    if (planar) n.z() = 0.0;
    if (!(n.norm() > 0)) throw std::invalid_argument("grasp analysis: contact with zero normal");
    c.n_in = -n.normalized();
    if (planar) {
      c.t1 = Eigen::Vector3d::UnitZ().cross(c.n_in).normalized();
      c.t2 = Eigen::Vector3d::UnitZ();
      c.torsion_axis = Eigen::Vector3d::UnitZ();
    } else {
      const Eigen::Vector3d a =
          std::abs(c.n_in.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
      c.t1 = c.n_in.cross(a).normalized();
      c.t2 = c.n_in.cross(c.t1).normalized();
      // The solver's torsion axis is the outward normal (kinestatic_workspace.cpp).
      c.torsion_axis = -c.n_in;
    }
    c.mu = spec.friction;
    c.nu = spec.torsional_friction;
    c.kn = spec.stiffness.size() > 0 ? spec.stiffness(0) : 0.0;
    c.kt = spec.model != ContactModel::kPC && spec.stiffness.size() > 1 ? spec.stiffness(1) : 0.0;
    // Missing springs stay 0 (the wrench space needs none); graspStiffness rejects them.
    c.ktheta = spec.model == ContactModel::kSF && spec.stiffness.size() > 2
                   ? spec.stiffness(spec.stiffness.size() - 1)
                   : 0.0;
    c.force_dirs.push_back(c.n_in);
    if (spec.model != ContactModel::kPC) {
      c.force_dirs.push_back(c.t1);
      if (!planar) c.force_dirs.push_back(c.t2);
    }
    c.torsion = spec.model == ContactModel::kSF;
    frames.push_back(c);
  }
  return frames;
}

void worldJacobians(const HandModel& hand, HandState& state, const Eigen::Isometry3d& X_WP,
                    const Eigen::VectorXd& q, int link, const Eigen::Vector3d& p_T,
                    Eigen::Vector3d& x_W, Eigen::MatrixXd& Jp_W, Eigen::MatrixXd& Jw_W) {
  const int m = hand.dofCount();
  forwardKinematics(hand, q, state);
  x_W = X_WP * (state.X_PL[link] * p_T);
  Eigen::MatrixXd Jp(3, m), Jw(3, m);
  pointJacobian(hand, state, link, p_T, Jp);
  rotationalJacobian(hand, state, link, Jw);
  Jp_W = X_WP.linear() * Jp;
  Jw_W = X_WP.linear() * Jw;
}

}  // namespace analysis

using analysis::ContactFrame;

double torqueLength(const GraspProblem& problem, const QualityOptions& options) {
  if (options.torque_length > 0) return options.torque_length;
  if (!problem.object) throw std::invalid_argument("grasp analysis: the problem has no object");
  return problem.object->boundingRadius();
}

Eigen::MatrixXd graspMatrix(const GraspProblem& problem, const GraspSolution& solution,
                            double torque_length) {
  const std::vector<ContactFrame> frames = analysis::contactFrames(problem, solution);
  const bool planar = problem.hand->planar;
  int cols = 0;
  for (const ContactFrame& c : frames) cols += c.size();
  Eigen::MatrixXd G(analysis::wrenchDim(problem), cols);
  int k = 0;
  for (const ContactFrame& c : frames) {
    for (const Eigen::Vector3d& b : c.force_dirs)
      G.col(k++) = analysis::wrenchOf(planar, b, c.point.cross(b) / torque_length);
    if (c.torsion)
      G.col(k++) =
          analysis::wrenchOf(planar, Eigen::Vector3d::Zero(), c.torsion_axis / torque_length);
  }
  return G;
}

Eigen::MatrixXd primitiveWrenches(const GraspProblem& problem, const GraspSolution& solution,
                                  int cone_edges, double torque_length) {
  const std::vector<ContactFrame> frames = analysis::contactFrames(problem, solution);
  const bool planar = problem.hand->planar;
  std::vector<Eigen::VectorXd> w;
  const auto add = [&](const ContactFrame& c, const Eigen::Vector3d& f, double torsion) {
    w.push_back(analysis::wrenchOf(planar, f,
                                   (c.point.cross(f) + torsion * c.torsion_axis) / torque_length));
  };
  for (const ContactFrame& c : frames) {
    if (c.model == ContactModel::kPC) {
      add(c, c.n_in, 0.0);
      continue;
    }
    // Vertices of the cone section at unit normal force: inscribed polygon, so the
    // linearised cone never claims friction the exact cone lacks.
    const int edges = planar ? 2 : cone_edges;
    for (int j = 0; j < edges; ++j) {
      const double a = 2.0 * std::numbers::pi * j / edges;
      const Eigen::Vector3d t = planar ? Eigen::Vector3d((j == 0 ? 1.0 : -1.0) * c.t1)
                                       : Eigen::Vector3d(std::cos(a) * c.t1 + std::sin(a) * c.t2);
      add(c, c.n_in + c.mu * t, 0.0);
    }
    if (c.model == ContactModel::kSF) {
      // |f_t|/mu + |m_n|/nu <= f_n: at f_t = 0 the torsion reaches +-nu.
      add(c, c.n_in, c.nu);
      add(c, c.n_in, -c.nu);
    }
  }
  Eigen::MatrixXd P(analysis::wrenchDim(problem), static_cast<Eigen::Index>(w.size()));
  for (std::size_t i = 0; i < w.size(); ++i) P.col(static_cast<Eigen::Index>(i)) = w[i];
  return P;
}

Eigen::MatrixXd graspStiffness(const GraspProblem& problem, const GraspSolution& solution) {
  const std::vector<ContactFrame> frames = analysis::contactFrames(problem, solution);
  const HandModel& hand = *problem.hand;
  const bool planar = hand.planar;
  const int m = hand.dofCount();
  if (solution.q_grasping.size() != m || problem.joint_stiffness.size() != m)
    throw std::invalid_argument("grasp analysis: joint vectors do not match the hand's dofs");
  int nc = 0;
  for (const ContactFrame& c : frames) nc += c.size();
  // Physical units: force columns (b; x_g x b), torsion columns (0; axis).
  Eigen::MatrixXd G(analysis::wrenchDim(problem), nc), J(nc, m);
  Eigen::VectorXd kc(nc);
  HandState state(hand);
  int k = 0;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    const ContactFrame& c = frames[i];
    const SolvedContact& sc = solution.contacts[i];
    Eigen::Vector3d x;
    Eigen::MatrixXd Jp, Jw;
    analysis::worldJacobians(hand, state, solution.X_WP, solution.q_grasping, sc.link, sc.p_T, x,
                             Jp, Jw);
    for (std::size_t d = 0; d < c.force_dirs.size(); ++d) {
      const Eigen::Vector3d& b = c.force_dirs[d];
      G.col(k) = analysis::wrenchOf(planar, b, c.point.cross(b));
      J.row(k) = b.transpose() * Jp;
      kc(k) = d == 0 ? c.kn : c.kt;
      ++k;
    }
    if (c.torsion) {
      G.col(k) = analysis::wrenchOf(planar, Eigen::Vector3d::Zero(), c.torsion_axis);
      J.row(k) = c.torsion_axis.transpose() * Jw;
      kc(k) = c.ktheta;
      ++k;
    }
  }
  if ((kc.array() <= 0).any() || (problem.joint_stiffness.array() <= 0).any())
    throw std::invalid_argument("grasp analysis: stiffness must be positive");
  // Compliances add in series: the contact springs present (so Kc is never singular, PC has
  // just its normal one) and the joint springs seen through J.
  Eigen::MatrixXd C = J * problem.joint_stiffness.cwiseInverse().asDiagonal() * J.transpose();
  C.diagonal() += kc.cwiseInverse();
  const Eigen::MatrixXd K = G * C.ldlt().solve(G.transpose());
  return 0.5 * (K + K.transpose());
}

GraspQuality computeGraspQuality(const GraspProblem& problem, const GraspSolution& solution,
                                 const QualityOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.cone_edges < 3)
    throw std::invalid_argument("grasp analysis: cone_edges must be at least 3");
  GraspQuality q;
  q.wrench_dim = analysis::wrenchDim(problem);
  q.cone_edges = problem.hand->planar ? 2 : options.cone_edges;
  q.torque_length = torqueLength(problem, options);
  q.torque_length_source = options.torque_length > 0 ? "user" : "object bounding radius";
  const double L = q.torque_length;

  const WrenchSpace ws = wrenchSpace(primitiveWrenches(problem, solution, q.cone_edges, L));
  q.epsilon = ws.epsilon;
  q.volume = ws.volume;
  q.force_closure = ws.force_closure;

  const Eigen::MatrixXd G = graspMatrix(problem, solution, L);
  if (G.cols() >= G.rows()) {
    q.grasp_matrix_min_singular_value =
        Eigen::JacobiSVD<Eigen::MatrixXd>(G).singularValues().minCoeff();
  }

  q.stiffness = graspStiffness(problem, solution);
  Eigen::VectorXd s = Eigen::VectorXd::Ones(q.wrench_dim);
  s.tail(q.wrench_dim == 6 ? 3 : 1).setConstant(1.0 / L);
  const Eigen::MatrixXd scaled = s.asDiagonal() * q.stiffness * s.asDiagonal();
  q.stiffness_eigenvalues = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(scaled).eigenvalues();

  if (options.robustness)
    q.robustness = estimateRobustness(problem, solution, options.robustness_options, L);
  q.compute_time_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return q;
}

std::string_view toString(QualityMeasure measure) {
  switch (measure) {
    case QualityMeasure::kEnergy:
      return "energy";
    case QualityMeasure::kEpsilon:
      return "epsilon";
    case QualityMeasure::kVolume:
      return "volume";
    case QualityMeasure::kMinSingularValue:
      return "min-singular-value";
    case QualityMeasure::kStiffness:
      return "stiffness";
    case QualityMeasure::kRobustness:
      return "robustness";
  }
  return "energy";
}

std::optional<QualityMeasure> parseQualityMeasure(std::string_view text) {
  for (QualityMeasure m : {QualityMeasure::kEnergy, QualityMeasure::kEpsilon,
                           QualityMeasure::kVolume, QualityMeasure::kMinSingularValue,
                           QualityMeasure::kStiffness, QualityMeasure::kRobustness}) {
    if (text == toString(m)) return m;
  }
  return std::nullopt;
}

std::string qualityMeasureNames() {
  return "energy, epsilon, volume, min-singular-value, stiffness, robustness";
}

namespace {

// The measure as "higher is better" (energy negated); nullopt when not known.
std::optional<double> score(const GraspSolution& s, const std::optional<GraspQuality>& q,
                            QualityMeasure measure) {
  if (measure == QualityMeasure::kEnergy) return -s.energy;
  if (!q) return std::nullopt;
  switch (measure) {
    case QualityMeasure::kEpsilon:
      return q->epsilon;
    case QualityMeasure::kVolume:
      return q->volume;
    case QualityMeasure::kMinSingularValue:
      return q->grasp_matrix_min_singular_value;
    case QualityMeasure::kStiffness:
      if (q->stiffness_eigenvalues.size() == 0) return std::nullopt;
      return q->stiffness_eigenvalues.minCoeff();
    case QualityMeasure::kRobustness:
      if (!q->robustness) return std::nullopt;
      return q->robustness->fraction;
    case QualityMeasure::kEnergy:
      break;
  }
  return std::nullopt;
}

}  // namespace

std::vector<std::size_t> rankSolutions(const std::vector<GraspSolution>& solutions,
                                       const std::vector<std::optional<GraspQuality>>& qualities,
                                       QualityMeasure measure) {
  if (qualities.size() != solutions.size())
    throw std::invalid_argument("rankSolutions: one quality entry per solution expected");
  std::vector<std::size_t> order(solutions.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::vector<std::optional<double>> scores(solutions.size());
  for (std::size_t i = 0; i < order.size(); ++i)
    scores[i] = score(solutions[i], qualities[i], measure);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (solutions[a].feasible != solutions[b].feasible) return solutions[a].feasible;
    const auto& sa = scores[a];
    const auto& sb = scores[b];
    if (sa.has_value() != sb.has_value()) return sa.has_value();
    if (sa && !std::isnan(*sa) && !std::isnan(*sb) && *sa != *sb) return *sa > *sb;
    // Equal or unknown measures (e.g. epsilon 0 for every non-closure grasp): lower energy.
    return solutions[a].energy < solutions[b].energy;
  });
  return order;
}

}  // namespace prehensile
