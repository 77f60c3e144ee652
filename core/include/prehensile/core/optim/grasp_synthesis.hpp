#pragma once
// Multi-start grasp synthesis: seeded starts on a thread pool, each a staged initialisation
// followed by the full kinestatic optimisation; feasible results de-duplicated and ranked
// by energy (19).

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <random>

#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/optim/grasp_solution.hpp"
#include "prehensile/core/optim/kinestatic_problem.hpp"

namespace prehensile {

/// Reported after every finished start (from a worker thread; keep it short).
struct SynthesisProgress {
  int starts_done = 0;
  int starts_total = 0;
  int feasible = 0;
  double best_energy = 0.0;                    ///< Of the feasible grasps so far; NaN when none.
  const GraspSolution* latest_best = nullptr;  ///< Valid during the call only.
};

struct SynthesisOptions {
  std::function<void(const SynthesisProgress&)> progress;
  const std::atomic<bool>* cancel = nullptr;
  bool compute_clearance = true;  ///< FCL post-check of every kept grasp.
  /// When nothing is feasible, find which constraints block (re-solves relaxed problems).
  bool diagnose_infeasible = true;
  /// Time bound of that diagnosis, in seconds; negative: as long as the search itself took
  /// (at least a second). What it had no time to try is left out and the summary says so.
  double diagnosis_max_seconds = -1.0;
};

/// The outcome of one start (for tests and benchmarks).
struct StartOutcome {
  GraspSolution solution;
  int evaluations = 0;
  double time_ms = 0.0;
  bool cancelled = false;
};

/// Runs one start: initial guess from the start's own seeded RNG, staged if the settings say
/// so, then the full problem. Deterministic for a given (problem, settings.seed, index).
/// A set `cancel` flag stops it at the optimiser's next evaluation (the outcome is then marked
/// cancelled and says nothing).
StartOutcome runStart(KinestaticProblem& formulation, int index,
                      const std::atomic<bool>* cancel = nullptr);

/// Runs problem.solver.starts starts on problem.solver.threads threads (0: all cores).
/// Results do not depend on the thread count.
/// @throws std::invalid_argument when the problem is invalid.
SynthesisResult synthesizeGrasps(const GraspProblem& problem, const SynthesisOptions& options = {});

/// Relaxes one constraint group at a time (torque min, friction, torque max, alignment) and
/// re-solves with a few starts; for the minimum torque, bisects the largest feasible fraction.
InfeasibilityDiagnosis diagnoseInfeasibility(const GraspProblem& problem,
                                             const SynthesisOptions& options);

/// The RNG seed of start `index` for a run seeded with `seed` (splitmix64).
std::uint64_t startSeed(std::uint64_t seed, int index);

/// How deep the exact post-check lets any part of a feasible grasp's hand lie inside the
/// object or inside itself: 1e-3 of the hand's size (its longest reach from the palm origin to
/// a fingertip contact point at the zero configuration), in the hand's length unit.
double clearanceTolerance(const HandModel& hand);

}  // namespace prehensile
