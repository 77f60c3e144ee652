#pragma once
// Cameras for grasp pictures: named presets framed automatically on the scene, or an explicit
// pose. The world is z-up (planar hands move in the x-y plane, so "top" shows their plane).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

namespace prehensile::render {

/// An axis-aligned box. Empty (lower > upper) until a point is added.
struct Bounds {
  Eigen::Vector3d lower = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d upper = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());

  bool empty() const { return (lower.array() > upper.array()).any(); }
  void extend(const Eigen::Vector3d& p) {
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  void extend(const Bounds& other) {
    if (!other.empty()) {
      extend(other.lower);
      extend(other.upper);
    }
  }
  Eigen::Vector3d center() const { return 0.5 * (lower + upper); }
  /// Half the diagonal; 0 for an empty box.
  double radius() const { return empty() ? 0.0 : 0.5 * (upper - lower).norm(); }
};

/// Named views. front: from -y looking along +y; side: from +x; top: from +z looking down
/// with +y up in the picture; iso: from (+1, -1, +1). grasp: depends on the grasp shown, from
/// the object's side towards the palm and from above at an angle (graspViewDirection()), so
/// that the palm does not hide the fingers and the object; for a planar hand, top. Iso when
/// the scene has no grasp.
enum class ViewPreset { kFront, kSide, kTop, kIso, kGrasp };

/// The world-fixed presets, the four tiles of a contact sheet.
inline constexpr std::array<ViewPreset, 4> kAllViewPresets = {ViewPreset::kFront, ViewPreset::kSide,
                                                              ViewPreset::kTop, ViewPreset::kIso};
/// Every preset, in the order their names are listed.
inline constexpr std::array<ViewPreset, 5> kNamedViewPresets = {
    ViewPreset::kFront, ViewPreset::kSide, ViewPreset::kTop, ViewPreset::kIso, ViewPreset::kGrasp};

std::string_view toString(ViewPreset preset);
/// "front", "side", "top", "iso" or "grasp".
/// @throws std::invalid_argument naming the text and listing the known presets.
ViewPreset parseViewPreset(std::string_view name);

/// A perspective camera. Lengths in the scene's unit.
struct Camera {
  Eigen::Vector3d eye = Eigen::Vector3d(0, -5, 0);
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  double fov_y_deg = 30.0;  ///< Vertical field of view.
  /// Clip distances; 0 lets resolveCamera() derive them from the scene's extent.
  double z_near = 0.0;
  double z_far = 0.0;
  /// Off-axis shift of the picture, in normalised device units (2 = the picture's width or
  /// height): the view direction lands at (0.5 + x/2, 0.5 - y/2) of the picture. Used to
  /// frame the subject beside the legend without tilting the view.
  Eigen::Vector2d lens_shift = Eigen::Vector2d::Zero();
};

/// A rectangle of the picture in normalised device coordinates (x right, y up, -1..1).
struct PictureRegion {
  double x0 = -1.0, y0 = -1.0, x1 = 1.0, y1 = 1.0;
};

/// What a scene asks for: a preset framed on the scene at render time (the framing depends on
/// the picture's aspect ratio), or an explicit pose when `pose` is set.
struct CameraSpec {
  ViewPreset preset = ViewPreset::kIso;
  std::optional<Camera> pose;
  /// The grasp preset's view direction, set by the scene builder from the grasp drawn.
  std::optional<Eigen::Vector3d> grasp_forward;
  double fov_y_deg = 30.0;  ///< For presets.
  double margin = 1.08;     ///< For presets: > 1 leaves a border around the framed points.
};

/// Unit view direction (from the eye towards the target) and picture-up vector of a preset.
/// The grasp preset gives iso's here; resolveCamera() uses CameraSpec::grasp_forward.
void presetDirection(ViewPreset preset, Eigen::Vector3d& forward, Eigen::Vector3d& up);

/// The grasp preset's view direction: towards `palm` from `grasp_centre` (so that the palm is
/// behind what it holds), turned 40 degrees to come from above and 30 degrees about that, so
/// that depth reads. Iso's direction when the two points (nearly) coincide.
Eigen::Vector3d graspViewDirection(const Eigen::Vector3d& palm,
                                   const Eigen::Vector3d& grasp_centre);
/// The picture-up vector for a view direction: world z, or world y when looking (nearly)
/// straight up or down.
Eigen::Vector3d viewUp(const Eigen::Vector3d& forward);

/// A camera looking along `forward` that shows every point of `points` inside `region` of a
/// picture of the given aspect ratio (width / height), centred on their projection there.
/// @pre points non-empty, forward and up not parallel, region not empty.
Camera framePoints(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& forward,
                   const Eigen::Vector3d& up, double fov_y_deg, double aspect, double margin = 1.08,
                   const PictureRegion& region = {});

/// The concrete camera for a spec: presets framed on `framing_points` inside `region`; clip
/// distances left at 0 are set so that everything in `all_bounds` is visible.
Camera resolveCamera(const CameraSpec& spec, const std::vector<Eigen::Vector3d>& framing_points,
                     const Bounds& all_bounds, double aspect, const PictureRegion& region = {});

/// World-to-camera (OpenGL convention: camera looks along -z).
Eigen::Matrix4d viewMatrix(const Camera& camera);
/// OpenGL perspective projection. @pre camera.z_near > 0, camera.z_far > camera.z_near.
Eigen::Matrix4d projectionMatrix(const Camera& camera, double aspect);

/// Where p_W lands in a width x height picture, in pixels from the top-left corner
/// (x right, y down, pixel centres at +0.5). nullopt when the point is behind the camera.
std::optional<Eigen::Vector2d> projectToPixel(const Camera& camera, int width, int height,
                                              const Eigen::Vector3d& p_W);

}  // namespace prehensile::render
