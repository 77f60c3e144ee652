#pragma once
// Where the command finds the shipped hands, objects and problems: the same folders as the
// hand registry (PREHENSILE_DATA, ':'-separated, then the installed data or the checkout's),
// and the hands a command resolves problem files against.

#include <filesystem>
#include <vector>

#include "prehensile/core/plugin/hand_registry.hpp"

namespace prehensile::cli {

inline std::vector<std::filesystem::path> dataDirs() { return plugin::defaultDataDirs(); }

/// The command's hands: plugins from `plugin_dirs` (its --plugin-path options) before the
/// standard plugin folders, then the data-only hands of dataDirs().
inline plugin::HandRegistry scanHands(const std::vector<std::filesystem::path>& plugin_dirs) {
  return plugin::HandRegistry::scan({plugin::defaultPluginDirs(plugin_dirs), dataDirs()});
}

}  // namespace prehensile::cli
