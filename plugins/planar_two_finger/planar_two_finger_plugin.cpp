// The planar two-finger hand of the paper's Example 1 as a plugin. Its data stays in
// hands/planar_two_finger/; the plugin adds the named postures.
#include <numbers>

#include "prehensile/core/plugin/hand_plugin.hpp"

namespace {

using prehensile::plugin::HandPlugin;
using prehensile::plugin::PluginContext;

HandPlugin makePlanarTwoFinger(const PluginContext& context) {
  HandPlugin plugin;
  plugin.hand =
      prehensile::loadHand(context.findData("hands/planar_two_finger/planar_two_finger.hand.json"));
  const double half = std::numbers::pi / 4;
  // Dofs: f1_j1, f1_j2, f2_j1, f2_j2; positive angles close either finger.
  plugin.postures.push_back(
      {"open", Eigen::Vector4d(0, 0, 0, 0), "both fingers straight, pointing along palm +y"});
  plugin.postures.push_back({"pinch", Eigen::Vector4d(half, -half / 2, half, -half / 2),
                             "proximal joints at 45 deg, tips turned back towards the object"});
  return plugin;
}

}  // namespace

PREHENSILE_HAND_PLUGIN("planar_two_finger", "Planar two-finger hand (Rosales 2012, Ex. 1)", "1.0.0",
                       "Two fingers of two revolute joints each, lengths in cm",
                       makePlanarTwoFinger)
