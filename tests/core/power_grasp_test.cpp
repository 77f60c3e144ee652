// Contacts on any link and on the palm: the sidecar's contact sites, problem files that use
// them and the errors they get, and the shipped power grasp (the SAH wrapping a cylinder with
// its palm and two proximal phalanges besides the fingertips), every grasp re-checked by the
// independent statics and geometry checkers.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "prehensile/core/plugin/hand_registry.hpp"
#include "support/independent_checks.hpp"
#include "support/untimed_problem.hpp"

namespace prehensile {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = PREHENSILE_DATA_DIR;
const fs::path kPower = kRoot / "resources/problems/sah_cylinder_power.json";

std::string powerText() {
  std::ifstream in(kPower);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

GraspProblem parsePower(const std::string& text) {
  return parseProblem(text, kPower, plugin::defaultHandRegistry(), ProblemSearchPaths{{kRoot}, {}});
}

std::string parseError(const std::string& text) {
  try {
    parsePower(text);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(ContactSites, TheSahSidecarNamesThePalmAndEveryPhalanx) {
  const GraspProblem p = parsePower(powerText());
  const HandModel& hand = *p.hand;
  ASSERT_EQ(hand.sites.size(), 7u);
  const int palm = hand.findSite("palm");
  ASSERT_GE(palm, 0);
  EXPECT_EQ(hand.sites[palm].link, 0);
  EXPECT_EQ(hand.sites[palm].finger, -1);
  EXPECT_EQ(hand.sites[palm].contact.slide.count, 2);
  const int proximal = hand.findSite("index_proximal");
  ASSERT_GE(proximal, 0);
  EXPECT_EQ(hand.sites[proximal].finger, hand.findFinger("index"));
  EXPECT_EQ(hand.links[hand.sites[proximal].link].name, "index_l2");
  // The problem: a palm site (rigid), two phalanx sites and three fingertips.
  ASSERT_EQ(p.contacts.size(), 6u);
  EXPECT_TRUE(isRigidContact(hand, p.contacts[0]));
  EXPECT_FALSE(isRigidContact(hand, p.contacts[1]));
  EXPECT_EQ(contactName(hand, p.contacts[1]), "index_proximal");
  EXPECT_EQ(p.contacts[4].site, -1);
  EXPECT_FALSE(p.contacts[1].use_pad);  // the defaults' "pad" is the fingertips' choice
  // Written back, the sites keep their names.
  const GraspProblem back = parsePower(serializeProblem(p, plugin::defaultHandRegistry()));
  ASSERT_EQ(back.contacts.size(), 6u);
  for (std::size_t c = 0; c < 6; ++c) {
    EXPECT_EQ(back.contacts[c].site, p.contacts[c].site);
    EXPECT_EQ(back.contacts[c].finger, p.contacts[c].finger);
  }
}

TEST(ContactSites, MistakesAreRefusedWithTheirField) {
  EXPECT_NE(parseError(replaced(powerText(), R"("site": "palm")", R"("site": "wrist")"))
                .find("/contacts/0/site"),
            std::string::npos);
  EXPECT_NE(
      parseError(replaced(powerText(), R"("site": "palm")", R"("site": "palm", "finger": "index")"))
          .find("not both"),
      std::string::npos);
  EXPECT_NE(parseError(replaced(powerText(), R"({"site": "index_proximal")", R"({"site": "palm")"))
                .find("already used"),
            std::string::npos);
  EXPECT_NE(
      parseError(replaced(powerText(), R"({"site": "palm", "region")",
                          R"({"site": "palm", "model": "SF", "stiffness": [5, 5, 5, 1], "region")"))
          .find("palm site"),
      std::string::npos);
}

TEST(ContactSites, SidecarMistakesNameTheSite) {
  const fs::path dir = fs::temp_directory_path() / "prehensile_contact_sites";
  fs::create_directories(dir);
  const fs::path sah = kRoot / "hands/schunk_sah";
  fs::copy_file(sah / "schunk_sah.urdf", dir / "schunk_sah.urdf",
                fs::copy_options::overwrite_existing);
  std::ifstream in(sah / "schunk_sah.hand.json");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  auto errorWith = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    t = replaced(t, R"("default_problem": "../../resources/problems/example2.json",)", "");
    t = replaced(t, from, to);
    std::ofstream(dir / "hand.hand.json") << t;
    try {
      loadHand(dir / "hand.hand.json");
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(
      errorWith(R"("link": "index_l2")", R"("link": "index_l9")").find("contact_sites[3].link"),
      std::string::npos);
  EXPECT_NE(errorWith(R"({"name": "thumb_proximal")", R"({"name": "thumb")").find("already names"),
            std::string::npos);
  EXPECT_NE(errorWith(R"({"direction": [0, 1, 0], "range": [-35, 35]})",
                      R"({"direction": [1, 0, 0], "range": [-35, 35]})")
                .find("perpendicular"),
            std::string::npos);
  fs::remove_all(dir);
}

TEST(PowerGrasp, TheSahWrapsTheCylinderWithPalmAndPhalanges) {
  GraspProblem p = test_support::untimed(parsePower(powerText()));
  const SynthesisResult r = synthesizeGrasps(p);
  // 3 of these 16 starts land (README, "Power grasps").
  EXPECT_GE(r.stats.feasible, 1);
  ASSERT_FALSE(r.solutions.empty());
  for (const GraspSolution& s : r.solutions) {
    ASSERT_EQ(s.contacts.size(), 6u);
    // Every contact pushes, the palm's and the phalanges' too.
    for (const SolvedContact& c : s.contacts) EXPECT_GT(-c.force.dot(c.normal), 0.0);
    // The palm holds without joint torque: it does not move between touching and grasping.
    EXPECT_LT((s.contacts[0].point_touching - s.contacts[0].point_grasping).norm(), 1e-9);
    EXPECT_EQ(s.contacts[0].site, p.hand->findSite("palm"));
  }
  const fs::path path = fs::temp_directory_path() / "prehensile_power_grasp.json";
  writeFileAtomically(path, serializeSolution(p, r, kRoot));
  // At touching every link counts whole, the palm and phalanges at their sites included.
  test_support::expectIndependentChecksPass(path, kRoot);
  const SolutionDocument back = readSolutionFile(path);
  ASSERT_EQ(back.result.solutions.size(), r.solutions.size());
  EXPECT_EQ(back.result.solutions.front().contacts[1].site, p.hand->findSite("index_proximal"));
  fs::remove(path);
}

}  // namespace
}  // namespace prehensile
