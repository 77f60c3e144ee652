#pragma once
// The "quality" object of a solution (docs/analysis.md), shared by the solution file writer
// and reader. Never installed.

#include <optional>

#include "internal/json_helpers.hpp"
#include "prehensile/core/analysis/grasp_quality.hpp"

namespace prehensile::analysis {

internal::Json qualityJson(const GraspQuality& q);

/// Reads a "quality" object; errors name the reader's file and `at`.
GraspQuality readQualityJson(const internal::Json& j, const internal::Pointer& at,
                             const internal::JsonReader& r);

}  // namespace prehensile::analysis
