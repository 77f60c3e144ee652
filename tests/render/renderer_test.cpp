#include <gtest/gtest.h>

#include <chrono>

#include "prehensile/render/renderer.hpp"
#include "render_test_support.hpp"

namespace prehensile::render {
namespace {

using test::cubeScene;
using test::sharedRenderer;
using test::toByte;

TEST(OsMesaRenderer, ReportsACoreContext) {
  const std::string description = sharedRenderer().description();
  EXPECT_NE(description.find("Core Profile"), std::string::npos) << description;
}

TEST(OsMesaRenderer, DrawsBackgroundAndCubeColour) {
  const Color red{0.8f, 0.1f, 0.1f, 1.0f};
  const Image image = sharedRenderer().render(cubeScene(red), 64, 48);
  ASSERT_EQ(image.width, 64);
  ASSERT_EQ(image.height, 48);
  ASSERT_EQ(image.rgba.size(), 64u * 48u * 4u);
  for (const auto& [x, y] : {std::pair{0, 0}, std::pair{63, 0}, std::pair{0, 47}}) {
    const std::uint8_t* corner = image.pixel(x, y);
    EXPECT_EQ(corner[0], 255);
    EXPECT_EQ(corner[1], 255);
    EXPECT_EQ(corner[2], 255);
    EXPECT_EQ(corner[3], 255);
  }
  const std::uint8_t* centre = image.pixel(32, 24);
  EXPECT_NEAR(centre[0], toByte(red.r), 1);
  EXPECT_NEAR(centre[1], toByte(red.g), 1);
  EXPECT_NEAR(centre[2], toByte(red.b), 1);
}

TEST(OsMesaRenderer, RowsAreTopDown) {
  // A cube above the origin (positive z, picture-up for the front view) fills the upper half.
  Scene scene = cubeScene();
  scene.instances[0].X_WM.translation() = Eigen::Vector3d(0, 0, 0.6);
  scene.camera.pose =
      Camera{Eigen::Vector3d(0, -6, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 30.0};
  const Image image = sharedRenderer().render(scene, 64, 64);
  EXPECT_LT(image.pixel(32, 20)[1], 100) << "upper half should be the red cube";
  EXPECT_EQ(image.pixel(32, 50)[1], 255) << "lower half should be background";
}

TEST(OsMesaRenderer, LitCubeIsShadedButKeepsItsHue) {
  const Image image =
      sharedRenderer().render(cubeScene({0.2f, 0.7f, 0.2f, 1.0f}, true, ViewPreset::kIso), 96, 96);
  const std::uint8_t* centre = image.pixel(48, 48);
  EXPECT_GT(centre[1], centre[0] + 40);
  EXPECT_GT(centre[1], centre[2] + 40);
  // Three visible faces at different angles to the lights: not one flat colour.
  int distinct = 0;
  std::uint8_t last = 0;
  for (int x = 20; x < 76; ++x) {
    const std::uint8_t g = image.pixel(x, 60)[1];
    if (g != 255 && g != last) ++distinct;
    last = g;
  }
  EXPECT_GE(distinct, 2);
}

TEST(OsMesaRenderer, TranslucentMeshShowsWhatIsBehind) {
  Scene scene = cubeScene({0.1f, 0.1f, 0.9f, 1.0f});
  MeshInstance front;
  front.mesh = 0;
  front.X_WM = Eigen::Translation3d(0, -1.5, 0) * Eigen::Scaling(1.2);
  front.color = {1.0f, 0.0f, 0.0f, 0.5f};
  front.lit = false;
  scene.instances.push_back(front);
  scene.camera.pose =
      Camera{Eigen::Vector3d(0, -8, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ(), 30.0};
  const Image image = sharedRenderer().render(scene, 64, 64);
  const std::uint8_t* centre = image.pixel(32, 32);
  // Back faces then front faces of the red box, each at alpha 0.5, over the blue cube.
  EXPECT_GT(centre[0], 150);
  EXPECT_GT(centre[2], 10);
  EXPECT_LT(centre[1], 40);
}

TEST(OsMesaRenderer, IsDeterministic) {
  Scene scene = cubeScene({0.9f, 0.6f, 0.2f, 0.6f}, true, ViewPreset::kIso);
  scene.arrows.push_back({Eigen::Vector3d::Zero(), Eigen::Vector3d(1.2, 0, 0), 0.03, {}});
  scene.points.push_back({Eigen::Vector3d(0, 0, 0.8), 0.1, {0.1f, 0.2f, 0.9f, 1.0f}});
  scene.legend.push_back({"cube", {0.9f, 0.6f, 0.2f, 0.6f}});
  const Image a = sharedRenderer().render(scene, 200, 150);
  const Image b = sharedRenderer().render(scene, 200, 150);
  EXPECT_TRUE(a == b);
  auto other = makeOsMesaRenderer();
  EXPECT_TRUE(other->render(scene, 200, 150) == a);
}

TEST(OsMesaRenderer, RefusesBadSizes) {
  const Scene scene = cubeScene();
  for (const auto& [w, h] : {std::pair{15, 100}, std::pair{100, 15}, std::pair{8193, 100},
                             std::pair{100, 8193}, std::pair{0, 0}, std::pair{-5, 100}}) {
    EXPECT_THROW(sharedRenderer().render(scene, w, h), std::invalid_argument) << w << "x" << h;
  }
  try {
    sharedRenderer().render(scene, 15, 100);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("width 15"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("[16, 8192]"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(sharedRenderer().render(scene, 16, 16));
}

TEST(OsMesaRenderer, EmptySceneNeedsAPose) {
  EXPECT_THROW(sharedRenderer().render(Scene{}, 32, 32), std::invalid_argument);
  Scene scene;
  scene.camera.pose = Camera{};
  const Image image = sharedRenderer().render(scene, 32, 32);
  EXPECT_EQ(image.pixel(16, 16)[0], 255);
}

TEST(OsMesaRenderer, DrawsTheLegend) {
  Scene scene = cubeScene();
  const Image without = sharedRenderer().render(scene, 320, 240);
  scene.legend.push_back({"touching", {0.1f, 0.1f, 0.1f, 1.0f}});
  const Image with = sharedRenderer().render(scene, 320, 240);
  int changed = 0;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 100; ++x) changed += with.pixel(x, y)[0] != without.pixel(x, y)[0];
  }
  EXPECT_GT(changed, 50);
  EXPECT_EQ(with.pixel(160, 120)[0], without.pixel(160, 120)[0]);
}

}  // namespace
}  // namespace prehensile::render
