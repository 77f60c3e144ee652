#pragma once
// Shared by the problem and solution file readers: JSON parsing with line/column errors,
// typed field access whose errors read "<file>: <json pointer>: expected X, got Y", and a
// compact pretty printer (scalar arrays on one line). Never installed.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "prehensile/core/object/parametric_surface.hpp"

namespace prehensile::internal {

// Ordered, so that written files keep the contract's field order.
using Json = nlohmann::ordered_json;
using Pointer = nlohmann::json_pointer<std::string>;

/// Input files (problem, solution, hand sidecar, URDF) larger than this are refused before
/// they are read. Documented in docs/fuzzing.md.
inline constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t{256} << 20;
/// JSON nested deeper than this is refused: our formats nest about six levels, and deeper
/// documents would only feed recursive copies and dumps.
inline constexpr int kMaxJsonDepth = 64;
/// JSON objects with more members than this are refused: ordered_json finds keys by linear
/// search, so a huge object would take quadratic time to parse.
inline constexpr std::size_t kMaxJsonObjectMembers = 10000;

/// "a string \"abc\"", "the number 3", "an array of 2 elements", "an object", "null", ...
std::string describeJson(const Json& value);
/// The pointer as text; the document root is written "/".
std::string pointerText(const Pointer& at);

/// Refuses, before anything is read, what is not a regular file (a folder, a FIFO, a device
/// such as /dev/zero) or is larger than `max_bytes`. Missing files pass: opening them fails.
/// @throws std::runtime_error "<file>: <what>".
void checkInputFile(const std::filesystem::path& path,
                    std::uintmax_t max_bytes = kMaxInputFileBytes);

/// Reads a whole file after checkInputFile.
/// @throws std::runtime_error "<file>: cannot read (<reason>)".
std::string readTextFile(const std::filesystem::path& path);

/// Refuses JSON text over kMaxInputFileBytes, nested deeper than kMaxJsonDepth or with an
/// object of more than kMaxJsonObjectMembers members, without parsing it (a linear scan).
/// @throws std::runtime_error "<origin>: line L, column C: <what>".
void checkJsonLimits(std::string_view text, const std::string& origin);

/// Parses JSON text after checkJsonLimits.
/// @throws std::runtime_error "<origin>: line L, column C: <reason>".
Json parseJsonText(const std::string& text, const std::string& origin);
/// The same for the unordered document type (hand sidecars).
nlohmann::json parsePlainJsonText(const std::string& text, const std::string& origin);

/// Typed access to a parsed document; every failure names the origin and the pointer.
class JsonReader {
 public:
  explicit JsonReader(std::string origin) : origin_(std::move(origin)) {}

  const std::string& origin() const { return origin_; }

  [[noreturn]] void fail(const Pointer& at, const std::string& expected,
                         const std::string& got) const;
  [[noreturn]] void failValue(const Pointer& at, const std::string& expected,
                              const Json& got) const {
    fail(at, expected, describeJson(got));
  }
  /// Error without the "expected/got" shape, for messages passed on from elsewhere.
  [[noreturn]] void failMessage(const Pointer& at, const std::string& message) const;

  /// Requires `value` to be an object whose keys are all in `allowed`.
  void requireObject(const Json& value, const Pointer& at,
                     std::initializer_list<std::string_view> allowed) const;
  /// The member `key` of object `parent`, which must exist.
  const Json& member(const Json& parent, const Pointer& at, const std::string& key,
                     const std::string& expected) const;

  double number(const Json& value, const Pointer& at, bool null_is_nan = false) const;
  long long integer(const Json& value, const Pointer& at, long long min, long long max) const;
  bool boolean(const Json& value, const Pointer& at) const;
  std::string string(const Json& value, const Pointer& at) const;
  /// A string naming a file: no NUL character, which the file system would cut it at.
  std::string path(const Json& value, const Pointer& at) const;
  /// An array of numbers; `size` < 0 accepts any length. With `scalar_ok` a single number is
  /// read as a 1-vector.
  Eigen::VectorXd vector(const Json& value, const Pointer& at, int size = -1,
                         bool scalar_ok = false, bool null_is_nan = false) const;
  /// An array of `rows` arrays of `cols` numbers.
  Eigen::MatrixXd matrix(const Json& value, const Pointer& at, int rows, int cols) const;

 private:
  std::string origin_;
};

/// A finite number as JSON; NaN and infinities become null (JSON has no such numbers).
Json numberJson(double v);
Json vectorJson(const Eigen::VectorXd& v);
Json vector3Json(const Eigen::Vector3d& v);
Json matrixJson(const Eigen::MatrixXd& m);

/// Indented JSON text in which arrays of scalars stay on one line, so that vectors and
/// matrix rows read naturally. Numbers keep nlohmann's round-trip precision.
std::string prettyJson(const Json& value);

}  // namespace prehensile::internal
