#include "prehensile/core/analysis/batch.hpp"

#include <algorithm>
#include <charconv>
#include <fstream>
#include <map>
#include <stdexcept>
#include <system_error>

#include "internal/json_helpers.hpp"

namespace prehensile {
namespace fs = std::filesystem;
using internal::Json;

std::optional<Shard> parseShard(std::string_view text) {
  const auto slash = text.find('/');
  if (slash == std::string_view::npos) return std::nullopt;
  const auto number = [](std::string_view s) -> std::optional<int> {
    int v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty()) return std::nullopt;
    return v;
  };
  const auto i = number(text.substr(0, slash));
  const auto n = number(text.substr(slash + 1));
  if (!i || !n || *n < 1 || *i < 1 || *i > *n) return std::nullopt;
  return Shard{*i, *n};
}

std::vector<std::size_t> shardItems(std::size_t size, const Shard& shard) {
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count)
    throw std::invalid_argument("shard index must be in 1..N");
  std::vector<std::size_t> items;
  const auto n = static_cast<std::size_t>(shard.count);
  for (std::size_t k = static_cast<std::size_t>(shard.index - 1); k < size; k += n)
    items.push_back(k);
  return items;
}

std::vector<BatchItem> planBatch(const std::vector<fs::path>& problems, const fs::path& out_dir) {
  std::vector<BatchItem> items;
  std::map<std::string, fs::path> seen;
  for (const fs::path& p : problems) {
    BatchItem it;
    it.problem = p;
    it.name = p.stem().string();
    it.solution = out_dir / (it.name + ".solution.json");
    const auto [where, fresh] = seen.emplace(it.name, p);
    if (!fresh) {
      throw std::runtime_error(p.string() + " and " + where->second.string() +
                               " would both write " + it.solution.string() +
                               " (rename one: output files are named after the problem file)");
    }
    items.push_back(std::move(it));
  }
  return items;
}

std::vector<fs::path> readProblemList(const fs::path& list_file) {
  std::ifstream in(list_file);
  if (!in) throw std::runtime_error(list_file.string() + ": cannot read the problem list");
  std::vector<fs::path> out;
  std::string line;
  while (std::getline(in, line)) {
    const auto b = line.find_first_not_of(" \t\r");
    if (b == std::string::npos || line[b] == '#') continue;
    const auto e = line.find_last_not_of(" \t\r");
    fs::path p = line.substr(b, e - b + 1);
    if (p.is_relative()) p = list_file.parent_path() / p;
    out.push_back(p.lexically_normal());
  }
  return out;
}

std::vector<fs::path> listObjectFiles(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw std::runtime_error(folder.string() + ": not a folder of object files");
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(folder, ec)) {
    if (e.is_regular_file() && e.path().extension() == ".json") out.push_back(e.path());
  }
  if (ec) throw std::runtime_error(folder.string() + ": cannot list (" + ec.message() + ")");
  std::sort(out.begin(), out.end());
  return out;
}

std::string problemFromTemplate(const fs::path& template_file, const fs::path& object_file,
                                const std::string& name) {
  Json problem =
      internal::parseJsonText(internal::readTextFile(template_file), template_file.string());
  if (!problem.is_object())
    throw std::runtime_error(template_file.string() + ": expected a problem object");
  Json object = internal::parseJsonText(internal::readTextFile(object_file), object_file.string());
  // An object file is either the object itself or a document with an "object" member.
  if (object.is_object() && object.contains("object")) object = object["object"];
  if (!object.is_object() || !object.contains("type"))
    throw std::runtime_error(object_file.string() +
                             ": expected an object description with a \"type\"");
  problem["object"] = object;
  problem["name"] = name;
  // The generated file lives in the output folder: pin the hand to where the template meant.
  if (problem.contains("hand") && problem["hand"].is_string()) {
    const fs::path hand = problem["hand"].get<std::string>();
    std::error_code ec;
    if (hand.is_relative() && fs::exists(template_file.parent_path() / hand, ec))
      problem["hand"] =
          fs::absolute(template_file.parent_path() / hand).lexically_normal().string();
  }
  return internal::prettyJson(problem);
}

bool isCompleteSolutionFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return false;
  try {
    const Json j = internal::parseJsonText(internal::readTextFile(path), path.string());
    return j.is_object() && j.value("format", std::string()) == "prehensile-solution/1" &&
           j.contains("solutions") && j["solutions"].is_array() && j.contains("stats") &&
           !j["stats"].value("cancelled", false);
  } catch (const std::exception&) {
    return false;
  }
}

int removeStaleTemporaries(const fs::path& target) {
  std::error_code ec;
  const fs::path dir = target.parent_path().empty() ? fs::path(".") : target.parent_path();
  if (!fs::is_directory(dir, ec)) return 0;
  const std::string prefix = target.filename().string() + ".tmp-";
  int removed = 0;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) == 0 && fs::remove(e.path(), ec)) ++removed;
  }
  return removed;
}

}  // namespace prehensile
