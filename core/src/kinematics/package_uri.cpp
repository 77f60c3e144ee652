#include "kinematics/package_uri.hpp"

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace prehensile::internal {

namespace fs = std::filesystem;

namespace {

/// package.xml files are small; a larger one is not read (it is not a package manifest).
constexpr std::uintmax_t kMaxPackageXmlBytes = 1 << 20;
/// ROS_PACKAGE_PATH folders are searched this many levels down (a workspace's src/ holds
/// packages, sometimes grouped in a repository folder).
constexpr int kSearchDepth = 3;

bool isDirectory(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

/// A folder NAME with a package.xml, at most `depth` levels below `root` (root included).
std::optional<fs::path> findBelow(const fs::path& root, const std::string& name, int depth) {
  if (!isDirectory(root)) return std::nullopt;
  if (root.filename() == name || packageXmlName(root) == name) return root;
  if (depth == 0) return std::nullopt;
  std::error_code ec;
  std::vector<fs::path> children;
  for (fs::directory_iterator it(root, fs::directory_options::skip_permission_denied, ec), end;
       !ec && it != end; it.increment(ec)) {
    std::error_code e2;
    if (it->is_directory(e2) && !it->is_symlink(e2)) children.push_back(it->path());
  }
  std::sort(children.begin(), children.end());  // the same answer on every file system
  // The direct child first: ROS_PACKAGE_PATH=.../src with .../src/NAME is the common case.
  for (const fs::path& c : children)
    if (c.filename() == name && fs::exists(c / "package.xml", ec)) return c;
  for (const fs::path& c : children)
    if (auto found = findBelow(c, name, depth - 1)) return found;
  return std::nullopt;
}

}  // namespace

std::string packageXmlName(const fs::path& folder) {
  const fs::path file = folder / "package.xml";
  std::error_code ec;
  if (!fs::is_regular_file(file, ec) || fs::file_size(file, ec) > kMaxPackageXmlBytes || ec)
    return {};
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();
  const auto open = xml.find("<name>");
  if (open == std::string::npos) return {};
  const auto start = open + 6;
  const auto close = xml.find("</name>", start);
  if (close == std::string::npos) return {};
  std::string name = xml.substr(start, close - start);
  const auto first = name.find_first_not_of(" \t\r\n");
  const auto last = name.find_last_not_of(" \t\r\n");
  return first == std::string::npos ? std::string() : name.substr(first, last - first + 1);
}

fs::path resolvePackageUri(const std::string& uri, const fs::path& urdf_dir,
                           const PackagePaths& packages) {
  const std::string rest = uri.substr(std::string("package://").size());
  const auto slash = rest.find('/');
  const std::string name = rest.substr(0, slash);
  if (name.empty() || slash == std::string::npos || slash + 1 >= rest.size()) {
    throw std::runtime_error("mesh '" + uri +
                             "': expected package://NAME/path/to/file (a package name, then "
                             "the file's path inside the package)");
  }
  const fs::path inside = fs::path(rest.substr(slash + 1)).lexically_normal();
  if (inside.is_absolute() || (!inside.empty() && *inside.begin() == "..")) {
    throw std::runtime_error("mesh '" + uri +
                             "': the path after the package name must stay "
                             "inside the package");
  }
  // 1. Given by the user.
  if (auto it = packages.packages.find(name); it != packages.packages.end())
    return it->second / inside;
  // 2. ROS_PACKAGE_PATH.
  std::string ros;
  if (packages.use_ros_package_path) {
    if (const char* env = std::getenv("ROS_PACKAGE_PATH")) ros = env;
    std::stringstream folders(ros);
    for (std::string dir; std::getline(folders, dir, ':');) {
      if (dir.empty()) continue;
      if (auto found = findBelow(dir, name, kSearchDepth)) return *found / inside;
    }
  }
  // 3. Above the URDF: the package it lives in, or a sibling package.
  std::error_code ec;
  fs::path dir = fs::absolute(urdf_dir, ec).lexically_normal();
  for (int guard = 0; guard < 256 && !dir.empty(); ++guard) {
    if (dir.filename() == name || packageXmlName(dir) == name) return dir / inside;
    if (isDirectory(dir / name)) return dir / name / inside;
    if (dir == dir.root_path() || dir.parent_path() == dir) break;
    dir = dir.parent_path();
  }
  throw std::runtime_error(
      "mesh '" + uri + "': package '" + name + "' not found; looked in " +
      (packages.packages.empty()
           ? std::string("no --package-path given")
           : std::string("the --package-path entries (none is '") + name + "')") +
      ", " +
      (!packages.use_ros_package_path ? std::string("not ROS_PACKAGE_PATH")
       : ros.empty()                  ? std::string("ROS_PACKAGE_PATH (unset)")
                                      : "ROS_PACKAGE_PATH (" + ros + ")") +
      " and the folders above the URDF (none is named '" + name +
      "', holds its package.xml or a folder of that name); give it with --package-path " + name +
      "=DIR, \"package_paths\" in the problem file, or ROS_PACKAGE_PATH");
}

}  // namespace prehensile::internal

namespace prehensile {

bool addPackagePath(PackagePaths& packages, const std::string& value, std::string& error) {
  const auto eq = value.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == value.size()) {
    error = "expects NAME=DIR (a ROS package name and its folder), got '" + value + "'";
    return false;
  }
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::absolute(value.substr(eq + 1), ec);
  packages.packages[value.substr(0, eq)] = ec ? std::filesystem::path(value.substr(eq + 1)) : dir;
  return true;
}

}  // namespace prehensile
