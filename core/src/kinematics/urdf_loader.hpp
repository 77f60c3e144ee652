#pragma once
// Internal: reads a URDF into the plain structures of hand_model.hpp, so that urdfdom and
// console_bridge stay inside urdf_loader.cpp. Not installed.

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
};

/// Parses the URDF at `urdf_path`. `display_path` is the name used in error messages.
/// @throws std::runtime_error "<display_path>: <what>": unreadable file, malformed URDF (with
/// urdfdom's reason), prismatic/floating/planar joints, zero or non-finite axes and origins,
/// lower > upper, unresolvable mesh file names.
UrdfTree readUrdf(const std::filesystem::path& urdf_path, const std::string& display_path);

}  // namespace prehensile::internal
