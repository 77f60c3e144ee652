#include "prehensile/render/view_choice.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace prehensile::render {

namespace {

// Nominal picture for the in-frame test; only the aspect ratio matters.
constexpr int kPictureHeight = 300;

}  // namespace

std::vector<Eigen::Vector3d> candidateViewDirections(const Eigen::Vector3d& preferred,
                                                     const ViewChoiceOptions& options) {
  std::vector<Eigen::Vector3d> directions;
  const Eigen::Vector3d p = preferred.normalized();
  directions.push_back(p);
  // Two unit vectors perpendicular to p.
  const Eigen::Vector3d a = p.unitOrthogonal();
  const Eigen::Vector3d b = p.cross(a);
  for (int ring = 1; ring <= options.rings; ++ring) {
    const double angle = ring * options.ring_step_deg * std::numbers::pi / 180.0;
    for (int k = 0; k < options.ring_directions; ++k) {
      // Rings alternate their phase so that their directions do not line up.
      const double phase =
          2.0 * std::numbers::pi * (k + 0.5 * (ring % 2)) / std::max(1, options.ring_directions);
      directions.push_back(
          (std::cos(angle) * p + std::sin(angle) * (std::cos(phase) * a + std::sin(phase) * b))
              .normalized());
    }
  }
  // A Fibonacci sphere: about evenly spaced directions.
  const int n = std::max(0, options.sphere_directions);
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * i + 1.0) / n;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    directions.emplace_back(r * std::cos(golden * i), r * std::sin(golden * i), z);
  }
  return directions;
}

ViewScore scoreViewDirection(const Eigen::Vector3d& forward, const std::vector<ViewTarget>& targets,
                             const TriangleTree& occluders,
                             const std::vector<Eigen::Vector3d>& framing_points,
                             const Eigen::Vector3d& preferred, const ViewChoiceOptions& options) {
  ViewScore score;
  score.forward = forward.normalized();
  const Camera camera = framePoints(framing_points, score.forward, viewUp(score.forward),
                                    options.fov_y_deg, options.aspect, options.margin);
  const Eigen::Vector3d up = camera.up.normalized();
  const Eigen::Vector3d right = score.forward.cross(up).normalized();
  const int height = kPictureHeight;
  const int width = std::max(1, static_cast<int>(std::lround(options.aspect * height)));
  double total_weight = 0.0, clear_weight = 0.0;
  for (const ViewTarget& target : targets) {
    total_weight += target.weight;
    const auto pixel = projectToPixel(camera, width, height, target.point);
    if (!pixel || pixel->x() < 0.0 || pixel->y() < 0.0 || pixel->x() > width ||
        pixel->y() > height) {
      continue;
    }
    ++score.in_frame;
    const double spread = options.eye_spread * (camera.eye - target.point).norm();
    const Eigen::Vector3d offsets[] = {Eigen::Vector3d::Zero(), spread * right, -spread * right,
                                       spread * up, -spread * up};
    // The ray to the eye first: the rays about it only tell how clearly a seen target shows.
    int passing = 0;
    for (const Eigen::Vector3d& offset : offsets) {
      const Eigen::Vector3d to_eye = camera.eye + offset - target.point;
      const double length = to_eye.norm();
      Ray ray;
      ray.direction = to_eye / length;
      ray.origin = target.point + target.radius * ray.direction;
      const bool passes = length > target.radius && !occluders.anyHit(ray, length - target.radius);
      if (!passes && passing == 0) break;
      passing += passes;
    }
    const bool central = passing > 0;
    clear_weight += target.weight * passing / 5.0;
    if (!central) continue;
    ++score.visible;
    score.visible_weight += target.weight;
  }
  score.clear_fraction = total_weight > 0.0 ? clear_weight / total_weight : 0.0;
  score.score = score.visible_weight + options.clearness * score.clear_fraction +
                options.preference * score.forward.dot(preferred.normalized());
  return score;
}

ViewScore chooseViewDirection(const std::vector<ViewTarget>& targets, const TriangleTree& occluders,
                              const std::vector<Eigen::Vector3d>& framing_points,
                              const Eigen::Vector3d& preferred, const ViewChoiceOptions& options) {
  ViewScore best;
  bool first = true;
  for (const Eigen::Vector3d& direction : candidateViewDirections(preferred, options)) {
    const ViewScore score =
        scoreViewDirection(direction, targets, occluders, framing_points, preferred, options);
    if (first || score.score > best.score + 1e-12) best = score;
    first = false;
  }
  return best;
}

}  // namespace prehensile::render
