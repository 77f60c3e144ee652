#pragma once
// Shared by the problem and solution file readers: JSON parsing with line/column errors,
// typed field access whose errors read "<file>: <json pointer>: expected X, got Y", and a
// compact pretty printer (scalar arrays on one line). Never installed.

#include <Eigen/Core>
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

/// "a string \"abc\"", "the number 3", "an array of 2 elements", "an object", "null", ...
std::string describeJson(const Json& value);
/// The pointer as text; the document root is written "/".
std::string pointerText(const Pointer& at);

/// Reads a whole file. @throws std::runtime_error "<file>: cannot read (<reason>)".
std::string readTextFile(const std::filesystem::path& path);

/// Parses JSON text. @throws std::runtime_error "<origin>: line L, column C: <reason>".
Json parseJsonText(const std::string& text, const std::string& origin);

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
/// An object as problem and solution files write it: its type and named dimensions, and for
/// a mesh its file (absolute), scale and contact regions.
Json objectJson(const ParametricSurface& object);

/// Indented JSON text in which arrays of scalars stay on one line, so that vectors and
/// matrix rows read naturally. Numbers keep nlohmann's round-trip precision.
std::string prettyJson(const Json& value);

}  // namespace prehensile::internal
