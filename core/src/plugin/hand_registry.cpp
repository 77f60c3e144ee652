// The hand registry: plugin folders, data-only hands, and the default registry on the
// standard folders.
#include "prehensile/core/plugin/hand_registry.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <system_error>

namespace prehensile::plugin {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> splitPathList(const char* text) {
  std::vector<fs::path> dirs;
  if (!text) return dirs;
  const std::string s = text;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = s.find(':', start);
    const std::string part = s.substr(start, end == std::string::npos ? end : end - start);
    if (!part.empty()) dirs.emplace_back(part);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return dirs;
}

fs::path canonicalOrNormal(const fs::path& p) {
  if (p.empty()) return p;
  std::error_code ec;
  fs::path c = fs::weakly_canonical(fs::absolute(p), ec);
  return ec ? fs::absolute(p).lexically_normal() : c;
}

// Sorted, so that the order of hands (and which duplicate wins) does not depend on the
// file system's directory order.
std::vector<fs::path> filesIn(const fs::path& dir, bool (*accept)(const fs::path&)) {
  std::vector<fs::path> files;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return files;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (accept(it->path())) files.push_back(it->path());
  std::sort(files.begin(), files.end());
  return files;
}

bool isSharedLibrary(const fs::path& p) {
  std::error_code ec;
  return p.extension() == ".so" && fs::is_regular_file(p, ec);
}

bool isSidecar(const fs::path& p) {
  std::error_code ec;
  const std::string name = p.filename().string();
  return name.size() > 10 && name.ends_with(".hand.json") && fs::is_regular_file(p, ec);
}

std::string sidecarId(const fs::path& sidecar) {
  const std::string name = sidecar.filename().string();
  return name.substr(0, name.size() - std::string(".hand.json").size());
}

// The folder of the core library itself (build/lib, or <prefix>/lib once installed): the
// anchor for the plugin and data folders, so that a moved or installed tree finds its own.
fs::path coreLibraryDir() {
  static const char anchor = 0;  // any object of this library: dladdr names its file
  Dl_info info{};
  if (::dladdr(&anchor, &info) == 0 || !info.dli_fname) return {};
  std::error_code ec;
  const fs::path lib = fs::weakly_canonical(fs::absolute(info.dli_fname), ec);
  return ec ? fs::path() : lib.parent_path();
}

}  // namespace

std::vector<fs::path> defaultPluginDirs(const std::vector<fs::path>& extra) {
  std::vector<fs::path> dirs = extra;
  for (const fs::path& d : splitPathList(std::getenv("PREHENSILE_PLUGIN_PATH"))) dirs.push_back(d);
  if (const fs::path lib = coreLibraryDir(); !lib.empty())
    dirs.push_back(lib / "prehensile" / "plugins");
  return dirs;
}

std::vector<fs::path> defaultDataDirs() {
  std::vector<fs::path> dirs = splitPathList(std::getenv("PREHENSILE_DATA"));
  // The installed data beside the library; the checkout's only for a build that has none.
  std::error_code ec;
  const fs::path lib = coreLibraryDir();
  const fs::path installed =
      lib.empty() ? fs::path() : (lib / PREHENSILE_LIB_TO_DATA).lexically_normal();
  if (!installed.empty() && fs::is_directory(installed / "hands", ec))
    dirs.push_back(installed);
  else
    dirs.emplace_back(PREHENSILE_DATA_DIR);
  return dirs;
}

HandRegistry HandRegistry::scan(const HandSearchPaths& paths) {
  HandRegistry r;
  std::set<fs::path> seen_dirs;
  std::set<fs::path> claimed_sidecars;
  auto duplicate = [&](const std::string& id, const fs::path& file) {
    const HandEntry* first = r.find(id);
    if (!first) return false;
    r.errors_.push_back({PluginErrorKind::kDuplicateId, file,
                         file.string() + ": hand id '" + id + "' is already provided by " +
                             first->file.string() + " (earlier in the search order); skipped"});
    return true;
  };
  for (const fs::path& dir : paths.plugin_dirs) {
    // The same folder reached twice (a --plugin-path that is also the build folder) is scanned
    // once, so its plugins do not report themselves as duplicates.
    if (dir.empty() || !seen_dirs.insert(canonicalOrNormal(dir)).second) continue;
    for (const fs::path& file : filesIn(dir, &isSharedLibrary)) {
      PluginLoadResult loaded = loadHandPlugin(file, paths.data_dirs);
      if (!loaded) {
        r.errors_.push_back(loaded.error);
        continue;
      }
      if (duplicate(loaded.entry->id, loaded.entry->file)) continue;
      if (!loaded.entry->hand->sidecar_path.empty())
        claimed_sidecars.insert(canonicalOrNormal(loaded.entry->hand->sidecar_path));
      r.hands_.push_back(std::move(*loaded.entry));
    }
  }
  seen_dirs.clear();
  for (const fs::path& data : paths.data_dirs) {
    if (data.empty() || !seen_dirs.insert(canonicalOrNormal(data)).second) continue;
    for (const fs::path& folder : filesIn(data / "hands", [](const fs::path& p) {
           std::error_code ec;
           return fs::is_directory(p, ec);
         })) {
      for (const fs::path& sidecar : filesIn(folder, &isSidecar)) {
        const fs::path abs = canonicalOrNormal(sidecar);
        if (claimed_sidecars.count(abs)) continue;
        HandEntry e;
        e.id = sidecarId(sidecar);
        e.source = HandSource::kData;
        e.file = abs;
        try {
          e.hand = std::make_shared<const HandModel>(loadHand(abs));
        } catch (const std::exception& ex) {
          // loadHand's messages already name the file and the field.
          r.errors_.push_back({PluginErrorKind::kBadSidecar, abs, ex.what()});
          continue;
        }
        e.display_name = e.hand->name;
        if (duplicate(e.id, abs)) continue;
        claimed_sidecars.insert(abs);
        r.hands_.push_back(std::move(e));
      }
    }
  }
  return r;
}

const HandEntry* HandRegistry::find(const std::string& id) const {
  for (const HandEntry& e : hands_)
    if (e.id == id) return &e;
  return nullptr;
}

const HandEntry* HandRegistry::findBySidecar(const fs::path& sidecar) const {
  const fs::path want = canonicalOrNormal(sidecar);
  for (const HandEntry& e : hands_)
    if (e.hand && !e.hand->sidecar_path.empty() && canonicalOrNormal(e.hand->sidecar_path) == want)
      return &e;
  return nullptr;
}

const HandRegistry& defaultHandRegistry() {
  // A function-local static: initialised once, thread-safe, and never reassigned.
  static const HandRegistry registry = HandRegistry::scan({defaultPluginDirs(), defaultDataDirs()});
  return registry;
}

}  // namespace prehensile::plugin
