#pragma once
// Helpers shared by the commands' argument parsing.

#include <exception>
#include <filesystem>
#include <string>
#include <type_traits>

#include "prehensile/core/kinematics/hand_model.hpp"

namespace prehensile::cli {

/// Parses the whole of `text` as an int, a double or an unsigned long long; false when it is
/// not such a number (trailing characters included).
template <typename T>
bool parseNumber(const std::string& text, T& value) {
  try {
    std::size_t used = 0;
    if constexpr (std::is_same_v<T, int>) {
      value = std::stoi(text, &used);
    } else if constexpr (std::is_same_v<T, double>) {
      value = std::stod(text, &used);
    } else {
      value = std::stoull(text, &used);
    }
    return used == text.size();
  } catch (const std::exception&) {
    return false;
  }
}

/// Adds `--package-path NAME=DIR` to `packages`; false (and `error` says why) when the value
/// is not NAME=DIR with both parts non-empty.
inline bool addPackagePath(const std::string& value, PackagePaths& packages, std::string& error) {
  if (addPackagePath(packages, value, error)) return true;
  error = "--package-path " + error;
  return false;
}

}  // namespace prehensile::cli
