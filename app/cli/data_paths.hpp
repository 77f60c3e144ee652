#pragma once
// Where the command finds the shipped hands, objects and problems: the same folders as the
// hand registry (PREHENSILE_DATA, ':'-separated, then the installed data or the checkout's).

#include <filesystem>
#include <vector>

#include "prehensile/core/plugin/hand_registry.hpp"

namespace prehensile::cli {

inline std::vector<std::filesystem::path> dataDirs() { return plugin::defaultDataDirs(); }

}  // namespace prehensile::cli
