#pragma once
// Shared helpers of the render tests: synthetic scenes, a per-process renderer and golden
// image checks.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "prehensile/render/image.hpp"
#include "prehensile/render/primitives.hpp"
#include "prehensile/render/renderer.hpp"
#include "prehensile/render/scene.hpp"

namespace prehensile::render::test {

/// One OSMesa renderer for the whole test binary (context creation and shader compile cost
/// about 0.1 s each time).
inline Renderer& sharedRenderer() {
  static std::unique_ptr<Renderer> renderer = makeOsMesaRenderer();
  return *renderer;
}

/// A unit cube at the origin, on a white background, seen from the front.
inline Scene cubeScene(const Color& color = {0.8f, 0.1f, 0.1f, 1.0f}, bool lit = false,
                       ViewPreset view = ViewPreset::kFront) {
  Scene scene;
  MeshInstance cube;
  cube.mesh = scene.addMesh(makeBox(Eigen::Vector3d::Ones()));
  cube.color = color;
  cube.lit = lit;
  cube.group = "cube";
  scene.instances.push_back(cube);
  scene.camera.preset = view;
  scene.camera.margin = 1.5;
  return scene;
}

inline std::uint8_t toByte(float v) { return static_cast<std::uint8_t>(std::lround(v * 255.0f)); }

/// Compares `actual` with tests/render/golden/<name>.png. On failure writes <name>.actual.png
/// and <name>.diff.png into the build tree and names them in the failure message.
/// PREHENSILE_UPDATE_GOLDENS=1 rewrites the golden instead.
inline void expectMatchesGolden(const Image& actual, const std::string& name,
                                int per_pixel_threshold, double max_fraction) {
  const std::filesystem::path golden =
      std::filesystem::path(PREHENSILE_GOLDEN_DIR) / (name + ".png");
  const char* update = std::getenv("PREHENSILE_UPDATE_GOLDENS");
  if (update != nullptr && std::string(update) == "1") {
    writePng(actual, golden);
    GTEST_SKIP() << "updated golden " << golden;
  }
  const std::filesystem::path out_dir(PREHENSILE_RENDER_TEST_OUTPUT);
  std::filesystem::create_directories(out_dir);
  const auto actual_path = out_dir / (name + ".actual.png");
  const auto diff_path = out_dir / (name + ".diff.png");
  if (!std::filesystem::exists(golden)) {
    writePng(actual, actual_path);
    FAIL() << "no golden " << golden << "; actual picture written to " << actual_path
           << " (run with PREHENSILE_UPDATE_GOLDENS=1 to create it)";
  }
  const Image expected = readPng(golden);
  const ImageComparison result = compareImages(expected, actual, per_pixel_threshold, max_fraction);
  if (!result.passed) {
    writePng(actual, actual_path);
    if (!result.diff.empty()) writePng(result.diff, diff_path);
    ADD_FAILURE() << name << ": "
                  << (result.same_size
                          ? std::to_string(100.0 * result.differing_fraction) +
                                "% of pixels differ by more than " +
                                std::to_string(per_pixel_threshold) + " (allowed " +
                                std::to_string(100.0 * max_fraction) + "%), max difference " +
                                std::to_string(result.max_difference)
                          : std::string("size differs: golden ") + std::to_string(expected.width) +
                                "x" + std::to_string(expected.height) + ", actual " +
                                std::to_string(actual.width) + "x" + std::to_string(actual.height))
                  << "\n  golden: " << golden << "\n  actual: " << actual_path
                  << (result.diff.empty() ? std::string() : "\n  diff:   " + diff_path.string())
                  << "\n  (PREHENSILE_UPDATE_GOLDENS=1 refreshes the golden)";
  }
}

}  // namespace prehensile::render::test
