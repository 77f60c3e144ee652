// Hostile and broken inputs for every reader: what the fuzz targets in fuzz/ found, and the
// limits refused up front (docs/fuzzing.md). Each input must give a std::runtime_error that
// names the file and the field, never a crash or another exception type.

#include <gtest/gtest.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"
#include "prehensile/core/object/mesh.hpp"

namespace prehensile {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot(PREHENSILE_DATA_DIR);
const ProblemSearchPaths kSearch{{kRoot}};
const fs::path kOrigin = kRoot / "resources" / "problems" / "robustness.json";
const fs::path kFuzzData = kRoot / "tests" / "data" / "fuzz";

std::string readAll(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// The message of the std::runtime_error `f` throws, which must contain every one of `parts`;
// "accepted" if it throws nothing. Other exception types fail the test by escaping.
std::string errorOf(const std::function<void()>& f, const std::vector<std::string>& parts) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    for (const std::string& p : parts) {
      EXPECT_NE(msg.find(p), std::string::npos) << "'" << p << "' not in: " << msg;
    }
    return msg;
  }
  ADD_FAILURE() << "accepted";
  return "accepted";
}

std::string problemError(const std::string& text, std::vector<std::string> parts) {
  parts.insert(parts.begin(), kOrigin.string());
  return errorOf([&] { parseProblem(text, kOrigin, plugin::defaultHandRegistry(), kSearch); },
                 parts);
}

const std::string kHead = R"({"format": "prehensile-problem/1",
    "hand": "hands/planar_two_finger/planar_two_finger.hand.json",
    "object": {"type": "ellipse", "semi_axes": [0.8, 0.7]})";

// A scratch folder per test, removed afterwards.
class InputRobustness : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("prehensile-robustness-" + std::string(info->name()) + "-" +
                                        std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }
  fs::path dir_;
};

// ---------------------------------------------------------------------------------------------
// JSON in general (problem, solution and sidecar files share the reader).

TEST(JsonLimits, OverflowingNumberIsAnInvalidJsonError) {
  // nlohmann throws out_of_range (not parse_error) for 1e999; it used to escape as such.
  problemError(kHead + R"(, "phalanx_samples": 1e999})", {"invalid JSON", "1e999"});
}

TEST(JsonLimits, LongNonAsciiStringIsDescribedWithoutThrowingAgain) {
  // The description of a long string was cut inside a UTF-8 sequence, and dumping it threw
  // nlohmann's type_error 316 instead of the message.
  std::string s(56, 'a');
  for (int i = 0; i < 10; ++i) s += "\xc3\xa9";  // é
  problemError(R"({"format": ")" + s + R"("})",
               {": /format: ", "expected \"prehensile-problem/1\""});
}

TEST(JsonLimits, DeepNestingIsRefused) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  problemError(kHead + R"(, "description": )" + deep + "}",
               {"line 3, column ", "nested deeper than 64 levels"});
}

TEST(JsonLimits, HugeObjectIsRefused) {
  std::string members;
  for (int i = 0; i <= 10000; ++i) {
    members += i ? ",\"k" : "\"k";
    members += std::to_string(i);
    members += "\": 0";
  }
  problemError(kHead + R"(, "joint_stiffness": {)" + members + "}}", {"more than 10000 members"});
}

TEST_F(InputRobustness, NonRegularAndOversizedFilesAreRefused) {
  errorOf([&] { readProblemFile(dir_, plugin::defaultHandRegistry(), kSearch); },
          {dir_.string(), "not a regular file"});
  errorOf([] { readProblemFile("/dev/zero", plugin::defaultHandRegistry(), kSearch); },
          {"/dev/zero", "not a regular file"});
  // A sparse file: no disk space is used, but its size is over the limit.
  const fs::path big = write("big.json", "{");
  fs::resize_file(big, (std::uintmax_t{256} << 20) + 1);
  errorOf([&] { readProblemFile(big, plugin::defaultHandRegistry(), kSearch); },
          {big.string(), "256 MiB"});
  errorOf([&] { readSolutionFile(big); }, {big.string(), "256 MiB"});
  errorOf([&] { loadHand(big); }, {big.string(), "256 MiB"});
}

// ---------------------------------------------------------------------------------------------
// Problem files.

TEST(ProblemLimits, AbsurdStartsAndThreadsAreRefused) {
  problemError(kHead + R"(, "solver": {"starts": 1000001}})",
               {": /solver/starts: ", "[1, 1000000]", "1000001"});
  problemError(kHead + R"(, "solver": {"threads": 1025}})", {": /solver/threads: ", "[0, 1024]"});
  const GraspProblem p =
      parseProblem(kHead + R"(, "solver": {"starts": 1000000, "threads": 1024}})", kOrigin,
                   plugin::defaultHandRegistry(), kSearch);
  EXPECT_EQ(p.solver.starts, 1000000);
  EXPECT_EQ(p.solver.threads, 1024);
}

TEST(ProblemRobustness, MeshRegionFieldsAreChecked) {
  const std::string mesh = R"({"format": "prehensile-problem/1",
      "hand": "hands/schunk_sah/schunk_sah.hand.json",
      "object": {"type": "mesh", "file": "objects/box/box.obj", "unit": "mm", "regions": )";
  problemError(mesh + R"([{"name": 5, "center": [0, 0, 0], "radius": 1}]}})",
               {": /object/regions/0/name: ", "expected a string"});
  problemError(mesh + R"([{"center": [0, 0], "radius": 1}]}})",
               {": /object/regions/0/center: ", "3 numbers"});
  problemError(mesh + R"([]}})", {": /object/regions: ", "non-empty"});
  problemError(R"({"format": "prehensile-problem/1",
      "hand": "hands/schunk_sah/schunk_sah.hand.json",
      "object": {"type": "mesh", "file": "/dev/zero", "regions": [{"center": [0, 0, 0], "radius": 1}]}})",
               {": /object/file: ", "an existing mesh file"});
}

// ---------------------------------------------------------------------------------------------
// Solution files: parseSolution on an edited copy of a shipped solution.

const fs::path kSolutionOrigin = kRoot / "robustness-solution.json";
using Json = nlohmann::ordered_json;

Json shippedSolution() {
  return Json::parse(readAll(kRoot / "tests" / "render" / "data" / "example1_solution.json"));
}

// The shipped solution with the value at `pointer` replaced by `value` (or removed if null).
std::string editedSolution(const std::string& pointer, const Json& value) {
  Json doc = shippedSolution();
  const Json::json_pointer at(pointer);
  EXPECT_TRUE(doc.contains(at)) << pointer;
  if (value.is_null()) {
    doc[at.parent_pointer()].erase(at.back());
  } else {
    doc[at] = value;
  }
  return doc.dump();
}

std::string solutionError(const std::string& text, std::vector<std::string> parts) {
  parts.insert(parts.begin(), kSolutionOrigin.string());
  return errorOf([&] { parseSolution(text, kSolutionOrigin); }, parts);
}

TEST(SolutionParse, ShippedFileParsesFromText) {
  const SolutionDocument doc = parseSolution(shippedSolution().dump(), kSolutionOrigin);
  const SolutionDocument file =
      readSolutionFile(kRoot / "tests" / "render" / "data" / "example1_solution.json");
  EXPECT_EQ(doc.problem.hand->name, file.problem.hand->name);
  EXPECT_EQ(doc.result.solutions.size(), file.result.solutions.size());
  ASSERT_FALSE(doc.result.solutions.empty());
  EXPECT_EQ(doc.result.solutions[0].q_grasping, file.result.solutions[0].q_grasping);
}

TEST(SolutionRobustness, EmptyContactModelArray) {
  // Used to index model.at(size - 1) of an empty array: nlohmann's out_of_range escaped.
  solutionError(editedSolution("/problem/contact_model", Json::array()),
                {": /problem/contact_model: ", "one per contact"});
}

TEST(SolutionRobustness, NonBooleanBestInfeasible) {
  // s.value("best_infeasible", false) threw nlohmann's type_error for a string.
  solutionError(editedSolution("/solutions/0/best_infeasible", "no"),
                {": /solutions/0/best_infeasible: ", "true or false"});
}

TEST(SolutionRobustness, SidecarThatIsNotARegularFile) {
  // /dev/zero passed fs::exists and loadHand read it until memory ran out.
  solutionError(editedSolution("/hand/sidecar", "/dev/zero"),
                {": /hand/sidecar: ", "\"/dev/zero\""});
}

TEST(SolutionRobustness, ContactWithoutAFinger) {
  // Without "fingers", contact c took finger c: a third contact pointed past the hand's two.
  Json doc = shippedSolution();
  doc["problem"].erase("fingers");
  for (const char* key :
       {"friction", "torsional_friction", "contact_stiffness", "align_normals", "regions"}) {
    doc["problem"][key].push_back(doc["problem"][key][0]);
  }
  solutionError(doc.dump(), {": /problem/fingers/2: ", "not a finger of hand"});
}

TEST(SolutionRobustness, PalmPoseMustBeRigid) {
  solutionError(editedSolution("/solutions/0/palm_pose/0/0", 3.0),
                {": /solutions/0/palm_pose: ", "rigid transform"});
  solutionError(editedSolution("/solutions/0/palm_pose/3/0", 1.0),
                {": /solutions/0/palm_pose: ", "rigid transform"});
}

TEST(SolutionRobustness, ObjectIsReadLikeAProblemObject) {
  solutionError(editedSolution("/object/semi_axes/1", -0.7), {": /object/semi_axes: "});
  solutionError(editedSolution("/object/type", 3), {": /object/type: ", "expected a string"});
}

TEST(SolutionRobustness, InvalidProblemSettings) {
  solutionError(editedSolution("/problem/friction/1", 0.0), {": /problem/friction/1: ", "> 0"});
  solutionError(editedSolution("/problem/torque_max/2", 0.1),
                {": /problem/torque_max/2: ", "must be >= min"});
}

// ---------------------------------------------------------------------------------------------
// Hands: the URDF as urdfdom returns it, validated by our reader.

const std::string kSidecar = R"({"format": "prehensile-hand/1", "name": "h", "urdf": "h.urdf",
  "length_unit": "m", "fingers": [{"name": "f", "tip_link": "tip",
  "contact": {"point": [0, 0, 0], "normal": [1, 0, 0]}}],
  "joint_stiffness": 1, "torque_limits": {"min": 0, "max": 1}})";

std::string urdf(const std::string& body) {
  return std::string("<robot name=\"h\">").append(body).append("</robot>");
}

const std::string kTipJoint = R"(<link name="palm"/><link name="tip"/>
  <joint name="j" type="revolute"><parent link="palm"/><child link="tip"/><axis xyz="0 0 1"/>
  <limit lower="0" upper="1" effort="1" velocity="1"/></joint>)";

class UrdfRobustness : public InputRobustness {
 protected:
  std::string handError(const std::string& urdf_text, std::vector<std::string> parts) {
    write("h.urdf", urdf_text);
    const fs::path sidecar = write("h.hand.json", kSidecar);
    parts.insert(parts.begin(), "h.urdf");
    return errorOf([&] { loadHand(sidecar); }, parts);
  }
};

TEST_F(UrdfRobustness, ValidHandLoads) {
  write("h.urdf", urdf(kTipJoint));
  EXPECT_EQ(loadHand(write("h.hand.json", kSidecar)).dofCount(), 1);
}

TEST_F(UrdfRobustness, HugeAxisComponentsGiveAUnitAxis) {
  // Found by fuzz_hand_urdf: an axis "1e308 0 1" is a direction, but its plain norm overflowed
  // to infinity and the joint's axis came out as zeros. The same holds for a contact normal.
  write("h.urdf", urdf(R"(<link name="palm"/><link name="tip"/>
    <joint name="j" type="revolute"><parent link="palm"/><child link="tip"/>
    <axis xyz="1e308 0 1e308"/><limit lower="0" upper="1" effort="1" velocity="1"/></joint>)"));
  std::string sidecar = kSidecar;
  sidecar.replace(sidecar.find("[1, 0, 0]"), 9, "[0, 1e308, 0]");
  const HandModel hand = loadHand(write("h.hand.json", sidecar));
  EXPECT_NEAR(hand.joints.back().axis.norm(), 1.0, 1e-12);
  EXPECT_NEAR(hand.joints.back().axis.x(), std::sqrt(0.5), 1e-12);
  EXPECT_NEAR(hand.fingers[0].contact.n_T.y(), 1.0, 1e-12);
}

TEST_F(UrdfRobustness, JointLoopIsRefused) {
  // urdfdom keeps the last parent of "a", so palm -> a -> b -> a was a cycle that recursed
  // until the stack overflowed.
  handError(urdf(R"(<link name="palm"/><link name="a"/><link name="b"/><link name="tip"/>
    <joint name="j1" type="fixed"><parent link="palm"/><child link="a"/></joint>
    <joint name="j2" type="fixed"><parent link="a"/><child link="b"/></joint>
    <joint name="j3" type="fixed"><parent link="b"/><child link="a"/></joint>
    <joint name="j4" type="fixed"><parent link="palm"/><child link="tip"/></joint>)"),
            {"link 'a'", "already the child of joint"});
}

TEST_F(UrdfRobustness, JointFromALinkToItselfIsRefused) {
  handError(urdf(kTipJoint + R"(<link name="x"/>
    <joint name="self" type="fixed"><parent link="x"/><child link="x"/></joint>)"),
            {"joint 'self'", "both its parent and its child"});
}

TEST_F(UrdfRobustness, NonPositiveAndAbsurdSizesAreRefused) {
  // Only the first box extent and the cylinder radius used to be checked.
  handError(urdf(R"(<link name="palm"><collision><geometry><box size="1 0 1"/></geometry>
    </collision></link><link name="tip"/><joint name="j" type="fixed"><parent link="palm"/>
    <child link="tip"/></joint>)"),
            {"link 'palm' collision[0]", "geometry size must be finite, positive"});
  handError(urdf(R"(<link name="palm"><visual><geometry><cylinder radius="1" length="-2"/>
    </geometry></visual></link><link name="tip"/><joint name="j" type="fixed">
    <parent link="palm"/><child link="tip"/></joint>)"),
            {"link 'palm' visual[0]", "geometry size"});
  handError(urdf(R"(<link name="palm"><visual><geometry><sphere radius="1e7"/></geometry>
    </visual></link><link name="tip"/><joint name="j" type="fixed"><parent link="palm"/>
    <child link="tip"/></joint>)"),
            {"link 'palm' visual[0]", "at most 1e+06"});
  handError(urdf(R"(<link name="palm"/><link name="tip"/><joint name="j" type="fixed">
    <parent link="palm"/><child link="tip"/><origin xyz="0 2e6 0"/></joint>)"),
            {"joint 'j'", "origin xyz"});
  handError(urdf(R"(<link name="palm"><visual><geometry><mesh filename="/dev/zero"/></geometry>
    </visual></link><link name="tip"/><joint name="j" type="fixed"><parent link="palm"/>
    <child link="tip"/></joint>)"),
            {"link 'palm' visual[0]", "not a regular file"});
}

TEST_F(UrdfRobustness, NonUtf8NameIsRefused) {
  handError(urdf("<link name=\"palm\"/><link name=\"tip\xe9\"/><link name=\"tip\"/>"
                 "<joint name=\"j\" type=\"fixed\"><parent link=\"palm\"/><child link=\"tip\"/>"
                 "</joint><joint name=\"k\" type=\"fixed\"><parent link=\"palm\"/>"
                 "<child link=\"tip\xe9\"/></joint>"),
            {"line 1, column 51", "byte 233 is not UTF-8 text"});
}

TEST_F(UrdfRobustness, TextThatIsNotXmlCharactersIsRefusedBeforeParsing) {
  // Found by fuzz_hand_urdf: a file ending inside a multi-byte character made TinyXML (under
  // urdfdom) step past the end of the text. The whole file is checked first.
  handError("<robot name=\"r\">\n<link name=\"a\xf4", {"line 2, column 14", "byte 244"});
  handError("<robot name=\"r\">\n  <link name=\"a\xc0\x80\"/>", {"line 2, column 16", "byte 192"});
  handError("<robot name=\"r\">\x01</robot>", {"line 1, column 17", "byte 1", "control character"});
  // Valid UTF-8 passes the check (and this name is fine JSON too).
  write("h.urdf", urdf(R"(<link name="palm"/><link name="tip"/>
    <joint name="j" type="revolute"><parent link="palm"/><child link="tip"/><axis xyz="0 0 1"/>
    <limit lower="0" upper="1" effort="1" velocity="1"/></joint><!-- Größe ✓ 𝄞 -->)"));
  EXPECT_EQ(loadHand(write("h.hand.json", kSidecar)).dofCount(), 1);
}

TEST_F(UrdfRobustness, TooManyLinksAreRefused) {
  std::string body = "<link name=\"palm\"/>";
  std::string parent = "palm";
  for (int i = 0; i < 1000; ++i) {
    std::string child = "tip";
    if (i < 999) {
      child = "l";
      child += std::to_string(i);
    }
    for (const std::string& part :
         {std::string("<link name=\""), child, std::string("\"/><joint name=\"j"),
          std::to_string(i), std::string("\" type=\"fixed\"><parent link=\""), parent,
          std::string("\"/><child link=\""), child, std::string("\"/></joint>")}) {
      body += part;
    }
    parent = child;
  }
  handError(urdf(body), {"1001 links", "at most 1000"});
}

TEST_F(InputRobustness, SidecarThatIsAFolder) {
  errorOf([&] { loadHand(dir_); }, {dir_.string(), "not a regular file"});
}

TEST_F(InputRobustness, DeeplyNestedSidecar) {
  const fs::path sidecar = write("deep.hand.json", std::string(1000, '[') + std::string(1000, ']'));
  errorOf([&] { loadHand(sidecar); }, {sidecar.string(), "nested deeper than 64"});
}

// ---------------------------------------------------------------------------------------------
// Meshes.

std::string binaryStl(std::uint32_t declared, std::size_t triangles) {
  std::string s(80, '\0');
  for (int i = 0; i < 4; ++i) s += static_cast<char>((declared >> (8 * i)) & 0xff);
  s += std::string(50 * triangles, '\0');
  return s;
}

std::string meshError(const std::string& bytes, const std::string& format,
                      std::vector<std::string> parts) {
  const std::string name = "robustness." + format;
  parts.insert(parts.begin(), name);
  return errorOf([&] { loadMeshFromMemory(bytes.data(), bytes.size(), format, name); }, parts);
}

TEST(MeshLimits, BinaryStlDeclaringABillionTriangles) {
  meshError(binaryStl(1000000000, 1), "stl",
            {"declares 1000000000 triangles", "more than 20000000 are refused"});
  meshError(binaryStl(20, 3), "stl", {"declaring 20 triangles has 1084 bytes, this one has 234"});
  meshError(std::string(40, 'x'), "stl", {"too short for a binary STL"});
}

TEST_F(InputRobustness, BinaryStlFileIsCheckedBeforeAssimpReadsIt) {
  const fs::path stl = write("huge.stl", binaryStl(0xffffffffu, 2));
  errorOf([&] { loadMesh(stl); }, {stl.string(), "declares 4294967295 triangles"});
}

TEST(MeshLimits, PlyAndOffHeadersDeclaringMoreThanTheFileHolds) {
  meshError(
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
      "end_header\n",
      "ply", {"'vertex' elements", "more than 60000000"});
  meshError(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nelement face 900000\n"
      "property list uchar int vertex_indices\nend_header\n0\n0\n0\n",
      "ply", {"900000 'face' elements", "bytes can hold"});
  meshError("OFF\n4000000000 1 0\n", "off", {"4000000000 vertices"});
  meshError("OFF 1000 1000 0\n0 0 0\n", "off", {"1000 vertices and 1000 faces", "bytes"});
}

TEST(MeshLimits, PlyListCountsAreCheckedBeforeAssimpAllocates) {
  // assimp sized a face's index list from its count before reading it: 4e9 entries asked
  // for 32 GB (an out-of-memory abort under the fuzzer, swapping or the OOM killer outside).
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n";
  meshError(head + "4000000000 0 1 2\n", "ply",
            {"a PLY list at byte 171 declares 4000000000 entries"});
  meshError(head + "-3 0 1 2\n", "ply", {"a PLY list at byte 171"});
  // The fuzzer's variants: assimp compares header words to the letter and skips a line it
  // does not know, so a "prOperty" or a "floAt" changes the layout it reads; refused.
  std::string mixed = head;
  mixed.replace(mixed.find("property float y"), 8, "prOperty");
  meshError(mixed + "4000000000 0 1 2\n", "ply", {"PLY header line 5", "keyword 'prOperty'"});
  std::string mixed_type = head;
  mixed_type.replace(mixed_type.find("float y"), 5, "floAt");
  meshError(mixed_type + "4000000000 0 1 2\n", "ply",
            {"PLY header line 5", "unknown property type 'floAt'"});
  meshError("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nEND_HEADER\n0\n1\n2\n",
            "ply", {"PLY header line 5", "keyword 'END_HEADER'"});
  // And when the header holds a line the check does not understand, it cannot know where the
  // lists are: refused (found with a property type "floaN\0...").
  std::string garbage = head;
  garbage.replace(garbage.find("float y"), 5, std::string("floaN\0\0", 7));
  meshError(garbage + "4000000000 0 1 2\n", "ply", {"PLY header line 5", "control character 0"});
  std::string typo = head;
  typo.replace(typo.find("float y"), 5, "floaN");
  meshError(typo + "4000000000 0 1 2\n", "ply", {"PLY header line 5", "unknown property type"});
  std::string binary =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uint int vertex_indices\nend_header\n";
  binary += std::string(36, '\0');               // three vertices at the origin
  binary += std::string("\x00\x28\x6b\xee", 4);  // 4000000000, little endian
  binary += std::string(12, '\0');
  meshError(binary, "ply", {"declares 4000000000 entries"});
  // Found by fuzz_mesh: a vertex line a word short. Read word by word the huge count falls
  // into the last vertex; assimp reads a line per instance and took it as the face's count.
  std::string short_line = head;
  short_line.replace(short_line.find("0 0 0\n"), 6, "-10 0\n");
  meshError(short_line + "4000000000 0 1 2\n", "ply",
            {"a PLY list at byte 171 declares 4000000000 entries"});
  // Found by the CI fuzz stage: a backspace between two vertex lines, where assimp ended a line.
  std::string backspace = head;
  backspace.replace(backspace.find("0 0 0\n"), 6, "0 0 0\b");
  meshError(backspace + "4000000000 0 1 2\n", "ply",
            {"control character 8 at byte 158 of the ASCII PLY data"});
}

TEST_F(InputRobustness, OffWithShortFacesIsRefusedBeforeAssimpAborts) {
  // Found by fuzz_mesh: 8 vertices and 12 faces declared, the faces missing. assimp 5.2 read
  // them short and its triangulation stopped the process on an assertion
  // (TriangulateProcess.cpp: numOut != pMesh->mNumFaces).
  const fs::path off = kFuzzData / "mesh" / "off_short_faces_assert.off";
  errorOf([&] { loadMesh(off); },
          {off.string(), "8 vertices and 12 faces, the file has 9 lines after it"});
  meshError("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "off", {"OFF line 6", "3 <= n <= 9"});
  meshError("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "off", {"vertex index 7 of 3"});
  // Found next: junk where the counts belong led assimp to the same assertion.
  meshError("#OF3OFFF\n3#OF3OFFF\n8", "off", {"OFF line 2", "expected the vertex and face counts"});
}

TEST_F(InputRobustness, PlyFilesAssimpMishandles) {
  // Found by fuzz_mesh: a binary PLY cut short inside its vertices; assimp read on past the end
  // and spent seconds in a face list of 4e9 garbage entries.
  const fs::path truncated = kFuzzData / "mesh" / "ply_truncated_binary_slow.ply";
  errorOf([&] { loadMesh(truncated); },
          {truncated.string(), "the PLY data ends (at byte 220) before 'vertex' element 4"});
  // Found by fuzz_mesh: a face line of garbage; assimp left the mesh's primitive types
  // inconsistent with its faces and its triangulation aborted the process on an assertion.
  const fs::path bad_face = kFuzzData / "mesh" / "ply_bad_face_assert.ply";
  errorOf([&] { loadMesh(bad_face); }, {bad_face.string(), "control character 127 at byte 279"});
  // Found by fuzz_mesh: "plY" as the magic word escaped the strict header check, and assimp
  // spun on the header that followed.
  const fs::path mixed_case = kFuzzData / "mesh" / "ply_mixed_case_magic_hang.ply";
  errorOf([&] { loadMesh(mixed_case); },
          {mixed_case.string(), "PLY header line 1", "expected \"ply\" (in lowercase)"});
  // Found by the CI fuzz stage: "end_header" followed by a vertical tab; assimp did not see
  // the header end and spun at the end of the file.
  meshError("ply\nformat ascii 1.0\nend_header\v-1 -1 -1\n3\n", "ply",
            {"PLY header line 3", "control character 11"});
  // Found by the CI fuzz stage: assimp reads header words, not lines, and took this for the
  // header's end (then crashed); every header line must hold exactly its words.
  meshError(
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "element face 1end_header list uchar int vertex_indices\nend_header\n",
      "ply", {"PLY header line 5", "expected \"element NAME COUNT\""});
  meshError("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x end_header\nend_header\n",
            "ply", {"PLY header line 4", "more words after the property's name"});
  // Found by fuzz_mesh: headers that declare no element; assimp crashed on the binary one.
  meshError("ply\nformat binary_little_endian 1.0\nend_header\n" + std::string(16, '\0'), "ply",
            {"the PLY header declares no elements"});
  meshError("ply\nformat binary_little_endian 1.0~elet vertex_indices\nend_header\n", "ply",
            {"PLY header line 2", "expected \"format binary_little_endian 1.0\""});
  meshError("solid x\nendsolid x\n", "ply", {"a PLY file starts with the line \"ply\""});
  // Found by the CI fuzz stage: one line short of the declared elements; assimp read the last
  // line again as the face, whose list count became 4e9 (a 32 GB allocation).
  meshError(
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement extra 1\nproperty float w\nelement face 1\n"
      "property list uint int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n"
      "4000000000 0\n",
      "ply", {"no line left for 'face' element 0"});
  // Found by fuzz_mesh: assimp took the digits of an element name for its count (4e9
  // vertices); names must start with a letter or '_'.
  meshError("ply\nformat ascii 1.0\nelement 3333333333vertex 3\nproperty float x\nend_header\n",
            "ply", {"PLY header line 3", "element name '3333333333vertex' is not a name"});
  meshError("ply\nformat ascii 1.0\nelement vertex 3\nproperty float 1x\nend_header\n", "ply",
            {"PLY header line 4", "property name '1x' is not a name"});
}

TEST(MeshImportFiles, ObjMaterialLibrariesAreNeverRead) {
  // Found by fuzz_mesh: "mtllib" naming a missing file made assimp fall back to the mesh's
  // own stem with ".mtl", which for an in-memory mesh is the mesh itself; read as a material
  // library, its "map_d" line without a material made assimp follow a wild pointer (seen
  // under AddressSanitizer). Geometry is all we read, so no material library is opened.
  const std::string material_lines = std::string("mtllib x\nmap_d \0", 16);
  meshError(material_lines, "obj", {"the file holds no triangles"});
  const std::string tetrahedron =
      "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  const std::string with_library =
      "mtllib robustness.mtl\nusemtl m\n" + tetrahedron + "newmtl m\nmap_d \n";
  const Mesh from_memory =
      loadMeshFromMemory(with_library.data(), with_library.size(), "obj", "robustness.obj");
  EXPECT_EQ(from_memory.triangles.size(), 4u);
  // On disk, a broken library beside the mesh (the name it gives, and the stem's fallback)
  // is not read either.
  const fs::path dir = fs::path(testing::TempDir()) / "prehensile_obj_mtl";
  fs::create_directories(dir);
  const fs::path obj = dir / "tetra.obj";
  std::ofstream(obj) << "mtllib tetra.mtl\nusemtl m\n" << tetrahedron;
  std::ofstream(dir / "tetra.mtl") << std::string("map_d \0\nnewmtl", 14);
  EXPECT_EQ(loadMesh(obj).triangles.size(), 4u);
  fs::remove_all(dir);
}

TEST_F(InputRobustness, BinaryPlyWhoseDataStartsWithALineFeedIsReadRight) {
  // assimp 5.2 skips a line feed right after "end_header\n": binary data whose first byte is
  // 10 was read a byte late (a vertex of 1.0000012 starts 0a 00 80 3f). The data is served to
  // assimp after "end_header\r\n", which it reads right.
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const auto put = [&ply](std::uint32_t bits) {
    for (int i = 0; i < 4; ++i) ply += static_cast<char>((bits >> (8 * i)) & 0xff);
  };
  const std::uint32_t one = 0x3f800000, just_over_one = 0x3f80000a;
  for (std::uint32_t bits : {just_over_one, 0u, 0u, 0u, one, 0u, 0u, 0u, one}) put(bits);
  ply += '\3';
  for (std::uint32_t index : {0u, 1u, 2u}) put(index);
  ASSERT_EQ(ply[ply.find("end_header\n") + 11], '\n');
  const fs::path file = write("lf.ply", ply);
  for (const Mesh& m :
       {loadMeshFromMemory(ply.data(), ply.size(), "ply", "lf.ply"), loadMesh(file)}) {
    ASSERT_EQ(m.triangles.size(), 1u);
    ASSERT_EQ(m.vertices.size(), 3u);
    EXPECT_NEAR(m.vertices[0].x(), 1.0000012, 1e-7);
    EXPECT_EQ(m.vertices[1], Eigen::Vector3d(0, 1, 0));
    EXPECT_EQ(m.vertices[2], Eigen::Vector3d(0, 0, 1));
  }
  // The same file with "end_header\r\n" needs no help.
  std::string crlf = ply;
  crlf.insert(crlf.find("end_header\n") + 10, 1, '\r');
  const Mesh m = loadMeshFromMemory(crlf.data(), crlf.size(), "ply", "crlf.ply");
  ASSERT_EQ(m.vertices.size(), 3u);
  EXPECT_NEAR(m.vertices[0].x(), 1.0000012, 1e-7);
}

TEST(MeshLimits, NonFiniteAndAbsurdCoordinates) {
  meshError("v 0 0 0\nv 1 0 0\nv nan 1 0\nf 1 2 3\n", "obj", {"not a finite number"});
  meshError("v 0 0 0\nv 1 0 0\nv 1e12 1 0\nf 1 2 3\n", "obj", {"exceeds 1e9"});
}

TEST(MeshLimits, BadFormatHintsAndEmptyData) {
  meshError("", "obj", {"empty"});
  meshError("v 0 0 0", "../obj", {"not a mesh file extension"});
}

TEST(MeshLimits, RepairRefusesIndicesOutOfRange) {
  Mesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.triangles = {{0, 1, 5}};
  EXPECT_THROW(repairMesh(m, 1e-9), MeshError);
}

TEST(MeshImportFromMemory, SameMeshAsFromTheFile) {
  const fs::path path = kRoot / "tests" / "data" / "meshes" / "cube.obj";
  const std::string bytes = readAll(path);
  const Mesh a = loadMesh(path);
  const Mesh b = loadMeshFromMemory(bytes.data(), bytes.size(), "obj", "cube.obj");
  EXPECT_EQ(a.vertices.size(), b.vertices.size());
  EXPECT_EQ(a.triangles.size(), b.triangles.size());
  EXPECT_NEAR(meshStats(a).volume, meshStats(b).volume, 1e-12);
}

}  // namespace
}  // namespace prehensile
