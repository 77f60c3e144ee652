// FCL clearance against mesh objects; hand self-clearance; the case the paper's test misses.
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <numbers>
#include <random>

#include "prehensile/core/clearance/clearance.hpp"
#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"
#include "prehensile/core/object/mesh.hpp"
#include "prehensile/core/object/mesh_surface.hpp"

namespace prehensile {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = PREHENSILE_DATA_DIR;

HandModel sah() { return loadHand(kRoot / "hands/schunk_sah/schunk_sah.hand.json"); }

std::shared_ptr<const MeshSurface> mug() {
  MeshObjectSpec spec;
  spec.file = kRoot / "objects/mug/mug.stl";
  spec.regions = {{"wall", {0, -32, 45}, 15.0}};
  return loadMeshSurface(spec);
}

Eigen::VectorXd randomQ(const HandModel& hand, std::mt19937& rng) {
  Eigen::VectorXd q(hand.dofCount());
  for (int i = 0; i < hand.dofCount(); ++i)
    q(i) = std::uniform_real_distribution<double>(hand.dof_lower(i), hand.dof_upper(i))(rng);
  return q;
}

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
}

TEST(MeshClearance, AgreesWithParametricEllipsoid) {
  // A fine ellipsoid mesh and the FCL ellipsoid primitive give the same clearances (to the
  // mesh's sagitta) wherever the hand is apart from the object.
  const HandModel hand = sah();
  auto e = makeParametricSurface("ellipsoid", {{"semi_axes", {60, 40, 20}}});
  Mesh m;
  const TriangleMesh t = e->tessellate(256);
  m.vertices = t.vertices;
  m.triangles = t.triangles;
  repairMesh(m, 1e-9);
  auto field = std::make_shared<const MeshDistanceField>(std::move(m));
  const MeshSurface mesh(field, MeshObjectSpec{"", "ellipsoid", 1.0, {{"a", {60, 0, 0}, 5}}});
  const ClearanceChecker exact(hand, *e), meshed(hand, mesh);
  HandState st(hand);
  std::mt19937 rng(11);
  int compared = 0;
  for (int k = 0; k < 40; ++k) {
    forwardKinematics(hand, randomQ(hand, rng), st);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = randomRotation(rng);
    X.translation() = Eigen::Vector3d(std::uniform_real_distribution<double>(-80, 80)(rng),
                                      std::uniform_real_distribution<double>(-80, 80)(rng), 60);
    const ClearanceResult a = exact.compute(st, X), b = meshed.compute(st, X);
    ASSERT_EQ(a.links.size(), b.links.size());
    for (std::size_t l = 0; l < a.links.size(); ++l) {
      if (a.links[l].distance < 1.0) continue;  // penetration depths are estimates on meshes
      EXPECT_NEAR(a.links[l].distance, b.links[l].distance, 0.05);
      ++compared;
    }
    if (a.min_distance < -2.0) {
      EXPECT_LT(b.min_distance, 0.0) << "penetration missed";
    }
  }
  EXPECT_GT(compared, 100);
}

TEST(MeshClearance, SameDistancesAsFclOnTheMeshModel) {
  // The checker's own branch and bound (mesh box tree, core-capsule and slab bounds, closed
  // forms and GJK) against plain fcl::distance on an FCL BVHModel of the same mesh, link by
  // link (whole shapes), wherever the hand is apart from the mug: same exact distances.
  const HandModel hand = sah();
  const auto object = mug();
  const ClearanceChecker checker(hand, *object);
  const Mesh& mesh = object->field()->mesh();
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Triangle> triangles;
  for (const Eigen::Vector3i& t : mesh.triangles)
    triangles.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                           static_cast<std::size_t>(t[2]));
  model->beginModel();
  model->addSubModel(mesh.vertices, triangles);
  model->endModel();
  auto geometry = [](const LinkShape& s) -> std::shared_ptr<fcl::CollisionGeometryd> {
    switch (s.kind) {
      case LinkShape::Kind::kBox:
        return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
      case LinkShape::Kind::kCylinder:
        return std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.y());
      case LinkShape::Kind::kSphere:
        return std::make_shared<fcl::Sphered>(s.size.x());
      case LinkShape::Kind::kCapsule:
        return std::make_shared<fcl::Capsuled>(s.size.x(), s.size.y());
      case LinkShape::Kind::kMesh:
        break;
    }
    return nullptr;
  };
  ClearanceRequest whole;
  whole.tip_exclusion_radius = 0.0;
  whole.include_hand_pairs = false;
  HandState st(hand);
  std::mt19937 rng(8);
  int compared = 0;
  double worst = 0.0;
  for (int k = 0; k < 60; ++k) {
    forwardKinematics(hand, randomQ(hand, rng), st);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = randomRotation(rng);
    std::normal_distribution<double> n;
    const Eigen::Vector3d dir = Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
    X.translation() = Eigen::Vector3d(0, 0, 40) + (60 + 2.0 * k) * dir;
    const ClearanceResult r = checker.compute(st, X, whole);
    for (const LinkClearance& lc : r.links) {
      double expected = std::numeric_limits<double>::infinity();
      for (const LinkShape& s : hand.links[static_cast<std::size_t>(lc.link)].collisions) {
        const auto g = geometry(s);
        if (!g) continue;
        fcl::DistanceRequestd request;
        fcl::DistanceResultd result;
        fcl::distance(g.get(), X * st.X_PL[static_cast<std::size_t>(lc.link)] * s.X_LS, model.get(),
                      fcl::Transform3d::Identity(), request, result);
        expected = std::min(expected, result.min_distance);
      }
      if (expected <= 0.0 || lc.distance <= 0.0) {
        // In contact for one, then at most touching for the other.
        EXPECT_LT(std::min(expected, lc.distance), 1e-6) << "link " << lc.link;
        continue;
      }
      EXPECT_NEAR(lc.distance, expected, 1e-5) << "link " << lc.link;
      worst = std::max(worst, std::abs(lc.distance - expected));
      ++compared;
    }
  }
  EXPECT_GT(compared, 300);
  std::printf(
      "[ mesh     ] %d link distances compared with fcl::distance, largest difference "
      "%.2g mm\n",
      compared, worst);
}

TEST(MeshClearance, PhalanxThroughHandleCaughtWhereJointOriginTestPasses) {
  // The paper's test (3): every joint origin of the finger on the outer side of the tangent
  // plane at its contact. It tests points, so a phalanx whose axis passes just outside the
  // plane while its body (radius about 8 mm) cuts the object passes it, as does one crossing
  // the mug's handle, which stands outside the tangent planes of the wall next to it.
  // Search: the index fingertip touches the mug wall next to the handle; keep configurations
  // whose joint origins all pass the plane test but whose phalanges (tip excluded) FCL finds
  // in the mug.
  const HandModel hand = sah();
  const auto object = mug();
  const ClearanceChecker checker(hand, *object);
  const int index = hand.findFinger("index");
  ASSERT_GE(index, 0);
  const Finger& finger = hand.fingers[static_cast<std::size_t>(index)];
  const double theta = 30.0 * std::numbers::pi / 180;  // the handle is at 0 deg (+x)
  const Eigen::Vector3d c(32 * std::cos(theta), 32 * std::sin(theta), 42);
  const Eigen::Vector3d n(std::cos(theta), std::sin(theta), 0);
  HandState st(hand);
  std::mt19937 rng(5);
  int caught = 0;
  for (int k = 0; k < 10000 && caught == 0; ++k) {
    forwardKinematics(hand, randomQ(hand, rng), st);
    const Eigen::Isometry3d X_PT = st.X_PL[static_cast<std::size_t>(finger.tip_link)];
    const Eigen::Vector3d tip_P = X_PT * finger.contact.p_T;
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = randomRotation(rng);
    X.translation() = c - X.linear() * tip_P;
    // Fingertip pointing into the wall, as alignment (2) would have it.
    if ((X.linear() * X_PT.linear() * finger.contact.n_T).dot(-n) < 0.7) continue;
    bool plane_test = true;
    for (int l : finger.links) {
      if ((X * st.X_PL[static_cast<std::size_t>(l)].translation() - c).dot(n) < 0.0)
        plane_test = false;
    }
    if (!plane_test) continue;
    ClearanceRequest request;
    request.include_palm = false;
    const ClearanceResult r = checker.compute(st, X, request);
    for (const LinkClearance& lc : r.links) {
      bool on_index = false;
      for (int l : finger.links) on_index |= l == lc.link;
      // The joint origins are outside but the phalanx, thick around its axis, is not.
      if (on_index && lc.distance < -1.0 && lc.link != finger.tip_link) ++caught;
    }
  }
  EXPECT_GT(caught, 0) << "no configuration found where the plane test misses a cut";
}

TEST(MeshClearance, HandPairs) {
  const HandModel hand = sah();
  const auto object = mug();
  const ClearanceChecker checker(hand, *object);
  HandState st(hand);
  forwardKinematics(hand, Eigen::VectorXd::Zero(hand.dofCount()), st);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, 0, 300);
  const ClearanceResult r = checker.compute(st, X);
  EXPECT_FALSE(r.hand_pairs.empty());
  EXPECT_GT(r.min_finger_finger, 0.0);
  EXPECT_TRUE(std::isfinite(r.min_finger_finger));
  double lowest = 1e300;
  for (const LinkPairClearance& p : r.hand_pairs)
    if (p.kind == LinkPairClearance::Kind::kFingerFinger) lowest = std::min(lowest, p.distance);
  EXPECT_DOUBLE_EQ(lowest, r.min_finger_finger);
  // Some reachable configuration makes two fingers collide, and it is reported negative.
  std::mt19937 rng(2);
  double worst = 1e300;
  for (int k = 0; k < 3000 && worst >= 0.0; ++k) {
    forwardKinematics(hand, randomQ(hand, rng), st);
    worst = std::min(worst, checker.compute(st, X).min_finger_finger);
  }
  EXPECT_LT(worst, 0.0);
  ClearanceRequest off;
  off.include_hand_pairs = false;
  EXPECT_TRUE(checker.compute(st, X, off).hand_pairs.empty());
}

TEST(MeshClearance, ShallowFaceToFaceOverlapReadsItsDepth) {
  // The SAH's palm box (30 x 90 x 110 mm) pressed flat into a face of the 100 x 60 x 190 mm
  // box mesh: the reported distance is minus the depth, down to depths far below the
  // clearance tolerance (0.27 mm for this hand), never a clamped 0. Into the object's +x
  // face (60 x 190 mm: the palm face runs over its edges) and its +y face (100 x 190 mm: the
  // whole palm face is inside it), flat and tilted by a degree.
  const HandModel hand = sah();
  MeshObjectSpec spec;
  spec.file = kRoot / "tests/data/meshes/large_box.obj";
  spec.regions = {{"side", {50, 0, 0}, 20.0}};
  const auto object = loadMeshSurface(spec);
  const Eigen::Vector3d half(50.0, 30.0, 95.0);
  const ClearanceChecker checker(hand, *object);
  HandState st(hand);
  forwardKinematics(hand, Eigen::VectorXd::Zero(hand.dofCount()), st);
  ClearanceRequest palm_only;
  palm_only.include_hand_pairs = false;
  // Palm frame: the box spans x in [-4.3, 25.7], y in [-45, 45], z in [25, 135]; its front
  // face (x = -4.3, normal -x) is the one pressed in.
  const Eigen::Vector3d face_centre(-4.3, 0.0, 80.0);
  const double rad = std::numbers::pi / 180.0;
  for (const int axis : {0, 1})
    for (const double tilt : {0.0, 1.0})
      for (const double depth : {0.02, 0.12, 0.5, 3.0}) {
        SCOPED_TRACE(testing::Message() << "object face " << (axis == 0 ? "+x" : "+y") << ", tilt "
                                        << tilt << " deg, depth " << depth);
        // Palm -x onto the object's -axis direction; then tilted about the world z.
        const Eigen::Matrix3d onto =
            axis == 0 ? Eigen::Matrix3d::Identity()
                      : Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ())
                            .toRotationMatrix();
        Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
        X.linear() = Eigen::AngleAxisd(tilt * rad, Eigen::Vector3d::UnitZ()) * onto;
        Eigen::Vector3d at = Eigen::Vector3d::Zero();
        at(axis) = half(axis) - depth;
        X.translation() = at - X.linear() * face_centre;
        // The depth of a shallow face-to-face overlap is the deepest point of the palm's
        // front face over the object's face (along the object's face normal): sampled.
        double expected = -std::numeric_limits<double>::infinity();
        for (int i = 0; i <= 400; ++i)
          for (int j = 0; j <= 400; ++j) {
            const Eigen::Vector3d p =
                X * Eigen::Vector3d(-4.3, -45.0 + 90.0 * i / 400, 25.0 + 110.0 * j / 400);
            bool over = true;
            for (int d = 0; d < 3; ++d)
              if (d != axis) over &= std::abs(p(d)) <= half(d);
            if (over) expected = std::max(expected, half(axis) - p(axis));
          }
        ASSERT_GT(expected, 0.0);
        const ClearanceResult r = checker.compute(st, X, palm_only);
        double palm = std::numeric_limits<double>::infinity();
        for (const LinkClearance& lc : r.links)
          if (lc.link == 0) palm = lc.distance;
        ASSERT_TRUE(std::isfinite(palm));
        EXPECT_NEAR(palm, -expected, 0.01 + 0.05 * expected);
      }
}

}  // namespace
}  // namespace prehensile
