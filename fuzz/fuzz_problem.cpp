// Problem files: parseProblem on arbitrary text, as if read from resources/problems/. What it
// accepts must pass validate() and survive a serialize/parse round trip.

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "prehensile/core/io/problem_file.hpp"

namespace {

using namespace prehensile;

void checkAccepted(const GraspProblem& p, const std::filesystem::path& origin,
                   const ProblemSearchPaths& search) {
  fuzz::require(p.hand && p.object, "an accepted problem has a hand and an object");
  try {
    validate(p);
  } catch (const std::exception& e) {
    fuzz::finding(std::string("an accepted problem fails validate(): ") + e.what());
  }
  try {
    const GraspProblem again = parseProblem(serializeProblem(p, plugin::defaultHandRegistry()),
                                            origin, plugin::defaultHandRegistry(), search);
    fuzz::require(again.contacts.size() == p.contacts.size(), "round trip keeps the contacts");
  } catch (const std::exception& e) {
    fuzz::finding(std::string("an accepted problem does not read back: ") + e.what());
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path origin =
      fuzz::dataDir() / "resources" / "problems" / "fuzz-input.json";
  static const ProblemSearchPaths search{{fuzz::dataDir()}};
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expectCleanRejection({origin.string()}, [&] {
    const GraspProblem p = parseProblem(text, origin, plugin::defaultHandRegistry(), search);
    checkAccepted(p, origin, search);
  });
  return 0;
}
