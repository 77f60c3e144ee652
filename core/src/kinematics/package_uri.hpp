#pragma once
// `package://NAME/path` URIs, as ROS URDFs reference their meshes: where package NAME lives
// (PackagePaths, hand_model.hpp).

#include <filesystem>
#include <string>

#include "prehensile/core/kinematics/hand_model.hpp"

namespace prehensile::internal {

/// The file a `package://NAME/path` URI names, for a URDF in `urdf_dir`. The file need not
/// exist (the caller checks it and says so).
/// @throws std::runtime_error for a malformed URI, or when no package NAME is found: the
/// message lists where it looked and how to point at it.
std::filesystem::path resolvePackageUri(const std::string& uri,
                                        const std::filesystem::path& urdf_dir,
                                        const PackagePaths& packages);

/// The <name> of the package.xml in `folder`; empty if there is none or it has no name.
std::string packageXmlName(const std::filesystem::path& folder);

}  // namespace prehensile::internal
