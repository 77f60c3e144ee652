#include "hand_catalog.hpp"

#include <algorithm>
#include <cstdlib>
#include <set>
#include <system_error>

#include "prehensile/core/kinematics/hand_model.hpp"

namespace prehensile::gui {

namespace fs = std::filesystem;

std::vector<fs::path> dataDirs() {
  std::vector<fs::path> dirs;
  if (const char* env = std::getenv("PREHENSILE_DATA")) {
    const std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = s.find(':', start);
      const std::string part = s.substr(start, end == std::string::npos ? end : end - start);
      if (!part.empty()) dirs.emplace_back(part);
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  dirs.emplace_back(PREHENSILE_DATA_DIR);
  return dirs;
}

HandCatalog::HandCatalog(const std::vector<fs::path>& data_dirs) {
  std::set<std::string> seen;
  for (const fs::path& dir : data_dirs) {
    std::error_code ec;
    const fs::path hands = dir / "hands";
    if (!fs::is_directory(hands, ec)) continue;
    std::vector<HandEntry> found;
    for (const auto& sub : fs::directory_iterator(hands, ec)) {
      if (!sub.is_directory(ec)) continue;
      for (const auto& file : fs::directory_iterator(sub.path(), ec)) {
        const std::string name = file.path().filename().string();
        const std::string suffix = ".hand.json";
        if (name.size() <= suffix.size() || !name.ends_with(suffix)) continue;
        const std::string stem = name.substr(0, name.size() - suffix.size());
        if (!seen.insert(stem).second) continue;
        found.push_back({stem, fs::weakly_canonical(file.path(), ec)});
      }
    }
    // Directory order is unspecified; a stable list keeps the combo box and tests steady.
    std::sort(found.begin(), found.end(),
              [](const HandEntry& a, const HandEntry& b) { return a.name < b.name; });
    entries_.insert(entries_.end(), found.begin(), found.end());
  }
  cache_.resize(entries_.size());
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
  auto& cached = cache_.at(static_cast<std::size_t>(index));
  if (!cached) cached = std::make_shared<const HandModel>(loadHand(entries_[index].sidecar_path));
  return cached;
}

}  // namespace prehensile::gui
