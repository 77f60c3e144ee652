// Hand plugins: the shipped plugins load and solve their problems, data-only hands are listed,
// broken plugins (built in this test tree) are rejected with a clear message and no crash,
// and the template, built here as an out-of-tree plugin, loads and solves.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "prehensile/core/plugin/hand_registry.hpp"
#include "prehensile/core/plugin/plugin_metadata.hpp"
#include "support/solution_checker.hpp"
#include "support/untimed_problem.hpp"

namespace prehensile::plugin {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = PREHENSILE_DATA_DIR;
const fs::path kBuildPlugins = PLUGIN_BUILD_DIR;
const fs::path kBroken = PLUGIN_BROKEN_DIR;
const fs::path kOutOfTree = PLUGIN_OOT_DIR;
const fs::path kTestData = PLUGIN_TEST_DATA_DIR;

fs::path pluginFile(const fs::path& dir, const std::string& target) {
  return dir / ("lib" + target + ".so");
}

PluginError rejection(const std::string& target) {
  const PluginLoadResult r = loadHandPlugin(pluginFile(kBroken, target), {kRoot});
  EXPECT_FALSE(r) << target << " was accepted";
  return r.error;
}

void expectContains(const std::string& text, const std::string& part) {
  EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
}

// Solves with a few starts and re-checks the kept grasps with the independent checker.
void expectSolves(GraspProblem problem, int starts, const std::string& name) {
  problem.solver.starts = starts;
  problem.solver.seed = 7;
  problem = test_support::untimed(problem);
  SynthesisOptions options;
  options.diagnose_infeasible = false;
  const SynthesisResult result = synthesizeGrasps(problem, options);
  ASSERT_GT(result.stats.feasible, 0) << name << ": no feasible grasp in " << starts << " starts";
  const fs::path out = fs::path(testing::TempDir()) / (name + "-solution.json");
  writeFileAtomically(out, serializeSolution(problem, result, kRoot));
  const auto failures = checker::checkSolutionFile(out, kRoot);
  EXPECT_TRUE(failures.empty()) << checker::formatFailures(failures);
}

HandRegistry shippedRegistry() { return HandRegistry::scan({{kBuildPlugins}, {kRoot}}); }

TEST(HandRegistry, ListsTheThreeCompiledPluginsAndTheDataOnlyHands) {
  const HandRegistry r = shippedRegistry();
  for (const PluginError& e : r.errors()) ADD_FAILURE() << e.message;
  struct Expected {
    const char* id;
    HandSource source;
    int fingers, dofs;
  };
  for (const Expected& want : {Expected{"planar_two_finger", HandSource::kPlugin, 2, 4},
                               Expected{"schunk_sah", HandSource::kPlugin, 3, 10},
                               Expected{"barrett_bh", HandSource::kPlugin, 3, 7},
                               Expected{"barrett_bh_inner", HandSource::kData, 3, 7},
                               Expected{"allegro_class", HandSource::kData, 4, 16}}) {
    const HandEntry* e = r.find(want.id);
    ASSERT_NE(e, nullptr) << want.id;
    EXPECT_EQ(e->source, want.source) << want.id;
    EXPECT_EQ(e->hand->fingerCount(), want.fingers) << want.id;
    EXPECT_EQ(e->hand->dofCount(), want.dofs) << want.id;
  }
  // A plugin's sidecar is that plugin's hand, not listed a second time as data.
  int sah = 0;
  for (const HandEntry& e : r.hands()) sah += e.hand->name == "schunk_sah";
  EXPECT_EQ(sah, 1);
  // The SAH's own guess is opt-in (PREHENSILE_SAH_STAGED_GUESS=1): it did not beat the generic one.
  EXPECT_FALSE(r.find("schunk_sah")->initial_guess);
  EXPECT_FALSE(r.find("schunk_sah")->postures.empty());
}

TEST(ShippedHands, PlanarTwoFingerSolvesExample1) {
  GraspProblem p =
      readProblemFile(kRoot / "resources/problems/example1.json", shippedRegistry(), {{kRoot}});
  EXPECT_EQ(p.hand->sidecar_path, shippedRegistry().find("planar_two_finger")->hand->sidecar_path);
  expectSolves(p, 4, "planar");
}

TEST(ShippedHands, SchunkSahByIdSolvesExample2) {
  // The paper's problem, naming the hand by its plugin id instead of the sidecar path.
  std::string text = R"({"format": "prehensile-problem/1", "hand": "schunk_sah",
    "object": {"type": "ellipsoid", "semi_axes": [60, 40, 20]},
    "contact_defaults": {"model": "PCWF", "friction": 0.25, "stiffness": [5, 5, 5],
                         "align_normal": true},
    "contacts": [{"finger": "thumb"}, {"finger": "index"}, {"finger": "middle"}],
    "joint_stiffness": {"thumb_j0": 400, "thumb_j1": 300, "thumb_j2": 200, "thumb_j3": 100,
      "index_j1": 300, "index_j2": 200, "index_j3": 100,
      "middle_j1": 300, "middle_j2": 200, "middle_j3": 100},
    "torque_limits": {"min": 10, "max": 1000}})";
  const GraspProblem p =
      parseProblem(text, kRoot / "resources/problems/sah_by_id.json", shippedRegistry(), {{kRoot}});
  EXPECT_EQ(p.hand->name, "schunk_sah");
  expectSolves(p, 4, "sah");
}

TEST(ShippedHands, BarrettSolvesItsSphere) {
  const GraspProblem p = readProblemFile(kRoot / "resources/problems/barrett_sphere.json",
                                         shippedRegistry(), {{kRoot}});
  EXPECT_EQ(p.hand->name, "barrett_bh");
  expectSolves(p, 6, "barrett");
}

TEST(ShippedHands, SahInitialGuessIsInsideTheLimitsAndReproducible) {
  setenv("PREHENSILE_SAH_STAGED_GUESS", "1", 1);
  const HandRegistry registry = shippedRegistry();
  unsetenv("PREHENSILE_SAH_STAGED_GUESS");
  GraspProblem p = readProblemFile(kRoot / "resources/problems/example2.json", registry, {{kRoot}});
  const HandEntry* sah = registry.find("schunk_sah");
  ASSERT_TRUE(sah && sah->initial_guess);
  std::mt19937_64 a(3), b(3);
  InitialGuess ga, gb;
  ASSERT_TRUE(sah->initial_guess(p, a, ga));
  ASSERT_TRUE(sah->initial_guess(p, b, gb));
  EXPECT_EQ(ga.q_touching, gb.q_touching);
  ASSERT_EQ(ga.q_touching.size(), p.hand->dofCount());
  for (int k = 0; k < p.hand->dofCount(); ++k) {
    EXPECT_GE(ga.q_touching(k), p.hand->dof_lower(k));
    EXPECT_LE(ga.q_touching(k), p.hand->dof_upper(k));
  }
  EXPECT_GT(ga.q_touching(0), 1.3) << "thumb rotation should be near 90 deg";
  EXPECT_EQ(ga.gamma.size(), p.contacts.size());
  // And it solves, when asked for.
  p.initial_guess = sah->initial_guess;
  expectSolves(p, 4, "sah-guess");
}

TEST(PluginLoader, RejectsAFileThatIsNotASharedLibrary) {
  const PluginError e = rejection("not_a_plugin");
  EXPECT_EQ(e.kind, PluginErrorKind::kNotAPlugin);
  expectContains(e.message, "libnot_a_plugin.so: not a loadable shared library");
}

TEST(PluginLoader, RejectsALibraryWithoutTheEntryPoint) {
  const PluginError e = rejection("test_plugin_no_entry");
  EXPECT_EQ(e.kind, PluginErrorKind::kMissingEntryPoint);
  expectContains(e.message, "no prehensile_hand_plugin_entry symbol");
}

TEST(PluginLoader, RejectsAnotherApiVersionWithoutCallingIt) {
  const PluginError e = rejection("test_plugin_wrong_api");
  EXPECT_EQ(e.kind, PluginErrorKind::kApiVersionMismatch);
  expectContains(e.message, "built for hand plugin API version 999, this program loads version 1");
}

TEST(PluginLoader, RejectsAnotherAbi) {
  const PluginError e = rejection("test_plugin_abi_mismatch");
  EXPECT_EQ(e.kind, PluginErrorKind::kAbiMismatch);
  expectContains(e.message, "sizeof(HandModel)");
}

TEST(PluginLoader, ReportsAFactoryThatThrows) {
  const PluginError e = rejection("test_plugin_throws");
  EXPECT_EQ(e.kind, PluginErrorKind::kFactoryThrew);
  expectContains(e.message, "plugin 'throws' failed to build its hand: calibration file");
}

TEST(PluginLoader, ReportsASidecarNamingALinkTheUrdfLacks) {
  const PluginError e = rejection("test_plugin_ghost_link");
  EXPECT_EQ(e.kind, PluginErrorKind::kFactoryThrew);
  expectContains(e.message, "fingers[0].tip_link: link 'f1_l9' is not in ghost_link.urdf");
}

TEST(PluginLoader, RejectsAnInvalidHandModel) {
  const PluginError e = rejection("test_plugin_invalid_hand");
  EXPECT_EQ(e.kind, PluginErrorKind::kInvalidHand);
  expectContains(e.message, "built an invalid hand: the hand has no links");
}

TEST(PluginLoader, RejectsADataOnlyHandNamingAMissingLink) {
  const HandRegistry r = HandRegistry::scan({{}, {kTestData}});
  ASSERT_EQ(r.errors().size(), 1u);
  EXPECT_EQ(r.errors()[0].kind, PluginErrorKind::kBadSidecar);
  expectContains(r.errors()[0].message, "link 'f1_l9' is not in ghost_link.urdf");
  EXPECT_TRUE(r.hands().empty());
}

TEST(HandRegistry, KeepsWorkingBesideBrokenPlugins) {
  const HandRegistry r = HandRegistry::scan({{kBroken, kBuildPlugins}, {kTestData, kRoot}});
  EXPECT_EQ(r.errors().size(), 8u);  // 7 broken files in kBroken, the ghost sidecar
  for (const PluginError& e : r.errors()) EXPECT_FALSE(e.message.empty());
  EXPECT_NE(r.find("schunk_sah"), nullptr);
  EXPECT_NE(r.find("barrett_bh_inner"), nullptr);
  EXPECT_EQ(r.find("throws"), nullptr);
}

TEST(HandRegistry, DefaultFoldersAreFoundFromTheCoreLibrary) {
  // No folder compiled in: the build's plugins are lib/prehensile/plugins beside the core
  // library, as installed (scripts/check-install.sh checks the installed layout).
  const std::vector<fs::path> plugins = defaultPluginDirs({"/first"});
  ASSERT_GE(plugins.size(), 2u);
  EXPECT_EQ(plugins.front(), fs::path("/first"));
  EXPECT_EQ(fs::weakly_canonical(plugins.back()), fs::weakly_canonical(kBuildPlugins));
  // A build has no share/prehensile beside it, so its data is the checkout's.
  EXPECT_EQ(fs::weakly_canonical(defaultDataDirs().back()), fs::weakly_canonical(kRoot));
}

TEST(HandRegistry, FirstHandOfAnIdWins) {
  // The build folder twice under two spellings: scanned once, no duplicate errors.
  const HandRegistry r = HandRegistry::scan({{kBuildPlugins, kBuildPlugins / "."}, {kRoot}});
  EXPECT_TRUE(r.errors().empty());
  EXPECT_EQ(r.hands().size(), 5u);  // the three plugins, barrett_bh_inner and allegro_class
}

TEST(OutOfTreePlugin, TemplateLoadsAndSolves) {
  const PluginLoadResult loaded = loadHandPlugin(pluginFile(kOutOfTree, "my_hand_plugin"), {kRoot});
  ASSERT_TRUE(loaded) << loaded.error.message;
  EXPECT_EQ(loaded.entry->id, "my_hand");
  EXPECT_TRUE(loaded.entry->initial_guess);
  // Through a problem file naming it by id, as a user would after --plugin-path.
  const HandRegistry hands = HandRegistry::scan({defaultPluginDirs({kOutOfTree}), {kRoot}});
  const GraspProblem p =
      readProblemFile(kTestData / "problems/my_hand_ellipse.json", hands, {{kRoot}});
  EXPECT_EQ(p.hand->name, "my_hand");
  EXPECT_TRUE(p.initial_guess);
  expectSolves(p, 8, "template");
}

TEST(ProblemFile, UnknownHandIdListsTheKnownOnes) {
  try {
    parseProblem(R"({"format": "prehensile-problem/1", "hand": "no_such_hand",
                     "object": {"type": "sphere", "radius": 1}})",
                 kTestData / "problems/x.json", shippedRegistry(), {{kRoot}});
    FAIL() << "accepted an unknown hand id";
  } catch (const std::exception& e) {
    expectContains(e.what(), "/hand");
    expectContains(e.what(), "schunk_sah");
    expectContains(e.what(), "no_such_hand");
  }
}

TEST(ProblemFile, ResolvesHandsAgainstTheRegistryItIsGivenAndNoOther) {
  // The template plugin's sidecar, by path; and the plugin on the environment's plugin path, so
  // that a reader consulting the default registry (scanned on first use; ctest runs each test
  // in its own process) would find it.
  const fs::path sidecar = kRoot / "plugins/template/hand/my_hand.hand.json";
  const std::string text = R"({"format": "prehensile-problem/1", "hand": ")" + sidecar.string() +
                           R"(", "object": {"type": "ellipse", "semi_axes": [0.7, 0.6]},
    "contacts": [{"finger": "f1"}, {"finger": "f2"}]})";
  const fs::path origin = kTestData / "problems/by_sidecar.json";
  setenv("PREHENSILE_PLUGIN_PATH", kOutOfTree.c_str(), 1);
  const HandRegistry none;
  const GraspProblem bare = parseProblem(text, origin, none, {{kRoot}});
  unsetenv("PREHENSILE_PLUGIN_PATH");
  EXPECT_EQ(bare.hand->name, "my_hand");
  EXPECT_FALSE(bare.initial_guess) << "a plugin's hook came from a registry not passed";
  // Written back against no registry: the sidecar path, not the plugin's id.
  EXPECT_NE(serializeProblem(bare, none).find("my_hand.hand.json"), std::string::npos);

  // Given the plugin's registry, the sidecar brings the plugin's hand and hooks, and its id
  // resolves; written back, the hand is named by that id.
  const HandRegistry with_plugin = HandRegistry::scan({{kOutOfTree}, {}});
  const HandEntry* entry = with_plugin.find("my_hand");
  ASSERT_NE(entry, nullptr);
  const GraspProblem hooked = parseProblem(text, origin, with_plugin, {{kRoot}});
  EXPECT_EQ(hooked.hand, entry->hand);
  EXPECT_TRUE(hooked.initial_guess);
  const std::string by_id = serializeProblem(hooked, with_plugin);
  EXPECT_NE(by_id.find(R"("hand": "my_hand")"), std::string::npos) << by_id;
  EXPECT_TRUE(parseProblem(by_id, origin, with_plugin, {{kRoot}}).initial_guess);

  // The id against a registry without the plugin: refused, listing that registry's hands.
  try {
    parseProblem(by_id, origin, shippedRegistry(), {{kRoot}});
    ADD_FAILURE() << "resolved an id the registry does not list";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    expectContains(what, "/hand");
    const std::size_t open = what.find("a hand id (");
    ASSERT_NE(open, std::string::npos) << what;
    const std::string listed = what.substr(open, what.find(')', open) - open);
    expectContains(listed, "schunk_sah");
    EXPECT_EQ(listed.find("my_hand"), std::string::npos) << what;
  }
}

TEST(HandRegistry, TheDefaultRegistryIsScannedOnceAndStays) {
  const HandRegistry& first = defaultHandRegistry();
  EXPECT_NE(first.find("schunk_sah"), nullptr);
  const HandEntry* sah = first.find("schunk_sah");
  // Another scan elsewhere (a program's own, with --plugin-path) leaves it as it was.
  const HandRegistry own = HandRegistry::scan({defaultPluginDirs({kOutOfTree}), {kRoot}});
  EXPECT_NE(own.find("my_hand"), nullptr);
  EXPECT_EQ(&defaultHandRegistry(), &first);
  EXPECT_EQ(defaultHandRegistry().find("schunk_sah"), sah);
  EXPECT_EQ(defaultHandRegistry().find("my_hand"), nullptr);
}

std::string runCli(const std::string& arguments, int& status) {
  const std::string command = std::string(PREHENSILE_CLI) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) {
    status = -1;
    return {};
  }
  std::string out;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  status = pclose(pipe);
  return out;
}

TEST(PluginMetadata, TheBuildWritesItBesideEveryPluginAndItMatchesTheEntry) {
  const HandRegistry r = shippedRegistry();
  for (const char* id : {"planar_two_finger", "schunk_sah", "barrett_bh"}) {
    const HandEntry* e = r.find(id);
    ASSERT_NE(e, nullptr) << id;
    const PluginMetadata m = readPluginMetadata(pluginMetadataFile(e->file));
    EXPECT_EQ(m.id, e->id);
    EXPECT_EQ(m.display_name, e->display_name);
    EXPECT_EQ(m.version, e->version);
    EXPECT_EQ(m.description, e->description);
    EXPECT_EQ(m.api_version, kHandPluginApiVersion);
    EXPECT_EQ(fs::weakly_canonical(m.library), fs::weakly_canonical(e->file));
  }
  std::vector<std::string> errors;
  const std::vector<PluginMetadata> all = scanPluginMetadata({kBuildPlugins}, errors);
  EXPECT_TRUE(errors.empty()) << errors.front();
  EXPECT_EQ(all.size(), 3u);
}

TEST(PluginMetadata, ReadingTheEntryDoesNotRunTheFactory) {
  // The factory of this plugin throws; its entry is still read.
  const PluginMetadata m = readPluginEntry(pluginFile(kBroken, "test_plugin_throws"));
  EXPECT_EQ(m.id, "throws");
  EXPECT_EQ(m.display_name, "Throws");
}

TEST(PluginMetadata, ABrokenEntryOrFileIsNamed) {
  try {
    readPluginEntry(pluginFile(kBroken, "test_plugin_wrong_api"));
    ADD_FAILURE() << "read the entry of another API version";
  } catch (const std::runtime_error& e) {
    expectContains(e.what(), "libtest_plugin_wrong_api.so");
    expectContains(e.what(), "API version");
  }
  EXPECT_THROW(readPluginEntry(pluginFile(kBroken, "not_a_plugin")), std::runtime_error);
  const fs::path dir = fs::path(testing::TempDir()) / "plugin-metadata";
  fs::create_directories(dir);
  writeFileAtomically(dir / "libx.plugin.json",
                      R"({"format": "prehensile-plugin/1", "id": "x", "api_version": "one",
                          "library": "libx.so"})");
  try {
    readPluginMetadata(dir / "libx.plugin.json");
    ADD_FAILURE() << "accepted a text api_version";
  } catch (const std::runtime_error& e) {
    expectContains(e.what(), "libx.plugin.json");
    expectContains(e.what(), "/api_version");
  }
  writeFileAtomically(dir / "liby.plugin.json",
                      R"({"format": "prehensile-plugin/1", "id": "y", "api_version": 1,
                          "library": "../elsewhere/liby.so"})");
  EXPECT_THROW(readPluginMetadata(dir / "liby.plugin.json"), std::runtime_error);
  std::vector<std::string> errors;
  EXPECT_TRUE(scanPluginMetadata({dir}, errors).empty());
  EXPECT_EQ(errors.size(), 2u);
}

TEST(Cli, HandsNoLoadListsPluginsFromTheirMetadataWithoutLoadingThem) {
  int status = 0;
  const std::string out = runCli("hands --no-load --plugin-path " + kBroken.string(), status);
  EXPECT_EQ(status, 0) << out;
  for (const char* row : {"schunk_sah           plugin  1.0.0    1", "throws               plugin"})
    expectContains(out, row);
  // Loading would run the throwing factory and say so; listing from metadata does not.
  EXPECT_EQ(out.find("factory-threw"), std::string::npos) << out;
  EXPECT_EQ(out.find("wrong_api"), std::string::npos) << out;
}

TEST(Cli, HandsListsPluginsAndDataHands) {
  const std::string command =
      std::string(PREHENSILE_CLI) + " hands --plugin-path " + kOutOfTree.string() + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr);
  std::string out;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  EXPECT_EQ(pclose(pipe), 0) << out;
  for (const char* row :
       {"planar_two_finger    plugin  2        4", "schunk_sah           plugin  3        10",
        "barrett_bh           plugin  3        7", "barrett_bh_inner     data    3        7",
        "my_hand              plugin  2        4"})
    expectContains(out, row);
}

}  // namespace
}  // namespace prehensile::plugin
