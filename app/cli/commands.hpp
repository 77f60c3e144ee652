#pragma once
// One function per prehensile-cli sub-command. Each takes the arguments after the command
// name, prints its own errors to stderr and returns the process exit code.

#include <string>
#include <vector>

namespace prehensile::cli {

int runSolve(const std::vector<std::string>& args);
int runRender(const std::vector<std::string>& args);
int runHands(const std::vector<std::string>& args);

}  // namespace prehensile::cli
