#include "prehensile/render/camera.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace prehensile::render {

namespace {

constexpr double kPi = 3.14159265358979323846;

double tanHalf(double fov_deg) { return std::tan(0.5 * fov_deg * kPi / 180.0); }

// Right-handed camera basis: x right, y up, z towards the viewer.
Eigen::Matrix3d cameraBasis(const Eigen::Vector3d& forward, const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = forward.normalized();
  const Eigen::Vector3d r = f.cross(up).normalized();
  const Eigen::Vector3d u = r.cross(f);
  Eigen::Matrix3d R;
  R.row(0) = r.transpose();
  R.row(1) = u.transpose();
  R.row(2) = -f.transpose();
  return R;
}

}  // namespace

std::string_view toString(ViewPreset preset) {
  switch (preset) {
    case ViewPreset::kFront:
      return "front";
    case ViewPreset::kSide:
      return "side";
    case ViewPreset::kTop:
      return "top";
    case ViewPreset::kIso:
      return "iso";
    case ViewPreset::kGrasp:
      return "grasp";
  }
  return "iso";
}

ViewPreset parseViewPreset(std::string_view name) {
  std::string known;
  for (ViewPreset preset : kNamedViewPresets) {
    if (name == toString(preset)) return preset;
    known += (known.empty() ? "" : ", ") + std::string(toString(preset));
  }
  throw std::invalid_argument("unknown view '" + std::string(name) + "' (known: " + known + ")");
}

void presetDirection(ViewPreset preset, Eigen::Vector3d& forward, Eigen::Vector3d& up) {
  up = Eigen::Vector3d::UnitZ();
  switch (preset) {
    case ViewPreset::kFront:
      forward = Eigen::Vector3d::UnitY();
      break;
    case ViewPreset::kSide:
      forward = -Eigen::Vector3d::UnitX();
      break;
    case ViewPreset::kTop:
      forward = -Eigen::Vector3d::UnitZ();
      up = Eigen::Vector3d::UnitY();
      break;
    case ViewPreset::kIso:
    case ViewPreset::kGrasp:
      forward = Eigen::Vector3d(-1.0, 1.0, -1.0).normalized();
      break;
  }
}

Eigen::Vector3d graspViewDirection(const Eigen::Vector3d& palm,
                                   const Eigen::Vector3d& grasp_centre) {
  const Eigen::Vector3d towards_palm = palm - grasp_centre;
  const double distance = towards_palm.norm();
  if (!(distance > 1e-9 * std::max(1.0, palm.norm()))) {
    Eigen::Vector3d forward, up;
    presetDirection(ViewPreset::kIso, forward, up);
    return forward;
  }
  const Eigen::Vector3d a = towards_palm / distance;
  // The direction perpendicular to a that points most downwards: tilting towards it puts the
  // eye above the grasp. When a is vertical, any horizontal direction serves.
  Eigen::Vector3d down = -Eigen::Vector3d::UnitZ() + a.z() * a;
  if (down.norm() < 1e-6) down = Eigen::Vector3d::UnitY() - a.y() * a;
  down.normalize();
  const Eigen::Vector3d aside = a.cross(down);
  const double tilt = 40.0 * kPi / 180.0, turn = 30.0 * kPi / 180.0;
  return (std::cos(tilt) * a + std::sin(tilt) * (std::cos(turn) * down + std::sin(turn) * aside))
      .normalized();
}

Eigen::Vector3d viewUp(const Eigen::Vector3d& forward) {
  return std::abs(forward.normalized().z()) > 0.99 ? Eigen::Vector3d::UnitY()
                                                   : Eigen::Vector3d::UnitZ();
}

Camera framePoints(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& forward,
                   const Eigen::Vector3d& up, double fov_y_deg, double aspect, double margin,
                   const PictureRegion& region) {
  const Eigen::Matrix3d R = cameraBasis(forward, up);
  // Fit the region's half-size about the view axis, then shift the lens to its centre.
  const double ty = tanHalf(fov_y_deg) / margin * 0.5 * (region.y1 - region.y0);
  const double tx = tanHalf(fov_y_deg) / margin * aspect * 0.5 * (region.x1 - region.x0);

  // Start from the box centre; then re-centre on the projected extent, which a perspective
  // view shifts when the subject is deeper on one side. Two passes settle it closely.
  Eigen::Vector3d lower = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d upper = -lower;
  for (const auto& p : points) {
    lower = lower.cwiseMin(p);
    upper = upper.cwiseMax(p);
  }
  Eigen::Vector3d target = 0.5 * (lower + upper);
  double distance = 1.0;
  for (int pass = 0; pass < 3; ++pass) {
    // Distance so that every point fits: |x| <= (d - z) tan, z towards the viewer.
    distance = 0.0;
    for (const auto& p : points) {
      const Eigen::Vector3d c = R * (p - target);
      distance = std::max(distance, std::abs(c.x()) / tx + c.z());
      distance = std::max(distance, std::abs(c.y()) / ty + c.z());
    }
    distance = std::max(distance, 1e-6);
    if (pass == 2) break;
    // Projected extent at this distance, in normalised picture coordinates.
    double x_lo = 1e300, x_hi = -1e300, y_lo = 1e300, y_hi = -1e300;
    for (const auto& p : points) {
      const Eigen::Vector3d c = R * (p - target);
      const double depth = std::max(distance - c.z(), 1e-9);
      x_lo = std::min(x_lo, c.x() / depth);
      x_hi = std::max(x_hi, c.x() / depth);
      y_lo = std::min(y_lo, c.y() / depth);
      y_hi = std::max(y_hi, c.y() / depth);
    }
    // Moving the target sideways by s shifts a point at the framing depth by s / distance.
    target += R.row(0).transpose() * (0.5 * (x_lo + x_hi) * distance) +
              R.row(1).transpose() * (0.5 * (y_lo + y_hi) * distance);
  }

  Camera camera;
  camera.target = target;
  camera.eye = target - forward.normalized() * distance;
  camera.up = R.row(1).transpose();
  camera.fov_y_deg = fov_y_deg;
  camera.lens_shift = Eigen::Vector2d(0.5 * (region.x0 + region.x1), 0.5 * (region.y0 + region.y1));
  return camera;
}

Camera resolveCamera(const CameraSpec& spec, const std::vector<Eigen::Vector3d>& framing_points,
                     const Bounds& all_bounds, double aspect, const PictureRegion& region) {
  Camera camera;
  if (spec.pose) {
    camera = *spec.pose;
  } else {
    if (framing_points.empty()) {
      throw std::invalid_argument("cannot frame an empty scene: give an explicit camera pose");
    }
    Eigen::Vector3d forward, up;
    presetDirection(spec.preset, forward, up);
    if (spec.preset == ViewPreset::kGrasp && spec.grasp_forward &&
        spec.grasp_forward->allFinite() && spec.grasp_forward->norm() > 0.0) {
      forward = spec.grasp_forward->normalized();
      up = viewUp(forward);
    }
    camera = framePoints(framing_points, forward, up, spec.fov_y_deg, aspect, spec.margin, region);
  }
  if (camera.z_near <= 0.0 || camera.z_far <= camera.z_near) {
    const Eigen::Vector3d f = (camera.target - camera.eye).normalized();
    double nearest = std::numeric_limits<double>::infinity(), farthest = 0.0;
    if (!all_bounds.empty()) {
      for (int i = 0; i < 8; ++i) {
        const Eigen::Vector3d corner((i & 1) ? all_bounds.upper.x() : all_bounds.lower.x(),
                                     (i & 2) ? all_bounds.upper.y() : all_bounds.lower.y(),
                                     (i & 4) ? all_bounds.upper.z() : all_bounds.lower.z());
        const double depth = f.dot(corner - camera.eye);
        nearest = std::min(nearest, depth);
        farthest = std::max(farthest, depth);
      }
    }
    const double reach = std::max(farthest, (camera.target - camera.eye).norm());
    if (!std::isfinite(nearest)) nearest = 0.01 * reach;
    // Near as far out as possible keeps depth precision; never behind the eye.
    if (camera.z_far <= 0.0) camera.z_far = 1.05 * reach + 1e-6;
    if (camera.z_near <= 0.0) {
      camera.z_near = std::max(0.95 * nearest, camera.z_far * 1e-4);
    }
    if (camera.z_far <= camera.z_near) camera.z_far = camera.z_near * 2.0;
  }
  return camera;
}

Eigen::Matrix4d viewMatrix(const Camera& camera) {
  const Eigen::Matrix3d R = cameraBasis(camera.target - camera.eye, camera.up);
  Eigen::Matrix4d V = Eigen::Matrix4d::Identity();
  V.topLeftCorner<3, 3>() = R;
  V.topRightCorner<3, 1>() = -R * camera.eye;
  return V;
}

Eigen::Matrix4d projectionMatrix(const Camera& camera, double aspect) {
  const double f = 1.0 / tanHalf(camera.fov_y_deg);
  const double n = camera.z_near, fa = camera.z_far;
  Eigen::Matrix4d P = Eigen::Matrix4d::Zero();
  P(0, 0) = f / aspect;
  P(1, 1) = f;
  P(2, 2) = (fa + n) / (n - fa);
  P(2, 3) = 2.0 * fa * n / (n - fa);
  P(3, 2) = -1.0;
  // Lens shift: x_ndc += shift.x, i.e. x_clip += shift.x * w_clip with w_clip = -z.
  P(0, 2) = -camera.lens_shift.x();
  P(1, 2) = -camera.lens_shift.y();
  return P;
}

std::optional<Eigen::Vector2d> projectToPixel(const Camera& camera, int width, int height,
                                              const Eigen::Vector3d& p_W) {
  const Eigen::Vector4d p_C = viewMatrix(camera) * p_W.homogeneous();
  if (p_C.z() >= 0.0) return std::nullopt;
  const double aspect = static_cast<double>(width) / height;
  const double f = 1.0 / tanHalf(camera.fov_y_deg);
  const double x_ndc = f / aspect * p_C.x() / -p_C.z() + camera.lens_shift.x();
  const double y_ndc = f * p_C.y() / -p_C.z() + camera.lens_shift.y();
  return Eigen::Vector2d(0.5 * (x_ndc + 1.0) * width, 0.5 * (1.0 - y_ndc) * height);
}

}  // namespace prehensile::render
