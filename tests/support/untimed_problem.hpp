#pragma once
// Tests judge what the solver finds, not how fast a machine finds it: the per-start
// wall-clock budget (solver.max_seconds_per_start, 5 s by default) would let a loaded CI
// machine or a sanitizer build end starts early and change a result. Tests that solve keep
// only a hang guard; the tests of the time budget itself set their own.

#include "prehensile/core/optim/grasp_problem.hpp"

namespace prehensile::test_support {

/// Ten minutes a start: no test start comes near it unless it hangs.
inline constexpr double kHangGuardSeconds = 600.0;

/// `p` with the wall-clock budget widened to a hang guard.
inline GraspProblem untimed(GraspProblem p) {
  p.solver.max_seconds_per_start = kHangGuardSeconds;
  return p;
}

}  // namespace prehensile::test_support
