// The synergy coordinates of a grasp as legend bars: the scene builder adds one per synergy of
// the problem's basis, the legend draws them (in-process and through `prehensile-cli render`),
// and a grasp without synergies gets none.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/render/image.hpp"
#include "prehensile/render/renderer.hpp"
#include "prehensile/render/scene_builder.hpp"

namespace prehensile::render {
namespace {

namespace fs = std::filesystem;

// Example 2's frozen solution, its reference hand put on the first two synergies of the SAH's
// basis at z = (1, -0.5).
SolutionDocument synergyDocument() {
  SolutionDocument document =
      readSolutionFile(fs::path(PREHENSILE_RENDER_TEST_DATA) / "example2_solution.json");
  document.problem.synergies = document.problem.hand->synergies.first(2);
  GraspSolution& s = document.result.solutions.at(0);
  s.synergy_z = Eigen::Vector2d(1.0, -0.5);
  s.q_reference = document.problem.synergies.reference(s.synergy_z);
  return document;
}

// Pixels of the bar colour (strongly blue) in the box.
int bluePixels(const Image& image, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = std::max(0, y0); y < std::min(image.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(image.width, x1); ++x) {
      const std::uint8_t* p = image.pixel(x, y);
      n += p[2] > p[0] + 60 && p[2] > p[1] + 40;
    }
  return n;
}

TEST(SynergyLegend, ABarPerSynergyWithItsNameValueAndRange) {
  const SolutionDocument document = synergyDocument();
  const SynergyBasis& basis = document.problem.synergies;
  const Scene scene = buildGraspScene(document.problem, document.result.solutions[0]);
  ASSERT_EQ(scene.legend_bars.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    const LegendBar& bar = scene.legend_bars[static_cast<std::size_t>(i)];
    EXPECT_EQ(bar.label.rfind(basis.names[static_cast<std::size_t>(i)] + " = ", 0), 0u)
        << bar.label;
    EXPECT_EQ(bar.value, document.result.solutions[0].synergy_z[i]);
    EXPECT_EQ(bar.lower, basis.z_lower[i]);
    EXPECT_EQ(bar.upper, basis.z_upper[i]);
  }
  EXPECT_NE(scene.legend_bars[0].label.find("= 1 ("), std::string::npos)
      << scene.legend_bars[0].label;
  // No legend, no bars.
  GraspSceneOptions quiet;
  quiet.show_legend = false;
  EXPECT_TRUE(
      buildGraspScene(document.problem, document.result.solutions[0], quiet).legend_bars.empty());
  // A solution file's problem records no basis: the hand's own first synergies name the bars.
  SolutionDocument from_file = document;
  from_file.problem.synergies = SynergyBasis{};
  const Scene named = buildGraspScene(from_file.problem, from_file.result.solutions[0]);
  ASSERT_EQ(named.legend_bars.size(), 2u);
  EXPECT_EQ(named.legend_bars[1].label, scene.legend_bars[1].label);
  EXPECT_EQ(named.legend_bars[1].upper, basis.z_upper[1]);
  // A grasp without synergies has none.
  const SolutionDocument plain =
      readSolutionFile(fs::path(PREHENSILE_RENDER_TEST_DATA) / "example2_solution.json");
  EXPECT_TRUE(buildGraspScene(plain.problem, plain.result.solutions.at(0)).legend_bars.empty());
}

// The track spans the range, the fill runs from zero to the value: z = 0.5 in [-1, 1] fills
// the third quarter of the track and leaves the rest white.
TEST(SynergyLegend, TheBarIsFilledFromZeroToTheValue) {
  Scene scene;
  scene.legend.push_back({"touching", {0.1f, 0.1f, 0.1f, 1.0f}});
  scene.legend_bars.push_back({"z", 0.5, -1.0, 1.0, {0.0f, 0.0f, 1.0f, 1.0f}});
  Image image(320, 240, 255, 255, 255);
  drawLegend(scene, image);
  // Scale 1 at this height: margin 8, padding 5, 12 pixels a row, a 48 pixel track.
  const int x = 13, y = 13 + 12, inside = 46;
  const PixelBox box = legendBox(scene, 320, 240);
  EXPECT_EQ(box.height, 2 * 5 + 2 * 12 - 3);
  const auto blue = [&](double f) {
    const std::uint8_t* p = image.pixel(x + 1 + int(f * (inside - 1)), y + 4);
    return p[2] > 200 && p[0] < 60 && p[1] < 60;
  };
  EXPECT_TRUE(blue(0.55));
  EXPECT_TRUE(blue(0.70));
  EXPECT_FALSE(blue(0.30));  // below zero
  EXPECT_FALSE(blue(0.90));  // beyond the value
  EXPECT_FALSE(blue(0.05));
}

#ifdef PREHENSILE_CLI
TEST(SynergyLegend, TheRenderCommandDrawsTheBars) {
  const SolutionDocument document = synergyDocument();
  const fs::path dir = fs::path(PREHENSILE_RENDER_TEST_OUTPUT) / "synergy_legend";
  fs::create_directories(dir);
  const fs::path solution = dir / "example2_synergies.json";
  writeFileAtomically(solution, serializeSolution(document.problem, document.result,
                                                  fs::path(PREHENSILE_DATA_DIR)));
  const auto render = [](const fs::path& in, const fs::path& png) {
    fs::remove(png);
    const std::string command = std::string("\"") + PREHENSILE_CLI + "\" render \"" + in.string() +
                                "\" --out \"" + png.string() +
                                "\" --size 400x300 2>/dev/null >/dev/null";
    const int status = std::system(command.c_str());
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
  };
  const fs::path png = dir / "with_synergies.png";
  ASSERT_TRUE(render(solution, png));
  const Image with = readPng(png.string());
  const Scene scene = buildGraspScene(document.problem, document.result.solutions[0]);
  const PixelBox box = legendBox(scene, 400, 300);
  const int rows = static_cast<int>(scene.legend.size());
  // The two bar rows under the entries: their tracks show the reference hand's blue.
  const int bars_top = box.y + 5 + rows * 12, bars_bottom = bars_top + 2 * 12;
  EXPECT_GT(bluePixels(with, box.x + 5, bars_top, box.x + 5 + 48, bars_bottom), 20);
}
#endif

}  // namespace
}  // namespace prehensile::render
