#pragma once
// Choosing a view direction that shows what matters: candidate directions on a sphere about
// the subject (more of them near a preferred direction) are scored by how much of a set of
// weighted target points (a grasp's contact points and fingertips) a camera framed on the
// scene from there sees, unhidden by occluding triangles (the palm and the object), and the
// best one is kept. A ray test on the CPU: the choice needs no GL context, so a scene builder
// makes it once and every renderer of the scene gets the same view.

#include <Eigen/Core>
#include <vector>

#include "prehensile/render/raycast.hpp"

namespace prehensile::render {

struct ViewTarget {
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  double weight = 1.0;
  /// The target is a marker of this radius: its point nearest the eye counts (a contact
  /// marker half in the object is seen when its outer half is).
  double radius = 0.0;
};

struct ViewChoiceOptions {
  /// Directions spread evenly over the whole sphere (about 14 degrees apart).
  int sphere_directions = 200;
  /// Rings of directions about the preferred one, `ring_step_deg` apart, `ring_directions`
  /// each.
  int rings = 3;
  int ring_directions = 8;
  double ring_step_deg = 15.0;
  /// A target is seen when the ray from it to the eye passes. Rays from it to four points
  /// about the eye, this fraction of the eye's distance to the right, left, up and down, tell
  /// how clearly: a target seen only just past an edge would hide when the picture is framed
  /// a little otherwise (another aspect ratio, beside the legend).
  double eye_spread = 0.1;
  /// Added to the score times the weighted fraction of those rays that pass (none for a
  /// target whose ray to the eye is blocked).
  double clearness = 0.5;
  /// Added to the score times the cosine of the angle to the preferred direction.
  /// clearness + 2 preference stays below the smallest target weight: these two only decide
  /// between directions that see the same targets.
  double preference = 0.2;
  /// The framing the score is taken for (as the presets frame a picture).
  double fov_y_deg = 30.0;
  double aspect = 4.0 / 3.0;
  double margin = 1.08;
};

struct ViewScore {
  Eigen::Vector3d forward = Eigen::Vector3d::UnitY();  ///< Unit, from the eye to the target.
  int visible = 0;   ///< Targets inside the picture and not hidden.
  int in_frame = 0;  ///< Targets inside the picture.
  double visible_weight = 0.0;
  double clear_fraction = 0.0;  ///< Weighted fraction of the rays to and about the eye that pass.
  /// visible_weight + clearness x clear_fraction + preference x cos(angle to the preferred
  /// direction).
  double score = 0.0;
};

/// The candidates: the preferred direction first, its rings, then the sphere's directions.
std::vector<Eigen::Vector3d> candidateViewDirections(const Eigen::Vector3d& preferred,
                                                     const ViewChoiceOptions& options = {});

/// How well a camera looking along `forward` (framed on `framing_points`, picture-up
/// viewUp(forward)) sees the targets past `occluders` (see ViewChoiceOptions).
/// @pre framing_points is not empty.
ViewScore scoreViewDirection(const Eigen::Vector3d& forward, const std::vector<ViewTarget>& targets,
                             const TriangleTree& occluders,
                             const std::vector<Eigen::Vector3d>& framing_points,
                             const Eigen::Vector3d& preferred,
                             const ViewChoiceOptions& options = {});

/// The best-scoring candidate; the first of equal ones (the preferred direction wins ties).
/// @pre framing_points is not empty.
ViewScore chooseViewDirection(const std::vector<ViewTarget>& targets, const TriangleTree& occluders,
                              const std::vector<Eigen::Vector3d>& framing_points,
                              const Eigen::Vector3d& preferred,
                              const ViewChoiceOptions& options = {});

}  // namespace prehensile::render
