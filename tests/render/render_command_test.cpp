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

CliRun runCli(const std::string& arguments) {
  const fs::path out_dir = fs::path(PREHENSILE_RENDER_TEST_OUTPUT) / "cli";
  fs::create_directories(out_dir);
  const fs::path err_file = out_dir / "stderr.txt";
  const std::string command = std::string("\"") + PREHENSILE_CLI + "\" render " + arguments +
                              " 2>\"" + err_file.string() + "\"";
  const int status = std::system(command.c_str());
  CliRun run;
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err_file);
  std::stringstream text;
  text << in.rdbuf();
  run.err = text.str();
  return run;
}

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
