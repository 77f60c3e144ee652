#pragma once
// A first sidecar for a URDF hand: what `prehensile-cli hand import` writes. Everything it
// cannot read from the URDF it guesses, and says so (ImportedHand::notes), for the user to
// check (by eye: `prehensile-cli hand show`) and edit.

#include <filesystem>
#include <string>
#include <vector>

#include "prehensile/core/kinematics/hand_model.hpp"

namespace prehensile {

struct HandImportOptions {
  std::string name;         ///< Hand name; empty: the URDF file's stem.
  std::string length_unit;  ///< "m", "cm" or "mm"; empty: guessed from the hand's size.
  PackagePaths packages;    ///< For the URDF's package:// meshes.
};

struct ImportedHand {
  std::string name;
  std::string sidecar_json;  ///< A "prehensile-hand/1" sidecar (its "urdf" relative to `dir`).
  std::string problem_json;  ///< A problem for it: a sphere sized to the hand, pads, PCWF.
  std::vector<std::string> notes;  ///< What was guessed, finger by finger.
};

/// Reads `urdf` and guesses a sidecar to be written in folder `dir`:
///  - palm: the URDF root; fingers: one per leaf link reached through a revolute joint, in
///    the URDF's order, named after the leaf (its tip link);
///  - distal direction of a tip: the principal axis of its geometry, pointing away from the
///    joint (the previous phalanx's direction when the geometry has no clear axis);
///  - contact point and normal: the tip geometry's extreme along that direction; a pad: the
///    sphere through the geometry near it, centred on the axis (45 degrees either way);
///  - length unit: from the hand's size (a hand spans 0.05 to 0.5 m);
///  - joint stiffness 3 N times the longest finger's length per radian, torque minimum
///    0.05 N and maximum 10 N times that length (or the URDF's effort, read in N m).
/// @throws std::runtime_error for a URDF that does not load, or has no finger.
ImportedHand importHand(const std::filesystem::path& urdf, const std::filesystem::path& dir,
                        const HandImportOptions& options = {});

}  // namespace prehensile
