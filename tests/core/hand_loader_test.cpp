// loadHand on the two shipped hands and on the broken fixtures of tests/data/hands/.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <ostream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "prehensile/core/kinematics/hand_model.hpp"

namespace prehensile {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot(PREHENSILE_DATA_DIR);
const fs::path kPlanar = kRoot / "hands/planar_two_finger/planar_two_finger.hand.json";
const fs::path kSah = kRoot / "hands/schunk_sah/schunk_sah.hand.json";
const fs::path kFixtures = kRoot / "tests/data/hands";

double deg(double d) { return d * std::numbers::pi / 180.0; }

TEST(HandLoader, PlanarHandLoads) {
  const HandModel hand = loadHand(kPlanar);
  EXPECT_EQ(hand.name, "planar_two_finger");
  EXPECT_EQ(hand.length_unit, "cm");
  EXPECT_TRUE(hand.planar);
  EXPECT_TRUE(hand.urdf_path.is_absolute());
  EXPECT_TRUE(hand.sidecar_path.is_absolute());
  EXPECT_TRUE(fs::exists(hand.urdf_path));
  EXPECT_EQ(hand.dof_names, (std::vector<std::string>{"f1_j1", "f1_j2", "f2_j1", "f2_j2"}));
  ASSERT_EQ(hand.fingerCount(), 2);
  EXPECT_EQ(hand.fingers[0].name, "f1");
  EXPECT_EQ(hand.fingers[1].name, "f2");
  EXPECT_EQ(hand.fingers[0].dofs, (std::vector<int>{0, 1}));
  EXPECT_EQ(hand.fingers[1].dofs, (std::vector<int>{2, 3}));
  EXPECT_EQ(hand.links[0].name, "palm");
  for (int f = 0; f < 2; ++f) {
    EXPECT_NEAR(hand.dof_lower[2 * f], 0.0, 1e-15);
    EXPECT_NEAR(hand.dof_upper[2 * f], deg(90), 1e-15);
    EXPECT_NEAR(hand.dof_lower[2 * f + 1], deg(-90), 1e-15);
    EXPECT_NEAR(hand.dof_upper[2 * f + 1], deg(45), 1e-15);
    EXPECT_TRUE(hand.fingers[f].contact.p_T.isApprox(Eigen::Vector3d(0, 1, 0)));
    EXPECT_TRUE(hand.fingers[f].contact.n_T.isApprox(Eigen::Vector3d(0, 1, 0)));
  }
  EXPECT_TRUE(hand.default_joint_stiffness.isApprox(Eigen::VectorXd::Ones(4)));
  EXPECT_TRUE(hand.default_torque_min.isApprox(Eigen::VectorXd::Constant(4, 1.0)));
  EXPECT_TRUE(hand.default_torque_max.isApprox(Eigen::VectorXd::Constant(4, 10.0)));
  // Mirror image: finger 2 turns about palm -z.
  EXPECT_TRUE(hand.joints[hand.findJoint("f2_j1")].axis.isApprox(-Eigen::Vector3d::UnitZ()));
  const Link& proximal = hand.links[hand.findLink("f1_l1")];
  ASSERT_EQ(proximal.collisions.size(), 1u);
  EXPECT_EQ(proximal.collisions[0].kind, LinkShape::Kind::kCylinder);
  EXPECT_DOUBLE_EQ(proximal.collisions[0].size.x(), 0.05);
  EXPECT_DOUBLE_EQ(proximal.collisions[0].size.y(), 1.0);
  // The cylinder's z axis runs along the link's y axis, centred half way.
  EXPECT_TRUE((proximal.collisions[0].X_LS.linear() * Eigen::Vector3d::UnitZ())
                  .isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_TRUE(proximal.collisions[0].X_LS.translation().isApprox(Eigen::Vector3d(0, 0.5, 0)));
  // The distal phalanx ends in its fingertip pad: a cylinder to the pad's centre, then the
  // pad's sphere, whose pole is the contact point.
  const Link& distal = hand.links[hand.findLink("f1_l2")];
  ASSERT_EQ(distal.collisions.size(), 2u);
  EXPECT_EQ(distal.collisions[0].kind, LinkShape::Kind::kCylinder);
  EXPECT_DOUBLE_EQ(distal.collisions[0].size.y(), 0.95);
  EXPECT_EQ(distal.collisions[1].kind, LinkShape::Kind::kSphere);
  EXPECT_DOUBLE_EQ(distal.collisions[1].size.x(), 0.05);
  EXPECT_TRUE(
      distal.collisions[1].X_LS.translation().isApprox(hand.fingers[0].contact.pad.center_T));
  EXPECT_EQ(hand.links[0].collisions.at(0).kind, LinkShape::Kind::kBox);
}

TEST(HandLoader, SahLoads) {
  const HandModel hand = loadHand(kSah);
  EXPECT_EQ(hand.length_unit, "mm");
  EXPECT_FALSE(hand.planar);
  const std::vector<std::string> names{"thumb_j0",  "thumb_j1", "thumb_j2", "thumb_j3",
                                       "index_j1",  "index_j2", "index_j3", "middle_j1",
                                       "middle_j2", "middle_j3"};
  EXPECT_EQ(hand.dof_names, names);
  ASSERT_EQ(hand.dofCount(), 10);
  ASSERT_EQ(hand.fingerCount(), 3);
  EXPECT_EQ(hand.fingers[0].name, "thumb");
  EXPECT_EQ(hand.fingers[1].name, "index");
  EXPECT_EQ(hand.fingers[2].name, "middle");
  EXPECT_EQ(hand.fingers[0].dofs, (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(hand.fingers[1].dofs, (std::vector<int>{4, 5, 6}));
  EXPECT_EQ(hand.fingers[2].dofs, (std::vector<int>{7, 8, 9}));
  // Thumb chain: j0, fixed base, j1..j4.
  EXPECT_EQ(hand.fingers[0].joints.size(), 6u);
  EXPECT_EQ(hand.fingers[1].joints.size(), 5u);

  Eigen::VectorXd k(10), lo(10), hi(10);
  k << 400, 300, 200, 100, 300, 200, 100, 300, 200, 100;
  lo << 0, -15, -4, 4, -15, -4, 4, -15, -4, 4;
  hi << 90, 15, 75, 75, 15, 75, 75, 15, 75, 75;
  EXPECT_TRUE(hand.default_joint_stiffness.isApprox(k));
  EXPECT_TRUE(hand.dof_lower.isApprox(lo * std::numbers::pi / 180.0, 1e-14));
  EXPECT_TRUE(hand.dof_upper.isApprox(hi * std::numbers::pi / 180.0, 1e-14));
  EXPECT_TRUE(hand.default_torque_min.isApprox(Eigen::VectorXd::Constant(10, 10.0)));
  EXPECT_TRUE(hand.default_torque_max.isApprox(Eigen::VectorXd::Constant(10, 1000.0)));

  for (const std::string f : {"thumb", "index", "middle"}) {
    const Joint& j4 = hand.joints[hand.findJoint(f + "_j4")];
    EXPECT_EQ(j4.dof, hand.joints[hand.findJoint(f + "_j3")].dof) << f;
    EXPECT_EQ(j4.multiplier, 1.0);
    EXPECT_EQ(j4.offset, 0.0);
    EXPECT_NEAR(j4.lower, deg(4), 1e-15);
    EXPECT_NEAR(j4.upper, deg(75), 1e-15);
    const Finger& finger = hand.fingers[hand.findFinger(f)];
    EXPECT_EQ(finger.tip_link, hand.findLink(f + "_l4"));
    EXPECT_TRUE(finger.contact.p_T.isApprox(Eigen::Vector3d(29.5, 0, 0)));
    EXPECT_TRUE(finger.contact.n_T.isApprox(Eigen::Vector3d(1, 0, 0)));
  }
}

TEST(HandLoader, SahBaseFramesAreTheSpecRotations) {
  const HandModel hand = loadHand(kSah);
  // Index: the table's rows (0,0,1), (0.035,-0.99,0), (0.99,0.035,0), rows normalised.
  const double n = std::hypot(0.035, 0.99);
  const double s = 0.035 / n, c = 0.99 / n;
  Eigen::Matrix3d R_index;
  R_index << 0, 0, 1, s, -c, 0, c, s, 0;
  const Joint& index = hand.joints[hand.findJoint("index_base_joint")];
  EXPECT_TRUE(index.X_PJ.linear().isApprox(R_index, 1e-12)) << index.X_PJ.linear();
  EXPECT_TRUE(index.X_PJ.translation().isApprox(Eigen::Vector3d(-4.3, 40.165, 145.43)));
  EXPECT_NEAR(R_index.determinant(), 1.0, 1e-15);

  Eigen::Matrix3d R_middle;
  R_middle << 0, 0, 1, 0, -1, 0, 1, 0, 0;
  const Joint& middle = hand.joints[hand.findJoint("middle_base_joint")];
  EXPECT_TRUE(middle.X_PJ.linear().isApprox(R_middle, 1e-12)) << middle.X_PJ.linear();
  EXPECT_TRUE(middle.X_PJ.translation().isApprox(Eigen::Vector3d(-4.3, 0, 145.43)));

  // Thumb base: x = palm +y, y = palm +x, z = palm -z (at thumb_j0 = 0).
  Eigen::Matrix3d R_thumb;
  R_thumb << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const Joint& thumb = hand.joints[hand.findJoint("thumb_base_joint")];
  EXPECT_TRUE(thumb.X_PJ.linear().isApprox(R_thumb, 1e-12)) << thumb.X_PJ.linear();
  const Joint& j0 = hand.joints[hand.findJoint("thumb_j0")];
  EXPECT_TRUE(j0.X_PJ.translation().isApprox(Eigen::Vector3d(-3, 27.1, 0)));
  EXPECT_TRUE(j0.axis.isApprox(Eigen::Vector3d::UnitZ()));
}

TEST(HandLoader, ModelInvariantsHold) {
  for (const fs::path& p : {kPlanar, kSah, kFixtures / "mini.hand.json"}) {
    const HandModel hand = loadHand(p);
    ASSERT_EQ(hand.links.size(), hand.joints.size() + 1) << p;
    EXPECT_EQ(hand.links[0].parent_joint, -1);
    for (std::size_t j = 0; j < hand.joints.size(); ++j) {
      const Joint& joint = hand.joints[j];
      EXPECT_LT(joint.parent_link, joint.child_link) << joint.name;
      EXPECT_EQ(hand.links[joint.child_link].parent_joint, static_cast<int>(j));
      EXPECT_NEAR(joint.axis.norm(), 1.0, 1e-15);
      EXPECT_LT(joint.dof, hand.dofCount());
      EXPECT_EQ(joint.dof < 0, joint.type == JointType::kFixed) << joint.name;
    }
  }
}

TEST(HandLoader, FindByName) {
  const HandModel hand = loadHand(kSah);
  EXPECT_EQ(hand.findLink("palm"), 0);
  EXPECT_EQ(hand.links[hand.findLink("index_l3")].name, "index_l3");
  EXPECT_EQ(hand.findLink("nope"), -1);
  EXPECT_EQ(hand.joints[hand.findJoint("middle_j2")].name, "middle_j2");
  EXPECT_EQ(hand.findJoint("nope"), -1);
  EXPECT_EQ(hand.findFinger("middle"), 2);
  EXPECT_EQ(hand.findFinger("ring"), -1);
}

TEST(HandLoader, MiniHandDetails) {
  const HandModel hand = loadHand(kFixtures / "mini.hand.json");
  EXPECT_EQ(hand.dof_names, (std::vector<std::string>{"f1_j1", "f1_j2"}));
  // Continuous joints get [-pi, pi]; axes are normalised.
  EXPECT_DOUBLE_EQ(hand.dof_lower[1], -std::numbers::pi);
  EXPECT_DOUBLE_EQ(hand.dof_upper[1], std::numbers::pi);
  EXPECT_TRUE(hand.joints[hand.findJoint("f1_j1")].axis.isApprox(Eigen::Vector3d::UnitZ()));
  // Per-joint torque table and the off-finger fixed link.
  EXPECT_DOUBLE_EQ(hand.default_torque_max[0], 10.0);
  EXPECT_DOUBLE_EQ(hand.default_torque_max[1], 5.0);
  EXPECT_GE(hand.findLink("camera"), 0);
  EXPECT_EQ(hand.links[hand.findLink("camera")].collisions.at(0).kind, LinkShape::Kind::kSphere);
}

struct BrokenCase {
  const char* file;
  std::vector<std::string> needles;  ///< Substrings the message must contain.
};

void PrintTo(const BrokenCase& c, std::ostream* os) { *os << c.file; }

class HandLoaderBroken : public ::testing::TestWithParam<BrokenCase> {};

TEST_P(HandLoaderBroken, ThrowsNamingFileAndField) {
  const BrokenCase& c = GetParam();
  try {
    loadHand(kFixtures / c.file);
    FAIL() << c.file << " loaded without error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << "message is not one line: " << what;
    for (const std::string& needle : c.needles) {
      EXPECT_NE(what.find(needle), std::string::npos)
          << "'" << needle << "' not in message: " << what;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, HandLoaderBroken,
    ::testing::Values(
        BrokenCase{"unknown_link.hand.json",
                   {"unknown_link.hand.json", "fingers[0].tip_link", "'f1_l9'", "mini.urdf"}},
        BrokenCase{"missing_stiffness.hand.json",
                   {"missing_stiffness.hand.json", "joint_stiffness.f1_j2", "missing"}},
        BrokenCase{"negative_stiffness.hand.json",
                   {"negative_stiffness.hand.json", "joint_stiffness.f1_j2", "positive"}},
        BrokenCase{"torque_min_above_max.hand.json",
                   {"torque_min_above_max.hand.json", "torque_limits", "f1_j2", "min 7 > max 5"}},
        BrokenCase{"zero_normal.hand.json",
                   {"zero_normal.hand.json", "fingers[0].contact.normal", "zero length"}},
        BrokenCase{"wrong_type.hand.json", {"wrong_type.hand.json", "planar", "boolean"}},
        BrokenCase{"rest_outside_limits.hand.json",
                   {"rest_outside_limits.hand.json", "rest_posture.f1_j1", "2 rad",
                    "outside the joint's limits [0, 1.5]"}},
        BrokenCase{"rest_unknown_joint.hand.json",
                   {"rest_unknown_joint.hand.json", "rest_posture.f1_j7", "no joint 'f1_j7'"}},
        BrokenCase{"rest_not_object.hand.json",
                   {"rest_not_object.hand.json", "rest_posture", "object keyed by joint name"}},
        BrokenCase{"missing_field.hand.json",
                   {"missing_field.hand.json", "fingers[0].contact", "missing"}},
        BrokenCase{"unknown_field.hand.json",
                   {"unknown_field.hand.json", "joint_stifness", "unknown field"}},
        BrokenCase{"bad_format.hand.json", {"bad_format.hand.json", "format", "prehensile-hand/2"}},
        BrokenCase{"infinite_number.hand.json",
                   {"infinite_number.hand.json", "invalid JSON", "1e999"}},
        BrokenCase{"bad_json.hand.json", {"bad_json.hand.json", "line 6", "invalid JSON"}},
        BrokenCase{"missing_urdf.hand.json",
                   {"missing_urdf.hand.json", "urdf", "no_such_file.urdf"}},
        BrokenCase{"zero_axis.hand.json", {"zero_axis.urdf", "joint 'f1_j1'", "axis", "zero"}},
        BrokenCase{"broken_joint.hand.json", {"broken_joint.urdf", "malformed URDF", "ghost"}},
        BrokenCase{"malformed_urdf.hand.json", {"malformed_urdf.urdf", "malformed URDF"}},
        BrokenCase{"prismatic.hand.json", {"prismatic.urdf", "joint 'f1_j2'", "prismatic"}},
        BrokenCase{"off_chain_revolute.hand.json",
                   {"off_chain_revolute.hand.json", "fingers", "'camera_mount'"}},
        BrokenCase{"does_not_exist.hand.json", {"does_not_exist.hand.json", "cannot open"}}),
    [](const ::testing::TestParamInfo<BrokenCase>& info) {
      std::string name = info.param.file;
      name = name.substr(0, name.find('.'));
      std::string out;
      bool upper = true;
      for (char ch : name) {
        if (ch == '_') {
          upper = true;
        } else {
          out += upper ? static_cast<char>(std::toupper(static_cast<unsigned char>(ch))) : ch;
          upper = false;
        }
      }
      return out;
    });

}  // namespace

// A collision mesh comes with its convex hull, scale applied; an unreadable one is an error
// naming the link.
TEST(HandLoader, RestPostureIsZeroInTheLimitsUnlessTheSidecarSaysOtherwise) {
  const HandModel plain = loadHand(kFixtures / "mini.hand.json");
  ASSERT_EQ(plain.rest_posture.size(), plain.dofCount());
  EXPECT_TRUE(plain.rest_posture.isZero());
  const HandModel rest = loadHand(kFixtures / "rest_posture.hand.json");
  EXPECT_EQ(rest.rest_posture(0), 0.0);
  EXPECT_EQ(rest.rest_posture(1), 0.75);
  // Some of the SAH's joints cannot reach 0 (their lower limits are above it): the nearer limit.
  const HandModel sah = loadHand(kRoot / "hands/schunk_sah/schunk_sah.hand.json");
  for (int k = 0; k < sah.dofCount(); ++k) {
    EXPECT_GE(sah.rest_posture(k), sah.dof_lower(k));
    EXPECT_LE(sah.rest_posture(k), sah.dof_upper(k));
    if (sah.dof_lower(k) > 0) {
      EXPECT_EQ(sah.rest_posture(k), sah.dof_lower(k));
    }
  }
}

TEST(HandLoader, CollisionMeshesCarryTheirConvexHull) {
  const fs::path dir = fs::temp_directory_path() / "prehensile_mesh_collision_hand";
  fs::remove_all(dir);
  fs::create_directories(dir);
  fs::copy_file(kFixtures / "mini.hand.json", dir / "mini.hand.json");
  std::ifstream in(kFixtures / "mini.urdf");
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string palm = "<link name=\"palm\"/>";
  const auto at = urdf.find(palm);
  ASSERT_NE(at, std::string::npos);
  urdf.replace(
      at, palm.size(),
      "<link name=\"palm\"><collision><origin xyz=\"0 0 0.5\"/><geometry><mesh filename=\"" +
          (kRoot / "tests/data/meshes/cube.obj").string() +
          "\" scale=\"2 3 4\"/></geometry></collision></link>");
  std::ofstream(dir / "mini.urdf") << urdf;
  const HandModel hand = loadHand(dir / "mini.hand.json");
  ASSERT_EQ(hand.links[0].collisions.size(), 1u);
  const LinkShape& s = hand.links[0].collisions[0];
  EXPECT_EQ(s.kind, LinkShape::Kind::kMesh);
  ASSERT_EQ(s.hull_vertices.size(), 8u);
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : s.hull_vertices) box.extend(v);
  // The fixture cube is 2 wide, centred: scaled to 4 x 6 x 8.
  EXPECT_TRUE(box.sizes().isApprox(Eigen::Vector3d(4, 6, 8), 1e-9)) << box.sizes().transpose();
  // A box's faces and edges, not its triangulation's: 6 planes, 12 edges, 12 triangles.
  ASSERT_EQ(s.hull_planes.size(), 6u);
  for (const Eigen::Vector4d& pl : s.hull_planes) {
    EXPECT_NEAR(pl.head<3>().norm(), 1.0, 1e-9);
    // Every vertex on the inner side of every face.
    for (const Eigen::Vector3d& v : s.hull_vertices) EXPECT_LE(pl.head<3>().dot(v), pl(3) + 1e-9);
  }
  EXPECT_EQ(s.hull_edges.size(), 12u);
  for (const auto& [i, j] : s.hull_edges) {
    // An edge of the box changes exactly one coordinate.
    const Eigen::Vector3d d = (s.hull_vertices[i] - s.hull_vertices[j]).cwiseAbs();
    EXPECT_EQ((d.array() > 1e-9).count(), 1) << d.transpose();
  }
  ASSERT_EQ(s.hull_triangles.size(), 12u);
  double volume = 0.0;  // outward, counter-clockwise triangles: a positive volume
  for (const Eigen::Vector3i& t : s.hull_triangles)
    volume += s.hull_vertices[t[0]].dot(s.hull_vertices[t[1]].cross(s.hull_vertices[t[2]])) / 6.0;
  EXPECT_NEAR(volume, 4.0 * 6.0 * 8.0, 1e-9);

  urdf.replace(urdf.find("cube.obj"), 8, "broken.stl");
  std::ofstream(dir / "mini.urdf") << urdf;
  try {
    loadHand(dir / "mini.hand.json");
    FAIL() << "an unreadable collision mesh must be refused";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("link 'palm' collision[0]"), std::string::npos)
        << e.what();
  }
}

// Links the solver cannot see are named once, when the hand loads; frames between coincident
// joints (the SAH's abduction links) are not.
TEST(HandLoader, LinksWithoutCollisionGeometryAreNamed) {
  EXPECT_TRUE(loadHand(kSah).warnings.empty());
  EXPECT_TRUE(loadHand(kPlanar).warnings.empty());
  const HandModel mini = loadHand(kFixtures / "mini.hand.json");
  std::string all;
  for (const std::string& w : mini.warnings) all += w + "\n";
  for (const char* link : {"'palm'", "'f1_l1'", "'f1_l2'"})
    EXPECT_NE(all.find(std::string("link ") + link + " has no collision geometry"),
              std::string::npos)
        << all;
}

}  // namespace prehensile

namespace prehensile {
namespace {

// ---- package:// URIs ----

const fs::path kHands = fs::path(PREHENSILE_DATA_DIR) / "tests/data/hands";

/// The package test hand (sah_package_uris) copied where no folder above it leads to the
/// package: a fresh temporary folder.
fs::path isolatedPackageHand() {
  const fs::path dir = fs::temp_directory_path() / "prehensile_package_uri_hand";
  fs::remove_all(dir);
  fs::create_directories(dir);
  for (const char* f : {"sah_package_uris.hand.json", "sah_package_uris.urdf"})
    fs::copy_file(kHands / "sah_package_uris" / f, dir / f);
  return dir / "sah_package_uris.hand.json";
}

std::string loadError(const fs::path& sidecar, const PackagePaths& packages) {
  try {
    loadHand(sidecar, packages);
  } catch (const std::exception& e) {
    return e.what();
  }
  return {};
}

// A URDF beside its mesh package: the sibling folder named after the package is found, and
// the hand is the one its meshes make.
TEST(PackageUri, SiblingPackageFolderIsFound) {
  const HandModel a = loadHand(kHands / "sah_package_uris/sah_package_uris.hand.json");
  const HandModel b = loadHand(kHands / "sah_metres_meshes/sah_metres_meshes.hand.json");
  ASSERT_EQ(a.links.size(), b.links.size());
  for (std::size_t l = 0; l < a.links.size(); ++l) {
    ASSERT_EQ(a.links[l].collisions.size(), b.links[l].collisions.size());
    for (std::size_t s = 0; s < a.links[l].collisions.size(); ++s) {
      EXPECT_EQ(a.links[l].collisions[s].mesh_path, b.links[l].collisions[s].mesh_path);
      EXPECT_EQ(a.links[l].collisions[s].hull_vertices.size(),
                b.links[l].collisions[s].hull_vertices.size());
    }
  }
}

// Elsewhere, the package must be named: the error says which package, where it looked and
// how to give it; --package-path (PackagePaths) and ROS_PACKAGE_PATH each find it.
TEST(PackageUri, UnknownPackageIsNamedAndCanBeGiven) {
  const fs::path sidecar = isolatedPackageHand();
  ::unsetenv("ROS_PACKAGE_PATH");
  const std::string error = loadError(sidecar, {});
  EXPECT_NE(error.find("package 'sah_metres_meshes' not found"), std::string::npos) << error;
  EXPECT_NE(error.find("--package-path sah_metres_meshes=DIR"), std::string::npos) << error;
  EXPECT_NE(error.find("ROS_PACKAGE_PATH (unset)"), std::string::npos) << error;
  EXPECT_NE(error.find("palm"), std::string::npos) << "names the link: " << error;

  PackagePaths given;
  given.packages["sah_metres_meshes"] = kHands / "sah_metres_meshes";
  EXPECT_EQ(loadError(sidecar, given), "");

  // ROS_PACKAGE_PATH holds folders of packages: a folder NAME with a package.xml below it.
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + kHands.string()).c_str(), 1);
  EXPECT_EQ(loadError(sidecar, {}), "");
  PackagePaths no_ros;
  no_ros.use_ros_package_path = false;
  EXPECT_NE(loadError(sidecar, no_ros).find("not found"), std::string::npos);
  ::unsetenv("ROS_PACKAGE_PATH");
}

TEST(PackageUri, MalformedUrisAreRefusedClearly) {
  const fs::path sidecar = isolatedPackageHand();
  const fs::path urdf = sidecar.parent_path() / "sah_package_uris.urdf";
  std::ifstream in(urdf);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  PackagePaths given;
  given.packages["sah_metres_meshes"] = kHands / "sah_metres_meshes";
  for (const auto& [bad, expected] : std::vector<std::pair<std::string, std::string>>{
           {"package://", "expected package://NAME/path"},
           {"package://sah_metres_meshes", "expected package://NAME/path"},
           {"package://sah_metres_meshes/", "expected package://NAME/path"},
           {"package://sah_metres_meshes/../../etc/passwd", "must stay inside the package"},
           {"package://sah_metres_meshes/meshes/nothing.stl", "does not exist"}}) {
    std::string t = text;
    const std::string first = "package://sah_metres_meshes/meshes/palm_visual_0.stl";
    t.replace(t.find(first), first.size(), bad);
    std::ofstream(urdf) << t;
    const std::string error = loadError(sidecar, given);
    EXPECT_NE(error.find(expected), std::string::npos) << bad << " -> " << error;
  }
}

}  // namespace
}  // namespace prehensile
