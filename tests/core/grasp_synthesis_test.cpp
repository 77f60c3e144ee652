// Both paper examples solved from fixed seeds; every returned feasible grasp is re-checked by
// the independent checker (its own URDF reading, kinematics and constraint formulas).
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "prehensile/core/optim/kinestatic_problem.hpp"
#include "support/geometry_checker.hpp"
#include "support/independent_checks.hpp"
#include "support/solution_checker.hpp"
#include "support/untimed_problem.hpp"

namespace prehensile {
namespace {

const std::filesystem::path kRoot = PREHENSILE_DATA_DIR;

GraspProblem example(const std::string& file) {
  return test_support::untimed(readProblemFile(kRoot / "resources/problems" / file,
                                               plugin::defaultHandRegistry(),
                                               ProblemSearchPaths{{kRoot}}));
}

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// Writes the result as a solution file and runs the independent checker on it.
void expectIndependentlyVerified(const GraspProblem& problem, const SynthesisResult& result,
                                 const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("prehensile_" + name + ".json");
  writeFileAtomically(path, serializeSolution(problem, result, kRoot));
  const auto failures = checker::checkSolutionFile(path, kRoot);
  EXPECT_TRUE(failures.empty()) << checker::formatFailures(failures);
}

TEST(GraspSynthesis, Example1FindsVerifiedGrasps) {
  GraspProblem p = example("example1.json");
  p.solver.starts = 16;
  p.solver.threads = 2;
  p.solver.seed = 7;
  const SynthesisResult r = synthesizeGrasps(p);
  EXPECT_EQ(r.stats.starts, 16);
  EXPECT_GE(r.stats.feasible, 12);  // the benchmark measures the fraction; this guards it
  ASSERT_FALSE(r.solutions.empty());
  for (std::size_t i = 1; i < r.solutions.size(); ++i)
    EXPECT_LE(r.solutions[i - 1].energy, r.solutions[i].energy);
  for (const GraspSolution& s : r.solutions) {
    EXPECT_TRUE(s.feasible);
    // Energies of the paper's variant lie around 0.77 to 1 (kinestatic-model.md).
    EXPECT_GT(s.energy, 0.5);
    // Torque limits, recomputed from the configurations.
    const Eigen::VectorXd tau = p.joint_stiffness.cwiseProduct(s.q_reference - s.q_grasping);
    for (int k = 0; k < tau.size(); ++k) {
      EXPECT_GE(std::abs(tau(k)), p.torque_min(k) * (1 - 1e-6));
      EXPECT_LE(std::abs(tau(k)), p.torque_max(k) * (1 + 1e-6));
    }
  }
  expectIndependentlyVerified(p, r, "example1");
}

// kinestatic-model.md quotes an independent search: lowest energy about 0.766, then 0.872, in
// mirror-image pairs. Those are the optima of phalanges without thickness; the shipped hand's
// phalanges are cylinders of radius 0.05 cm that must clear the ellipse, which 0.766 does not.
// With hair-thin phalanges the solver must find the quoted optimum, and that grasp must be
// infeasible for the shipped hand because of interpenetration (3) alone.
TEST(GraspSynthesis, Example1WithLineThinPhalangesReachesTheIndependentOptimum) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "prehensile_thin_planar_hand";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path shipped = kRoot / "hands/planar_two_finger";
  fs::copy_file(shipped / "planar_two_finger.hand.json", dir / "planar_two_finger.hand.json");
  std::string urdf = readText(shipped / "planar_two_finger.urdf");
  int thinned = 0;
  const std::string thick = "radius=\"0.05\"", thin = "radius=\"0.0001\"";
  for (auto at = urdf.find(thick); at != std::string::npos; at = urdf.find(thick, at)) {
    urdf.replace(at, thick.size(), thin);
    ++thinned;
  }
  ASSERT_EQ(thinned, 10)
      << "each phalanx: a visual and a collision cylinder of radius 0.05; each distal one also "
         "its rounded tip, a collision sphere";
  std::ofstream(dir / "planar_two_finger.urdf") << urdf;

  const GraspProblem shipped_problem = example("example1.json");
  std::string text = readText(kRoot / "resources/problems/example1.json");
  const std::string rel = "hands/planar_two_finger/planar_two_finger.hand.json";
  const auto at = text.find(rel);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, rel.size(), (dir / "planar_two_finger.hand.json").string());
  std::ofstream(dir / "example1_thin.json") << text;
  GraspProblem p = test_support::untimed(readProblemFile(
      dir / "example1_thin.json", plugin::defaultHandRegistry(), ProblemSearchPaths{{kRoot}}));
  p.solver.starts = 48;  // the 0.766 grasp and its mirror are each found by seeded starts
  p.solver.threads = 2;
  p.solver.seed = 1;
  const SynthesisResult r = synthesizeGrasps(p);
  ASSERT_GE(r.solutions.size(), 2u);
  const GraspSolution& best = r.solutions[0];
  EXPECT_NEAR(best.energy, 0.766, 1e-3);
  // Its mirror image: finger 1 and finger 2 swap their configurations.
  const GraspSolution& mirror = r.solutions[1];
  EXPECT_NEAR(mirror.energy, best.energy, 1e-6);
  EXPECT_TRUE(mirror.q_touching.head(2).isApprox(best.q_touching.tail(2), 1e-3));
  EXPECT_TRUE(mirror.q_touching.tail(2).isApprox(best.q_touching.head(2), 1e-3));
  expectIndependentlyVerified(p, r, "example1_thin");

  // The same point, judged with the shipped hand's phalanges: only (3) is violated.
  KinestaticProblem shipped_nlp(std::make_shared<const GraspProblem>(shipped_problem));
  ASSERT_EQ(shipped_nlp.variableCount(), static_cast<int>(best.y.size()));
  const auto violated =
      shipped_nlp.violations(best.y, shipped_problem.solver.feasibility_tolerance);
  ASSERT_FALSE(violated.empty());
  for (const ConstraintViolation& v : violated)
    EXPECT_EQ(v.group, toString(ConstraintGroup::kPenetration)) << v.detail;
  fs::remove_all(dir);
}

TEST(GraspSynthesis, Example2FindsVerifiedGrasps) {
  GraspProblem p = example("example2.json");
  p.solver.starts = 6;
  p.solver.threads = 2;
  p.solver.seed = 3;
  const SynthesisResult r = synthesizeGrasps(p);
  EXPECT_GE(r.stats.feasible, 3);
  ASSERT_FALSE(r.solutions.empty());
  for (const GraspSolution& s : r.solutions) {
    EXPECT_TRUE(s.feasible);
    EXPECT_GT(s.energy, 100.0);  // no grasp needs less than ~150 N mm (kinestatic-model.md)
    ASSERT_EQ(s.contacts.size(), 3u);
    // Aligned normals: the fingertip normal opposes the object's at touching.
    EXPECT_GT(s.clearance, -1.0);  // FCL: no deep cut of a phalanx at touching
  }
  expectIndependentlyVerified(p, r, "example2");
}

TEST(GraspSynthesis, ResultsDoNotDependOnThreadCount) {
  GraspProblem p = example("example1.json");
  p.solver.starts = 6;
  p.solver.seed = 11;
  p.solver.threads = 1;
  const SynthesisResult a = synthesizeGrasps(p);
  p.solver.threads = 2;
  const SynthesisResult b = synthesizeGrasps(p);
  ASSERT_EQ(a.solutions.size(), b.solutions.size());
  for (std::size_t i = 0; i < a.solutions.size(); ++i)
    EXPECT_DOUBLE_EQ(a.solutions[i].energy, b.solutions[i].energy);
}

TEST(GraspSynthesis, PaperExample1IsDiagnosedAsBlockedByTheMinimumTorque) {
  GraspProblem p = example("example1_paper.json");
  p.solver.starts = 8;
  p.solver.threads = 2;
  SynthesisOptions o;
  o.diagnosis_max_seconds = 600;  // the whole diagnosis (by default it gets the search's time)
  const SynthesisResult r = synthesizeGrasps(p, o);
  EXPECT_TRUE(r.solutions.empty());
  ASSERT_TRUE(r.has_best_infeasible);
  EXPECT_FALSE(r.best_infeasible.feasible);
  EXPECT_FALSE(r.best_infeasible.violations.empty());
  ASSERT_TRUE(r.diagnosis.ran);
  ASSERT_FALSE(r.diagnosis.blocking.empty());
  EXPECT_EQ(r.diagnosis.blocking.front(), "torque min (16)");
  // The independent search of kinestatic-model.md reached a smallest torque of about 0.8.
  EXPECT_GT(r.diagnosis.torque_min_fraction, 0.5);
  EXPECT_LT(r.diagnosis.torque_min_fraction, 1.0);
}

TEST(GraspSynthesis, CancelStopsPromptly) {
  GraspProblem p = example("example2.json");
  p.solver.starts = 200;
  p.solver.threads = 2;
  std::atomic<bool> cancel{false};
  SynthesisOptions options;
  options.cancel = &cancel;
  // Cancel once two starts are done, from the progress callback (a worker thread); then count
  // the starts that still report as done. A start in flight stops at its next evaluation and
  // says nothing, so none may finish after the flag is set. How long it takes is measured by
  // `prehensile-bench --example responsiveness`, not asserted here.
  std::atomic<int> after_cancel{0};
  options.progress = [&](const SynthesisProgress& pr) {
    if (cancel.load()) ++after_cancel;
    if (pr.starts_done >= 2) cancel = true;
  };
  const SynthesisResult r = synthesizeGrasps(p, options);
  EXPECT_TRUE(r.stats.cancelled);
  EXPECT_LT(r.stats.starts, 200);
  EXPECT_LE(after_cancel.load(), 1) << "starts kept running to the end after the Cancel";
}

TEST(GraspSynthesis, ProgressIsReportedForEveryStart) {
  GraspProblem p = example("example1.json");
  p.solver.starts = 5;
  p.solver.threads = 2;
  std::atomic<int> calls{0};
  int last_done = 0;
  SynthesisOptions options;
  options.progress = [&](const SynthesisProgress& pr) {
    ++calls;
    last_done = std::max(last_done, pr.starts_done);
  };
  synthesizeGrasps(p, options);
  EXPECT_EQ(calls.load(), 5);
  EXPECT_EQ(last_done, 5);
}

TEST(GraspSynthesis, PassiveFingersAreHeldAtTheirRestPosture) {
  // Example 2 pinched between thumb and index leaves the SAH's middle finger without a
  // contact. By default it stays at the hand's rest posture in all three configurations; a
  // problem's own rest posture moves it; "free" lets it take any posture clear of everything.
  // Every grasp is checked by both independent checkers (statics, and geometry: the passive
  // finger stays out of the object).
  GraspProblem base = example("example2.json");
  base.contacts.pop_back();
  const HandModel& hand = *base.hand;
  ASSERT_EQ(hand.fingers[static_cast<std::size_t>(base.contacts.back().finger)].name, "index");
  const std::vector<int>& passive =
      hand.fingers[static_cast<std::size_t>(hand.findFinger("middle"))].dofs;
  ASSERT_FALSE(passive.empty());
  Eigen::VectorXd curled = hand.rest_posture;
  for (const int k : passive)
    curled(k) = hand.dof_lower(k) + 0.6 * (hand.dof_upper(k) - hand.dof_lower(k));
  struct Case {
    const char* name;
    PassiveFingers mode;
    Eigen::VectorXd rest;
  };
  for (const Case& c :
       {Case{"rest", PassiveFingers::kRest, {}}, Case{"curled", PassiveFingers::kRest, curled},
        Case{"free", PassiveFingers::kFree, {}}}) {
    SCOPED_TRACE(c.name);
    GraspProblem p = base;
    p.passive_fingers = c.mode;
    p.rest_posture = c.rest;
    p.solver.starts = 8;
    p.solver.threads = 2;
    SynthesisOptions options;
    options.diagnose_infeasible = false;
    const SynthesisResult r = synthesizeGrasps(p, options);
    ASSERT_FALSE(r.solutions.empty());
    const Eigen::VectorXd rest = restPosture(p);
    double moved = 0.0;
    for (const GraspSolution& s : r.solutions)
      for (const int k : passive) {
        const double off =
            std::max({std::abs(s.q_touching(k) - rest(k)), std::abs(s.q_grasping(k) - rest(k)),
                      std::abs(s.q_reference(k) - rest(k))});
        if (c.mode == PassiveFingers::kRest) {
          EXPECT_LT(off, 1e-12) << hand.dof_names[static_cast<std::size_t>(k)];
        }
        moved = std::max(moved, off);
        EXPECT_NEAR(s.torques(k), 0.0, 1e-9);
      }
    if (c.mode == PassiveFingers::kFree) {
      EXPECT_GT(moved, 1e-3) << "the free middle finger never moved";
    }
    const auto path = std::filesystem::temp_directory_path() /
                      (std::string("prehensile_passive_") + c.name + ".json");
    writeFileAtomically(path, serializeSolution(p, r, kRoot));
    test_support::expectIndependentChecksPass(path, kRoot);
    // The file says where the passive fingers were held, and reads back the same.
    const SolutionDocument doc = readSolutionFile(path);
    EXPECT_EQ(doc.problem.passive_fingers, c.mode);
    EXPECT_TRUE(restPosture(doc.problem).isApprox(rest, 1e-12));
  }
}

}  // namespace
}  // namespace prehensile
