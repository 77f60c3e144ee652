#pragma once
// The hands the workbench offers. Kept in one small class so that discovery can move to the
// hand-plugin registry without touching the widgets.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace prehensile {
struct HandModel;
}

namespace prehensile::gui {

/// PREHENSILE_DATA (':'-separated) first, then the data folder of the build.
std::vector<std::filesystem::path> dataDirs();

struct HandEntry {
  std::string name;                    ///< The sidecar's file name without ".hand.json".
  std::filesystem::path sidecar_path;  ///< Absolute.
};

class HandCatalog {
 public:
  /// Finds every hands/*/*.hand.json under the given data folders (first folder wins on
  /// duplicate names).
  explicit HandCatalog(const std::vector<std::filesystem::path>& data_dirs = dataDirs());

  const std::vector<HandEntry>& entries() const { return entries_; }
  /// Index of the entry with this sidecar (compared canonically), or -1.
  int find(const std::filesystem::path& sidecar_path) const;
  /// Loads (and caches) the hand of entry `index`. @throws std::runtime_error from loadHand.
  std::shared_ptr<const HandModel> load(int index) const;

 private:
  std::vector<HandEntry> entries_;
  mutable std::vector<std::shared_ptr<const HandModel>> cache_;
};

}  // namespace prehensile::gui
