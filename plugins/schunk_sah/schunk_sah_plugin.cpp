// The Schunk Anthropomorphic Hand of the paper's Example 2 as a plugin. Its data stays in
// hands/schunk_sah/; the plugin adds the staged initial guess and named postures.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <random>
#include <string>

#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/plugin/hand_plugin.hpp"

namespace {

using prehensile::GraspProblem;
using prehensile::HandModel;
using prehensile::InitialGuess;
using prehensile::plugin::HandPlugin;
using prehensile::plugin::PluginContext;

int dofIndex(const HandModel& hand, const char* name) {
  for (int k = 0; k < hand.dofCount(); ++k)
    if (hand.dof_names[k] == name) return k;
  return -1;
}

/// The SAH's own starting point: fingers mid-range, the thumb rotated to about 90 deg so that
/// it opposes index and middle, the fingertips' centroid on the object's centre from a random
/// direction, and each contact where its fingertip points (the region point closest to the
/// ray from the tip along its normal). Pure function of the problem and the RNG.
bool sahInitialGuess(const GraspProblem& problem, std::mt19937_64& rng, InitialGuess& guess) {
  const HandModel& hand = *problem.hand;
  const int thumb_rotation = dofIndex(hand, "thumb_j0");
  if (thumb_rotation < 0) return false;  // not the SAH: the generic guess is better than ours
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int m = hand.dofCount();
  guess.q_touching.resize(m);
  for (int k = 0; k < m; ++k) {
    const double lo = hand.dof_lower(k), hi = hand.dof_upper(k);
    guess.q_touching(k) = lo + (hi - lo) * (0.3 + 0.4 * u01(rng));
  }
  guess.q_touching(thumb_rotation) =
      std::clamp(std::numbers::pi / 2 - 0.2 * u01(rng), hand.dof_lower(thumb_rotation),
                 hand.dof_upper(thumb_rotation));

  prehensile::HandState state(hand);
  prehensile::forwardKinematics(hand, guess.q_touching, state);
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& c : problem.contacts)
    centroid +=
        state.X_PL[prehensile::contactLink(hand, c)] * prehensile::contactGeometry(hand, c).p_T;
  centroid /= std::max<double>(1.0, static_cast<double>(problem.contacts.size()));

  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Quaterniond rotation(n01(rng), n01(rng), n01(rng), n01(rng));
  rotation.normalize();
  guess.X_WP = Eigen::Isometry3d::Identity();
  guess.X_WP.linear() = rotation.toRotationMatrix();
  guess.X_WP.translation() = -(guess.X_WP.linear() * centroid);

  const int dims = problem.object->parameterCount();
  guess.gamma.clear();
  for (const auto& c : problem.contacts) {
    const prehensile::FingertipContact& at = prehensile::contactGeometry(hand, c);
    const Eigen::Isometry3d X_WT = guess.X_WP * state.X_PL[prehensile::contactLink(hand, c)];
    const Eigen::Vector3d tip = X_WT * at.p_T;
    const Eigen::Vector3d ray = X_WT.linear() * at.n_T;
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector2d best_gamma = 0.5 * (c.region.lower + c.region.upper);
    for (int s = 0; s < 64; ++s) {
      Eigen::Vector2d g = Eigen::Vector2d::Zero();
      for (int i = 0; i < dims; ++i)
        g(i) = c.region.lower(i) + (c.region.upper(i) - c.region.lower(i)) * u01(rng);
      const Eigen::Vector3d d = problem.object->evaluate(c.patch, g).p - tip;
      const double along = std::max(0.0, d.dot(ray));
      const double off_ray = (d - along * ray).squaredNorm();
      if (off_ray < best) {
        best = off_ray;
        best_gamma = g;
      }
    }
    guess.gamma.push_back(best_gamma);
  }
  return true;
}

HandPlugin makeSchunkSah(const PluginContext& context) {
  HandPlugin plugin;
  plugin.hand = prehensile::loadHand(context.findData("hands/schunk_sah/schunk_sah.hand.json"));
  // Off unless asked for: on the paper's example 2 (prehensile-bench, 32 starts) it found a
  // lower best energy (144.2 against 151.7 N mm) but fewer feasible starts (90.6 % against
  // 100 %, 9.2 against 11.6 feasible grasps/s), so the generic guess stays the default.
  if (const char* on = std::getenv("PREHENSILE_SAH_STAGED_GUESS"); on && std::string(on) == "1")
    plugin.initial_guess = &sahInitialGuess;
  const HandModel& hand = plugin.hand;
  auto posture = [&](const char* name, double thumb_rotation, double flexion, const char* what) {
    Eigen::VectorXd q(hand.dofCount());
    for (int k = 0; k < hand.dofCount(); ++k) {
      const bool is_flexion =
          !hand.dof_names[k].ends_with("_j1") && hand.dof_names[k] != "thumb_j0";
      q(k) = std::clamp(is_flexion ? flexion : 0.0, hand.dof_lower(k), hand.dof_upper(k));
    }
    if (const int t = dofIndex(hand, "thumb_j0"); t >= 0)
      q(t) = std::clamp(thumb_rotation, hand.dof_lower(t), hand.dof_upper(t));
    plugin.postures.push_back({name, q, what});
  };
  posture("open", 0.0, 0.07, "fingers straight, thumb beside the palm");
  posture("opposed", std::numbers::pi / 2, 0.5, "thumb rotated to oppose index and middle");
  return plugin;
}

}  // namespace

PREHENSILE_HAND_PLUGIN("schunk_sah", "Schunk Anthropomorphic Hand (Rosales 2012, Ex. 2)", "1.0.0",
                       "Thumb, index and middle finger, 10 dofs, lengths in mm", makeSchunkSah)
