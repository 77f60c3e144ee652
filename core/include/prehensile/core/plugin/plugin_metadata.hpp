#pragma once
// A hand plugin's metadata file, `lib<name>.plugin.json` beside `lib<name>.so`: the entry's
// id, names, version and API version ("prehensile-plugin/1"), written when the plugin is built
// (prehensile_add_hand_plugin runs `prehensile-cli plugin-info --write`), so that tools can
// list plugins without loading them.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace prehensile::plugin {

struct PluginMetadata {
  std::uint32_t api_version = 0;
  std::string id;
  std::string display_name;
  std::string version;
  std::string description;
  std::filesystem::path library;  ///< The plugin library the file describes (absolute)
};

/// `<dir>/lib<name>.plugin.json` for `<dir>/lib<name>.so`.
std::filesystem::path pluginMetadataFile(const std::filesystem::path& library);

/// Reads the entry of a plugin library (dlopen, the entry point, its API version and strings)
/// without running its factory, and closes the library again.
/// @throws std::runtime_error naming the library: not a shared library, no entry point, another
/// API version, a malformed id.
PluginMetadata readPluginEntry(const std::filesystem::path& library);

/// The metadata document as JSON text.
std::string serializePluginMetadata(const PluginMetadata& metadata);

/// Reads a metadata file; `library` is set to the library beside it.
/// @throws std::runtime_error naming the file and the field.
PluginMetadata readPluginMetadata(const std::filesystem::path& file);

/// The metadata of every `lib*.plugin.json` in the folders (not recursively, sorted by file
/// name within a folder), without loading a library. A file that cannot be read is reported
/// in `errors` ("<file>: <why>") and skipped.
std::vector<PluginMetadata> scanPluginMetadata(const std::vector<std::filesystem::path>& dirs,
                                               std::vector<std::string>& errors);

}  // namespace prehensile::plugin
