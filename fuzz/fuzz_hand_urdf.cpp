// URDFs: what urdfdom hands back for arbitrary XML must be validated by our reader. The text
// is parsed (internal::parseUrdf); when that succeeds, a sidecar is made up for it (one finger
// per leaf link) and the whole hand is loaded, so that the tree checks of loadHand (chains,
// mimic joints, dofs, planarity) see arbitrary trees as well.

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "fuzz_support.hpp"
#include "hand_checks.hpp"
#include "kinematics/urdf_loader.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"

namespace {

namespace fs = std::filesystem;
using prehensile::internal::UrdfTree;

std::string sidecarFor(const UrdfTree& tree, bool planar) {
  std::vector<bool> has_child(tree.links.size(), false);
  for (const auto& joint : tree.joints) {
    if (joint.parent_link >= 0) has_child[static_cast<std::size_t>(joint.parent_link)] = true;
  }
  nlohmann::json fingers = nlohmann::json::array();
  for (std::size_t l = 1; l < tree.links.size() && fingers.size() < 16; ++l) {
    if (has_child[l]) continue;
    fingers.push_back({{"name", "f" + std::to_string(l)},
                       {"tip_link", tree.links[l].name},
                       {"contact", {{"point", {0, 0, 0}}, {"normal", {1, 0, 0}}}}});
  }
  // A root without children still gets a finger, which loadHand must refuse.
  if (fingers.empty()) {
    fingers.push_back({{"name", "f"},
                       {"tip_link", tree.links.empty() ? "" : tree.links[0].name},
                       {"contact", {{"point", {0, 0, 0}}, {"normal", {1, 0, 0}}}}});
  }
  const nlohmann::json sidecar = {{"format", "prehensile-hand/1"},
                                  {"name", "fuzz"},
                                  {"urdf", "fuzz.urdf"},
                                  {"length_unit", "m"},
                                  {"planar", planar},
                                  {"fingers", fingers},
                                  {"joint_stiffness", 1},
                                  {"torque_limits", {{"min", 0}, {"max", 1}}}};
  // Names from the XML may be any bytes; the loader must refuse what is not UTF-8.
  return sidecar.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path dir = prehensile::fuzz::scratchDir();
  const fs::path urdf = dir / "fuzz.urdf";
  const fs::path sidecar = dir / "fuzz.hand.json";
  const std::string xml(reinterpret_cast<const char*>(data), size);
  bool parsed = false;
  UrdfTree tree;
  prehensile::fuzz::expectCleanRejection({urdf.string()}, [&] {
    tree = prehensile::internal::parseUrdf(xml, dir, urdf.string());
    parsed = true;
  });
  if (!parsed) return 0;
  prehensile::fuzz::require(!tree.links.empty(), "a parsed URDF has a root link");
  prehensile::fuzz::writeFile(urdf, xml);
  prehensile::fuzz::writeFile(sidecar, sidecarFor(tree, size % 2 == 1));
  prehensile::fuzz::expectCleanRejection({sidecar.string(), urdf.string()}, [&] {
    prehensile::fuzz::checkHand(prehensile::loadHand(sidecar));
  });
  return 0;
}
