// The property runner's own parts: the generator is reproducible and makes problems the
// reader accepts, and the diagnosis and determinism checks catch what they are meant to.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "prehensile/core/io/problem_file.hpp"
#include "property/problem_generator.hpp"
#include "property/property_checks.hpp"

namespace prehensile::property {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;
const fs::path kRoot = PREHENSILE_DATA_DIR;

GeneratorOptions options() {
  GeneratorOptions o;
  o.repo_root = kRoot;
  return o;
}

TEST(ProblemGenerator, SameSeedAndIndexSameProblem) {
  for (std::uint64_t i = 0; i < 50; ++i) {
    const GeneratedProblem a = generateProblem(7, i, options());
    const GeneratedProblem b = generateProblem(7, i, options());
    EXPECT_EQ(a.json, b.json);
    ASSERT_EQ(a.files.size(), b.files.size());
    for (std::size_t k = 0; k < a.files.size(); ++k) EXPECT_EQ(a.files[k].text, b.files[k].text);
  }
  EXPECT_NE(generateProblem(7, 0, options()).json, generateProblem(8, 0, options()).json);
}

// Every problem of the first few hundred is valid: the reader (and validate()) accepts it.
// Between them they use every hand, object type, contact model and both fingertip kinds.
TEST(ProblemGenerator, ProblemsAreAcceptedAndCoverTheFormat) {
  const fs::path dir =
      fs::temp_directory_path() / ("prehensile_generator_" + std::to_string(::getpid()));
  std::set<std::string> hands, objects, models, fingertips, units;
  int site_problems = 0, synergy_problems = 0;
  for (std::uint64_t i = 0; i < 300; ++i) {
    const GeneratedProblem g = generateProblem(1, i, options());
    const fs::path file = writeProblem(g, dir / g.name);
    GraspProblem p;
    ASSERT_NO_THROW(
        p = readProblemFile(file, plugin::defaultHandRegistry(), ProblemSearchPaths{{kRoot}}))
        << g.json;
    hands.insert(p.hand->name);
    objects.insert(p.object->type());
    units.insert(p.hand->length_unit);
    bool site = false;
    for (const ContactSpec& c : p.contacts) {
      models.insert(std::string(toString(c.model)));
      fingertips.insert(c.use_pad ? "pad" : "point");
      site = site || c.site >= 0;
    }
    site_problems += site;
    synergy_problems += !p.synergies.empty();
  }
  // Bent tubes whose regions crossed the tube's flat end or sat on a tight saddle inside the
  // bend, refused by the reader until the generator kept them clear (docs/fuzzing.md, F10).
  for (const std::uint64_t i : {1351u, 1465u, 1580u}) {
    const GeneratedProblem g = generateProblem(100, i, options());
    EXPECT_NO_THROW(readProblemFile(writeProblem(g, dir / g.name), plugin::defaultHandRegistry(),
                                    ProblemSearchPaths{{kRoot}}))
        << g.name;
  }
  fs::remove_all(dir);
  for (const char* h : {"planar_two_finger", "mini", "schunk_sah", "barrett_bh", "barrett_bh_inner",
                        "allegro_class"})
    EXPECT_TRUE(hands.count(h)) << h;
  for (const char* o : {"ellipse", "ellipsoid", "sphere", "cylinder", "superquadric", "mesh"})
    EXPECT_TRUE(objects.count(o)) << o;
  EXPECT_EQ(models, (std::set<std::string>{"PC", "PCWF", "SF"}));
  EXPECT_EQ(fingertips, (std::set<std::string>{"pad", "point"}));
  EXPECT_TRUE(units.count("m"));
  EXPECT_TRUE(units.count("mm"));
  // Contacts at sites (phalanges, palm) and synergy references, from their own stream.
  EXPECT_GE(site_problems, 5);
  EXPECT_GE(synergy_problems, 5);
}

// The 16-dof hand is drawn from a stream of its own: adding it left the other problems of a
// seed as they were, so that the indices in docs/fuzzing.md still name the same problems.
TEST(ProblemGenerator, HandsDrawnByShareLeaveTheOthersAsTheyWere) {
  EXPECT_EQ(
      generateProblem(100, 3904, options())
          .summary.rfind(
              "barrett mm | superquadric 26.99 41.7 32.83 e 1.33 0.854 | f1,f2,f3 SF mu 0.898 "
              "point",
              0),
      0u);
  EXPECT_EQ(
      generateProblem(100, 3582, options())
          .summary.rfind("barrett mm | mesh box 21 x 26.4 x 21.6 | f3 PCWF mu 0.179 point", 0),
      0u);
  // And none of the other problems named anywhere became one of the 16-dof hand.
  for (const auto& [seed, index] : std::vector<std::pair<std::uint64_t, std::uint64_t>>{
           {1, 42},     {1, 152},    {2, 0},      {3, 19},     {3, 35},     {3, 41},
           {4, 4},      {4, 61},     {4, 77},     {4, 87},     {4, 91},     {4, 109},
           {100, 128},  {100, 416},  {100, 824},  {100, 1351}, {100, 1465}, {100, 1580},
           {100, 3286}, {100, 4905}, {100, 6300}, {100, 8921}})
    EXPECT_NE(generateProblem(seed, index, options()).summary.rfind("allegro", 0), 0u)
        << seed << " " << index;
  int allegro = 0;
  for (std::uint64_t i = 0; i < 1000; ++i)
    allegro += generateProblem(3, i, options()).summary.rfind("allegro m | ", 0) == 0;
  EXPECT_GT(allegro, 50);
  EXPECT_LT(allegro, 110);
}

Json infeasibleDocument() {
  return Json::parse(R"json({
    "problem": {"align_normals": [true, false], "torque_min": [1, 1], "torque_max": [10, 10]},
    "solutions": [{"feasible": false, "best_infeasible": true, "max_violation": 0.2,
                   "violations": [{"group": "torque min (16)", "value": 0.2, "detail": ""}]
}],
    "diagnosis": {
  "blocking": ["torque min (16)", "friction cone (10)"],
                  "summary": "feasible once relaxed: torque min (16), friction cone (10); the largest minimum torque met is 0.75 of torque_min (its weakest joint then carries 0.8 against a minimum of 1)",
                  "torque_min_fraction": 0.75, "smallest_torque": 0.8
}
})json");
}

TEST(PropertyChecks, ConsistentDiagnosisPasses) {
  EXPECT_TRUE(checkDiagnosis(infeasibleDocument()).empty());
}

TEST(PropertyChecks, DiagnosisDisagreeingWithItsNumbersFails) {
  Json d = infeasibleDocument();
  d["diagnosis"]["smallest_torque"] = 0.5;  // below 0.75 of torque_min, and not the sentence's
  const auto f = checkDiagnosis(d);
  ASSERT_GE(f.size(), 2u);
  for (const auto& x : f) EXPECT_EQ(x.property, kDiagnosis);

  d = infeasibleDocument();
  d["diagnosis"]["blocking"] = {"friction cone (10)", "torque min (16)"};
  EXPECT_FALSE(checkDiagnosis(d).empty());

  d = infeasibleDocument();
  d["problem"]["align_normals"] = {false, false};
  d["diagnosis"]["blocking"] = {"normal alignment (2)"};
  d["diagnosis"]["summary"] = "feasible once relaxed: normal alignment (2)";
  d["diagnosis"]["torque_min_fraction"] = 0;
  d["diagnosis"]["smallest_torque"] = 0;
  const auto g = checkDiagnosis(d);
  ASSERT_EQ(g.size(), 1u);
  EXPECT_NE(g[0].detail.find("no contact aligns"), std::string::npos);

  d = infeasibleDocument();
  d["solutions"][0]["max_violation"] = 0.3;
  EXPECT_EQ(checkDiagnosis(d).size(), 1u);
}

TEST(PropertyChecks, FirstDifferenceIgnoresTimings) {
  const Json a = Json::parse(R"({"stats": {"wall_time_ms": 1, "threads": 1, "feasible": 2},
                                 "solutions": [{"solve_time_ms": 3, "energy": 1.5}]})");
  Json b = a;
  b["stats"]["wall_time_ms"] = 7;
  b["stats"]["threads"] = 2;
  b["solutions"][0]["solve_time_ms"] = 9;
  EXPECT_EQ(firstDifference(a, b), "");
  b["solutions"][0]["energy"] = 1.5000000001;
  EXPECT_EQ(firstDifference(a, b).rfind("/solutions/0/energy", 0), 0u);
}

}  // namespace
}  // namespace prehensile::property
