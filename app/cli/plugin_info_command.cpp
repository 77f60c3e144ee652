// `prehensile-cli plugin-info`: a plugin library's metadata, read from its entry without
// building its hand; --write keeps it beside the library (lib<name>.plugin.json), which is
// what the build does for every plugin, so that `hands --no-load` can list plugins unopened.
#include <cstdio>
#include <string>
#include <vector>

#include "commands.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/plugin/plugin_metadata.hpp"

namespace prehensile::cli {
namespace {

const char* kPluginInfoHelp =
    "usage: prehensile-cli plugin-info LIBRARY.so [--write]\n"
    "\n"
    "Prints a hand plugin's metadata (id, name, version, description, API version) as JSON,\n"
    "read from its entry point; the plugin's factory is not run.\n"
    "\n"
    "  --write    write it beside the library instead, as lib<name>.plugin.json\n"
    "\n"
    "exit status: 0 read, 2 not a plugin of this API version (the message says why).\n";

int runPluginInfo(const std::vector<std::string>& args) {
  std::string library;
  bool write = false;
  for (const std::string& arg : args) {
    if (arg == "--help" || arg == "-h") {
      std::fputs(kPluginInfoHelp, stdout);
      return 0;
    } else if (arg == "--write") {
      write = true;
    } else if (!arg.empty() && arg[0] == '-') {
      std::fprintf(stderr, "prehensile-cli plugin-info: unknown option '%s'\n", arg.c_str());
      return 2;
    } else if (library.empty()) {
      library = arg;
    } else {
      std::fprintf(stderr, "prehensile-cli plugin-info: more than one library given\n");
      return 2;
    }
  }
  if (library.empty()) {
    std::fputs(kPluginInfoHelp, stderr);
    return 2;
  }
  try {
    const plugin::PluginMetadata m = plugin::readPluginEntry(library);
    const std::string text = plugin::serializePluginMetadata(m);
    if (write)
      writeFileAtomically(plugin::pluginMetadataFile(m.library), text);
    else
      std::fputs(text.c_str(), stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prehensile-cli plugin-info: %s\n", e.what());
    return 2;
  }
  return 0;
}

const CommandRegistration kPluginInfo{
    "plugin-info", "a plugin's metadata, read without building its hand", 35, &runPluginInfo};

}  // namespace
}  // namespace prehensile::cli
