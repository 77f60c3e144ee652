// Loading one hand plugin library with dlopen, checking it step by step so that each way of
// failing gets its own PluginErrorKind and a message naming the file.
#include <dlfcn.h>

#include <cmath>
#include <cstring>
#include <exception>
#include <sstream>
#include <string>

#include "prehensile/core/plugin/hand_registry.hpp"

namespace prehensile::plugin {
namespace {

namespace fs = std::filesystem;

PluginLoadResult failure(PluginErrorKind kind, const fs::path& file, const std::string& what) {
  PluginLoadResult r;
  r.error = {kind, file, file.string() + ": " + what};
  return r;
}

// Closes a library unless released: a rejected plugin must not stay mapped.
class LibraryHandle {
 public:
  explicit LibraryHandle(void* handle) : handle_(handle) {}
  ~LibraryHandle() {
    if (handle_) dlclose(handle_);
  }
  LibraryHandle(const LibraryHandle&) = delete;
  LibraryHandle& operator=(const LibraryHandle&) = delete;
  void* get() const { return handle_; }
  // Loaded plugins stay mapped for the process: their hooks (std::function targets) run code
  // that lives in the library, and problems may hold copies of them at any time.
  void release() { handle_ = nullptr; }

 private:
  void* handle_;
};

std::string abiDifferences(const AbiTag& plugin, const AbiTag& host) {
  std::ostringstream s;
  auto field = [&](const char* name, std::uint32_t p, std::uint32_t h) {
    if (p != h) s << (s.tellp() > 0 ? ", " : "") << name << " " << p << " (host " << h << ")";
  };
  field("core layout revision", plugin.core_layout_revision, host.core_layout_revision);
  field("compiler (1 GCC, 2 Clang)", plugin.compiler, host.compiler);
  field("compiler major version", plugin.compiler_major, host.compiler_major);
  field("standard library", plugin.stdlib, host.stdlib);
  field("standard library debug mode", plugin.stdlib_debug, host.stdlib_debug);
  field("Eigen version", plugin.eigen_version, host.eigen_version);
  field("Eigen max alignment", plugin.eigen_max_align_bytes, host.eigen_max_align_bytes);
  field("sizeof(HandModel)", plugin.sizeof_hand_model, host.sizeof_hand_model);
  field("sizeof(Joint)", plugin.sizeof_joint, host.sizeof_joint);
  field("sizeof(Finger)", plugin.sizeof_finger, host.sizeof_finger);
  field("sizeof(Link)", plugin.sizeof_link, host.sizeof_link);
  field("sizeof(GraspProblem)", plugin.sizeof_grasp_problem, host.sizeof_grasp_problem);
  field("sizeof(InitialGuess)", plugin.sizeof_initial_guess, host.sizeof_initial_guess);
  field("sizeof(HandPlugin)", plugin.sizeof_hand_plugin, host.sizeof_hand_plugin);
  return s.str();
}

bool validId(const char* id) {
  if (!id || !*id) return false;
  for (const char* c = id; *c; ++c)
    if (!((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '_')) return false;
  return true;
}

}  // namespace

const char* toString(PluginErrorKind kind) {
  switch (kind) {
    case PluginErrorKind::kNotAPlugin:
      return "not-a-plugin";
    case PluginErrorKind::kMissingEntryPoint:
      return "missing-entry-point";
    case PluginErrorKind::kApiVersionMismatch:
      return "api-version-mismatch";
    case PluginErrorKind::kAbiMismatch:
      return "abi-mismatch";
    case PluginErrorKind::kBadMetadata:
      return "bad-metadata";
    case PluginErrorKind::kFactoryThrew:
      return "factory-threw";
    case PluginErrorKind::kInvalidHand:
      return "invalid-hand";
    case PluginErrorKind::kDuplicateId:
      return "duplicate-id";
    case PluginErrorKind::kBadSidecar:
      return "bad-sidecar";
  }
  return "unknown";
}

std::string checkHandModel(const HandModel& h) {
  const int m = h.dofCount();
  const int nl = static_cast<int>(h.links.size());
  const int nj = static_cast<int>(h.joints.size());
  if (h.name.empty()) return "the hand has no name";
  if (nl == 0) return "the hand has no links";
  if (h.links[0].parent_joint != -1) return "links[0] (the palm) has a parent joint";
  if (h.length_unit != "m" && h.length_unit != "cm" && h.length_unit != "mm")
    return "length_unit '" + h.length_unit + "' is not m, cm or mm";
  if (h.dof_lower.size() != m || h.dof_upper.size() != m || h.default_joint_stiffness.size() != m ||
      h.default_torque_min.size() != m || h.default_torque_max.size() != m)
    return "dof_lower, dof_upper, default_joint_stiffness and default torque limits need " +
           std::to_string(m) + " values (one per dof)";
  for (int k = 0; k < m; ++k) {
    const std::string dof = "dof '" + h.dof_names[k] + "'";
    if (!(h.dof_lower(k) <= h.dof_upper(k))) return dof + ": lower limit above upper";
    if (!(h.default_joint_stiffness(k) > 0) || !std::isfinite(h.default_joint_stiffness(k)))
      return dof + ": stiffness must be positive";
    if (!(h.default_torque_min(k) >= 0) || !(h.default_torque_min(k) <= h.default_torque_max(k)))
      return dof + ": torque limits need 0 <= min <= max";
  }
  for (int j = 0; j < nj; ++j) {
    const Joint& J = h.joints[j];
    const std::string at = "joint '" + J.name + "'";
    if (J.parent_link < 0 || J.parent_link >= nl || J.child_link <= 0 || J.child_link >= nl)
      return at + ": link index out of range";
    if (J.parent_link != 0 && h.links[J.parent_link].parent_joint >= j)
      return at + ": its parent link is the child of a later joint (joints must be ordered)";
    if (J.type == JointType::kRevolute) {
      if (J.dof < 0 || J.dof >= m) return at + ": dof index out of range";
      if (!(std::abs(J.axis.norm() - 1) < 1e-9)) return at + ": axis is not a unit vector";
      if (!std::isfinite(J.multiplier) || !std::isfinite(J.offset))
        return at + ": coupling multiplier and offset must be finite";
    } else if (J.dof != -1) {
      return at + ": a fixed joint must have dof -1";
    }
  }
  if (h.fingers.empty()) return "the hand has no fingers";
  for (const Finger& f : h.fingers) {
    const std::string at = "finger '" + f.name + "'";
    if (f.tip_link <= 0 || f.tip_link >= nl) return at + ": tip link index out of range";
    if (f.joints.size() != f.links.size()) return at + ": joints and links differ in length";
    for (int j : f.joints)
      if (j < 0 || j >= nj) return at + ": joint index out of range";
    for (int d : f.dofs)
      if (d < 0 || d >= m) return at + ": dof index out of range";
    if (!(std::abs(f.contact.n_T.norm() - 1) < 1e-9)) return at + ": contact normal is not unit";
  }
  return {};
}

PluginLoadResult loadHandPlugin(const fs::path& file_in, const std::vector<fs::path>& data_dirs) {
  const fs::path file = fs::absolute(file_in).lexically_normal();
  // RTLD_LOCAL keeps one plugin's symbols (its copy of the core) from resolving another's.
  LibraryHandle lib(dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL));
  if (!lib.get()) {
    const char* why = dlerror();
    return failure(
        PluginErrorKind::kNotAPlugin, file,
        std::string("not a loadable shared library (") + (why ? why : "dlopen failed") + ")");
  }
  dlerror();
  void* symbol = dlsym(lib.get(), PREHENSILE_HAND_PLUGIN_ENTRY_SYMBOL);
  if (!symbol)
    return failure(PluginErrorKind::kMissingEntryPoint, file,
                   "a shared library but not a hand plugin (no " PREHENSILE_HAND_PLUGIN_ENTRY_SYMBOL
                   " symbol; see docs/writing-a-hand-plugin.md)");
  using EntryFunction = const PluginEntry* (*)();
  const PluginEntry* e = reinterpret_cast<EntryFunction>(symbol)();
  if (!e) return failure(PluginErrorKind::kBadMetadata, file, "the entry point returned null");
  // Only api_version is read before it matches: the rest of the struct may differ.
  if (e->api_version != kHandPluginApiVersion)
    return failure(PluginErrorKind::kApiVersionMismatch, file,
                   "built for hand plugin API version " + std::to_string(e->api_version) +
                       ", this program loads version " + std::to_string(kHandPluginApiVersion) +
                       " (rebuild the plugin against this Prehensile)");
  const std::string abi = abiDifferences(e->abi, currentAbiTag());
  if (!abi.empty())
    return failure(PluginErrorKind::kAbiMismatch, file,
                   "built with another compiler, standard library or core headers: " + abi +
                       " (rebuild it with this program's compiler and headers)");
  if (!validId(e->id))
    return failure(PluginErrorKind::kBadMetadata, file,
                   "its id must be non-empty and use only a-z, 0-9 and _");
  if (!e->create) return failure(PluginErrorKind::kBadMetadata, file, "it has no factory");

  PluginContext context{file, data_dirs};
  HandPlugin made;
  try {
    made = e->create(context);
  } catch (const std::exception& ex) {
    return failure(PluginErrorKind::kFactoryThrew, file,
                   std::string("plugin '") + e->id + "' failed to build its hand: " + ex.what());
  } catch (...) {
    return failure(PluginErrorKind::kFactoryThrew, file,
                   std::string("plugin '") + e->id + "' threw a non-standard exception");
  }
  if (const std::string bad = checkHandModel(made.hand); !bad.empty())
    return failure(PluginErrorKind::kInvalidHand, file,
                   std::string("plugin '") + e->id + "' built an invalid hand: " + bad);
  for (const NamedPosture& p : made.postures) {
    const std::string at = std::string("plugin '") + e->id + "': posture '" + p.name + "'";
    if (p.q.size() != made.hand.dofCount())
      return failure(PluginErrorKind::kInvalidHand, file,
                     at + " has " + std::to_string(p.q.size()) + " values, the hand has " +
                         std::to_string(made.hand.dofCount()) + " dofs");
    for (int k = 0; k < p.q.size(); ++k)
      if (!(p.q(k) >= made.hand.dof_lower(k) && p.q(k) <= made.hand.dof_upper(k)))
        return failure(PluginErrorKind::kInvalidHand, file,
                       at + ": " + made.hand.dof_names[k] + " outside its limits");
  }

  auto entry = std::make_unique<HandEntry>();
  entry->id = e->id;
  entry->display_name = e->display_name ? e->display_name : e->id;
  entry->version = e->version ? e->version : "";
  entry->description = e->description ? e->description : "";
  entry->source = HandSource::kPlugin;
  entry->file = file;
  entry->hand = std::make_shared<const HandModel>(std::move(made.hand));
  entry->initial_guess = std::move(made.initial_guess);
  entry->postures = std::move(made.postures);
  lib.release();
  PluginLoadResult r;
  r.entry = std::move(entry);
  return r;
}

fs::path PluginContext::findData(const fs::path& relative) const {
  std::vector<fs::path> dirs;
  if (!plugin_file.empty()) dirs.push_back(plugin_file.parent_path());
  dirs.insert(dirs.end(), data_dirs.begin(), data_dirs.end());
  std::string searched;
  for (const fs::path& d : dirs) {
    std::error_code ec;
    const fs::path candidate = d / relative;
    if (fs::exists(candidate, ec)) return fs::absolute(candidate).lexically_normal();
    searched += (searched.empty() ? "" : ", ") + d.string();
  }
  throw std::runtime_error(relative.string() + " not found (searched " + searched + ")");
}

}  // namespace prehensile::plugin
