#pragma once
// The problem file (JSON, "prehensile-problem/1"): one grasp synthesis problem. The format is
// documented in docs/problem-format.md. The GUI writes the same file the command line reads.

#include <filesystem>
#include <string>
#include <vector>

#include "prehensile/core/optim/grasp_problem.hpp"
#include "prehensile/core/plugin/hand_registry.hpp"

namespace prehensile {

/// Where relative hand and object paths in a problem file are looked up: first beside the
/// problem file, then in each of these folders in order (the data folder of the install).
struct ProblemSearchPaths {
  std::vector<std::filesystem::path> data_dirs;
  /// Where the hand URDF's package:// URIs point (hand_model.hpp). Its `packages` come
  /// before the problem file's own "package_paths".
  PackagePaths packages{};
};

/// Reads a problem file. Its "hand" is a sidecar path (beside the file, then in
/// `search.data_dirs`) or the id of a hand in `hands`; a sidecar that a compiled plugin of
/// `hands` was built on brings that plugin's hooks. Only `hands` is consulted: reading loads
/// no plugin (pass plugin::defaultHandRegistry() for the standard hands, or an empty
/// registry for sidecar paths alone). Refused up front: files over 256 MiB or that are not
/// regular files, JSON nested deeper than 64 levels or with an object of over 10000 members,
/// solver.starts over 1000000 and solver.threads over 1024.
/// @throws std::runtime_error naming the file and the field
/// (as a JSON pointer such as /contacts/1/region) and what was expected.
GraspProblem readProblemFile(const std::filesystem::path& path, const plugin::HandRegistry& hands,
                             const ProblemSearchPaths& search = {});
/// Parses a problem from JSON text, as readProblemFile does; `origin` names it in error
/// messages and resolves relative paths.
GraspProblem parseProblem(const std::string& json_text, const std::filesystem::path& origin,
                          const plugin::HandRegistry& hands, const ProblemSearchPaths& search = {});
/// Writes the problem back as JSON text (the inverse of parseProblem). The hand is written as
/// its id when `hands` lists it under an id that reads back as the same hand, else as its
/// sidecar path.
std::string serializeProblem(const GraspProblem& problem, const plugin::HandRegistry& hands);

/// A problem to start from with `hand`: the sidecar's default_problem (a shipped problem known
/// to solve; its hand must be this sidecar's), read against `hands` and the data folder the
/// sidecar sits in, else the paper's object for the hand's kind (Example 1's ellipse for a
/// planar hand, Example 2's ellipsoid otherwise, in the hand's unit) with one contact per
/// finger on the whole surface and the hand's springs and limits. The problem holds `hand`
/// itself and `initial_guess`. @throws std::runtime_error naming the default problem file.
GraspProblem defaultProblem(std::shared_ptr<const HandModel> hand,
                            const plugin::HandRegistry& hands,
                            InitialGuessFunction initial_guess = {});

}  // namespace prehensile
