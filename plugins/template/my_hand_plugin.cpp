// A hand plugin template: copy this folder, rename my_hand everywhere, put your URDF and
// sidecar in hand/, and fill in the optional hooks you need (or delete them).
// Guide: docs/writing-a-hand-plugin.md in the Prehensile repository.
#include <algorithm>
#include <filesystem>
#include <random>

#include "prehensile/core/plugin/hand_plugin.hpp"

namespace {

using prehensile::plugin::HandPlugin;
using prehensile::plugin::PluginContext;

// The sidecar: beside the sources while developing (MY_HAND_DATA_DIR, set by CMakeLists.txt),
// else installed next to the plugin library (my_hand/ beside lib...so).
std::filesystem::path sidecarPath(const PluginContext& context) {
  const std::filesystem::path source =
      std::filesystem::path(MY_HAND_DATA_DIR) / "my_hand.hand.json";
  if (std::filesystem::exists(source)) return source;
  return context.findData("my_hand/my_hand.hand.json");
}

HandPlugin makeMyHand(const PluginContext& context) {
  HandPlugin plugin;
  // Required: the hand model. loadHand() reads the sidecar and its URDF and throws a message
  // naming the file and field if something is wrong; the host reports it and moves on.
  plugin.hand = prehensile::loadHand(sidecarPath(context));

  // Optional: named postures, one value per dof (rad), inside the limits.
  plugin.postures.push_back(
      {"open", Eigen::VectorXd::Zero(plugin.hand.dofCount()), "both fingers straight"});

  // Optional: a hand-specific initial guess for each solver attempt. Use only the RNG you are
  // given (results stay reproducible) and keep no state (it runs on several threads).
  // Return false to fall back to the generic guess. Here: fingers a little closed.
  plugin.initial_guess = [](const prehensile::GraspProblem& problem, std::mt19937_64& rng,
                            prehensile::InitialGuess& guess) {
    const prehensile::HandModel& hand = *problem.hand;
    std::uniform_real_distribution<double> u(0.2, 0.6);
    guess.q_touching.resize(hand.dofCount());
    for (int k = 0; k < hand.dofCount(); ++k)
      guess.q_touching(k) =
          std::clamp(u(rng) * hand.dof_upper(k), hand.dof_lower(k), hand.dof_upper(k));
    // Palm below the object, fingers pointing up at it (planar: rotations about z only).
    guess.X_WP = Eigen::Isometry3d::Identity();
    guess.X_WP.translation() = Eigen::Vector3d(0, -1.2, 0);
    return true;
  };
  return plugin;
}

}  // namespace

// id (used in problem files as "hand": "my_hand"), display name, version, description, factory.
PREHENSILE_HAND_PLUGIN("my_hand", "My two-finger gripper", "0.1.0",
                       "Template plugin: a planar two-finger gripper", makeMyHand)
