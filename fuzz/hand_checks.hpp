#pragma once
// The invariants hand_model.hpp promises of a loaded hand, checked on every hand a fuzz
// target gets accepted, so that a loader passing on bad data is a finding too.

#include "prehensile/core/kinematics/hand_model.hpp"

namespace prehensile::fuzz {

/// Aborts (a finding) if `hand` breaks an invariant of HandModel or its forward kinematics
/// at the dof midpoints is not finite.
void checkHand(const HandModel& hand);

}  // namespace prehensile::fuzz
