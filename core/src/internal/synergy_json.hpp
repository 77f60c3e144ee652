#pragma once
// The "synergies" object of hand sidecars and problem files (docs/hand-format.md):
//   {"method": "...", "mean": {"joint": rad, ...},
//    "columns": [{"name": "...", "joints": {"joint": rad per unit, ...}, "range": [lo, hi]}]}
// Joints a map leaves out are 0 in a column and default_mean's in the mean.

#include "internal/json_helpers.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"

namespace prehensile::internal {

/// Reads and checks a basis: at least one column and no more than the hand's dofs, names
/// unique, columns linearly independent, each range lo < hi (default [-pi, pi]).
SynergyBasis readSynergyBasis(const Json& value, const Pointer& at, const JsonReader& reader,
                              const HandModel& hand, const Eigen::VectorXd& default_mean);
Json synergyBasisJson(const SynergyBasis& basis, const HandModel& hand);

}  // namespace prehensile::internal
