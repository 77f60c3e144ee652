#include "fuzz_support.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <set>
#include <system_error>

namespace prehensile::fuzz {
namespace fs = std::filesystem;

const fs::path& dataDir() {
  static const fs::path dir = PREHENSILE_DATA_DIR;
  return dir;
}

namespace {

fs::path makeScratch() {
  std::error_code ec;
  fs::path base = fs::temp_directory_path(ec);
  if (ec) base = "/tmp";
  std::string pattern = (base / "prehensile-fuzz-XXXXXX").string();
  if (!::mkdtemp(pattern.data())) {
    std::perror("prehensile fuzz: mkdtemp");
    std::abort();
  }
  return pattern;
}

}  // namespace

const fs::path& scratchDir() {
  static const fs::path dir = [] {
    fs::path d = makeScratch();
    static const fs::path removed = d;
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(removed, ec);
    });
    return d;
  }();
  return dir;
}

void writeFile(const fs::path& path, std::string_view data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  if (!out) finding("cannot write the scratch file " + path.string());
}

void noteRejection(const std::exception& e, const std::vector<std::string>& names) {
  static std::set<std::string> noted;
  const std::string msg = e.what();
  std::string kind;
  if (!dynamic_cast<const std::runtime_error*>(&e)) {
    kind = std::string("exception type ") + typeid(e).name();
  } else {
    bool named = false;
    for (const std::string& n : names) named = named || msg.find(n) != std::string::npos;
    if (named) return;
    kind = "message without the file name";
  }
  if (noted.insert(kind).second) {
    std::fprintf(stderr, "\n==== prehensile fuzz note (not fatal): %s: %s\n", kind.c_str(),
                 msg.c_str());
  }
}

void finding(const std::string& what) {
  std::fprintf(stderr, "\n==== prehensile fuzz finding: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

}  // namespace prehensile::fuzz
