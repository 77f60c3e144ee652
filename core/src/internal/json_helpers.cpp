#include "internal/json_helpers.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

namespace prehensile::internal {

std::string describeJson(const Json& value) {
  switch (value.type()) {
    case Json::value_t::null:
      return "null";
    case Json::value_t::boolean:
      return value.get<bool>() ? "true" : "false";
    case Json::value_t::string: {
      std::string s = value.get<std::string>();
      if (s.size() > 60) {
        // Cut at a character boundary: half a UTF-8 sequence would make dump() throw.
        std::size_t cut = 57;
        while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;
        s = s.substr(0, cut) + "...";
      }
      return "the string " + Json(s).dump();
    }
    case Json::value_t::number_integer:
    case Json::value_t::number_unsigned:
    case Json::value_t::number_float:
      return "the number " + value.dump();
    case Json::value_t::array:
      return "an array of " + std::to_string(value.size()) +
             (value.size() == 1 ? " element" : " elements");
    case Json::value_t::object:
      return "an object";
    default:
      return "an unsupported value";
  }
}

std::string pointerText(const Pointer& at) {
  const std::string s = at.to_string();
  return s.empty() ? "/" : s;
}

void checkInputFile(const std::filesystem::path& path, std::uintmax_t max_bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) return;  // reported by whoever opens it, with the reason
  if (!fs::is_regular_file(st)) {
    throw std::runtime_error(path.string() + ": is not a regular file (" +
                             (fs::is_directory(st) ? "a folder" : "a device, FIFO or socket") +
                             ")");
  }
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > max_bytes) {
    throw std::runtime_error(path.string() + ": is " + std::to_string(size) +
                             " bytes; files over " + std::to_string(max_bytes >> 20) +
                             " MiB are refused");
  }
}

std::string readTextFile(const std::filesystem::path& path) {
  checkInputFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw std::runtime_error(path.string() + ": cannot read (" + std::strerror(errno) + ")");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw std::runtime_error(path.string() + ": read error");
  return text.str();
}

namespace {

std::string positionText(std::string_view text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  byte = std::min(byte, text.size());
  for (std::size_t i = 0; i < byte; ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// nlohmann's message without its "[json.exception.x.n] " id and "parse error at ...: " prefix.
std::string jsonReason(const std::exception& e) {
  std::string reason = e.what();
  if (const auto p = reason.find("] "); p != std::string::npos) reason = reason.substr(p + 2);
  if (reason.rfind("parse error", 0) == 0) {
    if (const auto p = reason.find(": "); p != std::string::npos) reason = reason.substr(p + 2);
  }
  return reason;
}

template <typename Document>
Document parseChecked(const std::string& text, const std::string& origin) {
  checkJsonLimits(text, origin);
  try {
    return Document::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // nlohmann's byte is 1-based and points at the offending character (or one past the end).
    throw std::runtime_error(origin + ": " + positionText(text, e.byte == 0 ? 0 : e.byte - 1) +
                             ": invalid JSON: " + jsonReason(e));
  } catch (const nlohmann::json::exception& e) {
    // E.g. out_of_range.406 for 1e999, which carries no position.
    throw std::runtime_error(origin + ": invalid JSON: " + jsonReason(e));
  }
}

}  // namespace

void checkJsonLimits(std::string_view text, const std::string& origin) {
  if (text.size() > kMaxInputFileBytes) {
    throw std::runtime_error(origin + ": is " + std::to_string(text.size()) + " bytes; JSON over " +
                             std::to_string(kMaxInputFileBytes >> 20) + " MiB is refused");
  }
  // A lenient scan: syntax errors are left to the parser, which reports them better.
  struct Open {
    bool object;
    std::size_t members;
  };
  std::vector<Open> open;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (c == '\\') {
        ++i;
      } else if (c == '"') {
        in_string = false;
      }
      continue;
    }
    switch (c) {
      case '"':
        in_string = true;
        break;
      case '{':
      case '[':
        if (open.size() >= static_cast<std::size_t>(kMaxJsonDepth)) {
          throw std::runtime_error(origin + ": " + positionText(text, i) +
                                   ": JSON nested deeper than " + std::to_string(kMaxJsonDepth) +
                                   " levels is refused");
        }
        open.push_back({c == '{', 1});
        break;
      case '}':
      case ']':
        if (!open.empty()) open.pop_back();
        break;
      case ',':
        if (!open.empty() && open.back().object && ++open.back().members > kMaxJsonObjectMembers) {
          throw std::runtime_error(origin + ": " + positionText(text, i) +
                                   ": a JSON object of more than " +
                                   std::to_string(kMaxJsonObjectMembers) + " members is refused");
        }
        break;
      default:
        break;
    }
  }
}

Json parseJsonText(const std::string& text, const std::string& origin) {
  return parseChecked<Json>(text, origin);
}

nlohmann::json parsePlainJsonText(const std::string& text, const std::string& origin) {
  return parseChecked<nlohmann::json>(text, origin);
}

void JsonReader::fail(const Pointer& at, const std::string& expected,
                      const std::string& got) const {
  throw std::runtime_error(origin_ + ": " + pointerText(at) + ": expected " + expected + ", got " +
                           got);
}

void JsonReader::failMessage(const Pointer& at, const std::string& message) const {
  throw std::runtime_error(origin_ + ": " + pointerText(at) + ": " + message);
}

void JsonReader::requireObject(const Json& value, const Pointer& at,
                               std::initializer_list<std::string_view> allowed) const {
  if (!value.is_object()) failValue(at, "an object", value);
  for (const auto& item : value.items()) {
    bool known = false;
    for (std::string_view a : allowed) known = known || item.key() == a;
    if (!known) {
      std::string list;
      for (std::string_view a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      fail(at / item.key(), "one of the keys " + list,
           "the unknown key " + Json(item.key()).dump());
    }
  }
}

const Json& JsonReader::member(const Json& parent, const Pointer& at, const std::string& key,
                               const std::string& expected) const {
  auto it = parent.find(key);
  if (it == parent.end()) fail(at / key, expected, "nothing (the key is missing)");
  return *it;
}

double JsonReader::number(const Json& value, const Pointer& at, bool null_is_nan) const {
  if (null_is_nan && value.is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!value.is_number()) failValue(at, "a number", value);
  return value.get<double>();
}

long long JsonReader::integer(const Json& value, const Pointer& at, long long min,
                              long long max) const {
  const std::string range =
      "an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
  if (!value.is_number()) failValue(at, range, value);
  double d = value.get<double>();
  long long i = 0;
  if (value.is_number_unsigned()) {
    const auto u = value.get<unsigned long long>();
    if (u > static_cast<unsigned long long>(std::numeric_limits<long long>::max())) {
      failValue(at, range, value);
    }
    i = static_cast<long long>(u);
  } else if (value.is_number_integer()) {
    i = value.get<long long>();
  } else {
    // 64.0 is accepted: some tools write every number as a float.
    if (!std::isfinite(d) || d != std::floor(d) || std::abs(d) > 9e15) failValue(at, range, value);
    i = static_cast<long long>(d);
  }
  if (i < min || i > max) failValue(at, range, value);
  return i;
}

bool JsonReader::boolean(const Json& value, const Pointer& at) const {
  if (!value.is_boolean()) failValue(at, "true or false", value);
  return value.get<bool>();
}

std::string JsonReader::string(const Json& value, const Pointer& at) const {
  if (!value.is_string()) failValue(at, "a string", value);
  return value.get<std::string>();
}

std::string JsonReader::path(const Json& value, const Pointer& at) const {
  const std::string text = string(value, at);
  if (text.find('\0') != std::string::npos) {
    failValue(at, "a file path (a string without NUL characters)", value);
  }
  return text;
}

Eigen::VectorXd JsonReader::vector(const Json& value, const Pointer& at, int size, bool scalar_ok,
                                   bool null_is_nan) const {
  const std::string what =
      size < 0 ? std::string("an array of numbers")
               : "an array of " + std::to_string(size) + (size == 1 ? " number" : " numbers");
  if (scalar_ok && value.is_number() && (size < 0 || size == 1)) {
    return Eigen::VectorXd::Constant(1, value.get<double>());
  }
  if (!value.is_array()) failValue(at, what, value);
  if (size >= 0 && static_cast<int>(value.size()) != size) failValue(at, what, value);
  Eigen::VectorXd v(static_cast<Eigen::Index>(value.size()));
  for (std::size_t i = 0; i < value.size(); ++i) {
    v[static_cast<Eigen::Index>(i)] = number(value[i], at / i, null_is_nan);
  }
  return v;
}

Eigen::MatrixXd JsonReader::matrix(const Json& value, const Pointer& at, int rows, int cols) const {
  const std::string what =
      "an array of " + std::to_string(rows) + " rows of " + std::to_string(cols) + " numbers";
  if (!value.is_array() || static_cast<int>(value.size()) != rows) failValue(at, what, value);
  Eigen::MatrixXd m(rows, cols);
  for (int r = 0; r < rows; ++r) {
    m.row(r) = vector(value[static_cast<std::size_t>(r)], at / static_cast<std::size_t>(r), cols)
                   .transpose();
  }
  return m;
}

Json numberJson(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json vectorJson(const Eigen::VectorXd& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(numberJson(v[i]));
  return a;
}

Json vector3Json(const Eigen::Vector3d& v) { return vectorJson(v); }

Json matrixJson(const Eigen::MatrixXd& m) {
  Json a = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) a.push_back(vectorJson(m.row(r).transpose()));
  return a;
}

namespace {

bool isScalarArray(const Json& v) {
  if (!v.is_array()) return false;
  for (const auto& e : v) {
    if (e.is_array() || e.is_object()) return false;
  }
  return true;
}

void pretty(const Json& v, int indent, std::string& out) {
  const std::string pad(static_cast<std::size_t>(indent), ' ');
  const std::string inner(static_cast<std::size_t>(indent + 2), ' ');
  if (v.is_object()) {
    if (v.empty()) {
      out += "{}";
      return;
    }
    out += "{\n";
    bool first = true;
    for (const auto& item : v.items()) {
      if (!first) out += ",\n";
      first = false;
      out += inner + Json(item.key()).dump() + ": ";
      pretty(item.value(), indent + 2, out);
    }
    out += "\n" + pad + "}";
  } else if (v.is_array() && !isScalarArray(v)) {
    out += "[\n";
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (i) out += ",\n";
      out += inner;
      pretty(v[i], indent + 2, out);
    }
    out += "\n" + pad + "]";
  } else if (v.is_array()) {
    out += "[";
    for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + v[i].dump();
    out += "]";
  } else {
    out += v.dump();
  }
}

}  // namespace

std::string prettyJson(const Json& value) {
  std::string out;
  pretty(value, 0, out);
  out += "\n";
  return out;
}

}  // namespace prehensile::internal
