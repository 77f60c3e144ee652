// A third hand, written only against the public plugin API as a new user would: a
// Barrett-like three-finger hand (hands/barrett_bh/) with its grasp postures. No hook beyond
// postures: the generic initial guess solves its sphere problem.
#include <algorithm>
#include <map>
#include <string>

#include "prehensile/core/plugin/hand_plugin.hpp"

namespace {

using prehensile::HandModel;
using prehensile::plugin::HandPlugin;
using prehensile::plugin::NamedPosture;
using prehensile::plugin::PluginContext;

// A posture from named joint values; dofs not named stay at 0 (clamped into their limits).
NamedPosture posture(const HandModel& hand, std::string name,
                     const std::map<std::string, double>& values, std::string description) {
  Eigen::VectorXd q(hand.dofCount());
  for (int k = 0; k < hand.dofCount(); ++k) {
    const auto it = values.find(hand.dof_names[k]);
    q(k) = std::clamp(it == values.end() ? 0.0 : it->second, hand.dof_lower(k), hand.dof_upper(k));
  }
  return {std::move(name), q, std::move(description)};
}

HandPlugin makeBarrett(const PluginContext& context) {
  HandPlugin plugin;
  plugin.hand = prehensile::loadHand(context.findData("hands/barrett_bh/barrett_bh.hand.json"));
  const HandModel& h = plugin.hand;
  plugin.postures = {
      posture(h, "open", {}, "fingers straight up, f1 and f2 beside each other"),
      posture(h, "spherical",
              {{"f1_j1", 0.5},
               {"f1_j2", 0.6},
               {"f1_j3", 0.6},
               {"f2_j2", 0.6},
               {"f2_j3", 0.6},
               {"f3_j2", 0.6},
               {"f3_j3", 0.6}},
              "fingers spread by 30 deg and half closed, for balls"),
      posture(h, "cylindrical",
              {{"f1_j2", 1.0},
               {"f1_j3", 0.8},
               {"f2_j2", 1.0},
               {"f2_j3", 0.8},
               {"f3_j2", 1.0},
               {"f3_j3", 0.8}},
              "no spread, fingers wrapped, for handles"),
  };
  return plugin;
}

}  // namespace

PREHENSILE_HAND_PLUGIN("barrett_bh", "Barrett-like three-finger hand", "1.0.0",
                       "Two spreading fingers and an opposed thumb, 7 dofs, lengths in mm",
                       makeBarrett)
