#pragma once
// Both independent routes over a written solution file, as test expectations: the statics
// checker ((1)-(16) and the energy, from the file and the URDF alone) and the geometry checker
// (FCL on the URDF's shapes: nothing of the hand inside the object or inside itself).

#include <gtest/gtest.h>

#include <filesystem>

#include "support/geometry_checker.hpp"
#include "support/solution_checker.hpp"

namespace prehensile::test_support {

inline void expectIndependentChecksPass(const std::filesystem::path& solution_file,
                                        const std::filesystem::path& root) {
  const auto statics = checker::checkSolutionFile(solution_file, root);
  EXPECT_TRUE(statics.empty()) << checker::formatFailures(statics);
  const checker::GeometryReport geometry = checker::checkSolutionGeometry(solution_file, root);
  EXPECT_TRUE(geometry.failures.empty()) << checker::formatGeometryReport(geometry);
}

}  // namespace prehensile::test_support
