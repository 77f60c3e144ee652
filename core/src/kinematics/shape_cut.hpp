#pragma once
// What a fingertip's exclusion leaves of its tip link's collision shapes (clearance.hpp,
// defaultTipExclusion): one rule for the solver's non-penetration rows and the post-check,
// so that the two measure the same geometry.

#include <Eigen/Core>
#include <vector>

#include "prehensile/core/kinematics/hand_model.hpp"

namespace prehensile::internal {

/// The part of `shapes` (link frame) on the near side of the plane {x : x . axis = keep_below},
/// axis unit. Cylinders, capsules and boxes with an axis along `axis` are shortened (a capsule
/// cut within its near end cap keeps the largest sphere inside what is left of it), a sphere
/// across the plane becomes the largest sphere inside its kept cap, a mesh hull is clipped
/// and its hull recomputed; other shapes are kept whole unless wholly beyond.
std::vector<LinkShape> cutShapesAtPlane(const std::vector<LinkShape>& shapes,
                                        const Eigen::Vector3d& axis, double keep_below);

}  // namespace prehensile::internal
