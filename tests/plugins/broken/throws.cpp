// A plugin whose factory throws.
#include <stdexcept>

#include "prehensile/core/plugin/hand_plugin.hpp"

namespace {
prehensile::plugin::HandPlugin makeNothing(const prehensile::plugin::PluginContext&) {
  throw std::runtime_error("calibration file hand.cal is missing");
}
}  // namespace

PREHENSILE_HAND_PLUGIN("throws", "Throws", "1", "its factory throws", makeNothing)
