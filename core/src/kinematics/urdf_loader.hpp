#pragma once
// Internal: reads a URDF into the plain structures of hand_model.hpp, so that urdfdom and
// console_bridge stay inside urdf_loader.cpp. Not installed.

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "prehensile/core/kinematics/hand_model.hpp"

namespace prehensile::internal {

/// A URDF <mimic> element, by joint name (resolved to a dof later, in loadHand).
struct UrdfMimic {
  std::string joint;
  double multiplier = 1.0;
  double offset = 0.0;
};

/// The URDF tree in HandModel form, before the sidecar assigns dofs.
///
/// links[0] is the URDF root; each joint's parent link comes before its child link (depth
/// first); Link::parent_joint and Joint::parent_link / child_link index these vectors.
/// Joint::dof is -1 everywhere; limits are filled (continuous joints get [-pi, pi]).
struct UrdfTree {
  std::vector<Link> links;
  std::vector<Joint> joints;
  std::vector<std::optional<UrdfMimic>> mimic;  ///< Per joint; only revolute joints keep one.
  std::vector<bool> continuous;                 ///< Per joint.
  std::vector<double> effort;                   ///< Per joint: <limit effort>, 0 if none.
};

/// More links or joints than this are refused (hands have a few dozen).
inline constexpr std::size_t kMaxUrdfLinks = 1000;
/// Geometry sizes, mesh scale factors and origin coordinates beyond this magnitude are
/// refused, in the URDF's own unit (1e6 mm is a kilometre).
inline constexpr double kMaxUrdfLength = 1e6;

/// Parses URDF text; mesh file names are resolved against `urdf_dir`, package:// URIs
/// through `packages` (package_uri.hpp). `display_path` names
/// the file in error messages.
/// @throws std::runtime_error "<display_path>: <what>": malformed URDF (with urdfdom's
/// reason), more than kMaxUrdfLinks links, a link with two parents or a joint loop,
/// prismatic/floating/planar joints, zero or non-finite axes, non-finite or absurd origins
/// and sizes, lower > upper, missing or non-regular mesh files.
UrdfTree parseUrdf(const std::string& xml, const std::filesystem::path& urdf_dir,
                   const std::string& display_path, const PackagePaths& packages = {});

/// Reads the URDF at `urdf_path` (at most 256 MiB, a regular file) and parses it.
/// @throws std::runtime_error "<display_path>: <what>", as parseUrdf or for an unreadable file.
UrdfTree readUrdf(const std::filesystem::path& urdf_path, const std::string& display_path,
                  const PackagePaths& packages = {});

}  // namespace prehensile::internal
