// The solver on problems that push it to its edges: degenerate regions, singular and broken
// starting points, unreachable objects, infeasible limits, tight budgets. Whatever happens, a
// solve ends with a clear status, nothing it returns holds NaN, and every grasp it calls
// feasible passes the independent checker.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>

#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "prehensile/core/optim/kinestatic_problem.hpp"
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

bool finite(const Eigen::Isometry3d& X) { return X.matrix().allFinite(); }

/// Every number a caller could read from a solution is finite.
void expectFinite(const GraspSolution& s, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_TRUE(std::isfinite(s.energy));
  EXPECT_TRUE(std::isfinite(s.max_violation));
  EXPECT_TRUE(s.q_touching.allFinite());
  EXPECT_TRUE(s.q_grasping.allFinite());
  EXPECT_TRUE(s.q_reference.allFinite());
  EXPECT_TRUE(s.torques.allFinite());
  EXPECT_TRUE(finite(s.X_WP));
  for (const SolvedContact& c : s.contacts) {
    EXPECT_TRUE(c.point.allFinite());
    EXPECT_TRUE(c.normal.allFinite());
    EXPECT_TRUE(c.force.allFinite());
    EXPECT_TRUE(c.moment.allFinite());
  }
}

/// The result is well formed: finite numbers everywhere, feasible grasps independently
/// verified, and when nothing is feasible a best attempt that says what it violates.
void expectClearOutcome(const GraspProblem& problem, const SynthesisResult& r,
                        const std::string& name) {
  for (const GraspSolution& s : r.solutions) {
    EXPECT_TRUE(s.feasible);
    expectFinite(s, name + " solution");
  }
  if (!r.solutions.empty()) {
    const auto path = std::filesystem::temp_directory_path() / ("prehensile_" + name + ".json");
    writeFileAtomically(path, serializeSolution(problem, r, kRoot));
    const auto failures = checker::checkSolutionFile(path, kRoot);
    EXPECT_TRUE(failures.empty()) << checker::formatFailures(failures);
  } else if (!r.stats.cancelled && r.stats.starts > 0) {
    ASSERT_TRUE(r.has_best_infeasible) << name;
    EXPECT_FALSE(r.best_infeasible.feasible);
    EXPECT_GT(r.best_infeasible.max_violation, 0.0);
    EXPECT_FALSE(r.best_infeasible.violations.empty()) << name << ": no violated group named";
  }
}

SynthesisOptions quick() {
  SynthesisOptions o;
  o.diagnose_infeasible = false;
  return o;
}

TEST(SolverRobustness, NonFiniteStateIsNeverFeasible) {
  // A point with NaN anywhere must count as violated, not pass every comparison.
  GraspProblem p = example("example1.json");
  KinestaticProblem formulation(std::make_shared<const GraspProblem>(p));
  Eigen::VectorXd y = 0.5 * (formulation.lowerBounds() + formulation.upperBounds());
  y(0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(formulation.maxScaledViolation(y) <= p.solver.feasibility_tolerance);
  EXPECT_FALSE(formulation.decode(y).feasible);
  y(0) = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(formulation.decode(y).feasible);
}

TEST(SolverRobustness, PointRegionEndsWithAClearStatus) {
  // A region of zero extent: the contact point is fixed on the object.
  GraspProblem p = example("example1.json");
  for (ContactSpec& c : p.contacts)
    c.region.upper = c.region.lower = 0.5 * (c.region.lower + c.region.upper);
  p.solver.starts = 4;
  p.solver.threads = 2;
  const SynthesisResult r = synthesizeGrasps(p, quick());
  EXPECT_EQ(r.stats.starts, 4);
  expectClearOutcome(p, r, "point_region");
  for (const GraspSolution& s : r.solutions)
    for (std::size_t c = 0; c < s.contacts.size(); ++c)
      EXPECT_NEAR(s.contacts[c].gamma(0), p.contacts[c].region.lower(0), 1e-9);
}

TEST(SolverRobustness, ZeroStiffnessIsRefusedNamingTheField) {
  GraspProblem p = example("example1.json");
  p.joint_stiffness(2) = 0.0;
  try {
    synthesizeGrasps(p);
    FAIL() << "zero joint stiffness accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/joint_stiffness/2"), std::string::npos) << e.what();
  }
  p = example("example1.json");
  p.contacts[1].stiffness(0) = 0.0;
  try {
    synthesizeGrasps(p);
    FAIL() << "zero contact stiffness accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("stiffness/0"), std::string::npos) << e.what();
  }
}

TEST(SolverRobustness, SingularStartingConfigurationIsSurvived) {
  // Straight fingers (all joints zero): the finger Jacobians lose rank there.
  GraspProblem p = example("example1.json");
  p.initial_guess = [](const GraspProblem& problem, std::mt19937_64&, InitialGuess& g) {
    g.q_touching = Eigen::VectorXd::Zero(problem.hand->dofCount());
    g.X_WP = Eigen::Isometry3d::Identity();
    return true;
  };
  p.solver.starts = 4;
  p.solver.threads = 2;
  const SynthesisResult r = synthesizeGrasps(p, quick());
  expectClearOutcome(p, r, "singular_start");
}

TEST(SolverRobustness, BrokenHookGuessFallsBackToTheGenericOne) {
  // A plugin hook that hands back NaN, a wrong size or values outside the joint limits.
  int call = 0;
  GraspProblem p = example("example1.json");
  p.initial_guess = [&call](const GraspProblem& problem, std::mt19937_64&, InitialGuess& g) {
    const int dofs = problem.hand->dofCount();
    switch (call++ % 3) {
      case 0:
        g.q_touching = Eigen::VectorXd::Constant(dofs, std::numeric_limits<double>::quiet_NaN());
        break;
      case 1:
        g.q_touching = Eigen::VectorXd::Zero(dofs + 1);
        break;
      default:
        g.q_touching = Eigen::VectorXd::Constant(dofs, 1e6);
        g.gamma.assign(problem.contacts.size(), Eigen::Vector2d::Constant(1e9));
    }
    return true;
  };
  p.solver.starts = 6;
  p.solver.threads = 1;  // the hook counts calls; one thread keeps that simple
  const SynthesisResult r = synthesizeGrasps(p, quick());
  EXPECT_EQ(r.stats.starts, 6);
  expectClearOutcome(p, r, "broken_hook");
  EXPECT_FALSE(r.solutions.empty()) << "the generic guesses should still find grasps";
}

TEST(SolverRobustness, UnreachableObjectIsReportedInfeasible) {
  // The palm may only sit far beyond the fingers' reach of the ellipse.
  GraspProblem p = example("example1.json");
  p.has_palm_bounds = true;
  p.palm_bounds.lower = Eigen::Vector3d(20.0, 20.0, 0.0);
  p.palm_bounds.upper = Eigen::Vector3d(21.0, 21.0, 0.0);
  p.solver.starts = 3;
  p.solver.threads = 2;
  SynthesisOptions o;
  o.diagnose_infeasible = true;
  const SynthesisResult r = synthesizeGrasps(p, o);
  EXPECT_TRUE(r.solutions.empty());
  expectClearOutcome(p, r, "unreachable");
  bool reach_named = false;
  for (const ConstraintViolation& v : r.best_infeasible.violations)
    reach_named = reach_named || v.group.find("reach") != std::string::npos ||
                  v.group.find("bound") != std::string::npos;
  EXPECT_TRUE(reach_named) << "the best attempt should name reachability";
  EXPECT_TRUE(r.diagnosis.ran);
  EXPECT_FALSE(r.diagnosis.summary.empty());
}

TEST(SolverRobustness, TimeBudgetBoundsEveryStart) {
  // The printed Example 1 is infeasible, so every start spends its attempts to the end; with
  // an iteration budget far beyond reach, only the time budget can stop it.
  GraspProblem p = example("example1_paper.json");
  p.solver.max_iterations = 1000000;
  p.solver.max_seconds_per_start = 0.05;
  KinestaticProblem formulation(std::make_shared<const GraspProblem>(p));
  for (int i = 0; i < 3; ++i) {
    const StartOutcome o = runStart(formulation, i);
    EXPECT_FALSE(o.solution.feasible);
    expectFinite(o.solution, "budgeted start");
    // Every optimiser run gets what is left of the start's budget; one last evaluation and
    // the decoding may run over, never several budgets. The slack is for a sanitizer build on
    // a loaded machine; an unbounded start runs for minutes.
    EXPECT_LT(o.time_ms, 1000.0 * 4 * p.solver.max_seconds_per_start + 1000.0) << "start " << i;
  }
}

TEST(SolverRobustness, CancelStopsAStartAtItsNextEvaluation) {
  // The printed Example 1 never lands, so an uncancelled start runs all its attempts; a start
  // whose flag is already set stops in its first optimiser run.
  GraspProblem p = example("example1_paper.json");
  KinestaticProblem formulation(std::make_shared<const GraspProblem>(p));
  const StartOutcome full = runStart(formulation, 0);
  EXPECT_FALSE(full.cancelled);
  const std::atomic<bool> cancel{true};
  const StartOutcome stopped = runStart(formulation, 0, &cancel);
  EXPECT_TRUE(stopped.cancelled);
  EXPECT_FALSE(stopped.solution.feasible);
  expectFinite(stopped.solution, "cancelled start");
  EXPECT_LT(stopped.evaluations, full.evaluations / 4)
      << "a cancelled start ran " << stopped.evaluations << " evaluations, an uncancelled "
      << full.evaluations;
}

TEST(SolverRobustness, IterationBudgetEndsEveryStart) {
  GraspProblem p = example("example2.json");
  p.solver.max_iterations = 3;
  p.solver.starts = 4;
  p.solver.threads = 2;
  const SynthesisResult r = synthesizeGrasps(p, quick());
  EXPECT_EQ(r.stats.starts, 4);
  expectClearOutcome(p, r, "iteration_budget");
  // The budget, not a constraint, ended every start, and the result says so.
  ASSERT_TRUE(r.solutions.empty());
  EXPECT_EQ(r.best_infeasible.stop_reason, StopReason::kIterationLimit);
  EXPECT_EQ(r.stats.stopped_by_budget, 4);
}

TEST(SolverRobustness, ConvergedStartsAreNotCountedAsOutOfBudget) {
  // Example 2 with the defaults: every start lands, so none is counted as cut short.
  GraspProblem p = example("example2.json");
  p.solver.starts = 4;
  p.solver.threads = 2;
  const SynthesisResult r = synthesizeGrasps(p, quick());
  ASSERT_FALSE(r.solutions.empty());
  // A feasible start may still have used its whole budget (it landed on its last steps): it
  // says so, and is not counted as cut short.
  for (const GraspSolution& s : r.solutions)
    EXPECT_TRUE(s.stop_reason == StopReason::kConverged ||
                s.stop_reason == StopReason::kIterationLimit)
        << toString(s.stop_reason);
  EXPECT_EQ(r.stats.stopped_by_budget, 0);
}

TEST(SolverRobustness, TimeBudgetIsReportedAsSuch) {
  GraspProblem p = example("allegro_sphere40_pads.json");
  p.solver.starts = 2;
  p.solver.threads = 2;
  p.solver.max_iterations = 1000000;
  p.solver.max_seconds_per_start = 0.02;
  const SynthesisResult r = synthesizeGrasps(p, quick());
  ASSERT_TRUE(r.solutions.empty());
  ASSERT_TRUE(r.has_best_infeasible);
  EXPECT_EQ(r.best_infeasible.stop_reason, StopReason::kTimeLimit);
  EXPECT_EQ(r.stats.stopped_by_budget, 2);
}

TEST(SolverRobustness, AThrowingPluginHookIsReportedAndStopsTheSearch) {
  // A hand plugin's initial-guess hook runs inside the search, on the worker threads. What it
  // throws ends the solve with an error that names the hook; the other workers stop rather
  // than run the remaining starts.
  GraspProblem p = example("example2.json");
  p.solver.starts = 200;
  p.solver.threads = 2;
  auto calls = std::make_shared<std::atomic<int>>(0);
  p.initial_guess = [calls](const GraspProblem&, std::mt19937_64&, InitialGuess&) -> bool {
    if (calls->fetch_add(1) == 2) throw std::runtime_error("calibration table is empty");
    return false;  // declined: the generic guess is used
  };
  try {
    synthesizeGrasps(p, quick());
    ADD_FAILURE() << "the hook's exception was swallowed";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("initial-guess hook failed: calibration table is empty"),
              std::string::npos)
        << e.what();
  }
  // The hook runs once per attempt of a start. After the third call threw, the other worker
  // finishes the start it holds (at most staged_attempts calls) and takes no new one.
  EXPECT_LE(calls->load(), 3 + attemptBudget(p)) << "starts went on after the hook failed";
}

TEST(SolverRobustness, AbsurdBudgetsAreRefusedNamingTheField) {
  auto expectRefused = [](GraspProblem p, const std::string& field) {
    try {
      synthesizeGrasps(p, quick());
      ADD_FAILURE() << field << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  };
  GraspProblem p = example("example1.json");
  p.solver.starts = 0;
  expectRefused(p, "/solver/starts");
  p = example("example1.json");
  p.solver.max_seconds_per_start = std::numeric_limits<double>::quiet_NaN();
  expectRefused(p, "/solver/max_seconds_per_start");
}

}  // namespace
}  // namespace prehensile
