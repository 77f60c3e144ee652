// Mesh files through assimp. The only translation unit that includes assimp.

#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <assimp/DefaultIOSystem.h>
#include <assimp/MemoryIOWrapper.h>
#include <algorithm>
#include <assimp/IOSystem.hpp>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "prehensile/core/object/mesh.hpp"

namespace prehensile {

std::optional<double> lengthUnitInMetres(const std::string& unit) {
  if (unit == "m") return 1.0;
  if (unit == "cm") return 0.01;
  if (unit == "mm") return 0.001;
  if (unit == "um") return 1e-6;
  if (unit == "in") return 0.0254;
  if (unit == "ft") return 0.3048;
  return std::nullopt;
}

namespace {

// How much of a file the STL and OFF header checks read (PLY files are read whole).
constexpr std::size_t kHeadBytes = std::size_t{1} << 20;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string_view skipSpace(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  return s;
}

// Reads a decimal count; false if there is none. Saturates instead of overflowing.
bool readCount(std::string_view& s, std::uint64_t& out) {
  s = skipSpace(s);
  if (s.empty() || !std::isdigit(static_cast<unsigned char>(s.front()))) return false;
  out = 0;
  while (!s.empty() && std::isdigit(static_cast<unsigned char>(s.front()))) {
    const auto digit = static_cast<std::uint64_t>(s.front() - '0');
    out = out > (UINT64_MAX - digit) / 10 ? UINT64_MAX : out * 10 + digit;
    s.remove_prefix(1);
  }
  return true;
}

[[noreturn]] void refuseCount(const std::string& name, std::uint64_t count, const char* what,
                              std::size_t limit) {
  throw MeshError(name + ": the header declares " + std::to_string(count) + " " + what +
                  "; more than " + std::to_string(limit) + " are refused");
}

// Binary STL: an 80-byte header, a 32-bit triangle count, 50 bytes per triangle.
void checkBinaryStl(std::string_view head, std::uintmax_t size, const std::string& name) {
  if (skipSpace(head).substr(0, 5) == "solid") return;  // ASCII
  if (size < 84)
    throw MeshError(name +
                    ": not an STL file (it does not begin with 'solid', and it is too "
                    "short for a binary STL: " +
                    std::to_string(size) + " bytes, the header alone is 84)");
  std::uint32_t count = 0;
  for (int i = 3; i >= 0; --i) {
    count = (count << 8) | static_cast<unsigned char>(head[80 + static_cast<std::size_t>(i)]);
  }
  // Neither ASCII nor a binary STL whose size matches its count: most likely not an STL at all,
  // which is what the reader of the message needs first.
  const std::string not_stl = name + ": not an STL file (it does not begin with 'solid', and ";
  if (count > kMaxMeshTriangles) {
    throw MeshError(not_stl + "read as a binary STL its header declares " + std::to_string(count) +
                    " triangles; more than " + std::to_string(kMaxMeshTriangles) + " are refused)");
  }
  const std::uintmax_t needed = 84 + std::uintmax_t{50} * count;
  if (needed != size) {
    throw MeshError(not_stl + "a binary STL declaring " + std::to_string(count) +
                    " triangles has " + std::to_string(needed) + " bytes, this one has " +
                    std::to_string(size) + ")");
  }
}

// PLY. The header declares elements ("element <name> <count>") and their properties; assimp
// allocates each element's instances and each list ("property list <count type> <type>")
// before it reads them, so every count is checked against the limits and the bytes left.
struct PlyProperty {
  bool list = false;
  int count_bytes = 0;  ///< Of the list count.
  bool count_signed = false;
  int bytes = 0;  ///< Of a scalar or of one list entry.
};
struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

// Bytes of a PLY scalar type, 0 if unknown.
int plyTypeBytes(std::string_view type, bool& is_signed) {
  is_signed = !(type.substr(0, 1) == "u");
  if (type == "char" || type == "uchar" || type == "int8" || type == "uint8") return 1;
  if (type == "short" || type == "ushort" || type == "int16" || type == "uint16") return 2;
  if (type == "int" || type == "uint" || type == "int32" || type == "uint32") return 4;
  if (type == "float" || type == "float32") return 4;
  if (type == "double" || type == "float64") return 8;
  return 0;
}

std::string_view nextWord(std::string_view& s) {
  s = skipSpace(s);
  std::size_t n = 0;
  while (n < s.size() && !std::isspace(static_cast<unsigned char>(s[n]))) ++n;
  const std::string_view word = s.substr(0, n);
  s.remove_prefix(n);
  return word;
}

[[noreturn]] void refuseList(const std::string& name, std::uint64_t count, std::uint64_t at) {
  throw MeshError(name + ": a PLY list at byte " + std::to_string(at) + " declares " +
                  std::to_string(count) + " entries, more than the rest of the file holds");
}

[[noreturn]] void refuseTruncated(const std::string& name, const std::string& element,
                                  std::uint64_t instance, std::uint64_t size) {
  throw MeshError(name + ": the PLY data ends (at byte " + std::to_string(size) + ") before '" +
                  element + "' element " + std::to_string(instance) + " is complete");
}

// Walks the body of a binary PLY, reading list counts only.
void walkBinaryPly(std::string_view body, std::uint64_t offset, bool big_endian,
                   const std::vector<PlyElement>& elements, const std::string& name) {
  std::uint64_t pos = 0;
  for (const PlyElement& e : elements) {
    for (std::uint64_t i = 0; i < e.count; ++i) {
      for (const PlyProperty& p : e.properties) {
        if (!p.list) {
          pos += static_cast<std::uint64_t>(p.bytes);
          continue;
        }
        if (pos + static_cast<std::uint64_t>(p.count_bytes) > body.size()) {
          refuseTruncated(name, e.name, i, offset + body.size());
        }
        std::uint64_t count = 0;
        for (int k = 0; k < p.count_bytes; ++k) {
          const int byte = big_endian ? k : p.count_bytes - 1 - k;
          count = (count << 8) |
                  static_cast<unsigned char>(body[pos + static_cast<std::uint64_t>(byte)]);
        }
        const bool negative = p.count_signed && (count >> (8 * p.count_bytes - 1)) != 0;
        pos += static_cast<std::uint64_t>(p.count_bytes);
        if (negative || count * static_cast<std::uint64_t>(p.bytes) > body.size() - pos) {
          refuseList(name, count, offset + pos);
        }
        pos += count * static_cast<std::uint64_t>(p.bytes);
      }
      // assimp 5.2 reads on past the end of a short binary PLY (for seconds, on garbage).
      if (pos > body.size()) refuseTruncated(name, e.name, i, offset + body.size());
    }
  }
}

// Walks the body of an ASCII PLY token by token; an entry takes at least two bytes.
void walkAsciiPly(std::string_view body, std::uint64_t offset,
                  const std::vector<PlyElement>& elements, const std::string& name) {
  std::string_view rest = body;
  for (const PlyElement& e : elements) {
    for (std::uint64_t i = 0; i < e.count; ++i) {
      for (const PlyProperty& p : e.properties) {
        if (!p.list) {
          if (nextWord(rest).empty()) refuseTruncated(name, e.name, i, offset + body.size());
          continue;
        }
        std::string_view word = skipSpace(rest);
        const std::uint64_t at = offset + (body.size() - word.size());
        std::uint64_t count = 0;
        if (!word.empty() && word.front() == '-') refuseList(name, 0, at);
        if (word.empty()) refuseTruncated(name, e.name, i, offset + body.size());
        if (!readCount(word, count)) {
          throw MeshError(name + ": expected a PLY list count at byte " + std::to_string(at));
        }
        rest = word;
        if (count > rest.size() / 2) refuseList(name, count, at);
        for (std::uint64_t k = 0; k < count; ++k) nextWord(rest);
      }
    }
  }
}

// The same body as assimp 5.2 reads it: one instance per line (empty lines skipped), however
// many words the line holds. On a well-formed file both walks agree; on a broken one (a
// vertex line short of a word) the list counts can sit elsewhere, and each reading's are
// checked. A line short of its properties ends that instance; the token walk reports it.
// Lines must not run out before the instances do: at the end of the data assimp read the last
// line again, as the next instance (a face's list count of 4e9 from a number meant for
// another element).
void walkAsciiPlyByLines(std::string_view body, std::uint64_t offset,
                         const std::vector<PlyElement>& elements, const std::string& name) {
  std::string_view rest = body;
  const auto nextLine = [&rest]() {
    std::string_view line;
    while (line.empty() && !rest.empty()) {
      const std::size_t eol = rest.find('\n');
      line = skipSpace(rest.substr(0, eol));
      rest = eol == std::string_view::npos ? std::string_view() : rest.substr(eol + 1);
    }
    return line;
  };
  for (const PlyElement& e : elements) {
    for (std::uint64_t i = 0; i < e.count; ++i) {
      std::string_view line = nextLine();
      if (line.empty() && !e.properties.empty()) {
        throw MeshError(name + ": the ASCII PLY data has no line left for '" + e.name +
                        "' element " + std::to_string(i) + " (one element per line)");
      }
      for (const PlyProperty& p : e.properties) {
        std::string_view word = skipSpace(line);
        if (word.empty()) break;
        if (!p.list) {
          nextWord(line);
          continue;
        }
        const auto pos = static_cast<std::uint64_t>(word.data() - body.data());
        std::uint64_t count = 0;
        if (word.front() == '-') refuseList(name, 0, offset + pos);
        if (!readCount(word, count)) break;
        if (count > (body.size() - pos) / 2) refuseList(name, count, offset + pos);
        line = word;
        for (std::uint64_t k = 0; k < count && !line.empty(); ++k) nextWord(line);
      }
    }
  }
}

// Element and property names are words that start with a letter or '_': assimp read a name
// that starts with digits ("element 3333vertex 3") as the element's count.
bool isPlyName(std::string_view word) {
  const auto ok = [](char c, bool first) {
    const auto u = static_cast<unsigned char>(c);
    return std::isalpha(u) || c == '_' || (!first && (std::isdigit(u) || c == '-' || c == '.'));
  };
  if (word.empty() || !ok(word.front(), true)) return false;
  return std::all_of(word.begin() + 1, word.end(), [&](char c) { return ok(c, false); });
}

// The header is read strictly: a body can only be walked as assimp reads it if every line of
// the header is understood, so anything else is refused.
std::size_t checkPly(std::string_view data, std::uintmax_t size, const std::string& name) {
  std::vector<PlyElement> elements;
  std::string format;
  std::string_view rest = data;
  bool ended = false;
  std::size_t line_no = 0;
  const auto refuse = [&](const std::string& what) {
    throw MeshError(name + ": PLY header line " + std::to_string(line_no) + ": " + what);
  };
  while (!rest.empty()) {
    const std::size_t eol = rest.find('\n');
    std::string_view line = rest.substr(0, eol);
    rest = eol == std::string_view::npos ? std::string_view() : rest.substr(eol + 1);
    ++line_no;
    // Words are separated by spaces and tabs only: assimp did not take "end_header" followed
    // by a vertical tab as the header's end, and spun at the end of the file looking for it.
    std::string_view bare = line;
    if (!bare.empty() && bare.back() == '\r') bare.remove_suffix(1);
    for (const char c : bare) {
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t') {
        refuse("control character " + std::to_string(static_cast<int>(c)) +
               " in the header (only spaces and tabs separate words)");
      }
    }
    // Words are compared as assimp 5.2 compares them: to the letter. It ignores a "Property"
    // line (so the layout it reads differs from the declared one), does not know a "Float",
    // and never finds an "END_HEADER"; the PLY format's words are lowercase.
    if (line_no == 1 && bare != "ply") refuse("expected \"ply\" (in lowercase) on the first line");
    const std::string keyword(nextWord(line));
    if (keyword == "end_header") {
      ended = true;
      break;
    }
    if (keyword == "ply" || keyword == "comment" || keyword == "obj_info" || keyword.empty()) {
      continue;
    }
    if (keyword == "format") {
      format = std::string(nextWord(line));
      if (format != "ascii" && format != "binary_little_endian" && format != "binary_big_endian") {
        refuse("unknown format '" + format + "'");
      }
      // The version and nothing else: assimp read past a format line with more on it.
      const std::string_view version = nextWord(line);
      if (version.empty() || !nextWord(line).empty()) {
        refuse("expected \"format " + format + " 1.0\"");
      }
    } else if (keyword == "element") {
      PlyElement e;
      e.name = std::string(nextWord(line));
      if (!e.name.empty() && !isPlyName(e.name)) {
        refuse("the element name '" + e.name +
               "' is not a name (a letter or '_', then letters, digits, '_', '-' or '.')");
      }
      // Nothing may follow the count: assimp reads the header word by word, not line by line,
      // and took "element face 1end_header ..." as the end of the header.
      std::string_view count_word = nextWord(line);
      if (e.name.empty() || !readCount(count_word, e.count) || !count_word.empty() ||
          !nextWord(line).empty()) {
        refuse("expected \"element NAME COUNT\"");
      }
      const bool faces = e.name == "face" || e.name == "tristrips";
      const std::size_t limit = faces ? kMaxMeshTriangles : kMaxMeshVertices;
      const std::string what = "'" + e.name + "' elements";
      if (e.count > limit) refuseCount(name, e.count, what.c_str(), limit);
      // Every instance with a property takes at least a byte.
      if (e.count > size) {
        throw MeshError(name + ": the header declares " + std::to_string(e.count) + " " + what +
                        ", more than the file's " + std::to_string(size) + " bytes can hold");
      }
      elements.push_back(std::move(e));
    } else if (keyword == "property") {
      if (elements.empty()) refuse("a property before any element");
      PlyProperty p;
      std::string type(nextWord(line));
      bool is_signed = false;
      if (type == "list") {
        p.list = true;
        const std::string count_type(nextWord(line));
        p.count_bytes = plyTypeBytes(count_type, is_signed);
        p.count_signed = is_signed;
        if (p.count_bytes == 0 || count_type.find("float") != std::string::npos ||
            count_type == "double") {
          refuse("list count type '" + count_type + "' is not an integer type");
        }
        type = std::string(nextWord(line));
      }
      p.bytes = plyTypeBytes(type, is_signed);
      if (p.bytes == 0) refuse("unknown property type '" + type + "'");
      const std::string_view property_name = nextWord(line);
      if (property_name.empty()) refuse("the property has no name");
      if (!isPlyName(property_name)) {
        refuse("the property name '" + std::string(property_name) +
               "' is not a name (a letter or '_', then letters, digits, '_', '-' or '.')");
      }
      if (!nextWord(line).empty()) refuse("more words after the property's name");
      elements.back().properties.push_back(p);
    } else {
      refuse("unknown keyword '" + keyword + "' (PLY keywords, formats and types are lowercase)");
    }
  }
  if (!ended) {
    throw MeshError(name + ": no PLY end_header in the " + std::to_string(data.size()) + " bytes");
  }
  // assimp 5.2 crashed on a binary PLY and spun on an ASCII one that declares nothing.
  if (elements.empty()) throw MeshError(name + ": the PLY header declares no elements");
  const std::uint64_t offset = data.size() - rest.size();
  if (format == "ascii") {
    // Numbers and white space only: assimp ends a line at control characters we cannot
    // predict (a backspace between two vertices let a face's count of 4e9 through).
    for (std::size_t i = 0; i < rest.size(); ++i) {
      const auto c = static_cast<unsigned char>(rest[i]);
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r') || c == 0x7f) {
        throw MeshError(name + ": control character " + std::to_string(c) + " at byte " +
                        std::to_string(offset + i) + " of the ASCII PLY data");
      }
    }
    walkAsciiPly(rest, offset, elements, name);
    walkAsciiPlyByLines(rest, offset, elements, name);
  } else if (format == "binary_little_endian" || format == "binary_big_endian") {
    walkBinaryPly(rest, offset, format == "binary_big_endian", elements, name);
    // assimp 5.2 skips a line feed right after "end_header\n", so binary data whose first
    // byte is 10 (one float in 256) is read a byte late. After "end_header\r\n" it skips
    // just the header's own line feed; that is the form the data is served to it in.
    const bool bare_lf = offset < 2 || data[static_cast<std::size_t>(offset) - 2] != '\r';
    if (!rest.empty() && rest.front() == '\n' && bare_lf) {
      return static_cast<std::size_t>(offset) - 1;
    }
  } else {
    throw MeshError(name + ": the PLY header has no format line");
  }
  return std::string::npos;
}

// OFF: a keyword ending in "OFF" (COFF, NOFF, ...), the vertex, face and edge counts, a line
// per vertex and a line per face. assimp 5.2 reads it line by line (empty lines skipped,
// nothing after a NUL) and keeps going after a face it drops, which trips an assertion in its
// triangulation and aborts the process: so the file is read here the same way, strictly, and
// refused unless every face is "n i_1 ... i_n" with 3 <= n <= 9 and every index a vertex.
void checkOff(std::string_view data, std::uintmax_t size, const std::string& name) {
  if (const std::size_t nul = data.find('\0'); nul != std::string_view::npos) {
    data = data.substr(0, nul);
  }
  std::size_t line_no = 0;  // of non-empty lines, as assimp counts them
  const auto nextLine = [&](std::string_view& line) {
    while (!data.empty()) {
      const std::size_t end = data.find_first_of("\r\n");
      line = data.substr(0, end);
      data = end == std::string_view::npos ? std::string_view() : data.substr(end + 1);
      if (line.empty()) continue;
      ++line_no;
      if (line.size() > 4000) {
        throw MeshError(name + ": OFF line " + std::to_string(line_no) +
                        " is longer than 4000 characters");
      }
      return true;
    }
    return false;
  };
  const auto refuse = [&](const std::string& what) {
    throw MeshError(name + ": OFF line " + std::to_string(line_no) + ": " + what);
  };
  std::string_view line;
  if (!nextLine(line) || nextWord(line).find("OFF") == std::string_view::npos) {
    refuse("expected the OFF keyword");
  }
  if (skipSpace(line).empty() && !nextLine(line)) refuse("expected the vertex and face counts");
  std::uint64_t vertices = 0, faces = 0;
  if (!readCount(line, vertices) || !readCount(line, faces)) {
    refuse("expected the vertex and face counts");
  }
  if (vertices > kMaxMeshVertices) refuseCount(name, vertices, "vertices", kMaxMeshVertices);
  if (faces > kMaxMeshTriangles) refuseCount(name, faces, "faces", kMaxMeshTriangles);
  if (6 * vertices + 2 * faces > size) {
    throw MeshError(name + ": the header declares " + std::to_string(vertices) + " vertices and " +
                    std::to_string(faces) + " faces, more than the file's " + std::to_string(size) +
                    " bytes can hold");
  }
  std::uint64_t held = 0;
  for (; held < vertices + faces && nextLine(line); ++held) {
    if (held < vertices) continue;
    std::uint64_t n = 0;
    if (!readCount(line, n) || n < 3 || n > 9) {
      refuse("expected a face \"n i_1 ... i_n\" with 3 <= n <= 9");
    }
    for (std::uint64_t k = 0; k < n; ++k) {
      std::uint64_t index = 0;
      if (!readCount(line, index)) refuse("expected " + std::to_string(n) + " vertex indices");
      if (index >= vertices) {
        refuse("vertex index " + std::to_string(index) + " of " + std::to_string(vertices));
      }
    }
  }
  if (held < vertices + faces) {
    throw MeshError(name + ": the header declares " + std::to_string(vertices) + " vertices and " +
                    std::to_string(faces) + " faces, the file has " + std::to_string(held) +
                    " lines after it");
  }
}

bool startsWithOff(std::string_view head) {
  std::string_view s = skipSpace(head);
  std::size_t n = 0;
  while (n < s.size() && n < 8 && std::isalpha(static_cast<unsigned char>(s[n]))) ++n;
  return n >= 3 && s.substr(n - 3, 3) == "OFF";
}

bool hasPlyMagic(std::string_view head) { return lower(std::string(head.substr(0, 3))) == "ply"; }

/// PLY and OFF files refer to no other file and are checked whole: assimp reads them from the
/// very bytes that were checked.
bool isSelfContained(std::string_view head, const std::string& format) {
  return hasPlyMagic(head) || format == "off" || startsWithOff(head);
}

// Counts that assimp would allocate for are checked against the limits and the size first.
// Returns where a carriage return must go for assimp to read the data right (see checkPly),
// or npos.
std::size_t checkDeclaredCounts(std::string_view head, std::uintmax_t size,
                                const std::string& format, const std::string& name) {
  if (size > kMaxMeshFileBytes) {
    throw MeshError(name + ": is " + std::to_string(size) + " bytes; mesh files over " +
                    std::to_string(kMaxMeshFileBytes >> 30) + " GiB are refused");
  }
  if (format == "stl") checkBinaryStl(head, size, name);
  // assimp takes the magic word in any case ("PLY", "plY"), and hangs on some headers it
  // then cannot end: such files are checked (and refused, the magic word being "ply"). A .ply
  // that is not PLY at all is refused here too.
  const bool ply_magic = hasPlyMagic(head);
  if (format == "ply" && !ply_magic) {
    throw MeshError(name + ": a PLY file starts with the line \"ply\"");
  }
  if (ply_magic) return checkPly(head, size, name);
  if (format == "off" || startsWithOff(head)) checkOff(head, size, name);
  return std::string::npos;
}

/// Appends every triangle of the scene, node transforms applied, after checking what assimp
/// returned: mesh and vertex indices in range, counts within the limits. Walking the nodes
/// ourselves (instead of aiProcess_PreTransformVertices) keeps one copy of the data.
void collect(const aiScene& scene, double scale, const std::string& name, Mesh& out) {
  struct Item {
    const aiNode* node;
    aiMatrix4x4 parent;
  };
  // First pass: the sizes, so that nothing is allocated for a scene over the limits.
  std::vector<Item> stack{{scene.mRootNode, aiMatrix4x4()}};
  std::vector<Item> order;
  std::uint64_t vertices = 0, triangles = 0;
  while (!stack.empty()) {
    const Item item = stack.back();
    stack.pop_back();
    if (!item.node) continue;
    if (order.size() >= kMaxMeshVertices) throw MeshError(name + ": too many scene nodes");
    order.push_back(item);
    const aiNode& node = *item.node;
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
      if (!node.mMeshes || node.mMeshes[k] >= scene.mNumMeshes || !scene.mMeshes ||
          !scene.mMeshes[node.mMeshes[k]]) {
        throw MeshError(name + ": a scene node refers to a mesh the file does not have");
      }
      const aiMesh& m = *scene.mMeshes[node.mMeshes[k]];
      vertices += m.mNumVertices;
      triangles += m.mNumFaces;
    }
    if (vertices > kMaxMeshVertices) refuseCount(name, vertices, "vertices", kMaxMeshVertices);
    if (triangles > kMaxMeshTriangles) refuseCount(name, triangles, "faces", kMaxMeshTriangles);
    const aiMatrix4x4 X = item.parent * node.mTransformation;
    for (unsigned c = 0; c < node.mNumChildren && node.mChildren; ++c) {
      stack.push_back({node.mChildren[c], X});
    }
  }
  out.vertices.reserve(vertices);
  out.triangles.reserve(triangles);
  for (const Item& item : order) {
    const aiNode& node = *item.node;
    const aiMatrix4x4 X = item.parent * node.mTransformation;
    for (unsigned k = 0; k < node.mNumMeshes; ++k) {
      const aiMesh& m = *scene.mMeshes[node.mMeshes[k]];
      if (m.mNumVertices > 0 && !m.mVertices) {
        throw MeshError(name + ": a mesh of the file has no vertex positions");
      }
      const int base = static_cast<int>(out.vertices.size());
      for (unsigned v = 0; v < m.mNumVertices; ++v) {
        const aiVector3D p = X * m.mVertices[v];
        out.vertices.emplace_back(scale * static_cast<double>(p.x),
                                  scale * static_cast<double>(p.y),
                                  scale * static_cast<double>(p.z));
      }
      for (unsigned f = 0; f < m.mNumFaces && m.mFaces; ++f) {
        const aiFace& face = m.mFaces[f];
        if (face.mNumIndices != 3 || !face.mIndices) continue;  // points and lines: no surface
        for (int i = 0; i < 3; ++i) {
          if (face.mIndices[i] >= m.mNumVertices) {
            throw MeshError(name + ": face " + std::to_string(f) + " refers to vertex " +
                            std::to_string(face.mIndices[i]) + ", but its mesh has " +
                            std::to_string(m.mNumVertices));
          }
        }
        out.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]),
                                   base + static_cast<int>(face.mIndices[1]),
                                   base + static_cast<int>(face.mIndices[2]));
      }
    }
  }
}

// No JoinIdenticalVertices: it compares normals and UVs too, so it would not weld an STL's
// faces; repairMesh welds by position, faster.
constexpr unsigned kPostProcessing = aiProcess_Triangulate | aiProcess_SortByPType;

// What a reader returned, checked before assimp's post-processing touches it: every face's
// indices exist, and each mesh's primitive types are recomputed from its faces. assimp 5.2's
// readers can leave these inconsistent on broken files (a face read short, a polygon flag
// without polygons), and its triangulation then reads out of bounds or aborts the process on
// an assertion.
void checkRawScene(const aiScene& scene, const std::string& name) {
  for (unsigned i = 0; i < scene.mNumMeshes && scene.mMeshes; ++i) {
    aiMesh* m = scene.mMeshes[i];
    if (!m) throw MeshError(name + ": the file holds an empty mesh slot");
    if (m->mNumFaces > 0 && !m->mFaces) throw MeshError(name + ": a mesh has no face data");
    unsigned types = 0;
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices == 0 || !face.mIndices) {
        throw MeshError(name + ": face " + std::to_string(f) + " has no vertices");
      }
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= m->mNumVertices) {
          throw MeshError(name + ": face " + std::to_string(f) + " refers to vertex " +
                          std::to_string(face.mIndices[k]) + ", but its mesh has " +
                          std::to_string(m->mNumVertices));
        }
      }
      types |= face.mNumIndices == 1   ? aiPrimitiveType_POINT
               : face.mNumIndices == 2 ? aiPrimitiveType_LINE
               : face.mNumIndices == 3 ? aiPrimitiveType_TRIANGLE
                                       : aiPrimitiveType_POLYGON;
    }
    // A mesh without faces carries no surface: marked as points, it is dropped like them.
    m->mPrimitiveTypes = types != 0 ? types : static_cast<unsigned>(aiPrimitiveType_POINT);
  }
}

// Reads with no post-processing, checks and repairs what came back, then post-processes.
const aiScene* postProcess(Assimp::Importer& importer, const aiScene* raw,
                           const std::string& name) {
  if (!raw) return nullptr;
  checkRawScene(*raw, name);
  return importer.ApplyPostProcessing(kPostProcessing);
}

Mesh importMesh(Assimp::Importer& importer, const aiScene* scene, const std::string& name,
                const MeshImportOptions& options, MeshRepairReport* report) {
  Mesh mesh;
  if (!scene || !scene->mRootNode) {
    const std::string reason = importer.GetErrorString();
    // assimp's words for a file with vertices but no faces.
    if (reason.find("No meshes remaining") != std::string::npos)
      throw MeshError(name + ": the file holds no triangles");
    throw MeshError(name + ": cannot read the mesh: " + reason);
  }
  collect(*scene, options.scale, name, mesh);
  importer.FreeScene();  // the importer's copy goes before repair allocates its work arrays
  if (mesh.triangles.empty()) throw MeshError(name + ": the file holds no triangles");
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : mesh.vertices) {
    if (!v.allFinite()) throw MeshError(name + ": a vertex coordinate is not a finite number");
    if (v.cwiseAbs().maxCoeff() > kMaxMeshCoordinate) {
      throw MeshError(name + ": a vertex coordinate exceeds 1e9 in magnitude (after scaling)");
    }
    box.extend(v);
  }
  const double diagonal = box.diagonal().norm();
  if (!(diagonal > 0.0)) throw MeshError(name + ": every vertex is at the same point");
  MeshRepairReport r = repairMesh(mesh, options.weld_tolerance * diagonal);
  if (mesh.triangles.empty()) {
    throw MeshError(name + ": no triangle is left after dropping " +
                    std::to_string(r.degenerate_faces) + " degenerate faces");
  }
  if (report) *report = r;
  return mesh;
}

void checkOptions(const MeshImportOptions& options, const std::string& name) {
  if (!(options.scale > 0.0) || !std::isfinite(options.scale)) {
    throw MeshError(name + ": the scale must be a positive number");
  }
  if (!(options.weld_tolerance >= 0.0) || !std::isfinite(options.weld_tolerance)) {
    throw MeshError(name + ": the weld tolerance must be a finite number >= 0");
  }
}

bool namesMaterialLibrary(std::string_view file) {
  return file.size() >= 4 && lower(std::string(file.substr(file.size() - 4))) == ".mtl";
}

/// The files assimp may open while it reads one mesh. Only geometry is used, so OBJ material
/// libraries are never read: assimp's MTL reader is the part that broke on fuzzed input, and
/// when `mtllib` names a file that does not exist, assimp's OBJ reader falls back to
/// `<file stem>.mtl`, which for an in-memory mesh is the mesh itself. An in-memory mesh is
/// served under one name and nothing else can be opened; a mesh on disk may open the files
/// beside it (a glTF's buffers) except material libraries.
class GeometryIOSystem : public Assimp::IOSystem {
 public:
  GeometryIOSystem() = default;  // the file system, material libraries excepted
  GeometryIOSystem(std::string name, const void* data, std::size_t size)
      : name_(std::move(name)), data_(static_cast<const std::uint8_t*>(data)), size_(size) {}

  bool Exists(const char* file) const override {
    if (!file || namesMaterialLibrary(file)) return false;
    if (data_) return name_ == file;
    return disk_.Exists(file);
  }
  char getOsSeparator() const override { return disk_.getOsSeparator(); }
  Assimp::IOStream* Open(const char* file, const char* mode) override {
    if (!Exists(file)) return nullptr;
    if (data_) return new Assimp::MemoryIOStream(data_, size_);
    return disk_.Open(file, mode);
  }
  void Close(Assimp::IOStream* stream) override { delete stream; }

 private:
  std::string name_;
  const std::uint8_t* data_ = nullptr;
  std::size_t size_ = 0;
  mutable Assimp::DefaultIOSystem disk_;
};

void configure(Assimp::Importer& importer, GeometryIOSystem* files) {
  importer.SetIOHandler(files);  // the importer owns and deletes it
  // Points and lines are removed rather than split off: only faces bound an object.
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE,
                              aiPrimitiveType_POINT | aiPrimitiveType_LINE);
}

}  // namespace

Mesh loadMesh(const std::filesystem::path& path, const MeshImportOptions& options,
              MeshRepairReport* report) {
  const std::string name = path.string();
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) throw MeshError(name + ": no such mesh file");
  if (!std::filesystem::is_regular_file(status)) {
    throw MeshError(name + ": is not a regular file");
  }
  checkOptions(options, name);
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) throw MeshError(name + ": cannot read the mesh: " + ec.message());
  std::string head(static_cast<std::size_t>(std::min<std::uintmax_t>(size, kHeadBytes)), '\0');
  {
    std::ifstream in(path, std::ios::binary);
    if (!in || !in.read(head.data(), static_cast<std::streamsize>(head.size()))) {
      throw MeshError(name + ": cannot read the mesh: " + std::strerror(errno));
    }
  }
  std::string ext = path.extension().string();
  if (!ext.empty()) ext = lower(ext.substr(1));
  const bool self_contained = isSelfContained(head, ext);
  if (self_contained && size > head.size() && size <= kMaxMeshFileBytes) {
    // PLY list counts and OFF faces sit throughout the body: the checks need all of it.
    head.resize(static_cast<std::size_t>(size));
    std::ifstream in(path, std::ios::binary);
    if (!in || !in.read(head.data(), static_cast<std::streamsize>(head.size()))) {
      throw MeshError(name + ": cannot read the mesh: " + std::strerror(errno));
    }
  }
  const std::size_t guard = checkDeclaredCounts(head, size, ext, name);
  Assimp::Importer importer;
  const aiScene* raw = nullptr;
  if (self_contained) {
    if (guard != std::string::npos) head.insert(guard, 1, '\r');
    const std::string served = hasPlyMagic(head) ? "mesh.ply" : "mesh.off";
    configure(importer, new GeometryIOSystem(served, head.data(), head.size()));
    raw = importer.ReadFile(served, 0);
  } else {
    configure(importer, new GeometryIOSystem());
    raw = importer.ReadFile(name, 0);
  }
  std::string().swap(head);  // assimp holds its own copy now
  const aiScene* scene = postProcess(importer, raw, name);
  return importMesh(importer, scene, name, options, report);
}

Mesh loadMeshFromMemory(const void* data, std::size_t size, const std::string& format,
                        const std::string& name, const MeshImportOptions& options,
                        MeshRepairReport* report) {
  checkOptions(options, name);
  // assimp takes the hint as an extension; keep it to one.
  std::string hint = lower(format);
  if (!hint.empty() && hint.front() == '.') hint.erase(0, 1);
  if (hint.empty() || hint.size() > 16 || !std::all_of(hint.begin(), hint.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) != 0;
      })) {
    throw MeshError(name + ": '" + format + "' is not a mesh file extension");
  }
  if (!data || size == 0) throw MeshError(name + ": the mesh data is empty");
  const std::size_t guard =
      checkDeclaredCounts(std::string_view(static_cast<const char*>(data), size), size, hint, name);
  std::string patched;
  if (guard != std::string::npos) {
    patched.assign(static_cast<const char*>(data), size);
    patched.insert(guard, 1, '\r');
    data = patched.data();
    size = patched.size();
  }
  // Read through our own file system rather than ReadFileFromMemory, whose file system
  // serves the buffer under any name that starts with its magic word.
  const std::string served = "mesh." + hint;
  Assimp::Importer importer;
  configure(importer, new GeometryIOSystem(served, data, size));
  const aiScene* scene = postProcess(importer, importer.ReadFile(served, 0), name);
  return importMesh(importer, scene, name, options, report);
}

}  // namespace prehensile
