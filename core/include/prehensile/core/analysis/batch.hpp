#pragma once
// Planning a batch of grasp syntheses: which problems a shard runs, where their solution
// files go, and whether a solution file is complete (so an interrupted batch resumes).
// The `prehensile-cli batch` command drives these; docs/batch.md documents it.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace prehensile {

/// The I-th of N slices of a batch, 1-based: 1 <= index <= count.
struct Shard {
  int index = 1;
  int count = 1;
};

/// Parses "I/N" (1 <= I <= N). nullopt for anything else.
std::optional<Shard> parseShard(std::string_view text);

/// Indices (into a batch of `size` items) that shard `shard` runs: item k belongs to shard
/// (k mod N) + 1. Round-robin so that neighbouring (often similar) problems are spread, and
/// every item lands in exactly one shard whatever N.
std::vector<std::size_t> shardItems(std::size_t size, const Shard& shard);

/// One entry of a batch.
struct BatchItem {
  std::filesystem::path problem;   ///< Problem file (for object folders: the generated one).
  std::string name;                ///< Output stem, unique within the batch.
  std::filesystem::path solution;  ///< out_dir / (name + ".solution.json")
};

/// Batch items for problem files, in the given order. Output names are the file stems.
/// @throws std::runtime_error when two problems would write the same solution file.
std::vector<BatchItem> planBatch(const std::vector<std::filesystem::path>& problems,
                                 const std::filesystem::path& out_dir);

/// Reads a list file: one problem path per line, relative to the list's folder; blank
/// lines and lines starting with '#' are skipped. @throws std::runtime_error naming the file.
std::vector<std::filesystem::path> readProblemList(const std::filesystem::path& list_file);

/// Object files (*.json) of a folder, sorted by name so that every machine sees one order.
/// @throws std::runtime_error naming the folder.
std::vector<std::filesystem::path> listObjectFiles(const std::filesystem::path& folder);

/// A problem file's text: the template problem with its "object" replaced by the object
/// file's contents and its "name" by `name`. Relative hand paths in the template are made
/// absolute (resolved against `template_dir` when they exist there) so the text can live in
/// another folder. @throws std::runtime_error naming the file and the reason.
std::string problemFromTemplate(const std::filesystem::path& template_file,
                                const std::filesystem::path& object_file, const std::string& name);

/// True when `path` is a complete solution file: it parses as JSON, has the
/// prehensile-solution/1 format, a solutions array and the closing stats (so it was written
/// whole, by writeFileAtomically). False for missing, partial or foreign files.
bool isCompleteSolutionFile(const std::filesystem::path& path);

/// Removes temporary files writeFileAtomically left beside `target` when a run was killed
/// ("<name>.tmp-<pid>"). Returns how many were removed.
int removeStaleTemporaries(const std::filesystem::path& target);

}  // namespace prehensile
