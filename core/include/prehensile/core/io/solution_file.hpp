#pragma once
// The solution file ("prehensile-solution/1"), whose fields are fixed by
// shared/spec/solution-format.md: add fields freely, never rename or drop one.

#include <filesystem>
#include <string>

#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/optim/grasp_solution.hpp"

namespace prehensile {

/// The solution document as JSON text. `repository_root`: hand.description is written
/// relative to it when the URDF lies below it, absolute otherwise.
std::string serializeSolution(const GraspProblem& problem, const SynthesisResult& result,
                              const std::filesystem::path& repository_root = {});

/// The results of a solve as a solution file holds them: its "solutions" (the best infeasible
/// attempt last, flagged "best_infeasible"), "diagnosis" (when one ran) and "stats" members, as
/// one JSON object's text, written by the code that writes solution files. Solutions stay in
/// the result's order (solution i has rank i; a symmetric copy names its original's index)
/// and carry no quality measures. The workbench's session files embed it, so that every field
/// of a solution is written in one place, and read back in one place by parseResultSet.
/// @throws std::invalid_argument when the problem has no hand.
std::string serializeResultSet(const GraspProblem& problem, const SynthesisResult& result);

/// The search statistics as the solution file's "stats" object (JSON text).
std::string serializeStats(const SynthesisStats& stats);

/// Writes text to `path` atomically (a temporary file beside it, then rename), so that a crash
/// never leaves a half-written file. @throws std::runtime_error naming the path.
void writeFileAtomically(const std::filesystem::path& path, const std::string& text);

}  // namespace prehensile

namespace prehensile {

/// A solution file read back: the hand (from the sidecar the file names in hand.sidecar, or
/// the URDF's sidecar found beside it), the object, the problem settings and the solutions.
struct SolutionDocument {
  GraspProblem problem;    ///< Hand, object, contacts and limits as the file states them.
  SynthesisResult result;  ///< Solutions as written (vectors decoded; y left empty).
};

/// Parses a solution document from JSON text; `origin` names it in error messages, and
/// relative hand and mesh paths are looked up below $PREHENSILE_DATA_DIR, the data folders
/// (plugin::defaultDataDirs()) and `origin`'s folder. What it returns is consistent: the problem
/// passes validate(), every solution's vectors have one entry per dof, its contacts name fingers
/// and links of the hand and its palm pose is a rigid transform.
/// @throws std::runtime_error naming `origin`, the field (a JSON pointer) and what was
/// expected.
SolutionDocument parseSolution(const std::string& text, const std::filesystem::path& origin);

/// Reads a solution file (parseSolution of its text). @throws std::runtime_error naming the
/// file and the field.
SolutionDocument readSolutionFile(const std::filesystem::path& path);

/// Reads a result set (serializeResultSet's text, or the same members of a solution file) for
/// `problem`'s hand, checked as parseSolution checks a solution file's: one entry per dof in
/// every joint vector, contacts naming fingers and links of the hand, rigid palm poses.
/// `origin` and `at`, the JSON pointer of the set in its document ("" for the whole text, else
/// "/member/..."), name the field in error messages.
/// @throws std::runtime_error naming `origin`, the field and what was expected;
/// std::invalid_argument when the problem has no hand.
SynthesisResult parseResultSet(const std::string& json_text, const std::filesystem::path& origin,
                               const GraspProblem& problem, const std::string& at = "");

}  // namespace prehensile
