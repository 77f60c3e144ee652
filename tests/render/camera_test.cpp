#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "prehensile/render/camera.hpp"
#include "prehensile/render/scene.hpp"
#include "render_test_support.hpp"

namespace prehensile::render {
namespace {

TEST(ViewPreset, ParsesKnownNamesAndListsThemOtherwise) {
  for (ViewPreset preset : kNamedViewPresets) {
    EXPECT_EQ(parseViewPreset(toString(preset)), preset);
  }
  EXPECT_EQ(parseViewPreset("grasp"), ViewPreset::kGrasp);
  try {
    parseViewPreset("diagonal");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'diagonal'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("front, side, top, iso"), std::string::npos) << e.what();
  }
}

TEST(Camera, PresetsFrameEveryPointTightly) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 200; ++i) points.emplace_back(3.0 * u(rng) + 5, u(rng), 0.5 * u(rng));
  Bounds bounds;
  for (const auto& p : points) bounds.extend(p);
  for (ViewPreset preset : kAllViewPresets) {
    for (const auto& [w, h] : {std::pair{640, 480}, std::pair{300, 600}}) {
      CameraSpec spec;
      spec.preset = preset;
      spec.margin = 1.1;
      const Camera camera = resolveCamera(spec, points, bounds, double(w) / h);
      double x_lo = 1e9, x_hi = -1e9, y_lo = 1e9, y_hi = -1e9;
      for (const auto& p : points) {
        const auto px = projectToPixel(camera, w, h, p);
        ASSERT_TRUE(px.has_value());
        x_lo = std::min(x_lo, px->x());
        x_hi = std::max(x_hi, px->x());
        y_lo = std::min(y_lo, px->y());
        y_hi = std::max(y_hi, px->y());
      }
      SCOPED_TRACE(std::string(toString(preset)) + " " + std::to_string(w));
      EXPECT_GE(x_lo, 0.0);
      EXPECT_LE(x_hi, w);
      EXPECT_GE(y_lo, 0.0);
      EXPECT_LE(y_hi, h);
      // Tight in at least one direction (margin 1.1 leaves ~91% of it) and centred.
      EXPECT_GT(std::max((x_hi - x_lo) / w, (y_hi - y_lo) / h), 0.85);
      EXPECT_NEAR(0.5 * (x_lo + x_hi), 0.5 * w, 0.03 * w);
      EXPECT_NEAR(0.5 * (y_lo + y_hi), 0.5 * h, 0.03 * h);
      EXPECT_GT(camera.z_near, 0.0);
      EXPECT_GT(camera.z_far, camera.z_near);
    }
  }
}

TEST(Camera, GraspViewLooksTowardsThePalmFromAbove) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double cos40 = std::cos(40.0 * std::acos(-1.0) / 180.0);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d centre(u(rng), u(rng), u(rng));
    Eigen::Vector3d palm = centre + 100.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    if (i == 0) palm = centre + Eigen::Vector3d(0, 0, 50);  // straight above
    if (i == 1) palm = centre - Eigen::Vector3d(0, 0, 50);  // straight below
    const Eigen::Vector3d f = graspViewDirection(palm, centre);
    const Eigen::Vector3d a = (palm - centre).normalized();
    SCOPED_TRACE(i);
    ASSERT_TRUE(f.allFinite());
    EXPECT_NEAR(f.norm(), 1.0, 1e-12);
    // 40 degrees off the line to the palm: the palm lies behind the grasp, seen at an angle.
    EXPECT_NEAR(f.dot(a), cos40, 1e-9);
    // Turned towards the ground (never up), so the eye rises above the line to the palm.
    EXPECT_LE(f.z(), cos40 * a.z() + 1e-12);
  }
  Eigen::Vector3d iso, up;
  presetDirection(ViewPreset::kIso, iso, up);
  EXPECT_TRUE(graspViewDirection(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(1, 2, 3)).isApprox(iso));
}

TEST(Camera, GraspPresetLooksAlongTheScenesGraspDirection) {
  const std::vector<Eigen::Vector3d> points = {{-1, -1, -1}, {1, 1, 1}};
  Bounds bounds;
  for (const auto& p : points) bounds.extend(p);
  CameraSpec spec;
  spec.preset = ViewPreset::kGrasp;
  spec.grasp_forward = Eigen::Vector3d(2, 0, -1);
  Camera camera = resolveCamera(spec, points, bounds, 4.0 / 3.0);
  EXPECT_TRUE(
      (camera.target - camera.eye).normalized().isApprox(Eigen::Vector3d(2, 0, -1).normalized()));
  EXPECT_GT(camera.up.z(), 0.0);  // world z points up in the picture
  EXPECT_NEAR(camera.up.y(), 0.0, 1e-12);
  // Straight down (a planar hand's grasp view): +y is up in the picture, as for top.
  spec.grasp_forward = -Eigen::Vector3d::UnitZ();
  camera = resolveCamera(spec, points, bounds, 1.0);
  EXPECT_TRUE(camera.up.isApprox(Eigen::Vector3d::UnitY()));
  // No grasp in the scene: iso.
  spec.grasp_forward.reset();
  camera = resolveCamera(spec, points, bounds, 1.0);
  Eigen::Vector3d iso, up;
  presetDirection(ViewPreset::kIso, iso, up);
  EXPECT_TRUE((camera.target - camera.eye).normalized().isApprox(iso));
}

TEST(Camera, TopViewShowsPlusYUp) {
  CameraSpec spec;
  spec.preset = ViewPreset::kTop;
  const std::vector<Eigen::Vector3d> points = {{-1, -1, 0}, {1, 1, 0}};
  Bounds bounds;
  for (const auto& p : points) bounds.extend(p);
  const Camera camera = resolveCamera(spec, points, bounds, 1.0);
  const auto up = projectToPixel(camera, 100, 100, Eigen::Vector3d(0, 0.5, 0));
  const auto right = projectToPixel(camera, 100, 100, Eigen::Vector3d(0.5, 0, 0));
  ASSERT_TRUE(up && right);
  EXPECT_LT(up->y(), 50.0);
  EXPECT_GT(right->x(), 50.0);
}

void expectMarkerWhereProjected(bool with_legend) {
  // A small unlit marker far off-centre must appear where projectToPixel says.
  Scene scene = test::cubeScene({0.5f, 0.5f, 0.5f, 1.0f}, false, ViewPreset::kIso);
  scene.camera.margin = 1.05;
  const Eigen::Vector3d marker(0.7, -0.6, 0.9);
  MeshInstance dot;
  dot.mesh = scene.addMesh(makeSphere(0.05, 16));
  dot.X_WM.translation() = marker;
  dot.color = {0.0f, 0.0f, 1.0f, 1.0f};
  dot.lit = false;
  scene.instances.push_back(dot);
  if (with_legend) {
    scene.legend = {{"a long legend entry", {}}, {"another one", {}}, {"and a third", {}}};
  }
  const Image image = test::sharedRenderer().render(scene, 160, 120);
  const Camera camera = sceneCamera(scene, 160, 120);
  // With a legend in the way the subject moves beside or below it (an off-axis lens shift).
  EXPECT_EQ(camera.lens_shift.norm() > 0.0, with_legend);
  const auto px = projectToPixel(camera, 160, 120, marker);
  ASSERT_TRUE(px.has_value());
  const std::uint8_t* p = image.pixel(int(px->x()), int(px->y()));
  EXPECT_EQ(p[0], 0);
  EXPECT_EQ(p[2], 255);
  if (with_legend) {
    const PixelBox box = legendBox(scene, 160, 120);
    for (const auto& v : scene.meshes[0].positions) {
      const auto q = projectToPixel(camera, 160, 120, v.cast<double>());
      ASSERT_TRUE(q.has_value());
      EXPECT_FALSE(q->x() < box.x + box.width && q->y() < box.y + box.height)
          << "cube corner under the legend at " << q->x() << ", " << q->y();
    }
  }
}

TEST(Camera, ProjectionMatchesTheRenderedPicture) { expectMarkerWhereProjected(false); }

TEST(Camera, SubjectMovesOutFromUnderTheLegend) { expectMarkerWhereProjected(true); }

}  // namespace
}  // namespace prehensile::render
