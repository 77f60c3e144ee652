// prehensile-cli: the headless command. Needs no display and loads no Qt library.
#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"

namespace prehensile::cli {
namespace {

std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}

void printUsage(std::FILE* out) {
  std::fputs("usage: prehensile-cli <command> [options]\n\ncommands:\n", out);
  for (const Command& c : registeredCommands())
    std::fprintf(out, "  %-10s %s\n", c.name.c_str(), c.summary.c_str());
  std::fputs("  help       this text, or `help COMMAND` for a command's options\n"
             "  --version\n",
             out);
}

}  // namespace

CommandRegistration::CommandRegistration(std::string name, std::string summary, int order,
                                         CommandFunction run) {
  registry().push_back({std::move(name), std::move(summary), order, run});
}

std::vector<Command> registeredCommands() {
  std::vector<Command> commands = registry();
  std::stable_sort(commands.begin(), commands.end(),
                   [](const Command& a, const Command& b) { return a.order < b.order; });
  return commands;
}

const Command* findCommand(const std::string& name) {
  for (const Command& c : registry())
    if (c.name == name) return &c;
  return nullptr;
}

int runCommand(const std::string& name, const std::vector<std::string>& args) {
  const Command* c = findCommand(name);
  if (!c) {
    std::fprintf(stderr, "prehensile-cli: this build has no '%s' command\n", name.c_str());
    return 2;
  }
  return c->run(args);
}

}  // namespace prehensile::cli

int main(int argc, char** argv) {
  using namespace prehensile::cli;
  if (argc < 2) {
    printUsage(stderr);
    return 2;
  }
  const std::string command = argv[1];
  const std::vector<std::string> args(argv + 2, argv + argc);
  if (command == "--version" || command == "version") {
    std::printf("prehensile-cli %s\n", PREHENSILE_VERSION);
    return 0;
  }
  if (command == "help" || command == "--help" || command == "-h") {
    if (!args.empty() && findCommand(args[0])) return runCommand(args[0], {"--help"});
    printUsage(stdout);
    return 0;
  }
  if (const Command* c = findCommand(command)) return c->run(args);
  std::fprintf(stderr, "prehensile-cli: unknown command '%s'\n\n", command.c_str());
  printUsage(stderr);
  return 2;
}
