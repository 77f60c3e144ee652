// A plugin whose sidecar names a tip link that its URDF lacks: loadHand throws in the factory.
#include "prehensile/core/plugin/hand_plugin.hpp"

namespace {
prehensile::plugin::HandPlugin makeGhost(const prehensile::plugin::PluginContext&) {
  prehensile::plugin::HandPlugin plugin;
  plugin.hand = prehensile::loadHand(GHOST_SIDECAR);
  return plugin;
}
}  // namespace

PREHENSILE_HAND_PLUGIN("ghost_link", "Ghost link", "1", "sidecar names a missing link", makeGhost)
