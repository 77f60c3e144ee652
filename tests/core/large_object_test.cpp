// "A feasible grasp never passes through the object": the SAH on objects large enough for
// its palm and proximal phalanges to reach them (tests/data/problems/sah_*.json), and every
// shipped problem, solved by core and then measured by the independent geometry checker
// (support/geometry_checker.hpp) on the exact collision shapes: no feasible grasp may
// penetrate the object, or the hand itself, by more than the checker's tolerance.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "support/geometry_checker.hpp"
#include "support/untimed_problem.hpp"

namespace prehensile {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = PREHENSILE_DATA_DIR;

struct Outcome {
  int feasible = 0;
  checker::GeometryReport report;
};

/// Solves `problem` with `starts` starts, writes core's solution file and checks it.
Outcome solveAndCheck(const fs::path& problem, int starts) {
  GraspProblem p = test_support::untimed(
      readProblemFile(problem, plugin::defaultHandRegistry(), ProblemSearchPaths{{kRoot}}));
  p.solver.starts = starts;
  SynthesisOptions options;
  options.diagnose_infeasible = false;  // its relaxed re-solves say nothing about geometry
  const SynthesisResult result = synthesizeGrasps(p, options);
  const fs::path out =
      fs::temp_directory_path() / ("prehensile_geometry_" + problem.stem().string() + "_" +
                                   std::to_string(::getpid()) + ".json");
  writeFileAtomically(out, serializeSolution(p, result, kRoot));
  Outcome o;
  for (const GraspSolution& s : result.solutions) o.feasible += s.feasible ? 1 : 0;
  o.report = checker::checkSolutionGeometry(out, kRoot);
  fs::remove(out);
  return o;
}

/// One line: how many feasible grasps penetrate, how deep at most, and which links.
std::string summary(const std::string& name, const Outcome& o) {
  std::set<int> bad;
  std::map<std::string, std::pair<int, double>> by_check;  // check -> (count, deepest)
  std::map<std::string, int> links;
  for (const auto& f : o.report.failures) {
    bad.insert(f.solution);
    auto& [count, deepest] = by_check[f.check];
    ++count;
    deepest = std::max(deepest, f.depth);
    ++links[f.other == "object" ? f.link : f.link + "|" + f.other];
  }
  std::ostringstream s;
  s.precision(3);
  s << name << ": " << o.feasible << " feasible, " << bad.size() << " penetrate (tolerance "
    << o.report.tolerance << ")";
  for (const auto& [check, cd] : by_check) {
    s << "; " << check << ": " << cd.first << " failures, deepest " << cd.second;
  }
  if (!links.empty()) {
    s << "; links";
    for (const auto& [link, n] : links) s << " " << link << " x" << n;
  }
  return s.str();
}

void expectNoPenetration(const std::string& name, const Outcome& o) {
  std::cout << "[ geometry ] " << summary(name, o) << "\n";
  EXPECT_TRUE(o.report.failures.empty()) << checker::formatGeometryReport(o.report);
}

std::string testName(const ::testing::TestParamInfo<std::string>& info) {
  std::string n = fs::path(info.param).stem().string();
  for (char& c : n) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return n;
}

// ---- The large objects: at least one feasible grasp, none penetrating ----

class LargeObjectGeometry : public ::testing::TestWithParam<std::string> {};

TEST_P(LargeObjectGeometry, FeasibleGraspsDoNotPenetrate) {
  const Outcome o = solveAndCheck(kRoot / "tests/data/problems" / GetParam(), 8);
  EXPECT_GE(o.feasible, 1);
  expectNoPenetration(GetParam(), o);
}

// sah_m_meshes_*: the SAH in metres with every collision shape a mesh whose frame lies off
// its geometry (tests/data/hands/sah_metres_meshes, scripts/generate_test_hands.py).
INSTANTIATE_TEST_SUITE_P(Sah, LargeObjectGeometry,
                         ::testing::Values("sah_large_box.json", "sah_bottle.json",
                                           "sah_cylinder.json", "sah_ellipsoid.json",
                                           "sah_m_meshes_box.json", "sah_m_meshes_ellipsoid.json"),
                         testName);

// ---- Every shipped problem (resources/problems/*.json, objects/*/*.json) ----

std::vector<std::string> shippedProblems() {
  std::vector<std::string> out;
  const auto add = [&](const fs::path& dir) {
    std::error_code ec;
    for (const auto& e : fs::directory_iterator(dir, ec)) {
      if (e.path().extension() == ".json") out.push_back(fs::relative(e.path(), kRoot).string());
    }
  };
  add(kRoot / "resources/problems");
  std::error_code ec;
  for (const auto& d : fs::directory_iterator(kRoot / "objects", ec)) {
    if (d.is_directory()) add(d.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

class ShippedProblemsGeometry : public ::testing::TestWithParam<std::string> {};

// Infeasible problems (example1_paper) pass trivially: only what is feasible is measured.
TEST_P(ShippedProblemsGeometry, FeasibleGraspsDoNotPenetrate) {
  expectNoPenetration(GetParam(), solveAndCheck(kRoot / GetParam(), 8));
}

INSTANTIATE_TEST_SUITE_P(Shipped, ShippedProblemsGeometry, ::testing::ValuesIn(shippedProblems()),
                         testName);

// The shipped 16-dof hand (hands/allegro_class) on its sphere with the default budgets: at
// least half of the starts feasible, on four fingers and on three (the ring finger without a
// contact), and none penetrating. The run is deterministic (one thread, no time budget).
TEST(SixteenDofHand, HalfTheStartsAreFeasibleWithTheDefaults) {
  for (const char* file : {"allegro_sphere40_pads.json", "allegro_sphere40_three.json"}) {
    const Outcome o = solveAndCheck(kRoot / "resources/problems" / file, 8);
    EXPECT_GE(o.feasible, 4) << file;
    expectNoPenetration(file, o);
  }
}

}  // namespace
}  // namespace prehensile
