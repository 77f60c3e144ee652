#pragma once
// What every fuzz target shares: where the shipped data lives, a scratch folder for inputs
// that the code under test reads from files, and the rule that decides a finding: a parser
// may reject its input only with a std::runtime_error that names the input; anything else
// (another exception type, a message without the file, a broken invariant) aborts, which
// libFuzzer records as a crash next to sanitizer reports, hangs and memory blow-ups.

#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>
#include <vector>

namespace prehensile::fuzz {

/// The repository root (PREHENSILE_DATA_DIR of the build): hands, objects, problems.
const std::filesystem::path& dataDir();

/// A private folder for this process, removed at exit.
const std::filesystem::path& scratchDir();

/// Writes `data` to `path`, replacing it. Aborts if it cannot.
void writeFile(const std::filesystem::path& path, std::string_view data);

/// Reports a finding on stderr and aborts.
[[noreturn]] void finding(const std::string& what);

/// Aborts unless `condition`; `what` says which invariant broke.
inline void require(bool condition, const std::string& what) {
  if (!condition) finding("invariant broken: " + what);
}

/// Runs `body`. A std::runtime_error whose message contains one of `names` is the expected
/// rejection of a bad input; any other exception is a finding.
template <typename Body>
void expectCleanRejection(const std::vector<std::string>& names, Body&& body) {
  try {
    body();
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    for (const std::string& n : names) {
      if (msg.find(n) != std::string::npos) return;
    }
    finding("the error message does not name the input file: " + msg);
  } catch (const std::exception& e) {
    finding(std::string("an exception other than std::runtime_error (") + typeid(e).name() +
            "): " + e.what());
  } catch (...) {
    finding("an exception that is not a std::exception");
  }
}

/// For readers whose callers catch every std::exception (the GUI's): any std::exception is
/// a rejection. The first exception of each type other than std::runtime_error, and the first
/// message not naming the input, are printed once, as notes for whoever owns the reader.
void noteRejection(const std::exception& e, const std::vector<std::string>& names);

template <typename Body>
void expectAnyRejection(const std::vector<std::string>& names, Body&& body) {
  try {
    body();
  } catch (const std::exception& e) {
    noteRejection(e, names);
  } catch (...) {
    finding("an exception that is not a std::exception");
  }
}

}  // namespace prehensile::fuzz
