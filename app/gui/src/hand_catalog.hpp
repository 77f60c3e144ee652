#pragma once
// The hands the workbench offers: every hand of its hand registry (compiled plugins first,
// then data-only sidecars), the same list `prehensile-cli hands` prints, and the registry the
// problem and session files it opens resolve their "hand" against. Plugins that failed to
// load are kept as messages.

#include <QString>
#include <QStringList>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/plugin/hand_registry.hpp"

namespace prehensile::gui {

/// PREHENSILE_DATA (':'-separated) first, then the data folder of the build.
std::vector<std::filesystem::path> dataDirs();

struct HandEntry {
  std::string name;  ///< The hand's id (plugin id, or the sidecar's name without .hand.json).
  std::string display_name;
  std::string version;  ///< Plugin version; empty for data-only hands.
  std::string description;
  bool plugin = false;
  std::filesystem::path file;          ///< The plugin library, or the sidecar (absolute).
  std::filesystem::path sidecar_path;  ///< The hand's sidecar (absolute).
  std::shared_ptr<const HandModel> hand;
  InitialGuessFunction initial_guess;  ///< The plugin's hook; empty for data-only hands.

  /// "id — Display name 1.0 (plugin)", for the hand list.
  QString label() const;
};

class HandCatalog {
 public:
  /// The standard hands (plugin::defaultHandRegistry(): PREHENSILE_PLUGIN_PATH, the build's
  /// or the install's plugin folder, the data folders) or, given plugin folders
  /// (--plugin-path), a registry scanned with those first.
  explicit HandCatalog(const std::vector<std::filesystem::path>& plugin_dirs = {});
  /// A registry scanned on these paths (tests).
  explicit HandCatalog(const plugin::HandSearchPaths& paths);
  HandCatalog(const HandCatalog&) = delete;
  HandCatalog& operator=(const HandCatalog&) = delete;
  HandCatalog(HandCatalog&&) = default;
  HandCatalog& operator=(HandCatalog&&) = default;

  /// The registry the entries come from: what opened files resolve their "hand" against.
  const plugin::HandRegistry& registry() const { return *registry_; }

  const std::vector<HandEntry>& entries() const { return entries_; }
  /// Plugins or sidecars that could not be loaded, one line each.
  const QStringList& loadErrors() const { return errors_; }
  /// Index of the entry with this sidecar (compared canonically), or -1.
  int find(const std::filesystem::path& sidecar_path) const;
  /// The hand of entry `index`.
  std::shared_ptr<const HandModel> load(int index) const;

 private:
  void fill(const plugin::HandRegistry& registry);

  std::unique_ptr<const plugin::HandRegistry> owned_;  // null for the default registry
  const plugin::HandRegistry* registry_ = nullptr;
  std::vector<HandEntry> entries_;
  QStringList errors_;
};

}  // namespace prehensile::gui
