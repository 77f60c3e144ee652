// Golden pictures: tests/render/golden/*.png. PREHENSILE_UPDATE_GOLDENS=1 rewrites them; a
// failure writes <name>.actual.png and <name>.diff.png beside the test binary.
#include <gtest/gtest.h>

#include "grasp_scenes.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/render/scene_builder.hpp"
#include "render_test_support.hpp"

namespace prehensile::render {
namespace {

// Small differences (another llvmpipe build, rounding in blending) may touch edges only.
constexpr int kThreshold = 24;
constexpr double kMaxFraction = 0.003;

TEST(Golden, Primitives) {
  Scene scene;
  const auto add = [&](Mesh mesh, const Eigen::Vector3d& at, const Color& color) {
    MeshInstance instance;
    instance.mesh = scene.addMesh(std::move(mesh));
    instance.X_WM.translation() = at;
    instance.color = color;
    scene.instances.push_back(instance);
  };
  add(makeBox({1.0, 0.8, 0.6}), {0, 0, 0.3}, {0.8f, 0.2f, 0.2f, 1.0f});
  add(makeCylinder(0.3, 1.0), {1.2, 0, 0.5}, {0.2f, 0.6f, 0.3f, 1.0f});
  add(makeSphere(0.4), {0, 1.2, 0.4}, {0.2f, 0.4f, 0.9f, 1.0f});
  add(makeCapsule(0.2, 0.8), {1.2, 1.2, 0.6}, {0.5f, 0.5f, 0.5f, 1.0f});
  add(makeCone(0.4, 0.9), {-1.0, 1.0, 0.0}, {0.9f, 0.7f, 0.1f, 1.0f});
  add(makeSphere(0.9), {0.6, 0.6, 0.5}, {0.9f, 0.6f, 0.3f, 0.4f});
  scene.arrows.push_back({{-1, -1, 0}, {-1, -1, 1.2}, 0.04, {0.1f, 0.1f, 0.1f, 1.0f}});
  scene.points.push_back({{1.8, -0.6, 0.2}, 0.1, {0.8f, 0.1f, 0.1f, 1.0f}});
  Bounds bounds = sceneBounds(scene);
  scene.lines.push_back(makeGroundGrid(bounds, 0.0, {0.8f, 0.8f, 0.82f, 1.0f}));
  scene.legend = {{"box", {0.8f, 0.2f, 0.2f, 1.0f}}, {"sphere 0.4", {0.9f, 0.6f, 0.3f, 0.4f}}};
  test::expectMatchesGolden(test::sharedRenderer().render(scene, 320, 240), "primitives",
                            kThreshold, kMaxFraction);
}

// Frozen solver output (tests/render/data), read through the solution file reader, so the
// pictures do not change when the solver does: the fixture's first solution drawn with
// `options` at width x height, against golden `name`.
void expectGraspGolden(const std::string& fixture, const GraspSceneOptions& options, int width,
                       int height, const std::string& name) {
  const SolutionDocument document =
      readSolutionFile(std::filesystem::path(PREHENSILE_RENDER_TEST_DATA) / fixture);
  const Scene scene = buildGraspScene(document.problem, document.result.solutions.at(0), options);
  test::expectMatchesGolden(test::sharedRenderer().render(scene, width, height), name, kThreshold,
                            kMaxFraction);
}

TEST(Golden, Example1PlanarTop) {
  GraspSceneOptions options;
  options.camera.preset = ViewPreset::kTop;
  expectGraspGolden("example1_solution.json", options, 400, 300, "example1_top");
}

TEST(Golden, Example2SahIso) {
  expectGraspGolden("example2_solution.json", {}, 400, 300, "example2_iso");
}

// The grasp view, as `prehensile-cli render` draws by default: from the side, where all three
// contacts (two under the ellipsoid, the thumb's on top) show past the palm and the object.
TEST(Golden, Example2SahGraspView) {
  GraspSceneOptions options;
  options.camera.preset = ViewPreset::kGrasp;
  expectGraspGolden("example2_solution.json", options, 400, 300, "example2_grasp");
}

TEST(Golden, Example2OnlyReferenceNoCones) {
  GraspSceneOptions options;
  options.configurations = {HandConfiguration::kReference};
  options.show_cones = false;
  options.camera.preset = ViewPreset::kSide;
  expectGraspGolden("example2_solution.json", options, 320, 240, "example2_side_reference");
}

}  // namespace
}  // namespace prehensile::render
