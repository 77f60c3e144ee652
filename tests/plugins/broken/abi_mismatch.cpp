// A plugin whose ABI tag says its HandModel has another size (as if built against other
// core headers): the host must refuse to touch its objects.
#include "prehensile/core/plugin/hand_plugin.hpp"

namespace {
prehensile::plugin::HandPlugin neverCalled(const prehensile::plugin::PluginContext&) {
  throw std::logic_error("the host must not call the factory of a mismatched ABI");
}
constexpr prehensile::plugin::AbiTag otherTag() {
  prehensile::plugin::AbiTag t = prehensile::plugin::currentAbiTag();
  t.sizeof_hand_model += 8;
  return t;
}
}  // namespace

extern "C" PREHENSILE_PLUGIN_EXPORT const prehensile::plugin::PluginEntry*
prehensile_hand_plugin_entry() {
  static const prehensile::plugin::PluginEntry entry{prehensile::plugin::kHandPluginApiVersion,
                                                     otherTag(),
                                                     "abi_mismatch",
                                                     "ABI mismatch",
                                                     "1",
                                                     "",
                                                     &neverCalled};
  return &entry;
}
