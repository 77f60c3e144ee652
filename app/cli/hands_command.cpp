// `prehensile-cli hands`: every usable hand (compiled plugins and data-only sidecars) with its
// source, fingers and dofs, and every plugin or sidecar that failed to load, with why.
#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "data_paths.hpp"
#include "prehensile/core/plugin/hand_registry.hpp"
#include "prehensile/core/plugin/plugin_metadata.hpp"

namespace prehensile::cli {
namespace {

const char* kHandsHelp =
    "usage: prehensile-cli hands [--plugin-path DIR]... [--verbose | --no-load]\n"
    "\n"
    "Lists the hands a problem file can name in its \"hand\" field: compiled plugins (from\n"
    "--plugin-path, PREHENSILE_PLUGIN_PATH, the build's and the installed plugin folder) and\n"
    "data-only hands (hands/*/*.hand.json in PREHENSILE_DATA and the shipped data).\n"
    "\n"
    "  --plugin-path DIR    also load plugins from DIR (first; may be repeated)\n"
    "  --verbose            also print each hand's name, version, description and postures\n"
    "  --no-load            list the plugins from their metadata files (lib*.plugin.json),\n"
    "                       without loading any library or hand\n"
    "\n"
    "exit status: 0 at least one hand, 1 none; plugins that fail to load are reported on\n"
    "stderr and do not change the status.\n";

int runHands(const std::vector<std::string>& args) {
  bool verbose = false;
  bool no_load = false;
  std::vector<std::filesystem::path> extra;
  for (std::size_t i = 0; i < args.size(); ++i) {
    if (args[i] == "--help" || args[i] == "-h") {
      std::fputs(kHandsHelp, stdout);
      return 0;
    } else if (args[i] == "--verbose" || args[i] == "-v") {
      verbose = true;
    } else if (args[i] == "--no-load") {
      no_load = true;
    } else if (args[i] == "--plugin-path" && i + 1 < args.size()) {
      extra.emplace_back(args[++i]);
    } else {
      std::fprintf(stderr,
                   "prehensile-cli hands: unknown option '%s'\n(see prehensile-cli help hands)\n",
                   args[i].c_str());
      return 2;
    }
  }
  if (no_load) {
    std::vector<std::string> errors;
    const std::vector<plugin::PluginMetadata> found =
        plugin::scanPluginMetadata(plugin::defaultPluginDirs(extra), errors);
    std::printf("%-20s %-7s %-8s %-5s %s\n", "id", "source", "version", "api", "file");
    for (const plugin::PluginMetadata& m : found)
      std::printf("%-20s %-7s %-8s %-5u %s\n", m.id.c_str(), "plugin", m.version.c_str(),
                  m.api_version, m.library.string().c_str());
    for (const std::string& e : errors)
      std::fprintf(stderr, "skipped (bad-metadata): %s\n", e.c_str());
    return found.empty() ? 1 : 0;
  }
  const plugin::HandRegistry registry = scanHands(extra);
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
