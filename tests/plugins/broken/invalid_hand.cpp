// A plugin that builds its HandModel in code and gets it wrong (no links, no fingers).
#include "prehensile/core/plugin/hand_plugin.hpp"

namespace {
prehensile::plugin::HandPlugin makeEmpty(const prehensile::plugin::PluginContext&) {
  prehensile::plugin::HandPlugin p;
  p.hand.name = "empty";
  return p;
}
}  // namespace

PREHENSILE_HAND_PLUGIN("invalid_hand", "Invalid", "1", "an empty HandModel", makeEmpty)
