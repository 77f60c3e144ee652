#pragma once
// What a user asks for: one grasp synthesis problem (hand, object, contact regions, springs,
// limits, solver settings). It is plain data; problem_file.hpp reads and writes it as JSON,
// and KinestaticProblem turns it into the optimisation of the paper.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "prehensile/core/contact/contact_model.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"
#include "prehensile/core/object/parametric_surface.hpp"

namespace prehensile {

/// One contact: the finger (fingertip) or contact site that makes it and the object region S_c
/// it must reach.
struct ContactSpec {
  /// Index into hand->fingers: the fingertip's finger, or the site's (-1 for a palm site).
  int finger = -1;
  int site = -1;        ///< Index into hand->sites; -1: the finger's fingertip contact.
  int patch = 0;        ///< Object patch the region lies on.
  ParameterBox region;  ///< Sub-box of the patch domain (the whole patch by default).
  ContactModel model = ContactModel::kPCWF;
  double friction = 0.5;            ///< mu
  double torsional_friction = 0.1;  ///< nu (length unit), SF only
  /// Spring stiffness: normal, then tangential (force / length), then torsional
  /// (torque / rad, SF only). Tangential springs must be equal (isotropic tangent plane).
  Eigen::VectorXd stiffness;
  bool align_normal = false;  ///< Enforce (2).
  /// Contact anywhere on the finger's pad (its parameters beta become unknowns) instead of
  /// at the fixed fingertip point. Needs a hand whose finger has a pad.
  bool use_pad = false;
};

/// The link a contact touches with: the finger's tip link, or the site's link.
int contactLink(const HandModel& hand, const ContactSpec& contact);
/// The contact's point, normal and pad in that link's frame.
const FingertipContact& contactGeometry(const HandModel& hand, const ContactSpec& contact);
/// The finger's name for a fingertip contact, the site's for a site (as files name them).
std::string contactName(const HandModel& hand, const ContactSpec& contact);
/// Whether the contact's link is fixed to the palm (a palm site): it moves with no joint, so
/// its force is an unknown of its own rather than a spring's (kinestatic-model.md).
bool isRigidContact(const HandModel& hand, const ContactSpec& contact);

/// Optional bounds of the palm position (world frame, hand length unit).
struct PalmBounds {
  Eigen::Vector3d lower = Eigen::Vector3d::Constant(-1.0);
  Eigen::Vector3d upper = Eigen::Vector3d::Constant(1.0);
};

enum class OptimizerMethod { kSlsqp, kAuglag };

/// How to search: multi-start settings and per-start budgets.
struct SolverSettings {
  int starts = 32;
  int threads = 0;  ///< 0: all hardware threads.
  std::uint64_t seed = 1;
  OptimizerMethod method = OptimizerMethod::kSlsqp;
  bool staged_initialisation = true;
  /// Staged initialisation: fresh guesses a start may try until one ends feasible (each
  /// guess goes through the kinematic and statics stages, then the full problem); 0 (the
  /// default): attemptBudget chooses from the problem.
  int staged_attempts = 0;
  /// Per start, per stage; 0 (the default): iterationBudget chooses from the unknowns.
  int max_iterations = 0;
  double max_seconds_per_start = 5.0;
  /// Feasibility tolerance on every constraint, relative to the problem's scales
  /// (length, force, torque). 1e-7 leaves margin below the product's 1e-6 guarantee.
  double feasibility_tolerance = 1e-7;
  int max_solutions = 50;  ///< Distinct feasible grasps kept in the result.
};

struct GraspProblem;

/// Evaluations an optimiser run may take: settings.max_iterations when set, else 400 or 8 per
/// unknown, whichever is more. SLSQP builds its curvature one step at a time, so a hand of 16
/// to 24 joints (70 to 100 unknowns) needs more steps than the paper's hands (25 to 50).
int iterationBudget(const SolverSettings& settings, int unknowns);

/// Fresh guesses a start may try (staged initialisation): solver.staged_attempts when set, else
/// 6, or 48 when the reference hand is on synergies. The stages' guesses know nothing of the
/// synergies, and few of them land: on the paper's Example 2 with two synergies about one in
/// 35, against about one in three with the reference free.
int attemptBudget(const GraspProblem& problem);

/// A hand-specific starting point for one attempt of a start: the touching configuration,
/// the palm pose and, optionally, each contact's surface parameters (empty: the solver picks
/// the region point nearest the fingertip).
struct InitialGuess {
  Eigen::VectorXd q_touching;
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector2d> gamma;
};

/// A hand plugin's initial-guess hook: fills `guess` from the start's own RNG (so results stay
/// reproducible) and returns true, or returns false to use the generic guess. Called from
/// solver threads concurrently: it must not keep mutable state.
using InitialGuessFunction =
    std::function<bool(const GraspProblem& problem, std::mt19937_64& rng, InitialGuess& guess)>;

/// What a finger without a contact does (item 4 of the passive-finger rule: no torque, no
/// torque minimum, clear of the object and of the other fingers).
enum class PassiveFingers {
  kRest,  ///< Held at the rest posture (GraspProblem::rest_posture, else the hand's).
  kFree,  ///< Any posture within its limits that the collision rows allow.
};

/// "rest" or "free", as problem and solution files write it.
std::string_view toString(PassiveFingers passive);
/// "rest" or "free"; nullopt for anything else.
std::optional<PassiveFingers> parsePassiveFingers(std::string_view text);

/// A complete grasp synthesis problem.
struct GraspProblem {
  std::string name;
  std::filesystem::path source_path;  ///< The problem file, if read from one.
  std::shared_ptr<const HandModel> hand;
  /// The problem file's "package_paths" as written (package NAME -> folder, relative to the
  /// file), which resolved the hand URDF's package:// URIs; kept to write the file back.
  std::map<std::string, std::string> package_paths;
  std::shared_ptr<const ParametricSurface> object;
  std::vector<ContactSpec> contacts;       ///< One per finger taking part.
  Eigen::VectorXd joint_stiffness;         ///< K_q diagonal, dof order
  Eigen::VectorXd torque_min, torque_max;  ///< (15), (16), dof order
  PassiveFingers passive_fingers = PassiveFingers::kRest;
  /// rad, dof order: where passive fingers are held; empty: HandModel::rest_posture. Only the
  /// dofs of fingers without a contact are read.
  Eigen::VectorXd rest_posture;
  /// Synergy-constrained reference hand: q_r = mean + S z, and y holds z instead of q_r.
  /// Empty (the default): q_r free, as in the paper's examples.
  SynergyBasis synergies;
  /// External wrench on the object (force, moment), e.g. gravity; zero in the paper.
  Eigen::Matrix<double, 6, 1> external_wrench = Eigen::Matrix<double, 6, 1>::Zero();
  bool has_palm_bounds = false;
  PalmBounds palm_bounds;
  /// Accepted from older problem files and ignored: the whole-hand rows of (3) choose their
  /// own sampling (docs/collision.md).
  int phalanx_samples = 4;
  SolverSettings solver;
  /// Optional hand-specific guesses (set from the hand's plugin); empty: generic guesses.
  InitialGuessFunction initial_guess;
};

/// Checks a problem for nonsense (sizes, signs, regions outside the domain, a hand's finger
/// used twice). @throws std::invalid_argument with a message naming the field.
void validate(const GraspProblem& problem);

/// The rest posture the problem holds passive fingers at: its own, else the hand's, else
/// zero, clamped into the joint limits.
Eigen::VectorXd restPosture(const GraspProblem& problem);

}  // namespace prehensile
