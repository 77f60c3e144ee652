#pragma once
// The properties checked on one problem file by the solver property runner: core solves it
// (readProblemFile, synthesizeGrasps, serializeSolution), writes the solution file beside it,
// and the independent routes of tests/support judge the file. docs/fuzzing.md, "Solver
// properties", lists the properties and what counts as a failure.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace prehensile::property {

/// Property names, as counted in the runner's summary.
inline constexpr const char* kCrash = "crash";               // the solve died (signal)
inline constexpr const char* kHang = "hang";                 // over the per-problem time limit
inline constexpr const char* kRejected = "rejected";         // readProblemFile refused it
inline constexpr const char* kException = "exception";       // thrown after it was accepted
inline constexpr const char* kNonFinite = "non-finite";      // null (NaN, inf) in the file
inline constexpr const char* kReadBack = "read-back";        // core cannot read its own file
inline constexpr const char* kStatics = "statics";           // checkSolutionFile, (1)-(16)
inline constexpr const char* kGeometry = "geometry";         // checkSolutionGeometry (FCL)
inline constexpr const char* kMeshContact = "mesh-contact";  // contact off the mesh
inline constexpr const char* kStats = "stats";               // counts that contradict
inline constexpr const char* kDiagnosis = "diagnosis";       // sentences vs their numbers
inline constexpr const char* kDeterminism = "determinism";   // 1 thread vs 2 threads

struct PropertyFailure {
  PropertyFailure(std::string property_, std::string detail_, std::string known_ = {})
      : property(std::move(property_)), detail(std::move(detail_)), known(std::move(known_)) {}
  std::string property;
  std::string detail;
  /// Set when the failure matches an open finding that is reported and awaits its fix
  /// (docs/fuzzing.md, "Open findings"): counted apart, not a new failure of the run.
  std::string known;
};

struct CheckOptions {
  std::filesystem::path repo_root;
  /// Diagnose infeasible problems (the relaxed re-solves), and check the diagnosis.
  bool diagnose = true;
  /// Solve again on 2 threads and compare the files (timings aside).
  bool determinism = false;
};

struct CheckOutcome {
  bool accepted = false;    ///< readProblemFile took it.
  bool solved = false;      ///< synthesizeGrasps and serializeSolution returned.
  int feasible_grasps = 0;  ///< Feasible solutions in the file (each one checked).
  bool diagnosed = false;   ///< The file has a diagnosis (checked).
  bool compared = false;    ///< The two-thread solve was compared.
  std::string result;       ///< e.g. "3 feasible", "infeasible (torque min (16))".
  std::vector<PropertyFailure> failures;
};

/// Solves `problem_file`, writes solution.json (and solution-2threads.json when comparing)
/// beside it and checks every property. Never throws: what goes wrong is a failure.
CheckOutcome checkProblem(const std::filesystem::path& problem_file, const CheckOptions& options);

/// Only the properties of an existing solution file (non-finite, statics, geometry,
/// diagnosis); for tests of the checks themselves.
std::vector<PropertyFailure> checkSolutionText(const std::string& solution_text,
                                               const std::filesystem::path& solution_file,
                                               const std::filesystem::path& repo_root);

/// The diagnosis property alone, on a parsed solution document.
std::vector<PropertyFailure> checkDiagnosis(const nlohmann::json& solution);

/// The first difference of two solution documents, timings (wall_time_ms, solve_time_ms) and
/// the thread count left out; empty when they agree.
std::string firstDifference(const nlohmann::json& a, const nlohmann::json& b);

nlohmann::json toJson(const CheckOutcome& outcome);
CheckOutcome outcomeFromJson(const nlohmann::json& j);

}  // namespace prehensile::property
