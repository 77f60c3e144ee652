// prehensile-cli: the headless command. Needs no display and loads no Qt library.
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "commands.hpp"

namespace {

void printUsage(std::FILE* out) {
  std::fputs(
      "usage: prehensile-cli <command> [options]\n"
      "\n"
      "commands:\n"
      "  solve PROBLEM.json --out SOL.json   synthesise grasps for a problem file\n"
      "  solve --example 1|2 --out SOL.json  the paper's examples (1: tau_min = 0.5 variant,\n"
      "                                      1-paper: exactly as printed)\n"
      "  render SOL.json --out grasp.png     draw a solution (headless, OSMesa)\n"
      "  hands                               list the hands that can be used\n"
      "  help [command]                      this text, or a command's options\n"
      "  --version\n",
      out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    printUsage(stderr);
    return 2;
  }
  const std::string command = argv[1];
  std::vector<std::string> args(argv + 2, argv + argc);
  if (command == "--version" || command == "version") {
    std::printf("prehensile-cli %s\n", PREHENSILE_VERSION);
    return 0;
  }
  if (command == "help" || command == "--help" || command == "-h") {
    if (!args.empty()) {
      std::vector<std::string> help{"--help"};
      if (args[0] == "solve") return prehensile::cli::runSolve(help);
      if (args[0] == "render") return prehensile::cli::runRender(help);
      if (args[0] == "hands") return prehensile::cli::runHands(help);
    }
    printUsage(stdout);
    return 0;
  }
  if (command == "solve") return prehensile::cli::runSolve(args);
  if (command == "render") return prehensile::cli::runRender(args);
  if (command == "hands") return prehensile::cli::runHands(args);
  std::fprintf(stderr, "prehensile-cli: unknown command '%s'\n\n", command.c_str());
  printUsage(stderr);
  return 2;
}
