#pragma once
// The hands the workbench offers: every hand of the core's hand registry (compiled plugins
// first, then data-only sidecars), the same list `prehensile-cli hands` prints and problem
// files resolve their "hand" against. Plugins that failed to load are kept as messages.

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
  /// The process-wide registry (core::plugin::processHandRegistry(): the plugin folders of
  /// --plugin-path, PREHENSILE_PLUGIN_PATH, the build and the install; the data folders).
  HandCatalog();
  /// A registry scanned on these paths (tests).
  explicit HandCatalog(const plugin::HandSearchPaths& paths);

  const std::vector<HandEntry>& entries() const { return entries_; }
  /// Plugins or sidecars that could not be loaded, one line each.
  const QStringList& loadErrors() const { return errors_; }
  /// Index of the entry with this sidecar (compared canonically), or -1.
  int find(const std::filesystem::path& sidecar_path) const;
  /// The hand of entry `index`.
  std::shared_ptr<const HandModel> load(int index) const;

 private:
  void fill(const plugin::HandRegistry& registry);

  std::vector<HandEntry> entries_;
  QStringList errors_;
};

}  // namespace prehensile::gui
