#pragma once
// Grasp analysis of a solved kinestatic grasp: the grasp matrix, the grasp wrench space
// (Ferrari-Canny epsilon and volume, force closure), the grasp stiffness matrix of SynGrasp,
// and robustness to object pose error. docs/analysis.md states every definition.
//
// Conventions shared by every function here:
// - the object frame is the world frame (the object sits at the origin); moments are taken
//   about the object's origin;
// - wrenches are (force, moment); spatial problems use 6-vectors, planar ones (fx, fy, mz);
// - "scaled" wrenches divide the moment by a characteristic length L, so that force and
//   moment share the force unit and every measure below is free of the length unit.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/optim/grasp_solution.hpp"

namespace prehensile {

/// Settings of the pose-error robustness estimate.
struct RobustnessOptions {
  int samples = 64;                 ///< Perturbed poses tried.
  double position_spread = 0.0;     ///< Radius of the ball the object shift is drawn from
                                    ///< (hand length unit); <= 0: 5 % of the torque length.
  double angle_spread = 0.05;       ///< Largest rotation angle (rad), uniform in [0, spread].
  std::uint64_t seed = 1;           ///< Seeds the sample RNG (results are reproducible).
  bool require_torque_min = false;  ///< Also demand (16) |tau| >= tau_min after the error.
};

/// Settings of computeGraspQuality.
struct QualityOptions {
  /// Edges of each linearised friction cone (spatial contacts; planar cones have exactly 2).
  int cone_edges = 8;
  /// Characteristic length L dividing moments; <= 0: the object's bounding radius.
  double torque_length = 0.0;
  /// Also estimate robustness to pose error (a Newton solve per sample; off by default).
  bool robustness = false;
  RobustnessOptions robustness_options;
};

/// Fraction of perturbed object poses for which the grasp stays prehensile (see
/// estimateRobustness for the definition).
struct RobustnessResult {
  int samples = 0;
  int prehensile = 0;
  double fraction = 0.0;         ///< prehensile / samples
  double position_spread = 0.0;  ///< As used (hand length unit).
  double angle_spread = 0.0;     ///< As used (rad).
  std::uint64_t seed = 0;
  int not_converged = 0;  ///< Samples whose hand equilibrium did not converge (not prehensile).
  /// Mean norm of the scaled wrench left unbalanced on the object (force unit): what an
  /// external wrench would have to supply for the perturbed pose to be an equilibrium.
  double mean_residual_wrench = 0.0;
};

/// The measures of one grasp. Invariants: epsilon >= 0; force_closure == (epsilon > 0);
/// stiffness is symmetric, its size the wrench dimension (6 spatial, 3 planar).
struct GraspQuality {
  int wrench_dim = 6;                ///< 6 spatial, 3 planar (fx, fy, mz).
  int cone_edges = 8;                ///< Edges per friction cone as used (2 for planar contacts).
  double torque_length = 1.0;        ///< L, hand length unit.
  std::string torque_length_source;  ///< "object bounding radius" or "user".
  /// Ferrari-Canny L1 epsilon: distance from the origin to the boundary of the hull of the
  /// union of the unit-normal-force primitive wrenches (scaled); 0 without force closure.
  double epsilon = 0.0;
  double volume = 0.0;  ///< Volume of that hull (scaled wrench space, force^dim).
  bool force_closure = false;
  /// Smallest singular value of the scaled grasp matrix (0 when it has fewer columns than
  /// rows).
  double grasp_matrix_min_singular_value = 0.0;
  /// Grasp stiffness K = G (Kc^-1 + J Kq^-1 J^T)^-1 G^T in physical units: rows (force,
  /// moment), columns (translation, rotation in rad); moment about the object origin.
  Eigen::MatrixXd stiffness;
  /// Eigenvalues (ascending) of S K S, S = diag(1, 1, 1, 1/L, 1/L, 1/L): all in force / length.
  Eigen::VectorXd stiffness_eigenvalues;
  std::optional<RobustnessResult> robustness;
  double compute_time_ms = 0.0;
};

/// The characteristic length L used for the problem (options.torque_length if positive,
/// else the object's bounding radius).
double torqueLength(const GraspProblem& problem, const QualityOptions& options);

/// Grasp matrix G at the grasping configuration: one block per contact with a column per
/// spring of its model (PC: normal; PCWF: normal, tangents; SF: those plus torsion), frames
/// from the object normal at `point` (inward normal first), moment arms to point_grasping.
/// Moment rows divided by `torque_length`. Rows: 6 spatial, 3 planar.
Eigen::MatrixXd graspMatrix(const GraspProblem& problem, const GraspSolution& solution,
                            double torque_length);

/// Primitive wrenches (columns, scaled) of a unit normal force at every contact: cone edges
/// (PCWF), the normal alone (PC), plus the two torsion extremes (SF).
Eigen::MatrixXd primitiveWrenches(const GraspProblem& problem, const GraspSolution& solution,
                                  int cone_edges, double torque_length);

/// Epsilon, volume and force closure of the convex hull (Qhull) of wrench points (columns).
/// A point set of lower dimension than its rows gives zeros and no force closure.
struct WrenchSpace {
  double epsilon = 0.0;
  double volume = 0.0;
  bool force_closure = false;
};
/// @throws std::runtime_error when Qhull fails on a full-dimensional set.
WrenchSpace wrenchSpace(const Eigen::MatrixXd& points);

/// SynGrasp's grasp stiffness (physical units, see GraspQuality::stiffness). Contact
/// stiffness only for the springs the model has (PC: the normal), so Kc is never singular;
/// J is the hand Jacobian at q_grasping in each contact's frame.
Eigen::MatrixXd graspStiffness(const GraspProblem& problem, const GraspSolution& solution);

/// Every measure of one solution. @throws std::invalid_argument on a solution that does not
/// match the problem (contact count, dof count).
GraspQuality computeGraspQuality(const GraspProblem& problem, const GraspSolution& solution,
                                 const QualityOptions& options = {});

/// The hand after the object moved by (R_WO, p_WO) (object pose error), with q_reference,
/// q_touching and the palm kept: each contact spring's object end moves with the object.
struct PerturbedEquilibrium {
  bool converged = false;
  int iterations = 0;
  Eigen::VectorXd q_grasping;
  std::vector<Eigen::Vector3d> forces;   ///< On the object, world frame.
  std::vector<Eigen::Vector3d> moments;  ///< SF torsion moments, world frame.
  std::vector<Eigen::Vector3d> points;   ///< Fingertip contact points at q_grasping.
  std::vector<Eigen::Vector3d> normals;  ///< Moved object outward normals.
  Eigen::VectorXd torques;               ///< K_q (q_r - q_g)
  /// Net wrench of the contacts on the object (force, moment about the moved origin).
  Eigen::Matrix<double, 6, 1> wrench = Eigen::Matrix<double, 6, 1>::Zero();
};

/// Solves K_q (q_r - q_g) = J(q_g)^T f(q_g) for q_g by Newton's method from the solution's
/// q_grasping, with the spring law of kinestatic-model.md and the moved object.
PerturbedEquilibrium solveHandEquilibrium(const GraspProblem& problem,
                                          const GraspSolution& solution,
                                          const Eigen::Matrix3d& R_WO, const Eigen::Vector3d& p_WO);

/// Fraction of random object pose errors after which the grasp stays prehensile: the hand
/// equilibrium converges, every normal force pushes, every contact wrench is inside its exact
/// friction cone (10), |tau| <= tau_max (15) (and >= tau_min if asked), q_g within the joint
/// limits. Object balance is not required: the unbalanced wrench is reported instead.
RobustnessResult estimateRobustness(const GraspProblem& problem, const GraspSolution& solution,
                                    const RobustnessOptions& options, double torque_length);

/// What solutions can be ranked by. Energy: lowest first; every other measure: highest first.
enum class QualityMeasure {
  kEnergy,
  kEpsilon,
  kVolume,
  kMinSingularValue,
  kStiffness,  ///< Smallest eigenvalue of the scaled stiffness.
  kRobustness,
};

/// "energy", "epsilon", "volume", "min-singular-value", "stiffness", "robustness".
std::string_view toString(QualityMeasure measure);
std::optional<QualityMeasure> parseQualityMeasure(std::string_view text);
/// The accepted names, comma separated, for help and error messages.
std::string qualityMeasureNames();

/// The order (indices into `solutions`) that ranks them by `measure`: feasible before
/// infeasible, then by the measure, ties (and unknown measures) by energy, then in their given
/// order. Energy is always known; a missing quality (nullopt, or robustness not computed) ranks
/// last among its kind.
/// @pre qualities.size() == solutions.size()
std::vector<std::size_t> rankSolutions(const std::vector<GraspSolution>& solutions,
                                       const std::vector<std::optional<GraspQuality>>& qualities,
                                       QualityMeasure measure);

}  // namespace prehensile
