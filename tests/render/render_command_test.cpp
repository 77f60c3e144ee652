// `prehensile-cli render`, run as a process: exit codes, messages and the written pictures.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "prehensile/render/image.hpp"

#ifdef PREHENSILE_CLI

namespace prehensile::render {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code = -1;
  std::string err;
};

CliRun runCommand(const std::string& command_and_arguments) {
  const fs::path out_dir = fs::path(PREHENSILE_RENDER_TEST_OUTPUT) / "cli";
  fs::create_directories(out_dir);
  // ctest runs the tests of this file as parallel processes: each keeps its own stderr file.
  const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
  const fs::path err_file =
      out_dir / (std::string(test != nullptr ? test->name() : "stderr") + ".stderr.txt");
  const std::string command = std::string("\"") + PREHENSILE_CLI + "\" " + command_and_arguments +
                              " 2>\"" + err_file.string() + "\" >/dev/null";
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  std::stringstream text;
  text << in.rdbuf();
  run.err = text.str();
  return run;
}

CliRun runCli(const std::string& arguments) { return runCommand("render " + arguments); }

std::string fixture() {
  return (fs::path(PREHENSILE_RENDER_TEST_DATA) / "example1_solution.json").string();
}

std::string output(const std::string& name) {
  return (fs::path(PREHENSILE_RENDER_TEST_OUTPUT) / "cli" / name).string();
}

TEST(RenderCommand, WritesThePictureAtTheRequestedSize) {
  const std::string png = output("example1.png");
  fs::remove(png);
  const CliRun run = runCli(fixture() + " --out " + png + " --size 321x200 --no-cones");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Image image = readPng(png);
  EXPECT_EQ(image.width, 321);
  EXPECT_EQ(image.height, 200);
}

// hand show draws a hand alone: the picture has something besides the background where the
// hand is, for a plugin hand by id and for a mesh hand in metres by sidecar; a bad posture is
// refused.
TEST(RenderCommand, HandShowDrawsTheHandAlone) {
  const std::string sidecar = (fs::path(PREHENSILE_DATA_DIR) /
                               "tests/data/hands/sah_metres_meshes/sah_metres_meshes.hand.json")
                                  .string();
  for (const std::string& hand : {std::string("schunk_sah"), sidecar}) {
    const std::string png = output("hand_show.png");
    fs::remove(png);
    const CliRun run =
        runCommand("hand show " + hand + " --out " + png + " --posture mid --size 320x240");
    ASSERT_EQ(run.exit_code, 0) << hand << ": " << run.err;
    const Image image = readPng(png);
    EXPECT_EQ(image.width, 320);
    int drawn = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        drawn += image.pixel(x, y)[0] < 200 || image.pixel(x, y)[2] < 200 ? 1 : 0;
    EXPECT_GT(drawn, image.width * image.height / 50) << hand << ": the hand is missing";
  }
  const CliRun bad =
      runCommand("hand show schunk_sah --out " + output("x.png") + " --posture nojoint=1");
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_NE(bad.err.find("no joint 'nojoint'"), std::string::npos) << bad.err;
}

// A search with no feasible grasp: its file's closest attempt is drawn (by default, and with
// --solution best-attempt), and solve --render draws it too; a feasible file has none.
TEST(RenderCommand, DrawsTheBestAttemptOfAnInfeasibleSearch) {
  const std::string sol = output("infeasible.json"), png = output("infeasible.png");
  fs::remove(png);
  const CliRun solved =
      runCommand("solve --example 1-paper --starts 2 --quiet --no-diagnosis --out " + sol +
                 " --render " + png);
  EXPECT_EQ(solved.exit_code, 1) << solved.err;
  EXPECT_TRUE(fs::exists(png)) << solved.err;
  for (const std::string& extra : {std::string(), std::string(" --solution best-attempt")}) {
    fs::remove(png);
    const CliRun run = runCli(sol + " --out " + png + extra + " --size 200x150");
    EXPECT_EQ(run.exit_code, 0) << run.err;
    EXPECT_NE(run.err.find("best attempt"), std::string::npos) << run.err;
    EXPECT_TRUE(fs::exists(png));
  }
  const CliRun none = runCli(fixture() + " --out " + png + " --solution best-attempt");
  EXPECT_EQ(none.exit_code, 2);
  EXPECT_NE(none.err.find("no best attempt"), std::string::npos) << none.err;
}

TEST(RenderCommand, ViewAllMakesAContactSheet) {
  const std::string png = output("example1_all.png");
  const CliRun run = runCli(fixture() + " --out " + png + " --view all --size 301x241");
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const Image image = readPng(png);
  EXPECT_EQ(image.width, 301);
  EXPECT_EQ(image.height, 241);
}

TEST(RenderCommand, BadInputExitsWithTwoAndSaysWhy) {
  const std::string png = output("never.png");
  const struct {
    std::string arguments, message;
  } cases[] = {
      {fixture() + " --out " + png + " --size 8x100", "16 to 8192"},
      {fixture() + " --out " + png + " --size 9000x100", "16 to 8192"},
      {fixture() + " --out " + png + " --size big", "WxH"},
      {fixture() + " --out " + png + " --view diagonal", "front, side, top, iso, grasp, all"},
      {fixture() + " --out " + png + " --solution 7", "out of range"},
      {fixture() + " --out " + png + " --show touching,holding", "holding"},
      {"/nonexistent/solution.json --out " + png, "/nonexistent/solution.json"},
      {fixture(), "--out"},
  };
  for (const auto& c : cases) {
    const CliRun run = runCli(c.arguments);
    EXPECT_EQ(run.exit_code, 2) << c.arguments;
    EXPECT_NE(run.err.find(c.message), std::string::npos) << c.arguments << "\n" << run.err;
  }
  EXPECT_FALSE(fs::exists(png));
}

}  // namespace
}  // namespace prehensile::render

#endif  // PREHENSILE_CLI
