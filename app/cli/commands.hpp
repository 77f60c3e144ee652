#pragma once
// The sub-commands of prehensile-cli. Each command lives in its own file and registers itself
// with a file-scope CommandRegistration, so adding a command touches no shared file:
//
//   const prehensile::cli::CommandRegistration kRegistration{
//       "solve", "synthesise grasps for a problem file", 10, &runSolve};
//
// A command takes the arguments after its name, prints its own errors to stderr and returns
// the process exit code (0 success, 1 ran but found nothing, 2 bad input).

#include <string>
#include <vector>

namespace prehensile::cli {

using CommandFunction = int (*)(const std::vector<std::string>& args);

struct Command {
  std::string name;
  std::string summary;  ///< One line for `prehensile-cli help`.
  int order = 100;      ///< Position in the help listing.
  CommandFunction run = nullptr;
};

/// Registers a command at static initialisation.
struct CommandRegistration {
  CommandRegistration(std::string name, std::string summary, int order, CommandFunction run);
};

/// Every registered command, in help order.
std::vector<Command> registeredCommands();
/// The command of that name, or nullptr.
const Command* findCommand(const std::string& name);

/// Runs another command in-process (solve --render calls render).
int runCommand(const std::string& name, const std::vector<std::string>& args);

}  // namespace prehensile::cli
