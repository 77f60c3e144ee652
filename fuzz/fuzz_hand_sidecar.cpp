// Hand sidecars (*.hand.json): loadHand on arbitrary JSON, written next to copies of the
// shipped and test URDFs so that "urdf" can name any of them.

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_support.hpp"
#include "hand_checks.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"

namespace {

namespace fs = std::filesystem;

// The URDFs the seeds name, copied into the scratch folder once.
const fs::path& handDir() {
  static const fs::path dir = [] {
    const fs::path d = prehensile::fuzz::scratchDir() / "hands";
    fs::create_directories(d);
    const fs::path root = prehensile::fuzz::dataDir();
    for (const fs::path& folder :
         {root / "hands" / "planar_two_finger", root / "hands" / "schunk_sah",
          root / "hands" / "barrett_bh", root / "tests" / "data" / "hands"}) {
      for (const auto& entry : fs::directory_iterator(folder)) {
        if (entry.path().extension() == ".urdf") {
          fs::copy_file(entry.path(), d / entry.path().filename(),
                        fs::copy_options::overwrite_existing);
        }
      }
    }
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path sidecar = handDir() / "fuzz.hand.json";
  prehensile::fuzz::writeFile(sidecar, std::string_view(reinterpret_cast<const char*>(data), size));
  // Errors in the URDF name the URDF; it lies in the same folder.
  prehensile::fuzz::expectCleanRejection({sidecar.string(), handDir().string()}, [&] {
    prehensile::fuzz::checkHand(prehensile::loadHand(sidecar));
  });
  return 0;
}
