// A plugin built for another API version: only api_version is meaningful to the host.
#include "prehensile/core/plugin/hand_plugin.hpp"

namespace {
prehensile::plugin::HandPlugin neverCalled(const prehensile::plugin::PluginContext&) {
  throw std::logic_error("the host must not call the factory of another API version");
}
}  // namespace

extern "C" PREHENSILE_PLUGIN_EXPORT const prehensile::plugin::PluginEntry*
prehensile_hand_plugin_entry() {
  static const prehensile::plugin::PluginEntry entry{
      prehensile::plugin::kHandPluginApiVersion + 998,
      prehensile::plugin::currentAbiTag(),
      "wrong_api",
      "Wrong API",
      "1",
      "",
      &neverCalled};
  return &entry;
}
