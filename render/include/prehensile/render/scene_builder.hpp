#pragma once
// Builds the picture of a kinestatic grasp (Rosales et al., ICRA 2012): the object, the hand
// at its touching (black), grasping (green) and reference (blue) configurations, contact
// points, normals, forces and friction cones, the palm frame, a ground grid and a legend.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "prehensile/core/kinematics/hand_model.hpp"
#include "prehensile/core/object/parametric_surface.hpp"
#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/optim/grasp_solution.hpp"
#include "prehensile/render/scene.hpp"

namespace prehensile::render {

enum class HandConfiguration { kTouching, kGrasping, kReference };

std::string_view toString(HandConfiguration configuration);
/// "touching", "grasping" or "reference".
/// @throws std::invalid_argument naming the text and listing the known names.
HandConfiguration parseHandConfiguration(std::string_view name);
/// The paper's colours: touching black (drawn dark grey so it still shades), grasping green,
/// reference blue. Alpha 1.
Color configurationColor(HandConfiguration configuration);

struct GraspSceneOptions {
  /// Drawn in this order; each at most once.
  std::vector<HandConfiguration> configurations = {
      HandConfiguration::kTouching, HandConfiguration::kGrasping, HandConfiguration::kReference};
  /// Alpha per configuration, indexed by HandConfiguration. The reference hand usually sits
  /// inside the object, so it is the most transparent.
  std::array<float, 3> configuration_alpha = {1.0f, 0.6f, 0.35f};
  /// When both are drawn, the touching hand's moving links are drawn this much smaller about
  /// each shape's centre: the two configurations nearly coincide, and a slightly smaller copy
  /// inside the grasping hand reads as one hand tinted dark where they agree, instead of
  /// black and green fighting for depth in facet-sized patches. 1: same size.
  double touching_scale = 0.97;
  bool show_object = true;
  float object_alpha = 0.55f;  ///< 1: opaque.
  Color object_color{0.93f, 0.62f, 0.32f, 1.0f};
  bool show_contacts = true;  ///< Points on the object and their outward normals.
  bool show_forces = true;    ///< Finger-on-object forces, arrows starting at the contact.
  bool show_cones = true;     ///< Friction cones (half-angle atan(mu)), apex at the contact.
  /// true: forces and cones drawn into the object (the cone of admissible finger forces about
  /// the inward normal), seen through the translucent object. false: mirrored outside, with
  /// each arrow ending at its contact; clearer for thin planar fingers, but hidden inside
  /// fat fingertips.
  bool wrench_inside = true;
  /// Contact regions narrower than their whole patch, drawn on the object in each finger's
  /// colour (GraspProblem overload only: the regions come from the problem).
  bool show_regions = true;
  float region_alpha = 0.85f;
  bool show_palm_axes = true;
  bool show_grid = true;
  bool show_legend = true;
  int object_resolution = 64;  ///< ParametricSurface::tessellate resolution.
  int shape_segments = 32;     ///< Around cylinders, capsules and spheres of the links.
  /// Length of the largest force arrow, in the hand's length unit; 0: 0.7 x the object's
  /// bounding radius.
  double max_force_length = 0.0;
  /// Height of the friction cones; 0: 0.45 x the object's bounding radius.
  double cone_height = 0.0;
  /// The grasp preset's direction (CameraSpec::grasp_forward, non-planar hands): true, the
  /// candidate direction (view_choice.hpp; near graspViewDirection() preferred) from which the
  /// most contact points and fingertips are in the picture and not hidden by the palm or the
  /// object; false, graspViewDirection() itself.
  bool choose_grasp_view = true;
  CameraSpec camera;
};

/// Adds the links of `hand` at dof values q, with the palm at X_WP, as instances of `color`
/// tagged `group`. Link geometry is the visual shapes, or the collision shapes when a link has
/// no drawable visual; mesh shapes are read from their files (flat shaded), and one that
/// cannot be read is skipped (counted in the return value).
/// @pre q.size() == hand.dofCount().
/// @return the number of mesh shapes skipped.
int addHand(Scene& scene, const HandModel& hand, const Eigen::Isometry3d& X_WP,
            const Eigen::VectorXd& q, const Color& color, const std::string& group,
            int shape_segments = 24);

/// The whole grasp picture. `friction[c]` is mu of contact c (missing entries: no cone).
/// `object` may be null (no object drawn; scales then come from the hand).
/// @throws std::invalid_argument when a joint vector does not match hand.dofCount().
Scene buildGraspScene(const HandModel& hand, const ParametricSurface* object,
                      const GraspSolution& solution, const std::vector<double>& friction,
                      const GraspSceneOptions& options = {});

/// The instances that may hide a contact from the grasp view: the palm's (link 0) and the
/// object's.
std::vector<int> graspOccluders(const Scene& scene);

/// The colour of contact region c (a fixed palette, distinct from the configurations').
Color regionColor(int contact);

/// Same, taking the hand, object and friction coefficients from the problem, and drawing the
/// contact regions. When the problem puts the reference hand on synergies and the solution
/// carries their coordinates (synergy_z), the legend gets a bar per synergy: its name, value
/// and range (Scene::legend_bars), from the problem's basis or, when the problem has none (as
/// read from a solution file), the first synergies of the hand's sidecar.
/// @throws std::invalid_argument when the problem has no hand.
Scene buildGraspScene(const GraspProblem& problem, const GraspSolution& solution,
                      const GraspSceneOptions& options = {});

/// A grid of lines in the plane z = `z`, covering `bounds` (x-y) with a margin, at a round
/// spacing (1, 2 or 5 times a power of ten) giving about ten cells.
LineSet makeGroundGrid(const Bounds& bounds, double z, const Color& color);

}  // namespace prehensile::render
