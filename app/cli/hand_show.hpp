#pragma once
// `prehensile-cli hand show` (hand_show.cpp; needs the renderer).

#include <string>
#include <vector>

namespace prehensile::cli {

int runHandShow(const std::vector<std::string>& args);

}  // namespace prehensile::cli
