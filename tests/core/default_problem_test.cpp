// Every shipped hand starts from a problem that solves: the workbench opens on it, and choosing
// a hand there gives it (defaultProblem). Each default is solved here with a few starts and its
// grasps re-checked by the independent checker.
#include <gtest/gtest.h>

#include <filesystem>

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

/// The hands the product ships: sidecars under hands/ of the checkout, plugin or data-only.
std::vector<const plugin::HandEntry*> shippedHands() {
  std::vector<const plugin::HandEntry*> out;
  const fs::path hands = (kRoot / "hands").lexically_normal();
  for (const plugin::HandEntry& e : plugin::defaultHandRegistry().hands()) {
    if (!e.hand) continue;
    const fs::path rel = e.hand->sidecar_path.lexically_relative(hands);
    if (!rel.empty() && *rel.begin() != "..") out.push_back(&e);
  }
  return out;
}

TEST(DefaultProblem, EveryShippedHandStartsFromAProblemThatSolves) {
  const std::vector<const plugin::HandEntry*> hands = shippedHands();
  ASSERT_GE(hands.size(), 4u);
  for (const plugin::HandEntry* e : hands) {
    SCOPED_TRACE(e->id);
    GraspProblem p = defaultProblem(e->hand, plugin::defaultHandRegistry(), e->initial_guess);
    EXPECT_EQ(p.hand, e->hand);
    validate(p);
    ASSERT_FALSE(e->hand->default_problem.empty()) << "a shipped hand without a default problem";
    p = test_support::untimed(p);
    p.solver.starts = 4;
    p.solver.threads = 2;
    const SynthesisResult r = synthesizeGrasps(p);
    EXPECT_GE(r.stats.feasible, 1);
    const fs::path path = fs::temp_directory_path() / ("prehensile_default_" + e->id + ".json");
    writeFileAtomically(path, serializeSolution(p, r, kRoot));
    test_support::expectIndependentChecksPass(path, kRoot);
    fs::remove(path);
  }
}

TEST(DefaultProblem, ADefaultProblemOfAnotherHandIsRefused) {
  const plugin::HandEntry* sah = plugin::defaultHandRegistry().find("schunk_sah");
  ASSERT_NE(sah, nullptr);
  HandModel wrong = *sah->hand;
  wrong.default_problem = kRoot / "resources/problems/example1.json";  // the planar hand's
  try {
    defaultProblem(std::make_shared<const HandModel>(wrong), plugin::defaultHandRegistry());
    FAIL() << "accepted another hand's problem";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("example1.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace prehensile
