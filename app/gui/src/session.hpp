#pragma once
// A workbench session: the problem being edited, the results of its last solve and which
// grasp is selected, saved as one JSON file ("prehensile-session/2"). The problem part is
// exactly the problem file the command line reads, the results part the result set the
// solution file holds (serializeResultSet), which keeps every number bit-exact.

#include <QString>
#include <filesystem>
#include <string>
#include <vector>

#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/optim/grasp_solution.hpp"

namespace prehensile::gui {

inline constexpr const char* kSessionFormat = "prehensile-session/2";
/// The first format, whose results had a layout of their own: read, no longer written.
inline constexpr const char* kLegacySessionFormat = "prehensile-session/1";

struct Session {
  GraspProblem problem;
  SynthesisResult result;
  bool has_result = false;
  int selected = -1;  ///< Index into listedSolutions(result), or -1.
};

/// The grasps the results list shows: the distinct feasible ones, or when there are none the
/// best infeasible attempt (so the user sees how close it came).
std::vector<const GraspSolution*> listedSolutions(const SynthesisResult& result);

/// The session as JSON text; relative paths in it are relative to `session_path`'s folder.
/// The hand is named by its id when `hands` lists it (serializeProblem).
std::string serializeSession(const Session& session, const std::filesystem::path& session_path,
                             const plugin::HandRegistry& hands);
/// Reads a session of either format; its problem's "hand" resolves against `hands`
/// (parseProblem). @throws std::runtime_error naming `origin` and what is wrong.
Session parseSession(const std::string& text, const std::filesystem::path& origin,
                     const plugin::HandRegistry& hands, const ProblemSearchPaths& search);

/// What a JSON file claims to be: "session", "problem" or "" (unreadable or unknown).
std::string sniffFileKind(const std::filesystem::path& path);

/// Reads a whole file. @throws std::runtime_error naming the path.
std::string readTextFile(const std::filesystem::path& path);
/// Writes through QSaveFile, so a failure or crash leaves the old file intact.
/// @throws std::runtime_error naming the path and the reason.
void writeTextFileAtomically(const QString& path, const std::string& text);

}  // namespace prehensile::gui
