#pragma once
// The checkers' own reading of a solution document (they do not use core's reader): a file
// error type and field access that names the JSON path of what is missing.

#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

namespace prehensile::checker {

/// Thrown for a file that cannot be checked; the checkers turn it into a "file" failure.
struct FileError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// A number for a message, with `digits` significant digits.
inline std::string formatNumber(double v, int digits) {
  std::ostringstream out;
  out.precision(digits);
  out << v;
  return out.str();
}

/// j[key], or a FileError naming where/key.
inline const nlohmann::json& field(const nlohmann::json& j, const std::string& key,
                                   const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw FileError(where + "/" + key + " is missing");
  return j.at(key);
}

}  // namespace prehensile::checker
