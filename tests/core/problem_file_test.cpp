// Problem files: the shipped examples, the round trip and the error messages of broken files.

#include "prehensile/core/io/problem_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace {

namespace fs = std::filesystem;
using namespace prehensile;

const fs::path kRoot = PREHENSILE_DATA_DIR;
const ProblemSearchPaths kSearch{{kRoot}};

GraspProblem example(const std::string& name) {
  return readProblemFile(kRoot / "resources" / "problems" / (name + ".json"),
                         plugin::defaultHandRegistry(), kSearch);
}

int dof(const GraspProblem& p, const std::string& name) {
  for (int i = 0; i < p.hand->dofCount(); ++i) {
    if (p.hand->dof_names[i] == name) return i;
  }
  return -1;
}

TEST(ProblemFile, Example1) {
  const GraspProblem p = example("example1");
  EXPECT_EQ(p.name, "example1");
  EXPECT_EQ(p.hand->name, "planar_two_finger");
  EXPECT_EQ(p.object->type(), "ellipse");
  ASSERT_EQ(p.contacts.size(), 2u);
  for (int c = 0; c < 2; ++c) {
    const ContactSpec& s = p.contacts[c];
    EXPECT_EQ(p.hand->fingers[s.finger].name, c == 0 ? "f1" : "f2");
    EXPECT_EQ(s.model, ContactModel::kPCWF);
    EXPECT_DOUBLE_EQ(s.friction, 0.5);
    EXPECT_EQ(s.stiffness, Eigen::Vector2d(1, 1));
    EXPECT_FALSE(s.align_normal);
    // Whole patch by default.
    EXPECT_DOUBLE_EQ(s.region.lower[0], p.object->domain(0).lower[0]);
    EXPECT_DOUBLE_EQ(s.region.upper[0], p.object->domain(0).upper[0]);
  }
  EXPECT_EQ(p.joint_stiffness, Eigen::Vector4d::Ones());
  EXPECT_EQ(p.torque_min, Eigen::Vector4d::Constant(0.5));
  EXPECT_EQ(p.torque_max, Eigen::Vector4d::Constant(10));
  EXPECT_TRUE(p.external_wrench.isZero());
  EXPECT_EQ(p.solver.starts, 64);
  EXPECT_EQ(p.solver.seed, 1u);
  EXPECT_FALSE(p.has_palm_bounds);
}

TEST(ProblemFile, Example1AsPrinted) {
  const GraspProblem p = example("example1_paper");
  EXPECT_EQ(p.torque_min, Eigen::Vector4d::Constant(1));
  EXPECT_EQ(p.torque_max, Eigen::Vector4d::Constant(10));
}

TEST(ProblemFile, Example2) {
  const GraspProblem p = example("example2");
  EXPECT_EQ(p.hand->name, "schunk_sah");
  EXPECT_EQ(p.object->type(), "ellipsoid");
  ASSERT_EQ(p.object->parameters().size(), 1u);
  EXPECT_EQ(p.object->parameters()[0].second, (std::vector<double>{60, 40, 20}));
  ASSERT_EQ(p.contacts.size(), 3u);
  const char* fingers[] = {"thumb", "index", "middle"};
  for (int c = 0; c < 3; ++c) {
    const ContactSpec& s = p.contacts[c];
    EXPECT_EQ(p.hand->fingers[s.finger].name, fingers[c]);
    EXPECT_DOUBLE_EQ(s.friction, 0.25);
    EXPECT_EQ(s.stiffness, Eigen::Vector3d(5, 5, 5));
    EXPECT_TRUE(s.align_normal);
  }
  ASSERT_EQ(p.hand->dofCount(), 10);
  EXPECT_DOUBLE_EQ(p.joint_stiffness[dof(p, "thumb_j0")], 400);
  EXPECT_DOUBLE_EQ(p.joint_stiffness[dof(p, "thumb_j3")], 100);
  EXPECT_DOUBLE_EQ(p.joint_stiffness[dof(p, "index_j1")], 300);
  EXPECT_DOUBLE_EQ(p.joint_stiffness[dof(p, "middle_j3")], 100);
  EXPECT_DOUBLE_EQ(p.joint_stiffness.sum(), 100 * (4 + 3 + 2 + 1 + 2 * (3 + 2 + 1)));
  EXPECT_EQ(p.torque_min, Eigen::VectorXd::Constant(10, 10));
  EXPECT_EQ(p.torque_max, Eigen::VectorXd::Constant(10, 1000));
  EXPECT_EQ(p.solver.starts, 32);
}

void expectSameProblem(const GraspProblem& a, const GraspProblem& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(fs::weakly_canonical(a.hand->sidecar_path), fs::weakly_canonical(b.hand->sidecar_path));
  EXPECT_EQ(a.object->type(), b.object->type());
  EXPECT_EQ(a.object->parameters(), b.object->parameters());
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t c = 0; c < a.contacts.size(); ++c) {
    const ContactSpec &x = a.contacts[c], &y = b.contacts[c];
    EXPECT_EQ(x.finger, y.finger);
    EXPECT_EQ(x.patch, y.patch);
    EXPECT_EQ(x.region.lower, y.region.lower);
    EXPECT_EQ(x.region.upper, y.region.upper);
    EXPECT_EQ(x.model, y.model);
    EXPECT_EQ(x.friction, y.friction);
    EXPECT_EQ(x.torsional_friction, y.torsional_friction);
    EXPECT_EQ(x.stiffness, y.stiffness);
    EXPECT_EQ(x.align_normal, y.align_normal);
  }
  EXPECT_EQ(a.joint_stiffness, b.joint_stiffness);
  EXPECT_EQ(a.torque_min, b.torque_min);
  EXPECT_EQ(a.torque_max, b.torque_max);
  EXPECT_EQ(a.external_wrench, b.external_wrench);
  EXPECT_EQ(a.passive_fingers, b.passive_fingers);
  EXPECT_EQ(a.rest_posture, b.rest_posture);
  EXPECT_EQ(a.has_palm_bounds, b.has_palm_bounds);
  EXPECT_EQ(a.palm_bounds.lower, b.palm_bounds.lower);
  EXPECT_EQ(a.palm_bounds.upper, b.palm_bounds.upper);
  EXPECT_EQ(a.phalanx_samples, b.phalanx_samples);
  EXPECT_EQ(a.solver.starts, b.solver.starts);
  EXPECT_EQ(a.solver.threads, b.solver.threads);
  EXPECT_EQ(a.solver.seed, b.solver.seed);
  EXPECT_EQ(a.solver.method, b.solver.method);
  EXPECT_EQ(a.solver.staged_initialisation, b.solver.staged_initialisation);
  EXPECT_EQ(a.solver.staged_attempts, b.solver.staged_attempts);
  EXPECT_EQ(a.solver.max_iterations, b.solver.max_iterations);
  EXPECT_EQ(a.solver.max_seconds_per_start, b.solver.max_seconds_per_start);
  EXPECT_EQ(a.solver.feasibility_tolerance, b.solver.feasibility_tolerance);
  EXPECT_EQ(a.solver.max_solutions, b.solver.max_solutions);
}

TEST(ProblemFile, RoundTrip) {
  for (const char* name : {"example1", "example1_paper", "example2"}) {
    SCOPED_TRACE(name);
    GraspProblem p = example(name);
    // Exercise the non-default fields as well.
    p.contacts[0].region.lower[0] = 0.25;
    p.contacts[0].region.upper[0] = 1.0 / 3.0;
    p.contacts.back().model = ContactModel::kSF;
    p.contacts.back().torsional_friction = 0.7;
    p.contacts.back().stiffness =
        Eigen::VectorXd::LinSpaced(springCount(ContactModel::kSF, p.hand->planar), 2, 3);
    if (!p.hand->planar) p.contacts.back().stiffness[2] = p.contacts.back().stiffness[1];
    p.external_wrench << 0.1, -0.2, 0.3, 0, 0, 1e-17;
    p.has_palm_bounds = true;
    p.palm_bounds.lower = Eigen::Vector3d(-5, -6, -7);
    p.palm_bounds.upper = Eigen::Vector3d(5, 6, 7.125);
    p.phalanx_samples = 7;
    p.passive_fingers = PassiveFingers::kFree;
    p.rest_posture = 0.5 * (p.hand->dof_lower + p.hand->dof_upper);
    p.solver.method = OptimizerMethod::kAuglag;
    p.solver.staged_initialisation = false;
    p.solver.threads = 3;
    p.solver.staged_attempts = 2;
    p.solver.max_seconds_per_start = 0.1;
    validate(p);
    const std::string text = serializeProblem(p, plugin::defaultHandRegistry());
    const GraspProblem q =
        parseProblem(text, p.source_path, plugin::defaultHandRegistry(), kSearch);
    expectSameProblem(p, q);
    EXPECT_EQ(serializeProblem(q, plugin::defaultHandRegistry()), text);
  }
}

// A registered hand is written by its id, so the file runs on any machine with the hand
// installed; a hand from a folder of its own keeps its path.
TEST(ProblemFile, HandIsWrittenByIdWhenRegistered) {
  const GraspProblem p = example("example1");
  const std::string text = serializeProblem(p, plugin::defaultHandRegistry());
  EXPECT_NE(text.find("\"hand\": \"planar_two_finger\""), std::string::npos) << text;
  const GraspProblem q = parseProblem(text, p.source_path, plugin::defaultHandRegistry(), kSearch);
  EXPECT_EQ(fs::canonical(q.hand->sidecar_path), fs::canonical(p.hand->sidecar_path));

  const fs::path copy = fs::temp_directory_path() / "prehensile_problem_hand_copy";
  fs::remove_all(copy);
  fs::create_directories(copy / "planar_two_finger");
  fs::copy(kRoot / "hands" / "planar_two_finger", copy / "planar_two_finger",
           fs::copy_options::recursive);
  std::string moved = text;
  moved.replace(
      moved.find("\"planar_two_finger\""), 19,
      "\"" + (copy / "planar_two_finger" / "planar_two_finger.hand.json").string() + "\"");
  const GraspProblem r = parseProblem(moved, "", plugin::defaultHandRegistry(), kSearch);
  EXPECT_NE(serializeProblem(r, plugin::defaultHandRegistry()).find(copy.string()),
            std::string::npos);
  fs::remove_all(copy);
}

TEST(ProblemFile, Defaults) {
  const std::string text = R"({
    "format": "prehensile-problem/1",
    "hand": "hands/planar_two_finger/planar_two_finger.hand.json",
    "object": {"type": "ellipse", "semi_axes": [0.8, 0.7]},
    "contact_defaults": {"stiffness": 2},
    "joint_stiffness": {"f2_j1": 3},
    "torque_limits": {"max": [9, 8, 7, 6]}
  })";
  const GraspProblem p =
      parseProblem(text, kRoot / "my_problem.json", plugin::defaultHandRegistry(), kSearch);
  EXPECT_EQ(p.name, "my_problem");
  ASSERT_EQ(p.contacts.size(), 2u);  // One per finger.
  EXPECT_EQ(p.contacts[1].finger, 1);
  EXPECT_EQ(p.contacts[1].stiffness, Eigen::Vector2d(2, 2));
  Eigen::VectorXd expected = p.hand->default_joint_stiffness;
  expected[2] = 3;
  EXPECT_EQ(p.joint_stiffness, expected);
  EXPECT_EQ(p.torque_min, p.hand->default_torque_min);
  EXPECT_EQ(p.torque_max, Eigen::Vector4d(9, 8, 7, 6));
}

// The message of the error `path` raises, which must name the file.
std::string errorOf(const std::string& fixture) {
  const fs::path path = kRoot / "tests" / "data" / "problems" / fixture;
  try {
    readProblemFile(path, plugin::defaultHandRegistry(), kSearch);
  } catch (const std::runtime_error& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
    return msg;
  }
  ADD_FAILURE() << fixture << " was accepted";
  return {};
}

void expectContains(const std::string& msg, const std::string& part) {
  EXPECT_NE(msg.find(part), std::string::npos) << "'" << part << "' not in: " << msg;
}

TEST(ProblemFile, MalformedJsonGivesLineAndColumn) {
  const std::string msg = errorOf("malformed.json");
  expectContains(msg, "line 5, column ");
  expectContains(msg, "invalid JSON");
}

TEST(ProblemFile, UnknownHand) {
  const std::string msg = errorOf("unknown_hand.json");
  expectContains(msg, ": /hand: ");
  expectContains(msg, "no_such_hand.hand.json");
}

TEST(ProblemFile, UnknownObjectType) {
  const std::string msg = errorOf("unknown_object_type.json");
  expectContains(msg, ": /object/type: ");
  expectContains(msg, "dodecahedron");
}

TEST(ProblemFile, RegionOutsideTheDomain) {
  const std::string msg = errorOf("region_outside.json");
  expectContains(msg, ": /contacts/1/region/upper/0: ");
  expectContains(msg, "7.5");
}

TEST(ProblemFile, UnknownKeyIsNamed) {
  const std::string msg = errorOf("unknown_key.json");
  expectContains(msg, ": /contacts/1/regoin: ");
  expectContains(msg, "\"regoin\"");
}

TEST(ProblemFile, NegativeStiffness) {
  const std::string msg = errorOf("negative_stiffness.json");
  expectContains(msg, ": /contacts/1/stiffness/1: ");
  expectContains(msg, "-2");
}

TEST(ProblemFile, WrongSizeJointStiffness) {
  const std::string msg = errorOf("wrong_size_joint_stiffness.json");
  expectContains(msg, ": /joint_stiffness: ");
  expectContains(msg, "4 numbers");
  expectContains(msg, "got an array of 3 elements");
}

TEST(ProblemFile, FingerUsedTwice) {
  expectContains(errorOf("finger_twice.json"), ": /contacts/1/finger: ");
}

TEST(ProblemFile, WrongSpringCount) {
  const std::string msg = errorOf("wrong_spring_count.json");
  expectContains(msg, ": /contact_defaults/stiffness: ");
  expectContains(msg, "2 stiffnesses");
}

TEST(ProblemFile, MinTorqueAboveMax) {
  expectContains(errorOf("bad_torque_limits.json"), ": /torque_limits/max/1: ");
}

TEST(ProblemFile, TypeErrorsNameTheField) {
  const auto error = [](const std::string& text) {
    try {
      parseProblem(text, "inline.json", plugin::defaultHandRegistry(), kSearch);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string head = R"({"format": "prehensile-problem/1",
    "hand": "hands/planar_two_finger/planar_two_finger.hand.json",
    "object": {"type": "ellipse", "semi_axes": [0.8, 0.7]},)";
  expectContains(error(head + R"("solver": {"starts": "many"}})"),
                 "inline.json: /solver/starts: expected an integer");
  expectContains(
      error(head + R"("solver": {"method": "newton"}})"),
      "inline.json: /solver/method: expected \"slsqp\" or \"auglag\", got the string \"newton\"");
  expectContains(error(head + R"("contacts": [{"finger": "thumb"}]})"),
                 "inline.json: /contacts/0/finger: expected a finger of hand");
  expectContains(error(head + R"("contacts": [{"finger": "f1", "model": "XX"}]})"),
                 "inline.json: /contacts/0/model: ");
  expectContains(error(head + R"("external_wrench": [0, 0, 1]})"),
                 "inline.json: /external_wrench: expected an array of 6 numbers");
  expectContains(error(head + R"("joint_stiffness": {"f1_j9": 1}})"),
                 "inline.json: /joint_stiffness/f1_j9: ");
  expectContains(error(R"({"format": "prehensile-problem/2"})"), "inline.json: /format: ");
  expectContains(error(head + R"("passive_fingers": "limp"})"),
                 "inline.json: /passive_fingers: expected \"rest\" (held at the rest posture) or "
                 "\"free\"");
  expectContains(error(head + R"("rest_posture": {"f1_j9": 0}})"),
                 "inline.json: /rest_posture/f1_j9: ");
  expectContains(error(head + R"("rest_posture": {"f1_j1": 9}})"),
                 "inline.json: /rest_posture/0: joint f1_j1: 9 rad is outside the joint's limits");
  expectContains(error(head + R"("contacts": [{"finger": "f1", "region": {"patch": 3}}]})"),
                 "inline.json: /contacts/0/region/patch: ");
}

TEST(ProblemFile, ValidateNamesTheField) {
  GraspProblem p = example("example1");
  p.joint_stiffness[2] = 0;
  try {
    validate(p);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    expectContains(e.what(), "/joint_stiffness/2");
  }
  p = example("example1");
  p.contacts[0].friction = 0;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = example("example1");
  p.torque_min[0] = -1;
  EXPECT_THROW(validate(p), std::invalid_argument);
  p = example("example1");
  p.external_wrench[3] = std::nan("");
  EXPECT_THROW(validate(p), std::invalid_argument);
}

}  // namespace

namespace prehensile {
namespace {

// "package_paths" names where a hand URDF's package:// URIs point, relative to the problem
// file, and is written back.
TEST(ProblemFile, PackagePathsResolveTheHandsPackageUris) {
  const fs::path dir = fs::temp_directory_path() / "prehensile_problem_package_paths";
  fs::remove_all(dir);
  fs::create_directories(dir / "hand");
  const fs::path hands = fs::path(PREHENSILE_DATA_DIR) / "tests/data/hands";
  for (const char* f : {"sah_package_uris.hand.json", "sah_package_uris.urdf"})
    fs::copy_file(hands / "sah_package_uris" / f, dir / "hand" / f);
  const std::string rel = fs::relative(hands / "sah_metres_meshes", dir).string();
  const std::string text =
      R"({"format": "prehensile-problem/1", "hand": "hand/sah_package_uris.hand.json",
    "package_paths": {"sah_metres_meshes": ")" +
      rel + R"("},
    "object": {"type": "sphere", "radius": [0.04]}})";
  const GraspProblem p = parseProblem(text, dir / "p.json", plugin::defaultHandRegistry());
  ASSERT_TRUE(p.hand);
  EXPECT_EQ(p.hand->links[0].collisions[0].kind, LinkShape::Kind::kMesh);
  EXPECT_EQ(p.package_paths.at("sah_metres_meshes"), rel);
  const GraspProblem q = parseProblem(serializeProblem(p, plugin::defaultHandRegistry()),
                                      dir / "p.json", plugin::defaultHandRegistry());
  EXPECT_EQ(q.package_paths, p.package_paths);

  // Without it the error names the field and the package.
  std::string without = text;
  without.erase(without.find("\"package_paths\""),
                without.find("\"object\"") - without.find("\"package_paths\""));
  try {
    parseProblem(without, dir / "p.json", plugin::defaultHandRegistry());
    FAIL() << "the package cannot be found without package_paths";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("/hand"), std::string::npos) << m;
    EXPECT_NE(m.find("package 'sah_metres_meshes' not found"), std::string::npos) << m;
  }
  // A value that is not an object of folders is refused with the field's pointer.
  std::string bad = text;
  bad.replace(bad.find("{\"sah_metres_meshes\""),
              bad.find("},\n    \"object\"") + 1 - bad.find("{\"sah_metres_meshes\""), "[1]");
  try {
    parseProblem(bad, dir / "p.json", plugin::defaultHandRegistry());
    FAIL() << "package_paths must be an object";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/package_paths"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace prehensile
