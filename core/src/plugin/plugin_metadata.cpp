// Plugin metadata files: written from the plugin's entry at build time, read without dlopen.
#include "prehensile/core/plugin/plugin_metadata.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <system_error>

#include "internal/json_helpers.hpp"
#include "prehensile/core/plugin/hand_plugin.hpp"

namespace prehensile::plugin {
namespace {

namespace fs = std::filesystem;
using internal::Json;
using internal::Pointer;

constexpr const char* kFormat = "prehensile-plugin/1";
constexpr const char* kSuffix = ".plugin.json";

fs::path absoluteNormal(const fs::path& p) { return fs::absolute(p).lexically_normal(); }

}  // namespace

fs::path pluginMetadataFile(const fs::path& library) {
  fs::path file = library;
  file.replace_extension(kSuffix);
  return file;
}

PluginMetadata readPluginEntry(const fs::path& library) {
  const fs::path file = absoluteNormal(library);
  const auto fail = [&](const std::string& what) {
    throw std::runtime_error(file.string() + ": " + what);
  };
  // RTLD_LOCAL: nothing of the plugin becomes visible to later loads; closed again below.
  void* handle = ::dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = ::dlerror();
    fail(std::string("not a loadable shared library (") + (why ? why : "unknown error") + ")");
  }
  struct Closer {
    void* h;
    ~Closer() { ::dlclose(h); }
  } closer{handle};
  using EntryFunction = const PluginEntry* (*)();
  void* symbol = ::dlsym(handle, PREHENSILE_HAND_PLUGIN_ENTRY_SYMBOL);
  if (!symbol) fail("no " PREHENSILE_HAND_PLUGIN_ENTRY_SYMBOL " entry point");
  const auto entry_function = reinterpret_cast<EntryFunction>(symbol);
  const PluginEntry* entry = entry_function();
  if (!entry) fail("the entry point returned null");
  if (entry->api_version != kHandPluginApiVersion)
    fail("built for plugin API version " + std::to_string(entry->api_version) +
         ", this program reads version " + std::to_string(kHandPluginApiVersion));
  if (!entry->id || !*entry->id) fail("the entry has no id");
  PluginMetadata m;
  m.api_version = entry->api_version;
  m.id = entry->id;
  m.display_name = entry->display_name ? entry->display_name : "";
  m.version = entry->version ? entry->version : "";
  m.description = entry->description ? entry->description : "";
  m.library = file;
  return m;
}

std::string serializePluginMetadata(const PluginMetadata& m) {
  Json j;
  j["format"] = kFormat;
  j["id"] = m.id;
  j["display_name"] = m.display_name;
  j["version"] = m.version;
  j["description"] = m.description;
  j["api_version"] = m.api_version;
  j["library"] = m.library.filename().string();
  return internal::prettyJson(j);
}

PluginMetadata readPluginMetadata(const fs::path& file) {
  const std::string origin = file.string();
  const Json j = internal::parseJsonText(internal::readTextFile(file), origin);
  internal::JsonReader r(origin);
  const Pointer root;
  r.requireObject(
      j, root,
      {"format", "id", "display_name", "version", "description", "api_version", "library"});
  const std::string format = r.string(r.member(j, root, "format", kFormat), root / "format");
  if (format != kFormat)
    r.fail(root / "format", std::string("\"") + kFormat + "\"", "\"" + format + "\"");
  PluginMetadata m;
  m.id = r.string(r.member(j, root, "id", "a string"), root / "id");
  if (m.id.empty()) r.fail(root / "id", "a non-empty plugin id", "an empty string");
  m.api_version = static_cast<std::uint32_t>(r.integer(
      r.member(j, root, "api_version", "a whole number"), root / "api_version", 1, 1 << 30));
  const std::string library = r.path(r.member(j, root, "library", "a file name"), root / "library");
  if (library.empty() || fs::path(library).has_parent_path())
    r.fail(root / "library", "a file name beside the metadata file", "\"" + library + "\"");
  const auto optional_string = [&](const char* key, std::string& out) {
    if (j.contains(key)) out = r.string(j[key], root / key);
  };
  optional_string("display_name", m.display_name);
  optional_string("version", m.version);
  optional_string("description", m.description);
  m.library = absoluteNormal(file.parent_path() / library);
  return m;
}

std::vector<PluginMetadata> scanPluginMetadata(const std::vector<fs::path>& dirs,
                                               std::vector<std::string>& errors) {
  std::vector<PluginMetadata> out;
  std::set<fs::path> seen;
  for (const fs::path& dir : dirs) {
    std::error_code ec;
    if (dir.empty() || !fs::is_directory(dir, ec)) continue;
    if (!seen.insert(fs::weakly_canonical(fs::absolute(dir), ec)).second) continue;
    std::vector<fs::path> files;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (name.ends_with(kSuffix) && it->is_regular_file(ec)) files.push_back(it->path());
    }
    std::sort(files.begin(), files.end());
    for (const fs::path& f : files) {
      try {
        out.push_back(readPluginMetadata(f));
      } catch (const std::exception& e) {
        errors.emplace_back(e.what());
      }
    }
  }
  return out;
}

}  // namespace prehensile::plugin
