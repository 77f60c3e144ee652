// The synergy-constrained reference hand (q_r = mean + S z): problem files that ask for it,
// the errors they get, and example 2 solved on two of the SAH's shipped synergies, every grasp
// re-checked by the independent checker and against the basis.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "prehensile/core/plugin/hand_registry.hpp"
#include "support/independent_checks.hpp"
#include "support/untimed_problem.hpp"

namespace prehensile {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = PREHENSILE_DATA_DIR;

/// Example 2's problem text with `synergies` added.
std::string example2With(const std::string& synergies) {
  std::ifstream in(kRoot / "resources/problems/example2.json");
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::size_t end = text.rfind('}');
  return text.substr(0, end) + ", \"synergies\": " + synergies + "}";
}

GraspProblem parseExample2With(const std::string& synergies) {
  return parseProblem(example2With(synergies), kRoot / "resources/problems/example2.json",
                      plugin::defaultHandRegistry(), ProblemSearchPaths{{kRoot}, {}});
}

std::string parseError(const std::string& synergies) {
  try {
    parseExample2With(synergies);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(Synergies, TheSahSidecarShipsThreeAndAProblemTakesTheFirstFew) {
  const GraspProblem p = parseExample2With(R"({"count": 2})");
  ASSERT_EQ(p.hand->synergies.count(), 3);
  EXPECT_FALSE(p.hand->synergies.method.empty());
  ASSERT_EQ(p.synergies.count(), 2);
  EXPECT_EQ(p.synergies.names[0], p.hand->synergies.names[0]);
  EXPECT_TRUE(p.synergies.columns.isApprox(p.hand->synergies.columns.leftCols(2)));
  // Written back as it was asked for, and read again to the same basis.
  const std::string text = serializeProblem(p, plugin::defaultHandRegistry());
  EXPECT_NE(text.find("\"count\": 2"), std::string::npos) << text;
  const GraspProblem again =
      parseProblem(text, kRoot / "resources/problems/x.json", plugin::defaultHandRegistry(),
                   ProblemSearchPaths{{kRoot}, {}});
  EXPECT_TRUE(again.synergies.columns.isApprox(p.synergies.columns));
}

TEST(Synergies, ExplicitColumnsReadAndRoundTrip) {
  const GraspProblem p = parseExample2With(R"({"mean": {"thumb_j0": 0.2},
      "columns": [{"name": "close", "joints": {"index_j2": 1, "middle_j2": 1}, "range": [-1, 2]}]})");
  ASSERT_EQ(p.synergies.count(), 1);
  EXPECT_DOUBLE_EQ(p.synergies.mean(0), 0.2);
  EXPECT_DOUBLE_EQ(p.synergies.z_lower(0), -1);
  EXPECT_DOUBLE_EQ(p.synergies.z_upper(0), 2);
  EXPECT_DOUBLE_EQ(p.synergies.columns.col(0).sum(), 2.0);
  const GraspProblem again = parseProblem(
      serializeProblem(p, plugin::defaultHandRegistry()), kRoot / "resources/problems/x.json",
      plugin::defaultHandRegistry(), ProblemSearchPaths{{kRoot}, {}});
  EXPECT_EQ(again.synergies.names, p.synergies.names);
  EXPECT_TRUE(again.synergies.columns.isApprox(p.synergies.columns));
  EXPECT_TRUE(again.synergies.mean.isApprox(p.synergies.mean));
}

TEST(Synergies, NonsenseIsRefusedWithItsField) {
  EXPECT_NE(parseError(R"({"count": 4})").find("/synergies/count"), std::string::npos)
      << parseError(R"({"count": 4})");
  const std::string dependent = parseError(R"({"columns": [
      {"name": "a", "joints": {"index_j1": 1}}, {"name": "b", "joints": {"index_j1": 2}}]})");
  EXPECT_NE(dependent.find("linearly dependent"), std::string::npos) << dependent;
  const std::string unknown = parseError(R"({"columns": [{"name": "a", "joints": {"pinky": 1}}]})");
  EXPECT_NE(unknown.find("/synergies/columns/0/joints/pinky"), std::string::npos) << unknown;
  const std::string range =
      parseError(R"({"columns": [{"name": "a", "joints": {"index_j1": 1}, "range": [1, -1]}]})");
  EXPECT_NE(range.find("/synergies/columns/0/range"), std::string::npos) << range;
  const std::string twice = parseError(
      R"({"columns": [{"name": "a", "joints": {"index_j1": 1}}, {"name": "a", "joints": {"index_j2": 1}}]})");
  EXPECT_NE(twice.find("/synergies/columns/1/name"), std::string::npos) << twice;
}

TEST(Synergies, Example2OnTwoSynergiesFindsVerifiedGrasps) {
  GraspProblem p = test_support::untimed(parseExample2With(R"({"count": 2})"));
  p.solver.starts = 16;
  const SynthesisResult r = synthesizeGrasps(p);
  // Two synergies leave the reference 2 of its 10 dimensions: about one guess in 35 lands
  // (README, "Synergies"), and a start tries up to 48. Half of the starts at least find a grasp
  // (these 16 find 11; the result does not depend on the machine or the thread count).
  EXPECT_GE(r.stats.feasible, 8);
  ASSERT_FALSE(r.solutions.empty());
  for (const GraspSolution& s : r.solutions) {
    ASSERT_EQ(s.synergy_z.size(), 2);
    // The reference the controller commands is on the synergies, within their ranges.
    EXPECT_TRUE(s.q_reference.isApprox(p.synergies.reference(s.synergy_z), 1e-12));
    for (int j = 0; j < 2; ++j) {
      EXPECT_GE(s.synergy_z(j), p.synergies.z_lower(j));
      EXPECT_LE(s.synergy_z(j), p.synergies.z_upper(j));
    }
  }
  const fs::path path = fs::temp_directory_path() / "prehensile_synergies_example2.json";
  writeFileAtomically(path, serializeSolution(p, r, kRoot));
  test_support::expectIndependentChecksPass(path, kRoot);
  // The file says z next to q_r, and reads back to the same numbers.
  const SolutionDocument back = readSolutionFile(path);
  ASSERT_FALSE(back.result.solutions.empty());
  EXPECT_TRUE(
      back.result.solutions.front().synergy_z.isApprox(r.solutions.front().synergy_z, 1e-12));
  // The problem section carries the basis, so that the file re-evaluates and names each z.
  ASSERT_EQ(back.problem.synergies.count(), 2);
  EXPECT_EQ(back.problem.synergies.names, p.synergies.names);
  EXPECT_TRUE(back.problem.synergies.columns.isApprox(p.synergies.columns, 1e-12));
  EXPECT_TRUE(back.problem.synergies.mean.isApprox(p.synergies.mean, 1e-12));
  EXPECT_TRUE(back.problem.synergies.z_lower.isApprox(p.synergies.z_lower, 1e-12));
  fs::remove(path);
}

}  // namespace
}  // namespace prehensile
