// Used when the build has no renderer (configured without OSMesa).
#include <cstdio>

#include "commands.hpp"

namespace prehensile::cli {

int runRender(const std::vector<std::string>&) {
  std::fputs("prehensile-cli render: this build has no renderer (OSMesa was not found)\n", stderr);
  return 2;
}

namespace {
const CommandRegistration kRender{"render", "draw a solution file to PNG (headless, OSMesa)", 20,
                                  &runRender};
}  // namespace

}  // namespace prehensile::cli
