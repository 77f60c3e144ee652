#pragma once
// What a solve returns: decoded grasps (the three hand configurations, palm pose, contacts,
// forces) and the statistics of the multi-start search.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <limits>
#include <string>
#include <vector>

namespace prehensile {

/// One contact of a solved grasp. Every vector is in the world (object) frame unless the
/// name says otherwise.
struct SolvedContact {
  int finger = -1;  ///< -1 for a palm site
  int site = -1;    ///< Index into hand.sites; -1 for a fingertip contact.
  int link = -1;    ///< The touching link's index in the hand (tip link, or the site's).
  Eigen::Vector3d p_T = Eigen::Vector3d::Zero();  ///< Contact point in that link's frame.
  Eigen::Vector3d n_T = Eigen::Vector3d::Zero();  ///< Outward normal, in that link's frame.
  Eigen::Vector2d gamma = Eigen::Vector2d::Zero();
  int gamma_size = 0;
  Eigen::Vector2d beta = Eigen::Vector2d::Zero();  ///< Pad parameters (pad contacts only).
  int beta_size = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   ///< s(gamma)
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< Object outward normal at s(gamma).
  Eigen::Vector3d point_touching = Eigen::Vector3d::Zero();
  Eigen::Vector3d point_grasping = Eigen::Vector3d::Zero();
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   ///< On the object.
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();  ///< About point_grasping.
};

/// Which constraint group is most violated, and by how much (in the group's unit).
struct ConstraintViolation {
  std::string group;  ///< e.g. "reachability (1)", "torque min (16)"
  double value = 0.0;
  std::string detail;  ///< e.g. "joint f1_j2: |tau| = 0.80 < 1"
};

/// How a start's optimisation ended: for an infeasible result, whether a budget cut it short
/// (raise it) or the optimiser settled on a point off the constraints (a local minimum of
/// the violation: more starts, or a relaxation, may help).
enum class StopReason {
  kConverged,       ///< The optimiser met its tolerances (feasible or not).
  kIterationLimit,  ///< The evaluation budget (solver.max_iterations) ran out.
  kTimeLimit,       ///< The start's time budget (solver.max_seconds_per_start) ran out.
  kCancelled,
  kFailed,  ///< The optimiser gave up (round-off, a failed line search).
};

/// "converged", "iteration limit reached", "time limit reached", "cancelled", "optimiser
/// failure": the words the solution file and the CLI use.
const char* toString(StopReason r);
/// Inverse of toString; false for any other text.
bool parseStopReason(const std::string& text, StopReason& out);
/// Every stop reason's text, quoted and listed ("\"converged\", ... or \"optimiser
/// failure\""), for messages about a text that is none of them.
std::string stopReasonChoices();
/// Whether a budget (iteration or time limit) ended the run, rather than the optimiser.
inline bool stoppedByBudget(StopReason r) {
  return r == StopReason::kIterationLimit || r == StopReason::kTimeLimit;
}

struct GraspSolution {
  bool feasible = false;
  double energy = 0.0;         ///< (19)
  double max_violation = 0.0;  ///< Largest violation, in the constraint's own unit.
  std::vector<ConstraintViolation> violations;             ///< Groups with violation > tolerance.
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();  ///< Palm pose T_H.
  Eigen::VectorXd q_touching, q_grasping, q_reference;
  /// With synergies (GraspProblem::synergies): the coordinates z, q_reference = mean + S z.
  /// Empty when q_r is free.
  Eigen::VectorXd synergy_z;
  Eigen::VectorXd torques;          ///< K_q (q_r - q_g)
  double clearance = 0.0;           ///< FCL, at touching, fingertip contact excluded.
  double clearance_grasping = 0.0;  ///< Same at grasping.
  /// Hand self-clearance from the same post-check (ClearanceResult::min_finger_finger and
  /// min_finger_palm), the smaller of touching and grasping: between links of different
  /// fingers, and between a finger link and the palm. Negative when they overlap; +infinity
  /// when the hand has no such pair; NaN when not computed.
  double clearance_finger_finger = std::numeric_limits<double>::quiet_NaN();
  double clearance_finger_palm = std::numeric_limits<double>::quiet_NaN();
  std::vector<SolvedContact> contacts;
  int iterations = 0;
  /// How the optimiser run that produced this point ended (the last one of its attempt).
  StopReason stop_reason = StopReason::kConverged;
  double solve_time_ms = 0.0;
  int start_index = -1;
  /// Index (rank) in the same result of the grasp this one equals turned by a symmetry of the
  /// object and the load (symmetricCopy in grasp_equivalence.hpp); -1 when it is none's copy.
  int symmetric_copy_of = -1;
  /// The optimiser's variables, for re-evaluation: its palm rotation is relative to
  /// y_palm_base (KinestaticProblem::setPalmBaseRotation), which each attempt chooses.
  Eigen::VectorXd y;
  Eigen::Matrix3d y_palm_base = Eigen::Matrix3d::Identity();
};

struct SynthesisStats {
  int starts = 0;
  int feasible = 0;
  int distinct = 0;
  double wall_time_ms = 0.0;
  int threads = 1;
  unsigned long long seed = 0;
  bool cancelled = false;
  /// Starts whose optimum met every constraint row but whose exact post-check (FCL, clearance
  /// below minus clearanceTolerance) found the hand inside the object or inside itself: they
  /// are reported infeasible.
  int rejected_for_clearance = 0;
  /// Starts that ended infeasible because a budget ran out (iteration or time limit), not
  /// at a point the optimiser had settled on: a larger budget may make them feasible.
  int stopped_by_budget = 0;
  /// Of the distinct grasps, those marked as symmetric copies of another (symmetric_copy_of).
  int symmetric_copies = 0;
};

/// Why a problem found no feasible grasp: which constraint groups, relaxed alone, let a
/// feasible grasp be found, and for the minimum torque (16) the largest fraction of it that
/// can be met.
struct InfeasibilityDiagnosis {
  bool ran = false;
  std::vector<std::string> blocking;  ///< Groups whose relaxation alone gives a feasible grasp.
  bool torque_min_tested = false;
  /// Largest fraction of torque_min found feasible (0 when even none is infeasible).
  double torque_min_fraction = 0.0;
  /// At the grasp found at that fraction: over the joints of the fingers in contact that
  /// have a minimum, the smallest |tau| relative to its own minimum (torque unit), and
  /// that joint's minimum.
  double smallest_torque = 0.0;
  double smallest_torque_min = 0.0;
  /// The torque-minimum search found a grasp meeting the whole minimum: the problem is
  /// feasible and the search's starts missed it.
  bool missed_feasible = false;
  std::string summary;  ///< One sentence for the user.
};

/// The outcome of a multi-start synthesis: feasible grasps first, ranked by energy;
/// when nothing is feasible, the best infeasible attempt and its diagnosis.
struct SynthesisResult {
  std::vector<GraspSolution> solutions;
  SynthesisStats stats;
  /// When no start was feasible: the attempt with the smallest max violation.
  bool has_best_infeasible = false;
  GraspSolution best_infeasible;
  InfeasibilityDiagnosis diagnosis;  ///< Filled when nothing feasible was found.
};

}  // namespace prehensile
