// The program's blocks in stacking order: equalities (1), (2), (9), (13), then inequalities
// (2, branch), (10), (15)-(16), (3). A stage stacks the blocks it selects in this order.

#include "optim/constraints/constraint_block.hpp"
#include "optim/kinestatic_model.hpp"

namespace prehensile::internal {

std::vector<std::unique_ptr<ConstraintBlock>> makeConstraintBlocks(const KinestaticModel& model) {
  std::vector<std::unique_ptr<ConstraintBlock>> blocks;
  auto add = [&](std::unique_ptr<ConstraintBlock> b) {
    if (b) blocks.push_back(std::move(b));
  };
  add(makeReachability(model));
  add(makeNormalAlignment(model));
  add(makeObjectBalance(model));
  add(makeHandBalance(model));
  add(makePassiveFingers(model));
  add(makeNormalOpposition(model));
  add(makeFrictionCone(model));
  add(makeTorqueLimits(model));
  add(makeTangentPlaneTest(model));
  add(makeHandClearance(model, /*touching=*/true));
  add(makeHandClearance(model, /*touching=*/false));
  return blocks;
}

}  // namespace prehensile::internal
