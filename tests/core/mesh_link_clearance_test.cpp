// Links whose collision geometry is a mesh: the clearance post-check measures each mesh as its
// convex hull. The SAH with primitives (mm) against the same hand in metres with every shape
// a mesh inscribed in its primitive (tests/data/hands/sah_metres_meshes): the same distances
// to within the meshes' sagitta, apart and overlapping, for every kind of object.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <memory>
#include <random>
#include <string>

#include "prehensile/core/clearance/clearance.hpp"
#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"
#include "prehensile/core/object/mesh_surface.hpp"

namespace prehensile {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = PREHENSILE_DATA_DIR;

/// Largest gap between a primitive and the mesh inscribed in it (scripts/
/// generate_test_hands.py): a twice subdivided icosphere lies up to 1.8 % of its radius
/// (10 mm) inside its sphere, a 32-sided prism 0.5 % inside its cylinder.
constexpr double kSagittaMm = 0.2;
/// Distances compared: where clearance decides feasibility. Farther, GJK's convergence on a
/// polytope leaves errors of a few tenths of a per cent (0.2 mm at 60 mm).
constexpr double kNear = 20.0;
/// GJK's distance tolerance, 1e-6 of the hand unit: 1e-3 mm for the hand in metres.
constexpr double kGjkMm = 2e-3;

struct Pair {
  std::string name;
  std::shared_ptr<const ParametricSurface> mm, m;
};

using ObjectParameters = std::vector<std::pair<std::string, std::vector<double>>>;

std::vector<Pair> objects() {
  std::vector<Pair> out;
  auto both = [&](const std::string& name, const std::string& type, const ObjectParameters& mm,
                  const ObjectParameters& m) {
    out.push_back({name, makeParametricSurface(type, mm), makeParametricSurface(type, m)});
  };
  both("ellipsoid", "ellipsoid", {{"semi_axes", {50, 30, 70}}},
       {{"semi_axes", {0.05, 0.03, 0.07}}});
  both("sphere", "sphere", {{"radius", {40}}}, {{"radius", {0.04}}});
  both("cylinder", "cylinder", {{"radius", {30}}, {"length", {150}}},
       {{"radius", {0.03}}, {"length", {0.15}}});
  both("superquadric", "superquadric", {{"semi_axes", {40, 30, 60}}, {"exponents", {0.5, 0.5}}},
       {{"semi_axes", {0.04, 0.03, 0.06}}, {"exponents", {0.5, 0.5}}});
  MeshObjectSpec spec;
  spec.file = kRoot / "tests/data/meshes/large_box.obj";
  spec.regions = {{"side", {0, 30, 0}, 20.0}};
  std::shared_ptr<const ParametricSurface> box_mm = loadMeshSurface(spec);
  spec.scale = 0.001;
  spec.regions = {{"side", {0, 0.03, 0}, 0.02}};
  out.push_back({"mesh box", box_mm, loadMeshSurface(spec)});
  return out;
}

TEST(MeshLinkClearance, HullsMeasureAsThePrimitivesTheyApproximate) {
  const HandModel hand_mm = loadHand(kRoot / "hands/schunk_sah/schunk_sah.hand.json");
  const HandModel hand_m =
      loadHand(kRoot / "tests/data/hands/sah_metres_meshes/sah_metres_meshes.hand.json");
  ASSERT_EQ(hand_mm.links.size(), hand_m.links.size());
  for (const Link& l : hand_m.links)
    for (const LinkShape& s : l.collisions) {
      ASSERT_EQ(s.kind, LinkShape::Kind::kMesh) << l.name;
      ASSERT_FALSE(s.hull_triangles.empty()) << l.name;
    }
  ClearanceRequest whole;  // the tip cuts differ for spheres (see the second test)
  whole.tip_exclusion_radius = 0.0;
  HandState st_mm(hand_mm), st_m(hand_m);
  std::mt19937 rng(5);
  for (const Pair& object : objects()) {
    SCOPED_TRACE(object.name);
    const ClearanceChecker c_mm(hand_mm, *object.mm), c_m(hand_m, *object.m);
    int apart = 0, overlapping = 0, pairs = 0;
    for (int k = 0; k < 40; ++k) {
      Eigen::VectorXd q(hand_mm.dofCount());
      for (int i = 0; i < q.size(); ++i)
        q(i) =
            std::uniform_real_distribution<double>(hand_mm.dof_lower(i), hand_mm.dof_upper(i))(rng);
      forwardKinematics(hand_mm, q, st_mm);
      forwardKinematics(hand_m, q, st_m);
      std::normal_distribution<double> n;
      Eigen::Isometry3d X_mm = Eigen::Isometry3d::Identity();
      X_mm.linear() =
          Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized().toRotationMatrix();
      X_mm.translation() = Eigen::Vector3d(n(rng), n(rng), n(rng)) * 40.0;
      Eigen::Isometry3d X_m = X_mm;
      X_m.translation() *= 0.001;
      const ClearanceResult r_mm = c_mm.compute(st_mm, X_mm, whole);
      const ClearanceResult r_m = c_m.compute(st_m, X_m, whole);
      ASSERT_EQ(r_mm.links.size(), r_m.links.size());
      for (std::size_t i = 0; i < r_mm.links.size(); ++i) {
        const double d_mm = r_mm.links[i].distance, d_m = 1000.0 * r_m.links[i].distance;
        const std::string link = hand_mm.links[static_cast<std::size_t>(r_mm.links[i].link)].name;
        const bool exact_depth = object.name != "mesh box" && object.name != "superquadric";
        if (d_mm > kSagittaMm && d_mm < kNear) {
          // Inscribed: never nearer than the primitive, and no more than the sagitta farther.
          EXPECT_GE(d_m, d_mm - kGjkMm) << link << " pose " << k;
          EXPECT_LE(d_m, d_mm + kSagittaMm) << link << " pose " << k;
          ++apart;
        } else if (d_mm < -1.0) {
          EXPECT_LT(d_m, 0.0) << link << " pose " << k << ": an overlap of " << -d_mm
                              << " mm missed";
          // Convex objects: both depths exact (support functions); tessellated and mesh
          // objects: both estimates, of the same geometry to within the sagitta.
          // The superquadric is measured through its tessellation's signed distance, as a
          // mesh object is; a link sunk deep in it (tens of millimetres) gets its depth from
          // the balls that fill it, which fill a primitive and its hull differently: there the
          // two estimates differ by up to a third.
          if (exact_depth) {
            EXPECT_NEAR(d_m, d_mm, kSagittaMm) << link << " pose " << k;
          } else if (object.name == "superquadric") {
            EXPECT_NEAR(d_m, d_mm, std::max(0.5, 0.35 * -d_mm)) << link << " pose " << k;
          } else {
            EXPECT_NEAR(d_m, d_mm, std::max(0.5, 0.2 * -d_mm)) << link << " pose " << k;
          }
          ++overlapping;
        }
      }
      ASSERT_EQ(r_mm.hand_pairs.size(), r_m.hand_pairs.size());
      for (std::size_t i = 0; i < r_mm.hand_pairs.size(); ++i) {
        const double d_mm = r_mm.hand_pairs[i].distance, d_m = 1000.0 * r_m.hand_pairs[i].distance;
        if (d_mm > kSagittaMm && d_mm < kNear) {
          EXPECT_GE(d_m, d_mm - kGjkMm);
          EXPECT_LE(d_m, d_mm + 2.0 * kSagittaMm);
        } else if (d_mm < -1.0) {
          EXPECT_NEAR(d_m, d_mm, 2.0 * kSagittaMm);
        }
        ++pairs;
      }
    }
    EXPECT_GT(apart, 15);
    EXPECT_GT(overlapping, 10);
    EXPECT_GT(pairs, 15);
  }
}

// The fingertip exclusion cuts a mesh tip as it cuts a primitive one: the clipped hull.
// An object touching the tip only beyond the cut plane is not reported; one touching it
// before the plane is, at the same distance as the primitive hand's cylinder there.
TEST(MeshLinkClearance, TipExclusionClipsTheHull) {
  const HandModel hand_mm = loadHand(kRoot / "hands/schunk_sah/schunk_sah.hand.json");
  const HandModel hand_m =
      loadHand(kRoot / "tests/data/hands/sah_metres_meshes/sah_metres_meshes.hand.json");
  HandState st_mm(hand_mm), st_m(hand_m);
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(hand_mm.dofCount())
                                .cwiseMax(hand_mm.dof_lower)
                                .cwiseMin(hand_mm.dof_upper);
  forwardKinematics(hand_mm, q, st_mm);
  forwardKinematics(hand_m, q, st_m);
  const int tip = hand_mm.fingers[1].tip_link;                 // index
  const Eigen::Vector3d p_T = hand_mm.fingers[1].contact.p_T;  // 29.5 mm along the link's x
  // A small sphere object beside the tip's side, at 2 mm from it; the exclusion plane lies
  // max(2 r, len / 4) = 20 mm before the contact point, at x = 9.5 mm.
  for (const double x : {4.0, 15.0}) {
    auto ball_mm = makeParametricSurface("sphere", {{"radius", {3}}});
    auto ball_m = makeParametricSurface("sphere", {{"radius", {0.003}}});
    const Eigen::Vector3d centre_L(x, 0.0, 10.0 + 2.0 + 3.0);  // link radius 10, gap 2
    Eigen::Isometry3d X_mm =
        (st_mm.X_PL[static_cast<std::size_t>(tip)] * Eigen::Translation3d(centre_L))
            .inverse();  // palm pose in the ball's (world) frame
    Eigen::Isometry3d X_m = X_mm;
    X_m.translation() *= 0.001;
    ClearanceRequest r;
    r.include_hand_pairs = false;
    const ClearanceChecker c_mm(hand_mm, *ball_mm), c_m(hand_m, *ball_m);
    const ClearanceResult a = c_mm.compute(st_mm, X_mm, r), b = c_m.compute(st_m, X_m, r);
    double d_mm = std::numeric_limits<double>::infinity(), d_m = d_mm;
    for (const LinkClearance& lc : a.links)
      if (lc.link == tip) d_mm = lc.distance;
    for (const LinkClearance& lc : b.links)
      if (lc.link == tip) d_m = 1000.0 * lc.distance;
    SCOPED_TRACE("ball at x = " + std::to_string(x) + " mm, contact at " + std::to_string(p_T.x()));
    if (x < 9.5) {
      EXPECT_NEAR(d_mm, 2.0, 1e-6);
      EXPECT_NEAR(d_m, 2.0, kSagittaMm);
    } else {
      EXPECT_GT(d_mm, 2.5);  // the part of the tip beside the ball is left out
      EXPECT_GT(d_m, 2.5);
    }
  }
}

}  // namespace
}  // namespace prehensile
