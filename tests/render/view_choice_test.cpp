// The choice of the grasp view: a constructed scene where the preferred direction obviously hides a
// target, and example 2's frozen grasp, whose every contact the chosen view shows unhidden by the
// palm and the object.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/render/primitives.hpp"
#include "prehensile/render/raycast.hpp"
#include "prehensile/render/scene_builder.hpp"
#include "prehensile/render/view_choice.hpp"

namespace prehensile::render {
namespace {

TEST(ViewChoice, CandidatesStartAtThePreferredDirectionAndCoverTheSphere) {
  const Eigen::Vector3d preferred = Eigen::Vector3d(1, 2, -1).normalized();
  const ViewChoiceOptions options;
  const auto directions = candidateViewDirections(preferred, options);
  ASSERT_EQ(directions.size(),
            std::size_t(1 + options.rings * options.ring_directions + options.sphere_directions));
  EXPECT_TRUE(directions.front().isApprox(preferred));
  for (const auto& d : directions) EXPECT_NEAR(d.norm(), 1.0, 1e-12);
  // Every direction of the sphere has a candidate within 35 degrees.
  std::mt19937 random(3);
  std::normal_distribution<double> normal;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d u =
        Eigen::Vector3d(normal(random), normal(random), normal(random)).normalized();
    double best = -1.0;
    for (const auto& d : directions) best = std::max(best, d.dot(u));
    EXPECT_GT(best, std::cos(35.0 * 3.14159265358979 / 180.0)) << u.transpose();
  }
}

// A "palm" plate stands between the preferred eye and one of two targets: the preferred
// direction sees one target, the chosen one sees both, and nothing hidden counts.
TEST(ViewChoice, TurnsAwayFromADirectionThatHidesATarget) {
  Scene scene;
  MeshInstance plate;
  plate.mesh = scene.addMesh(makeBox({1.0, 0.05, 1.0}));
  plate.X_WM.translation() = Eigen::Vector3d(0.0, -1.0, 0.0);
  scene.instances.push_back(plate);
  const TriangleTree occluders = TriangleTree::fromInstances(scene, {0});
  const std::vector<ViewTarget> targets = {{Eigen::Vector3d(0.0, 0.0, 0.0), 2.0, 0.0},
                                           {Eigen::Vector3d(2.0, 0.0, 0.0), 2.0, 0.0}};
  std::vector<Eigen::Vector3d> framing = {Eigen::Vector3d(-0.5, -1.0, -0.5),
                                          Eigen::Vector3d(0.5, -1.0, 0.5),
                                          Eigen::Vector3d(2.0, 0.0, 0.0)};
  const Eigen::Vector3d preferred = Eigen::Vector3d::UnitY();  // from -y, through the plate
  const ViewScore hidden = scoreViewDirection(preferred, targets, occluders, framing, preferred);
  EXPECT_EQ(hidden.in_frame, 2);
  EXPECT_EQ(hidden.visible, 1);
  // From +y the plate is behind the targets.
  const ViewScore behind =
      scoreViewDirection(-Eigen::Vector3d::UnitY(), targets, occluders, framing, preferred);
  EXPECT_EQ(behind.visible, 2);

  const ViewScore chosen = chooseViewDirection(targets, occluders, framing, preferred);
  EXPECT_EQ(chosen.visible, 2);
  EXPECT_NEAR(chosen.visible_weight, 4.0, 1e-12);
  // Of the directions that see both, one of the nearest to the preferred direction: within
  // the first ring or two (the plate's edge is 27 degrees off the preferred line of sight).
  EXPECT_GT(chosen.forward.dot(preferred), std::cos(50.0 * 3.14159265358979 / 180.0));
  // With nothing in the way the preferred direction itself wins.
  const ViewScore free = chooseViewDirection(targets, TriangleTree(), framing, preferred);
  EXPECT_TRUE(free.forward.isApprox(preferred));
}

// Example 2's frozen grasp in the grasp view, at the CLI's default size: every contact
// projects inside the picture and the ray from it to the eye passes neither the palm nor the
// object; the whole scene is in the picture.
TEST(ViewChoice, Example2GraspViewShowsEveryContact) {
  const SolutionDocument document = readSolutionFile(
      std::filesystem::path(PREHENSILE_RENDER_TEST_DATA) / "example2_solution.json");
  const GraspSolution& solution = document.result.solutions.at(0);
  ASSERT_GE(solution.contacts.size(), 3u);
  GraspSceneOptions options;
  options.camera.preset = ViewPreset::kGrasp;
  const Scene scene = buildGraspScene(document.problem, solution, options);
  ASSERT_TRUE(scene.camera.grasp_forward.has_value());
  const TriangleTree occluders = TriangleTree::fromInstances(scene, graspOccluders(scene));
  ASSERT_GT(occluders.triangleCount(), 1000u);  // the object's tessellation and the palm
  const int width = 1280, height = 960;
  const Camera camera = sceneCamera(scene, width, height);
  const double scale = document.problem.object->boundingRadius();
  const auto seen = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector3d to_eye = camera.eye - p;
    Ray ray{p + 0.035 * scale * to_eye.normalized(), to_eye.normalized()};
    return !occluders.firstHit(ray, to_eye.norm()).has_value();
  };
  for (const SolvedContact& contact : solution.contacts) {
    const auto pixel = projectToPixel(camera, width, height, contact.point);
    ASSERT_TRUE(pixel.has_value());
    EXPECT_GE(pixel->x(), 0.0);
    EXPECT_LE(pixel->x(), width);
    EXPECT_GE(pixel->y(), 0.0);
    EXPECT_LE(pixel->y(), height);
    EXPECT_TRUE(seen(contact.point)) << "contact of finger " << contact.finger << " hidden";
  }
  for (const Eigen::Vector3d& p : framingPoints(scene)) {
    const auto pixel = projectToPixel(camera, width, height, p);
    ASSERT_TRUE(pixel.has_value());
    EXPECT_TRUE(pixel->x() >= 0.0 && pixel->x() <= width && pixel->y() >= 0.0 &&
                pixel->y() <= height);
  }

  // The direction graspViewDirection() alone gives hides some of them (which is why the view
  // is chosen).
  options.choose_grasp_view = false;
  const Scene plain = buildGraspScene(document.problem, solution, options);
  const Camera plain_camera = sceneCamera(plain, width, height);
  int hidden = 0;
  for (const SolvedContact& contact : solution.contacts) {
    const Eigen::Vector3d to_eye = plain_camera.eye - contact.point;
    Ray ray{contact.point + 0.035 * scale * to_eye.normalized(), to_eye.normalized()};
    hidden += occluders.firstHit(ray, to_eye.norm()).has_value();
  }
  EXPECT_GT(hidden, 0);
}

}  // namespace
}  // namespace prehensile::render
