// `prehensile-cli hands`: every usable hand (compiled plugins and data-only sidecars) with its
// source, fingers and dofs, and every plugin or sidecar that failed to load, with why.
#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "prehensile/core/plugin/hand_registry.hpp"

namespace prehensile::cli {
namespace {

const char* kHandsHelp =
    "usage: prehensile-cli hands [--plugin-path DIR]... [--verbose]\n"
    "\n"
    "Lists the hands a problem file can name in its \"hand\" field: compiled plugins (from\n"
    "--plugin-path, PREHENSILE_PLUGIN_PATH, the build's and the installed plugin folder) and\n"
    "data-only hands (hands/*/*.hand.json in PREHENSILE_DATA and the shipped data).\n"
    "\n"
    "  --plugin-path DIR    also load plugins from DIR (first; may be repeated)\n"
    "  --verbose            also print each hand's name, version, description and postures\n"
    "\n"
    "exit status: 0 at least one hand, 1 none; plugins that fail to load are reported on\n"
    "stderr and do not change the status.\n";

int runHands(const std::vector<std::string>& args) {
  bool verbose = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      std::fputs(kHandsHelp, stdout);
      return 0;
    } else if (args[i] == "--verbose" || args[i] == "-v") {
      verbose = true;
    } else if (args[i] == "--plugin-path" && i + 1 < args.size()) {
      plugin::addPluginDir(args[++i]);
    } else {
      std::fprintf(stderr,
                   "prehensile-cli hands: unknown option '%s'\n(see prehensile-cli help hands)\n",
                   args[i].c_str());
      return 2;
    }
  }
  const plugin::HandRegistry& registry = plugin::processHandRegistry();
  std::printf("%-20s %-7s %-8s %-5s %s\n", "id", "source", "fingers", "dofs", "file");
  for (const plugin::HandEntry& e : registry.hands()) {
    std::printf("%-20s %-7s %-8d %-5d %s\n", e.id.c_str(),
                e.source == plugin::HandSource::kPlugin ? "plugin" : "data", e.hand->fingerCount(),
                e.hand->dofCount(), e.file.string().c_str());
    if (!verbose) continue;
    std::printf("    %s%s%s\n", e.display_name.c_str(), e.version.empty() ? "" : " ",
                e.version.c_str());
    if (!e.description.empty()) std::printf("    %s\n", e.description.c_str());
    if (e.source == plugin::HandSource::kPlugin)
      std::printf("    sidecar %s%s\n", e.hand->sidecar_path.string().c_str(),
                  e.initial_guess ? ", own initial guess" : "");
    for (const plugin::NamedPosture& p : e.postures)
      std::printf("    posture %-12s %s\n", p.name.c_str(), p.description.c_str());
  }
  for (const plugin::PluginError& err : registry.errors())
    std::fprintf(stderr, "skipped (%s): %s\n", plugin::toString(err.kind), err.message.c_str());
  return registry.hands().empty() ? 1 : 0;
}

const CommandRegistration kHands{"hands", "list the hands that can be used (plugins and data)", 30,
                                 &runHands};

}  // namespace
}  // namespace prehensile::cli
