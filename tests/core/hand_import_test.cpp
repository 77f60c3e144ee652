// `hand import`: a sidecar guessed from a URDF alone. On the shipped SAH, the guess finds the
// hand-made sidecar's fingertip contacts and pads; on the package:// mesh test hand in
// metres, the guessed sidecar and problem solve unedited, and the grasps pass both
// independent checkers.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/kinematics/hand_import.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "support/independent_checks.hpp"
#include "support/untimed_problem.hpp"

namespace prehensile {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = PREHENSILE_DATA_DIR;

fs::path freshDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("prehensile_import_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

fs::path write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

TEST(HandImport, FindsTheSahFingertipsAsItsSidecarStatesThem) {
  const fs::path dir = freshDir("sah");
  const ImportedHand imported = importHand(kRoot / "hands/schunk_sah/schunk_sah.urdf", dir);
  const HandModel guessed = loadHand(write(dir / "sah.hand.json", imported.sidecar_json));
  const HandModel made = loadHand(kRoot / "hands/schunk_sah/schunk_sah.hand.json");
  EXPECT_EQ(guessed.length_unit, "mm");
  ASSERT_EQ(guessed.fingerCount(), made.fingerCount());
  EXPECT_EQ(guessed.dofCount(), made.dofCount());
  for (const Finger& f : made.fingers) {
    const int g = guessed.findFinger(made.links[static_cast<std::size_t>(f.tip_link)].name);
    ASSERT_GE(g, 0) << f.name;
    const FingertipContact& c = guessed.fingers[static_cast<std::size_t>(g)].contact;
    EXPECT_TRUE(c.p_T.isApprox(f.contact.p_T, 1e-6)) << f.name << ": " << c.p_T.transpose();
    EXPECT_TRUE(c.n_T.isApprox(f.contact.n_T, 1e-6)) << f.name << ": " << c.n_T.transpose();
    ASSERT_TRUE(c.pad.enabled);
    EXPECT_NEAR(c.pad.radius, f.contact.pad.radius, 1e-3 * f.contact.pad.radius) << f.name;
    EXPECT_TRUE(c.pad.center_T.isApprox(f.contact.pad.center_T, 1e-4)) << f.name;
  }
  // The Barrett-like hand: three fingers, the spread joints' mimic left to the URDF.
  const ImportedHand barrett = importHand(kRoot / "hands/barrett_bh/barrett_bh.urdf", dir);
  const HandModel b = loadHand(write(dir / "barrett.hand.json", barrett.sidecar_json));
  EXPECT_EQ(b.fingerCount(), 3);
  EXPECT_EQ(b.length_unit, "mm");
}

TEST(HandImport, PackageMeshHandInMetresSolvesUnedited) {
  const fs::path dir = freshDir("package");
  HandImportOptions options;
  options.name = "imported";
  const ImportedHand imported =
      importHand(kRoot / "tests/data/hands/sah_package_uris/sah_package_uris.urdf", dir, options);
  EXPECT_FALSE(imported.notes.empty());
  // The URDF is referenced from the sidecar's folder: its package:// meshes are found by the
  // sibling-folder rule, wherever the sidecar is.
  write(dir / "imported.hand.json", imported.sidecar_json);
  const fs::path problem_file = write(dir / "imported_sphere.json", imported.problem_json);
  GraspProblem problem =
      test_support::untimed(readProblemFile(problem_file, plugin::defaultHandRegistry()));
  EXPECT_EQ(problem.hand->length_unit, "m");
  problem.solver.starts = 4;
  SynthesisOptions o;
  o.diagnose_infeasible = false;
  const SynthesisResult r = synthesizeGrasps(problem, o);
  int feasible = 0;
  for (const GraspSolution& s : r.solutions) feasible += s.feasible ? 1 : 0;
  EXPECT_GE(feasible, 1);
  const fs::path out = dir / "solution.json";
  writeFileAtomically(out, serializeSolution(problem, r, kRoot));
  test_support::expectIndependentChecksPass(out, kRoot);
}

TEST(HandImport, AUrdfWithoutFingersIsRefused) {
  const fs::path dir = freshDir("none");
  const fs::path urdf = write(dir / "rigid.urdf", R"(<robot name="rigid">
  <link name="base"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
  <joint name="fixed" type="fixed"><parent link="base"/><child link="tool"/></joint>
  <link name="tool"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
</robot>)");
  try {
    importHand(urdf, dir);
    FAIL() << "a URDF with no revolute joint has no finger";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("no finger found"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace prehensile
