#pragma once
// The public hand plugin API, version 1: everything a compiled hand plugin includes.
//
// A hand plugin is a shared library with one `extern "C"` entry point,
// `prehensile_hand_plugin_entry()`, returning a static PluginEntry: plain C data (API
// version, ABI tag, id, display name, version) that the host reads before it runs any of the
// plugin's code, and a factory that builds a HandPlugin: the HandModel plus optional hooks.
//
//   prehensile::plugin::HandPlugin makeMyHand(const prehensile::plugin::PluginContext& ctx) {
//     prehensile::plugin::HandPlugin plugin;
//     plugin.hand = prehensile::loadHand(ctx.findData("hands/my_hand/my_hand.hand.json"));
//     return plugin;
//   }
//   PREHENSILE_HAND_PLUGIN("my_hand", "My hand", "1.0.0", "A two-finger gripper", makeMyHand)
//
// The factory's output holds C++ objects (std::vector, Eigen, std::function), so the plugin
// and the host must be built with the same compiler, standard library and core headers. The
// host checks this with the AbiTag below, filled in by the plugin's own compilation of this
// header, and rejects a mismatch before calling the factory. See docs/writing-a-hand-plugin.md.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "prehensile/core/kinematics/hand_model.hpp"
#include "prehensile/core/optim/grasp_problem.hpp"

namespace prehensile::plugin {

/// Version of this API. The host loads only plugins built against the same version; bump it
/// whenever PluginEntry, PluginContext or HandPlugin change.
inline constexpr std::uint32_t kHandPluginApiVersion = 1;

/// Revision of the layouts of the core types a plugin hands over (HandModel and its parts,
/// GraspProblem, InitialGuess). Bump it with any change to those structs that sizeof alone
/// might not catch (reordered members of equal size).
inline constexpr std::uint32_t kCoreLayoutRevision = 1;

/// What must agree between plugin and host for C++ objects to cross the library boundary.
/// Plain C data; every member is compared, and a mismatch is reported field by field.
struct AbiTag {
  std::uint32_t core_layout_revision;
  std::uint32_t compiler;  ///< 1 GCC, 2 Clang, 0 other
  std::uint32_t compiler_major;
  std::uint32_t stdlib;         ///< 1 libstdc++ (new std::string ABI), 2 libstdc++ (old), 3 libc++
  std::uint32_t stdlib_debug;   ///< _GLIBCXX_DEBUG or _LIBCPP_DEBUG changes container layouts
  std::uint32_t eigen_version;  ///< world * 10000 + major * 100 + minor
  std::uint32_t eigen_max_align_bytes;  ///< depends on -march (SSE, AVX)
  std::uint32_t sizeof_hand_model;
  std::uint32_t sizeof_joint;
  std::uint32_t sizeof_finger;
  std::uint32_t sizeof_link;
  std::uint32_t sizeof_grasp_problem;
  std::uint32_t sizeof_initial_guess;
  std::uint32_t sizeof_hand_plugin;
};

struct PluginContext;
struct HandPlugin;

/// The plugin's factory: builds the hand. May throw (std::exception); the host reports the
/// message and goes on without this plugin. Called once per scan, from one thread.
using HandPluginFactory = HandPlugin (*)(const PluginContext& context);

/// What `prehensile_hand_plugin_entry()` returns: a pointer to a static object of this type.
/// `api_version` stays the first member in every version, so that a host can reject a plugin
/// of another version without reading further.
struct PluginEntry {
  std::uint32_t api_version;
  AbiTag abi;
  const char* id;            ///< Unique, [a-z0-9_]+, used in problem files ("hand": "<id>")
  const char* display_name;  ///< For people, e.g. "Schunk Anthropomorphic Hand"
  const char* version;       ///< The plugin's own version, e.g. "1.0.0"
  const char* description;   ///< One line
  HandPluginFactory create;
};

/// A pose of the hand with a name ("open", "pinch"): one value per dof of the HandModel, in
/// dof order, inside the dof limits (checked by the host).
struct NamedPosture {
  std::string name;
  Eigen::VectorXd q;  ///< rad
  std::string description;
};

/// What the factory returns. Only `hand` is required; empty hooks mean "use the generic
/// behaviour". Hooks must not capture pointers into the factory's stack (they outlive it),
/// and may run on several solver threads at once.
struct HandPlugin {
  /// The hand. Usually `prehensile::loadHand(sidecar)`, possibly edited in code (for example
  /// linear couplings that the URDF does not state, through Joint::dof, multiplier and
  /// offset). Checked by the host against HandModel's invariants.
  HandModel hand;
  /// Hand-specific starting points for the solver (GraspProblem::initial_guess), set on every
  /// problem that uses this hand.
  InitialGuessFunction initial_guess;
  /// Named postures, listed by `prehensile-cli hands --verbose` and offered by the GUI.
  std::vector<NamedPosture> postures;
};

/// Plain data the host gives the factory.
struct PluginContext {
  std::filesystem::path plugin_file;  ///< The shared library being loaded (absolute)
  /// The host's data folders (PREHENSILE_DATA, then the shipped data), where hands/... live.
  std::vector<std::filesystem::path> data_dirs;

  /// The first existing `dir / relative` over: the plugin's own folder, then data_dirs.
  /// @throws std::runtime_error listing the folders searched.
  std::filesystem::path findData(const std::filesystem::path& relative) const;
};

/// The AbiTag of the code that includes this header (the plugin's, or the host's).
constexpr AbiTag currentAbiTag() {
  AbiTag t{};
  t.core_layout_revision = kCoreLayoutRevision;
#if defined(__clang__)
  t.compiler = 2;
  t.compiler_major = __clang_major__;
#elif defined(__GNUC__)
  t.compiler = 1;
  t.compiler_major = __GNUC__;
#endif
#if defined(_LIBCPP_VERSION)
  t.stdlib = 3;
#elif defined(__GLIBCXX__)
  t.stdlib = _GLIBCXX_USE_CXX11_ABI ? 1 : 2;
#endif
#if defined(_GLIBCXX_DEBUG) || defined(_LIBCPP_DEBUG)
  t.stdlib_debug = 1;
#endif
  t.eigen_version = EIGEN_WORLD_VERSION * 10000 + EIGEN_MAJOR_VERSION * 100 + EIGEN_MINOR_VERSION;
  t.eigen_max_align_bytes = EIGEN_MAX_ALIGN_BYTES;
  t.sizeof_hand_model = sizeof(HandModel);
  t.sizeof_joint = sizeof(Joint);
  t.sizeof_finger = sizeof(Finger);
  t.sizeof_link = sizeof(Link);
  t.sizeof_grasp_problem = sizeof(GraspProblem);
  t.sizeof_initial_guess = sizeof(InitialGuess);
  t.sizeof_hand_plugin = sizeof(HandPlugin);
  return t;
}

}  // namespace prehensile::plugin

/// The entry point's name, for the host's dlsym.
#define PREHENSILE_HAND_PLUGIN_ENTRY_SYMBOL "prehensile_hand_plugin_entry"

#define PREHENSILE_PLUGIN_EXPORT __attribute__((visibility("default")))

/// Defines the entry point of a hand plugin: one line per plugin, in one .cpp file.
/// `factory` is a function `HandPlugin f(const PluginContext&)`.
#define PREHENSILE_HAND_PLUGIN(id, display_name, version, description, factory) \
  extern "C" PREHENSILE_PLUGIN_EXPORT const ::prehensile::plugin::PluginEntry*  \
  prehensile_hand_plugin_entry() {                                              \
    static const ::prehensile::plugin::PluginEntry entry{                       \
        ::prehensile::plugin::kHandPluginApiVersion,                            \
        ::prehensile::plugin::currentAbiTag(),                                  \
        id,                                                                     \
        display_name,                                                           \
        version,                                                                \
        description,                                                            \
        &factory};                                                              \
    return &entry;                                                              \
  }
