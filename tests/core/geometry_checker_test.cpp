// The independent geometry checker on hand-written solution files: known placements of the
// SAH (mm) and of the planar hand (cm) against box meshes, an ellipsoid (exact, as a mesh and
// as a superquadric), a cylinder, a concave cup and an ellipse, each with the distance or
// penetration depth it must report. Placements are computed with the
// checkers' own forward kinematics (support/urdf_model.hpp), so they follow the URDF.

#include "support/geometry_checker.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "support/urdf_model.hpp"

namespace {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;
using nlohmann::json;
using prehensile::checker::checkSolutionGeometry;
using prehensile::checker::formatGeometryReport;
using prehensile::checker::GeometryOptions;
using prehensile::checker::GeometryReport;
using prehensile::checker::Kinematics;
using prehensile::checker::SolutionGeometry;

const fs::path kRoot = PREHENSILE_DATA_DIR;
constexpr double kPi = 3.14159265358979323846;
const char* const kSahUrdf = "hands/schunk_sah/schunk_sah.urdf";
const std::vector<std::string> kSahDofs = {"thumb_j0",  "thumb_j1", "thumb_j2", "thumb_j3",
                                           "index_j1",  "index_j2", "index_j3", "middle_j1",
                                           "middle_j2", "middle_j3"};
// The SAH's zero configuration clamped into its limits (the j3 joints start at 4 degrees).
const double kJ3Min = 0.06981317007977318;

VectorXd sahRest() {
  VectorXd q = VectorXd::Zero(10);
  q[3] = q[6] = q[9] = kJ3Min;
  return q;
}

Matrix3d columns(const Vector3d& x, const Vector3d& y, const Vector3d& z) {
  Matrix3d R;
  R << x, y, z;
  return R;
}

Isometry3d frame(const Matrix3d& R, const Vector3d& t) {
  Isometry3d X = Isometry3d::Identity();
  X.linear() = R;
  X.translation() = t;
  return X;
}

/// The palm pose that puts the frame X_LF of `link` (in the link frame) at X_WF in the world.
Isometry3d palmFor(const Kinematics& kin, const std::string& link, const VectorXd& q,
                   const Isometry3d& X_LF, const Isometry3d& X_WF) {
  return X_WF * (kin.pose(link, q) * X_LF).inverse();
}

// The cylinder frame of a SAH phalanx l2: centre (33.9, 0, 0), its axis z along the link's x,
// its y the link's y (the direction the next phalanx flexes towards).
const Isometry3d kL2Cylinder =
    frame(columns(Vector3d(0, 0, -1), Vector3d(0, 1, 0), Vector3d(1, 0, 0)), Vector3d(33.9, 0, 0));

json pose(const Isometry3d& X) {
  json rows = json::array();
  for (int r = 0; r < 4; ++r) {
    rows.push_back({X.matrix()(r, 0), X.matrix()(r, 1), X.matrix()(r, 2), X.matrix()(r, 3)});
  }
  return rows;
}

json vec(const VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

json solution(const Isometry3d& X_WP, const VectorXd& q_t, const VectorXd& q_g,
              json contacts = json::array(), bool feasible = true) {
  return {{"feasible", feasible},
          {"palm_pose", pose(X_WP)},
          {"q_touching", vec(q_t)},
          {"q_grasping", vec(q_g)},
          {"contacts", contacts}};
}

json document(const std::string& urdf, const std::vector<std::string>& dofs,
              const std::string& unit, const json& object, const json& solutions) {
  return {{"format", "prehensile-solution/1"},
          {"hand", {{"description", urdf}, {"length_unit", unit}, {"dofs", dofs}}},
          {"object", object},
          {"solutions", solutions}};
}

json meshObject(const fs::path& file, double scale = 1.0) {
  return {{"type", "mesh"}, {"file", file.string()}, {"scale", scale}};
}

class GeometryChecker : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("prehensile_geometry_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  GeometryReport check(const json& doc, const GeometryOptions& options = {}) {
    const fs::path path = dir_ / "solution.json";
    std::ofstream(path) << doc.dump(1);
    const GeometryReport r = checkSolutionGeometry(path, kRoot, options);
    SCOPED_TRACE(formatGeometryReport(r));
    for (const auto& f : r.failures) EXPECT_NE(f.check, "file") << f.detail;
    return r;
  }

  GeometryReport checkSah(const json& object, const json& solutions,
                          const GeometryOptions& options = {}) {
    return check(document(kSahUrdf, kSahDofs, "mm", object, solutions), options);
  }

  /// An ellipsoid as a closed OBJ mesh (own tessellation), semi-axes a, b, c.
  fs::path writeEllipsoidObj(const Vector3d& axes, int nu, int nv) {
    const fs::path path = dir_ / "ellipsoid.obj";
    std::ofstream out(path);
    const auto p = [&](double u, double w) {
      return Vector3d(axes.x() * std::cos(u) * std::sin(w), axes.y() * std::sin(u) * std::sin(w),
                      axes.z() * std::cos(w));
    };
    const auto put = [&](const Vector3d& v) {
      out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
    };
    out.precision(12);
    put(p(0, 0));
    for (int j = 1; j < nv; ++j) {
      for (int i = 0; i < nu; ++i) put(p(2 * kPi * i / nu, kPi * j / nv));
    }
    put(p(0, kPi));
    const int last = 1 + (nv - 1) * nu + 1;  // 1-based
    const auto idx = [&](int i, int j) { return 2 + (j - 1) * nu + (i % nu); };
    for (int i = 0; i < nu; ++i) out << "f 1 " << idx(i, 1) << ' ' << idx(i + 1, 1) << '\n';
    for (int j = 1; j < nv - 1; ++j) {
      for (int i = 0; i < nu; ++i) {
        out << "f " << idx(i, j) << ' ' << idx(i, j + 1) << ' ' << idx(i + 1, j + 1) << '\n';
        out << "f " << idx(i, j) << ' ' << idx(i + 1, j + 1) << ' ' << idx(i + 1, j) << '\n';
      }
    }
    for (int i = 0; i < nu; ++i) {
      out << "f " << last << ' ' << idx(i + 1, nv - 1) << ' ' << idx(i, nv - 1) << '\n';
    }
    return path;
  }

  fs::path dir_;
  Kinematics sah_{kRoot / kSahUrdf, kSahDofs};
};

const prehensile::checker::LinkDistance& linkOf(const SolutionGeometry& g,
                                                const std::string& link) {
  for (const auto& l : g.links) {
    if (l.link == link) return l;
  }
  ADD_FAILURE() << "no link " << link;
  static const prehensile::checker::LinkDistance kNone;
  return kNone;
}

bool names(const GeometryReport& r, const std::string& check, const std::string& link) {
  for (const auto& f : r.failures) {
    if (f.check == check && (f.link == link || f.other == link)) return true;
  }
  return false;
}

// The palm box (30 x 90 x 110 at (10.7, 0, 80) in the palm frame) with its front face
// (palm x = -4.3) parallel to the large box's +y face (y = 30) and `gap` from it, the palm
// lying across the box's 100 mm width: palm x -> world y, palm y -> world z, palm z -> x.
Isometry3d palmFacingTheBox(double gap) {
  return frame(columns(Vector3d(0, 1, 0), Vector3d(0, 0, 1), Vector3d(1, 0, 0)),
               Vector3d(-80.0, 30.0 + gap + 4.3, 0.0));
}

// The box mesh is convex, so its depth is exact; the sample estimate (every mesh treated as
// non-convex) must agree here, a face pressed flat into a face.
TEST_F(GeometryChecker, PalmSunkIntoTheLargeBoxReadsItsDepth) {
  const VectorXd q = sahRest();
  const json object = meshObject(kRoot / "tests/data/meshes/large_box.obj");
  const json sols = json::array({solution(palmFacingTheBox(-18.0), q, q)});
  GeometryOptions estimate;
  estimate.convex_meshes = false;
  for (const auto& options : {GeometryOptions{}, estimate}) {
    const GeometryReport r = checkSah(object, sols, options);
    ASSERT_EQ(r.solutions.size(), 1u) << formatGeometryReport(r);
    const SolutionGeometry& g = r.solutions[0];
    EXPECT_NEAR(linkOf(g, "palm").touching, -18.0, options.convex_meshes ? 1e-6 : 0.5)
        << formatGeometryReport(r);
    EXPECT_NEAR(linkOf(g, "palm").grasping, -18.0, 0.5);
    EXPECT_NEAR(g.min_touching, -18.0, 0.5);
    EXPECT_EQ(g.link_touching, "palm");
    EXPECT_TRUE(names(r, "hand-object touching", "palm"));
    EXPECT_TRUE(names(r, "hand-object grasping", "palm"));
  }
  const GeometryReport r = checkSah(object, sols);
  // The SAH spans about 270 mm at rest: the default tolerance is 1e-3 of that.
  EXPECT_GT(r.hand_size, 200.0);
  EXPECT_LT(r.hand_size, 350.0);
  EXPECT_DOUBLE_EQ(r.tolerance, 1e-3 * r.hand_size);
}

TEST_F(GeometryChecker, PalmClearOfTheLargeBoxReadsTheGap) {
  const VectorXd q = sahRest();
  const GeometryReport r = checkSah(meshObject(kRoot / "tests/data/meshes/large_box.obj"),
                                    json::array({solution(palmFacingTheBox(5.0), q, q)}));
  ASSERT_EQ(r.solutions.size(), 1u);
  EXPECT_NEAR(linkOf(r.solutions[0], "palm").touching, 5.0, 1e-6) << formatGeometryReport(r);
  EXPECT_NEAR(r.solutions[0].min_touching, 5.0, 1e-6);
  EXPECT_TRUE(r.failures.empty()) << formatGeometryReport(r);
}

TEST_F(GeometryChecker, ToleranceIsAParameter) {
  const VectorXd q = sahRest();
  const json object = meshObject(kRoot / "tests/data/meshes/large_box.obj");
  const json sols = json::array({solution(palmFacingTheBox(-0.5), q, q)});
  EXPECT_TRUE(names(checkSah(object, sols), "hand-object touching", "palm"));
  GeometryOptions loose;
  loose.tolerance = 1.0;
  const GeometryReport r = checkSah(object, sols, loose);
  EXPECT_DOUBLE_EQ(r.tolerance, 1.0);
  EXPECT_TRUE(r.failures.empty()) << formatGeometryReport(r);
  EXPECT_NEAR(r.solutions[0].min_touching, -0.5, 0.05);
}

TEST_F(GeometryChecker, OnlyFeasibleSolutionsAreChecked) {
  const VectorXd q = sahRest();
  const GeometryReport r =
      checkSah(meshObject(kRoot / "tests/data/meshes/large_box.obj"),
               json::array({solution(palmFacingTheBox(5.0), q, q),
                            solution(palmFacingTheBox(-30.0), q, q, json::array(), false)}));
  ASSERT_EQ(r.solutions.size(), 1u);
  EXPECT_EQ(r.solutions[0].solution, 0);
  EXPECT_TRUE(r.failures.empty()) << formatGeometryReport(r);
}

// index_l2 lying across the top face of a 20 mm cube (cube.obj, side 2, scaled 10), its axis
// 14 mm above the centre: 5 mm of the 9 mm cylinder sinks into the face; the next phalanx
// flexes up and away, the palm lies 44 mm behind the cube.
TEST_F(GeometryChecker, PhalanxThroughTheObjectNamesItsLink) {
  VectorXd q = sahRest();
  q[6] = 1.3;  // index_j3 (and j4) flexed
  // The cylinder's axis (z) along world +x, its y (the flexion side) up.
  const Isometry3d X_WF =
      frame(columns(Vector3d(0, 1, 0), Vector3d(0, 0, 1), Vector3d(1, 0, 0)), Vector3d(0, 0, 14));
  const Isometry3d X_WP = palmFor(sah_, "index_l2", q, kL2Cylinder, X_WF);
  GeometryOptions estimate;
  estimate.convex_meshes = false;
  for (const auto& options : {GeometryOptions{}, estimate}) {
    const GeometryReport r = checkSah(meshObject(kRoot / "tests/data/meshes/cube.obj", 10.0),
                                      json::array({solution(X_WP, q, q)}), options);
    ASSERT_EQ(r.solutions.size(), 1u);
    const SolutionGeometry& g = r.solutions[0];
    EXPECT_NEAR(linkOf(g, "index_l2").touching, -5.0, options.convex_meshes ? 1e-6 : 0.05)
        << formatGeometryReport(r);
    EXPECT_TRUE(names(r, "hand-object touching", "index_l2"));
    EXPECT_TRUE(names(r, "hand-object grasping", "index_l2"));
    for (const auto& f : r.failures) EXPECT_EQ(f.link, "index_l2") << f.detail;
    EXPECT_EQ(g.link_touching, "index_l2");
  }
}

// The sample estimate on a mesh (its convexity not used), and on a superquadric of exponents
// (1, 1) (tessellated), against the exact depth of the same ellipsoid (support functions): index_l2
// sunk 6 mm into the side of a 50 x 30 x 95 ellipsoid, tilted 0.4 rad in its tangent plane, the
// finger straight (index_l3 enters the surface too), the palm on its far side from the ellipsoid.
TEST_F(GeometryChecker, MeshDepthAgreesWithTheExactOneOnAnEllipsoid) {
  const Vector3d axes(50, 30, 95);
  const VectorXd q = sahRest();
  const Matrix3d R = Eigen::AngleAxisd(0.4, Vector3d::UnitY()).toRotationMatrix() *
                     columns(Vector3d(-1, 0, 0), Vector3d(0, -1, 0), Vector3d(0, 0, 1));
  const Isometry3d X_WP =
      palmFor(sah_, "index_l2", q, kL2Cylinder, frame(R, Vector3d(0, 30 + 9 - 6, 0)));
  const json sols = json::array({solution(X_WP, q, q)});
  const GeometryReport exact = checkSah({{"type", "ellipsoid"}, {"semi_axes", {50, 30, 95}}}, sols);
  GeometryOptions estimate;
  estimate.convex_meshes = false;
  const GeometryReport mesh =
      checkSah(meshObject(writeEllipsoidObj(axes, 256, 128)), sols, estimate);
  const GeometryReport quadric = checkSah(
      {{"type", "superquadric"}, {"semi_axes", {50, 30, 95}}, {"exponents", {1, 1}}}, sols);
  ASSERT_EQ(exact.solutions.size(), 1u);
  ASSERT_EQ(mesh.solutions.size(), 1u);
  ASSERT_EQ(quadric.solutions.size(), 1u);
  const double d_exact = linkOf(exact.solutions[0], "index_l2").touching;
  EXPECT_LT(d_exact, -5.0) << formatGeometryReport(exact);
  EXPECT_GT(d_exact, -6.5);
  EXPECT_LT(linkOf(exact.solutions[0], "index_l3").touching, -1.0);
  // Every link, penetrating or not.
  for (const auto& l : exact.solutions[0].links) {
    EXPECT_NEAR(linkOf(mesh.solutions[0], l.link).touching, l.touching, 0.1)
        << l.link << "\n"
        << formatGeometryReport(mesh);
    EXPECT_NEAR(linkOf(quadric.solutions[0], l.link).touching, l.touching, 0.1)
        << l.link << "\n"
        << formatGeometryReport(quadric);
  }
}

// Parallel cylinders: the index finger, straight, pointing down along the side of the
// cylinder object (radius 30) with its axis 35 from the object's: each phalanx sinks
// r_phalanx + 30 - 35 into it, exactly (index_l2 9, index_l3 8.5, index_l4 10).
TEST_F(GeometryChecker, PhalangesAlongACylinderObjectReadExactDepths) {
  const VectorXd q = sahRest();
  // Cylinder frame of index_l2: its axis down, its y (the flexion side) towards the object.
  const Isometry3d X_WF = frame(columns(Vector3d(1, 0, 0), Vector3d(0, -1, 0), Vector3d(0, 0, -1)),
                                Vector3d(0, 35, 115 - 33.9));
  const Isometry3d X_WP = palmFor(sah_, "index_l2", q, kL2Cylinder, X_WF);
  const GeometryReport r = checkSah({{"type", "cylinder"}, {"radius", 30}, {"length", 190}},
                                    json::array({solution(X_WP, q, q)}));
  ASSERT_EQ(r.solutions.size(), 1u);
  const SolutionGeometry& g = r.solutions[0];
  // The j3 joints start at 4 degrees, which tilts l3 and l4 slightly towards the object.
  EXPECT_NEAR(linkOf(g, "index_l2").touching, -4.0, 1e-6) << formatGeometryReport(r);
  EXPECT_NEAR(linkOf(g, "index_l3").touching, -3.5, 2.5);
  EXPECT_LT(linkOf(g, "index_l4").touching, linkOf(g, "index_l3").touching);
  EXPECT_TRUE(names(r, "hand-object touching", "index_l2"));
  EXPECT_GT(linkOf(g, "palm").touching, 0.0);
}

// index_l4 pressed 3 mm into the cube's top face, the finger pointing straight down.
class FingertipInTheCube : public GeometryChecker {
 protected:
  void run(const json& contact) {
    const VectorXd q = sahRest();
    const Isometry3d X_WL4 =
        frame(columns(Vector3d(0, 0, -1), Vector3d(0, 1, 0), Vector3d(1, 0, 0)),
              Vector3d(0, 0, 10 - 3 + 29.5));
    const Isometry3d X_WP = palmFor(sah_, "index_l4", q, Isometry3d::Identity(), X_WL4);
    report_ = checkSah(meshObject(kRoot / "tests/data/meshes/cube.obj", 10.0),
                       json::array({solution(X_WP, q, q, json::array({contact}))}));
  }
  GeometryReport report_;
};

TEST_F(FingertipInTheCube, AFixedFingertipPointMayPressIn) {
  run({{"finger", "index"}, {"link", "index_l4"}, {"local_point", {29.5, 0, 0}}});
  EXPECT_TRUE(report_.failures.empty()) << formatGeometryReport(report_);
  // What is left of the tip (its cylinder up to 20 mm from the contact) stays 17 mm clear.
  EXPECT_NEAR(linkOf(report_.solutions.at(0), "index_l4").touching, 17.0, 1e-3)
      << formatGeometryReport(report_);
}

TEST_F(FingertipInTheCube, ARoundedPadCountsWholeAtTouchingOnly) {
  run({{"finger", "index"},
       {"link", "index_l4"},
       {"local_point", {29.5, 0, 0}},
       {"beta", {0.0, 0.0}}});
  EXPECT_TRUE(names(report_, "hand-object touching", "index_l4")) << formatGeometryReport(report_);
  EXPECT_FALSE(names(report_, "hand-object grasping", "index_l4"));
  EXPECT_NEAR(linkOf(report_.solutions.at(0), "index_l4").touching, -3.0, 0.05);
}

TEST_F(FingertipInTheCube, WithoutTheContactTheWholeTipCounts) {
  run({{"finger", "index"}, {"link", "index_l3"}, {"local_point", {30, 0, 0}}});
  EXPECT_TRUE(names(report_, "hand-object touching", "index_l4"));
  EXPECT_TRUE(names(report_, "hand-object grasping", "index_l4"));
}

// The cup is concave: a fingertip inside its cavity is clear of it (the winding test must
// not call the cavity inside), 10 mm above the inside bottom.
TEST_F(GeometryChecker, FingertipInsideTheCupsCavityIsClear) {
  VectorXd q = sahRest();
  q[8] = q[9] = 1.3;  // the middle finger curled up, clear of the rim
  const Isometry3d X_WL4 = frame(columns(Vector3d(0, 0, -1), Vector3d(0, 1, 0), Vector3d(1, 0, 0)),
                                 Vector3d(0, 0, -20 + 19.5));
  const Isometry3d X_WP = palmFor(sah_, "index_l4", q, Isometry3d::Identity(), X_WL4);
  const GeometryReport r = checkSah(meshObject(kRoot / "tests/data/meshes/cup.obj"),
                                    json::array({solution(X_WP, q, q)}));
  ASSERT_EQ(r.solutions.size(), 1u);
  // The 10 mm tip sphere at (0, 0, -20), the inside bottom at z = -40; the 64-gon wall
  // (radius 35, chords 0.04 mm inside) is farther.
  EXPECT_NEAR(linkOf(r.solutions[0], "index_l4").touching, 10.0, 1e-3) << formatGeometryReport(r);
  EXPECT_TRUE(r.failures.empty()) << formatGeometryReport(r);
}

// Two fingers crossing: the index and the middle finger (bases 40 mm apart) both spread
// 15 degrees towards each other, their middle phalanges flexed: the index (the longer one
// sideways) passes through the middle finger. Spread away from each other they are clear.
TEST_F(GeometryChecker, FingersCrossingEachOtherAreASelfCollision) {
  const Isometry3d far = frame(Matrix3d::Identity(), Vector3d(0, 0, 500));
  const json object = meshObject(kRoot / "tests/data/meshes/large_box.obj");
  VectorXd crossed = sahRest();
  crossed[4] = 0.26;   // index_j1
  crossed[7] = -0.26;  // middle_j1
  VectorXd apart = crossed;
  apart[4] = -0.26;
  apart[7] = 0.26;
  const GeometryReport r =
      checkSah(object, json::array({solution(far, crossed, apart), solution(far, apart, apart)}));
  ASSERT_EQ(r.solutions.size(), 2u);
  EXPECT_FALSE(r.self_pairs.empty());
  bool index_middle = false;
  for (const auto& f : r.failures) {
    EXPECT_EQ(f.solution, 0) << f.detail;
    EXPECT_EQ(f.check, "self-collision touching") << f.detail;
    index_middle |= f.link.rfind("index_", 0) == 0 && f.other.rfind("middle_", 0) == 0;
  }
  EXPECT_TRUE(index_middle) << formatGeometryReport(r);
  EXPECT_LT(r.solutions[0].min_self, -1.0);
  EXPECT_GT(r.solutions[1].min_self, 0.0);
  EXPECT_EQ(r.solutions[0].self_configuration, "touching");
}

// The planar hand (cm) against the ellipse (0.8, 0.7) as a prism: f1's proximal phalanx
// (radius 0.05) lies across the top of the ellipse, 0.02 into it.
TEST_F(GeometryChecker, PlanarPhalanxAcrossTheEllipse) {
  const std::vector<std::string> dofs = {"f1_j1", "f1_j2", "f2_j1", "f2_j2"};
  // Palm y -> world x, palm x -> world -y: f1's base (palm (1, 0)) at (-0.5, 0.73).
  const Isometry3d X_WP = frame(columns(Vector3d(0, -1, 0), Vector3d(1, 0, 0), Vector3d(0, 0, 1)),
                                Vector3d(-0.5, 1.73, 0));
  const VectorXd q = VectorXd::Zero(4);
  const GeometryReport r = check(document("hands/planar_two_finger/planar_two_finger.urdf", dofs,
                                          "cm", {{"type", "ellipse"}, {"semi_axes", {0.8, 0.7}}},
                                          json::array({solution(X_WP, q, q)})));
  ASSERT_EQ(r.solutions.size(), 1u);
  EXPECT_NEAR(linkOf(r.solutions[0], "f1_l1").touching, -0.02, 1e-4) << formatGeometryReport(r);
  EXPECT_TRUE(names(r, "hand-object touching", "f1_l1"));
  for (const auto& f : r.failures) EXPECT_EQ(f.link, "f1_l1") << f.detail;
  EXPECT_GT(linkOf(r.solutions[0], "f1_l2").touching, 0.0);
}

TEST_F(GeometryChecker, AnUnreadableFileIsAFailure) {
  const GeometryReport r = checkSolutionGeometry(dir_ / "missing.json", kRoot);
  ASSERT_EQ(r.failures.size(), 1u);
  EXPECT_EQ(r.failures[0].check, "file");
  const fs::path bad = dir_ / "bad.json";
  std::ofstream(bad)
      << document(kSahUrdf, kSahDofs, "mm", {{"type", "torus"}}, json::array()).dump();
  const GeometryReport t = checkSolutionGeometry(bad, kRoot);
  ASSERT_EQ(t.failures.size(), 1u);
  EXPECT_NE(t.failures[0].detail.find("torus"), std::string::npos);
}

}  // namespace
