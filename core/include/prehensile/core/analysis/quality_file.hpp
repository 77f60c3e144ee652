#pragma once
// Quality measures in the solution file: each solution's "quality" object
// (docs/analysis.md). The plain serializeSolution (io/solution_file.hpp) computes them with
// default options; these calls choose the options and the ranking.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "prehensile/core/analysis/grasp_quality.hpp"
#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/optim/grasp_solution.hpp"

namespace prehensile {

/// A solution document with measures, ranked by one of them.
struct RankedSolutionText {
  std::string json;         ///< The whole solution document.
  double quality_ms = 0.0;  ///< Time spent computing the measures.
  int measured = 0;         ///< Solutions whose measures were computed.
};

/// Computes the measures of every written solution (feasible ones, and the best infeasible
/// attempt), orders the feasible solutions by `rank_by` (`rank` follows that order) and
/// serialises the document. Energy stays written whatever the order.
RankedSolutionText serializeRankedSolution(const GraspProblem& problem,
                                           const SynthesisResult& result, QualityMeasure rank_by,
                                           const QualityOptions& options,
                                           const std::filesystem::path& repository_root = {});

/// The measures of a solution file as written, in the order of SolutionDocument.
struct SolutionQualities {
  std::vector<std::optional<GraspQuality>> solutions;  ///< Same order as result.solutions.
  std::optional<GraspQuality> best_infeasible;
};

/// Reads the "quality" objects of a solution file (nullopt where a solution has none).
/// @throws std::runtime_error naming the file and the field.
SolutionQualities readSolutionQualities(const std::filesystem::path& path);

}  // namespace prehensile
