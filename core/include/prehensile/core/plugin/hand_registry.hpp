#pragma once
// The host side of hand plugins: finding and loading plugin libraries (dlopen, no Qt, so the
// headless command and the GUI share it), data-only hands (URDF plus sidecar, no code), and
// the registry that lists both. Failures never throw out of a scan: each becomes a typed
// PluginError in the registry's report, and every other hand stays usable.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "prehensile/core/kinematics/hand_model.hpp"
#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/plugin/hand_plugin.hpp"

namespace prehensile::plugin {

/// Why a plugin file or a sidecar was not loaded.
enum class PluginErrorKind {
  kNotAPlugin,          ///< dlopen failed: not a shared library, or unresolved symbols
  kMissingEntryPoint,   ///< a shared library without prehensile_hand_plugin_entry
  kApiVersionMismatch,  ///< built against another kHandPluginApiVersion
  kAbiMismatch,         ///< another compiler, standard library, Eigen or core layout
  kBadMetadata,         ///< entry with a null or malformed id, or no factory
  kFactoryThrew,        ///< the factory threw (its message is kept)
  kInvalidHand,         ///< the HandModel breaks its invariants, or a hook's data is wrong
  kDuplicateId,         ///< a hand of the same id was found earlier in the search order
  kBadSidecar,          ///< a data-only hand whose sidecar or URDF loadHand rejects
};

/// Short name of a kind, e.g. "api-version-mismatch".
const char* toString(PluginErrorKind kind);

/// One failure: which file, what kind, and a one-line message that names the file.
struct PluginError {
  PluginErrorKind kind = PluginErrorKind::kNotAPlugin;
  std::filesystem::path file;
  std::string message;
};

enum class HandSource { kPlugin, kData };

/// A usable hand: from a compiled plugin, or from a sidecar alone.
struct HandEntry {
  std::string id;  ///< Plugin id, or the sidecar's file name without ".hand.json"
  std::string display_name;
  std::string version;  ///< Plugin version; empty for data-only hands
  std::string description;
  HandSource source = HandSource::kData;
  std::filesystem::path file;  ///< The plugin library, or the sidecar (absolute)
  std::shared_ptr<const HandModel> hand;
  InitialGuessFunction initial_guess;  ///< Empty for data-only hands
  std::vector<NamedPosture> postures;
};

/// Where hands are looked for.
struct HandSearchPaths {
  /// Folders scanned (not recursively) for plugin libraries (*.so), in priority order.
  std::vector<std::filesystem::path> plugin_dirs;
  /// Data folders; every `<dir>/hands/*/*.hand.json` is a data-only hand.
  std::vector<std::filesystem::path> data_dirs;
};

/// The plugin folders in priority order: `extra` (the --plugin-path options), the folders of
/// PREHENSILE_PLUGIN_PATH (':'-separated), and `prehensile/plugins` beside the core library
/// (build/lib/prehensile/plugins in a build, `<prefix>/lib/prehensile/plugins` installed).
/// Folders that do not exist are kept (a scan skips them).
std::vector<std::filesystem::path> defaultPluginDirs(
    const std::vector<std::filesystem::path>& extra = {});

/// The data folders: PREHENSILE_DATA (':'-separated), then the installed data beside the core
/// library (`<prefix>/share/prehensile`), or, in a build that has none, the checkout.
std::vector<std::filesystem::path> defaultDataDirs();

/// Result of loading one plugin file: the hand, or why not.
struct PluginLoadResult {
  std::unique_ptr<HandEntry> entry;  ///< Null on failure
  PluginError error;                 ///< Meaningful only on failure
  explicit operator bool() const { return entry != nullptr; }
};

/// Loads one plugin library: dlopen, entry point, API version and ABI tag, metadata, factory,
/// HandModel checks. Never throws. A loaded library stays loaded for the life of the process
/// (its hooks' code lives there); a rejected one is closed.
PluginLoadResult loadHandPlugin(const std::filesystem::path& file,
                                const std::vector<std::filesystem::path>& data_dirs = {});

/// Checks a HandModel against its documented invariants (hand_model.hpp) and returns the
/// first problem found, or an empty string.
std::string checkHandModel(const HandModel& hand);

/// Every hand found on the search paths. Plugins come first in plugin_dirs order, then
/// data-only hands in data_dirs order; the first hand of an id wins. A sidecar that a plugin's
/// HandModel was loaded from is that plugin's hand and is not listed again.
class HandRegistry {
 public:
  HandRegistry() = default;
  HandRegistry(const HandRegistry&) = delete;
  HandRegistry& operator=(const HandRegistry&) = delete;
  HandRegistry(HandRegistry&&) = default;
  HandRegistry& operator=(HandRegistry&&) = default;

  /// Scans the paths. Never throws for a bad plugin or sidecar; see errors().
  static HandRegistry scan(const HandSearchPaths& paths);

  const std::vector<HandEntry>& hands() const { return hands_; }
  /// Failures of the scan, in the order met.
  const std::vector<PluginError>& errors() const { return errors_; }
  /// The hand of that id, or nullptr.
  const HandEntry* find(const std::string& id) const;
  /// The hand loaded from that sidecar (a plugin's or a data-only one), or nullptr.
  const HandEntry* findBySidecar(const std::filesystem::path& sidecar) const;

 private:
  std::vector<HandEntry> hands_;
  std::vector<PluginError> errors_;
};

/// The registry on defaultPluginDirs() and defaultDataDirs(), scanned on the first call
/// (thread-safe) and never changed afterwards, so references into it stay valid for the life
/// of the process. For callers that want the standard hands and no plugin folders of their
/// own; they pass it where a registry is asked for (readProblemFile and friends), so that
/// which hands a call sees is stated at the call. A program with options such as
/// --plugin-path scans its own registry instead.
const HandRegistry& defaultHandRegistry();

}  // namespace prehensile::plugin
