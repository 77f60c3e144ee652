#pragma once
// Where the command finds the shipped hands, objects and problems.

#include <cstdlib>
#include <filesystem>
#include <vector>

namespace prehensile::cli {

/// PREHENSILE_DATA (a ':'-separated list) first, then the data folder of the build.
inline std::vector<std::filesystem::path> dataDirs() {
  std::vector<std::filesystem::path> dirs;
  if (const char* env = std::getenv("PREHENSILE_DATA")) {
    std::string s = env;
    std::size_t start = 0;
    while (start <= s.size()) {
      const std::size_t end = s.find(':', start);
      const std::string part = s.substr(start, end == std::string::npos ? end : end - start);
      if (!part.empty()) dirs.emplace_back(part);
      if (end == std::string::npos) break;
      start = end + 1;
    }
  }
  dirs.emplace_back(PREHENSILE_DATA_DIR);
  return dirs;
}

}  // namespace prehensile::cli
