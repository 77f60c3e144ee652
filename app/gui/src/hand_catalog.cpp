#include "hand_catalog.hpp"

#include <system_error>

#include "prehensile/core/kinematics/hand_model.hpp"

namespace prehensile::gui {

namespace fs = std::filesystem;

std::vector<fs::path> dataDirs() { return plugin::defaultDataDirs(); }

QString HandEntry::label() const {
  QString text = QString::fromStdString(name);
  if (plugin) {
    text += QString::fromUtf8(" — ") + QString::fromStdString(display_name);
    if (!version.empty()) text += " " + QString::fromStdString(version);
    text += " (plugin)";
  }
  return text;
}

HandCatalog::HandCatalog(const std::vector<fs::path>& plugin_dirs) {
  if (plugin_dirs.empty()) {
    registry_ = &plugin::defaultHandRegistry();
  } else {
    owned_ = std::make_unique<const plugin::HandRegistry>(
        plugin::HandRegistry::scan({plugin::defaultPluginDirs(plugin_dirs), dataDirs()}));
    registry_ = owned_.get();
  }
  fill(*registry_);
}

HandCatalog::HandCatalog(const plugin::HandSearchPaths& paths)
    : owned_(std::make_unique<const plugin::HandRegistry>(plugin::HandRegistry::scan(paths))),
      registry_(owned_.get()) {
  fill(*registry_);
}

void HandCatalog::fill(const plugin::HandRegistry& registry) {
  for (const plugin::HandEntry& e : registry.hands()) {
    if (!e.hand) continue;
    HandEntry entry;
    entry.name = e.id;
    entry.display_name = e.display_name;
    entry.version = e.version;
    entry.description = e.description;
    entry.plugin = e.source == plugin::HandSource::kPlugin;
    entry.file = e.file;
    std::error_code ec;
    entry.sidecar_path = fs::weakly_canonical(e.hand->sidecar_path, ec);
    if (ec) entry.sidecar_path = e.hand->sidecar_path;
    entry.hand = e.hand;
    entry.initial_guess = e.initial_guess;
    entries_.push_back(std::move(entry));
  }
  for (const plugin::PluginError& err : registry.errors()) {
    errors_ << QString("%1 (%2)").arg(QString::fromStdString(err.message),
                                      plugin::toString(err.kind));
  }
}

int HandCatalog::find(const fs::path& sidecar_path) const {
  std::error_code ec;
  const fs::path wanted = fs::weakly_canonical(sidecar_path, ec);
  for (std::size_t i = 0; i < entries_.size(); ++i) {
    if (entries_[i].sidecar_path == wanted) return static_cast<int>(i);
  }
  return -1;
}

std::shared_ptr<const HandModel> HandCatalog::load(int index) const {
  return entries_.at(static_cast<std::size_t>(index)).hand;
}

}  // namespace prehensile::gui
