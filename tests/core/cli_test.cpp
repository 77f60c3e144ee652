// The headless command on good and bad input: exit codes and messages.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "support/solution_checker.hpp"

namespace {

const std::filesystem::path kRoot = PREHENSILE_DATA_DIR;

struct CliRun {
  int status = -1;
  std::string output;  // stdout and stderr
};

CliRun runCli(const std::string& args) {
  const std::string command = std::string(PREHENSILE_CLI) + " " + args + " 2>&1";
  CliRun r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buffer;
  while (fgets(buffer.data(), buffer.size(), pipe)) r.output += buffer.data();
  const int status = pclose(pipe);
  r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST(Cli, SolvesExampleOneAndWritesAVerifiedFile) {
  const auto out = std::filesystem::temp_directory_path() / "prehensile_cli_example1.json";
  const CliRun r = runCli("solve --example 1 --starts 8 --seed 2 --quiet --out " + out.string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("feasible"), std::string::npos);
  ASSERT_TRUE(std::filesystem::exists(out));
  const auto failures = prehensile::checker::checkSolutionFile(out, kRoot);
  EXPECT_TRUE(failures.empty()) << prehensile::checker::formatFailures(failures);
}

TEST(Cli, BadInputGivesAClearErrorAndExitCode2) {
  const std::filesystem::path data = kRoot / "tests/data/problems";
  const struct {
    std::string args;
    std::string expected;  // a piece of the message
  } cases[] = {
      {"solve " + (data / "malformed.json").string(), "line"},
      {"solve " + (data / "unknown_hand.json").string(), "hand"},
      {"solve " + (data / "region_outside.json").string(), "region"},
      {"solve " + (data / "unknown_key.json").string(), "unknown"},
      {"solve /nonexistent/problem.json", "problem.json"},
      {"solve --example 3", "--example"},
      {"solve --example 1 --starts zero", "--starts"},
      {"solve --example 1 --package-path nodir", "NAME=DIR"},
      {"solve --example 1 --diagnosis-seconds -1", "--diagnosis-seconds"},
      {"solve --example 1 --package-path =/tmp", "NAME=DIR"},
      {"frobnicate", "unknown command"},
  };
  for (const auto& c : cases) {
    const CliRun r = runCli(c.args);
    EXPECT_EQ(r.status, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.args << "\n" << r.output;
  }
}

// The diagnosis of an infeasible problem can be skipped, and is cut at its time bound with a
// sentence that says so.
TEST(Cli, DiagnosisCanBeSkippedOrBounded) {
  const CliRun skipped = runCli("solve --example 1-paper --starts 4 --quiet --no-diagnosis");
  EXPECT_EQ(skipped.status, 1) << skipped.output;
  EXPECT_EQ(skipped.output.find("diagnosis:"), std::string::npos) << skipped.output;
  const CliRun bounded =
      runCli("solve --example 1-paper --starts 4 --quiet --diagnosis-seconds 0.001");
  EXPECT_EQ(bounded.status, 1) << bounded.output;
  EXPECT_NE(bounded.output.find("time bound (0.001 s)"), std::string::npos) << bounded.output;
}

// hand import writes a sidecar that loads and a problem beside it, and says what it guessed.
TEST(Cli, HandImportWritesASidecarAndAProblem) {
  const auto dir = std::filesystem::temp_directory_path() / "prehensile_cli_hand_import";
  std::filesystem::remove_all(dir);
  const std::string urdf = (kRoot / "hands/schunk_sah/schunk_sah.urdf").string();
  const CliRun r = runCli("hand import " + urdf + " --out " + dir.string() + " --name sah");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("guessed"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "sah.hand.json")) << r.output;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "sah_sphere.json")) << r.output;
  const CliRun bad = runCli("hand import " + urdf + " --out " + dir.string() + " --unit inch");
  EXPECT_EQ(bad.status, 2) << bad.output;
  EXPECT_NE(bad.output.find("--unit"), std::string::npos) << bad.output;
  const CliRun missing = runCli("hand import /nonexistent.urdf --out " + dir.string());
  EXPECT_EQ(missing.status, 2) << missing.output;
  EXPECT_NE(missing.output.find("nonexistent.urdf"), std::string::npos) << missing.output;
}

// --out into a folder that does not exist yet makes it.
TEST(Cli, SolveOutMakesItsFolder) {
  const auto dir = std::filesystem::temp_directory_path() / "prehensile_cli_new_folder";
  std::filesystem::remove_all(dir);
  const auto out = dir / "a" / "b" / "sol.json";
  const CliRun r = runCli("solve --example 1 --starts 2 --quiet --out " + out.string());
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_TRUE(std::filesystem::is_regular_file(out)) << r.output;
}

// A hand whose URDF names its meshes by package://, solved with --package-path pointing at
// the package (from a folder where nothing above the URDF leads to it).
TEST(Cli, PackagePathResolvesTheHandsMeshes) {
  const auto dir = std::filesystem::temp_directory_path() / "prehensile_cli_package_path";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const auto hands = kRoot / "tests/data/hands";
  for (const char* f : {"sah_package_uris.hand.json", "sah_package_uris.urdf"})
    std::filesystem::copy_file(hands / "sah_package_uris" / f, dir / f);
  std::ifstream in(kRoot / "tests/data/problems/sah_m_meshes_ellipsoid.json");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string hand = "../hands/sah_metres_meshes/sah_metres_meshes.hand.json";
  text.replace(text.find(hand), hand.size(), "sah_package_uris.hand.json");
  std::ofstream(dir / "problem.json") << text;
  const std::string base = "solve " + (dir / "problem.json").string() + " --starts 2 --quiet";
  const CliRun without = runCli(base);
  EXPECT_EQ(without.status, 2) << without.output;
  EXPECT_NE(without.output.find("package 'sah_metres_meshes' not found"), std::string::npos)
      << without.output;
  const CliRun with =
      runCli(base + " --package-path sah_metres_meshes=" + (hands / "sah_metres_meshes").string() +
             " --out " + (dir / "sol.json").string());
  EXPECT_LE(with.status, 1) << with.output;
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "sol.json")) << with.output;
}

TEST(Cli, BrokenHandUrdfGivesAClearError) {
  // A problem that names a hand whose URDF has a joint with a missing child link.
  const auto problem = std::filesystem::temp_directory_path() / "prehensile_broken_hand.json";
  std::ofstream(problem) << R"({"format": "prehensile-problem/1", "hand": ")"
                         << (kRoot / "tests/data/hands/broken_joint.hand.json").string()
                         << R"(", "object": {"type": "ellipse", "semi_axes": [0.8, 0.7]}})";
  const CliRun r = runCli("solve " + problem.string());
  EXPECT_EQ(r.status, 2) << r.output;
  EXPECT_NE(r.output.find("broken_joint.urdf"), std::string::npos) << r.output;
}

TEST(Cli, ListsTheShippedHands) {
  const CliRun r = runCli("hands");
  EXPECT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("planar_two_finger"), std::string::npos);
  EXPECT_NE(r.output.find("schunk_sah"), std::string::npos);
}

}  // namespace
