// Workbench sessions (prehensile-session/2, and the first format, still read): the GUI's
// parseSession, compiled from app/gui/src/session.cpp, on arbitrary text. The workbench
// catches every std::exception from it, so exception types and messages are only noted
// (printed once each); crashes, sanitizer reports, hangs and a selection out of range are
// findings.

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "session.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace prehensile;
  static const std::filesystem::path origin =
      fuzz::dataDir() / "resources" / "problems" / "fuzz-input.session.json";
  static const ProblemSearchPaths search{{fuzz::dataDir()}};
  const std::string text(reinterpret_cast<const char*>(data), size);
  fuzz::expectAnyRejection({origin.string()}, [&] {
    const gui::Session s = gui::parseSession(text, origin, plugin::defaultHandRegistry(), search);
    const auto listed = gui::listedSolutions(s.result);
    fuzz::require(s.selected >= -1 && s.selected < static_cast<int>(listed.size()),
                  "the selection is in range");
  });
  return 0;
}
