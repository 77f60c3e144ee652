#pragma once
// Helpers shared by the commands' argument parsing.

#include <exception>
#include <string>
#include <type_traits>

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

}  // namespace prehensile::cli
