// Grasps on mesh objects: the ellipsoid as a mesh against the parametric one, and the
// shipped objects (contacts on the mesh, no phalanx penetration by an independent FCL query).
#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/distance.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>

#include "prehensile/core/clearance/clearance.hpp"
#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/object/mesh_surface.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "support/untimed_problem.hpp"

namespace prehensile {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = PREHENSILE_DATA_DIR;

void writeBinaryStl(const fs::path& path, const TriangleMesh& m) {
  std::ofstream f(path, std::ios::binary);
  char header[80] = {};
  f.write(header, 80);
  const auto n = static_cast<std::uint32_t>(m.triangles.size());
  f.write(reinterpret_cast<const char*>(&n), 4);
  for (const Eigen::Vector3i& t : m.triangles) {
    const Eigen::Vector3f zero = Eigen::Vector3f::Zero();
    f.write(reinterpret_cast<const char*>(zero.data()), 12);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3f v = m.vertices[static_cast<std::size_t>(t[k])].cast<float>();
      f.write(reinterpret_cast<const char*>(v.data()), 12);
    }
    const char attr[2] = {};
    f.write(attr, 2);
  }
}

/// Independent check: every non-tip link shape of the hand (whole, as FCL primitives) against
/// the mesh as an FCL BVH, distances from FCL, inside test from the mesh's signed distance.
/// Returns the smallest distance (negative: penetration, the amount is only -1 or -0).
double independentPhalanxClearance(const HandModel& hand, const HandState& st,
                                   const Eigen::Isometry3d& X_WP, const MeshSurface& object) {
  const Mesh& mesh = object.field()->mesh();
  fcl::BVHModel<fcl::OBBRSSd> bvh;
  bvh.beginModel();
  std::vector<fcl::Triangle> tris;
  for (const Eigen::Vector3i& t : mesh.triangles)
    tris.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]),
                      static_cast<std::size_t>(t[2]));
  bvh.addSubModel(mesh.vertices, tris);
  bvh.endModel();
  std::vector<bool> tip(hand.links.size(), false);
  for (const Finger& f : hand.fingers) tip[static_cast<std::size_t>(f.tip_link)] = true;
  double worst = std::numeric_limits<double>::infinity();
  for (std::size_t l = 1; l < hand.links.size(); ++l) {
    if (tip[l]) continue;  // the fingertip touches by design
    for (const LinkShape& s : hand.links[l].collisions) {
      std::shared_ptr<fcl::CollisionGeometryd> g;
      switch (s.kind) {
        case LinkShape::Kind::kCapsule:
          g = std::make_shared<fcl::Capsuled>(s.size.x(), s.size.y());
          break;
        case LinkShape::Kind::kCylinder:
          g = std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.y());
          break;
        case LinkShape::Kind::kSphere:
          g = std::make_shared<fcl::Sphered>(s.size.x());
          break;
        case LinkShape::Kind::kBox:
          g = std::make_shared<fcl::Boxd>(s.size);
          break;
        case LinkShape::Kind::kMesh:
          continue;
      }
      g->computeLocalAABB();
      const Eigen::Isometry3d X = X_WP * st.X_PL[l] * s.X_LS;
      fcl::DistanceRequestd req;
      fcl::DistanceResultd res;
      fcl::distance(g.get(), X, &bvh, fcl::Transform3d::Identity(), req, res);
      double d = res.min_distance;
      if (d > 0.0 && object.insideOutside(X.translation()).value < 0.0) d = -d;  // wholly inside
      worst = std::min(worst, d);
    }
  }
  return worst;
}

void expectGraspOnMesh(const GraspProblem& p, const GraspSolution& s, const std::string& what) {
  const auto* mesh = dynamic_cast<const MeshSurface*>(p.object.get());
  ASSERT_NE(mesh, nullptr);
  for (std::size_t i = 0; i < s.contacts.size(); ++i) {
    const SolvedContact& c = s.contacts[i];
    // Tolerances: the charts' guarantee, 2% of the region radius from the mesh (checked on a
    // grid when built; 0.01 to 0.14 mm seen here), and normals within 0.15 rad (8.6 deg) of
    // the mesh's pseudo-normal (the tool handle's facets turn 5.6 deg apart).
    const double r = p.object->domain(p.contacts[i].patch).upper.x();
    const MeshContactCheck check =
        checkMeshContact(*mesh->field(), c.point, c.normal, 0.02 * r, 0.15);
    EXPECT_TRUE(check.ok) << what << ": contact " << c.finger << " is " << check.distance
                          << " from the mesh, normal off by " << check.normal_angle << " rad";
  }
  HandState st(*p.hand);
  for (const Eigen::VectorXd* q : {&s.q_touching, &s.q_grasping}) {
    forwardKinematics(*p.hand, *q, st);
    EXPECT_GT(independentPhalanxClearance(*p.hand, st, s.X_WP, *mesh), 0.0) << what;
  }
  EXPECT_GT(s.clearance, 0.0) << what;
  // The post-check's hand self-clearance reaches the solution: the smaller of touching and
  // grasping, as a checker of its own measures it.
  ASSERT_FALSE(std::isnan(s.clearance_finger_finger)) << what;
  ASSERT_FALSE(std::isnan(s.clearance_finger_palm)) << what;
  const ClearanceChecker checker(*p.hand, *p.object);
  double finger_finger = std::numeric_limits<double>::infinity(), finger_palm = finger_finger;
  for (const Eigen::VectorXd* q : {&s.q_touching, &s.q_grasping}) {
    forwardKinematics(*p.hand, *q, st);
    const ClearanceResult r = checker.compute(st, s.X_WP);
    finger_finger = std::min(finger_finger, r.min_finger_finger);
    finger_palm = std::min(finger_palm, r.min_finger_palm);
  }
  EXPECT_DOUBLE_EQ(s.clearance_finger_finger, finger_finger) << what;
  EXPECT_DOUBLE_EQ(s.clearance_finger_palm, finger_palm) << what;
}

TEST(MeshGrasp, EllipsoidMeshMatchesParametricEnergies) {
  GraspProblem param = test_support::untimed(readProblemFile(
      kRoot / "resources/problems/example2.json", plugin::defaultHandRegistry(), {{kRoot}}));
  param.solver.starts = 8;
  const auto t0 = std::chrono::steady_clock::now();
  const SynthesisResult rp = synthesizeGrasps(param);
  const double param_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_FALSE(rp.solutions.empty());
  // The parametric optimum, as far as 32 starts find it: eight starts may all miss it.
  GraspProblem param_many = param;
  param_many.solver.starts = 32;
  const SynthesisResult rp_many = synthesizeGrasps(param_many);
  ASSERT_FALSE(rp_many.solutions.empty());

  // 240 x 120 latitude-longitude mesh (57k triangles, sagitta under 0.01 mm), the regions
  // the parametric grasps use: the thumb on the +z face, index and middle on the -z face.
  const fs::path dir = fs::temp_directory_path() / "prehensile_mesh_grasp";
  fs::create_directories(dir);
  writeBinaryStl(dir / "ellipsoid.stl", param.object->tessellate(240));
  const std::string text = R"({
    "format": "prehensile-problem/1", "name": "example2_mesh",
    "hand": "hands/schunk_sah/schunk_sah.hand.json",
    "object": {"type": "mesh", "file": "ellipsoid.stl", "unit": "mm",
               "regions": [{"name": "top", "center": [0, 0, 20], "radius": 25},
                           {"name": "bottom", "center": [0, 0, -20], "radius": 25}]},
    "contact_defaults": {"model": "PCWF", "friction": 0.25, "stiffness": [5, 5, 5],
                         "align_normal": true},
    "contacts": [{"finger": "thumb", "region": {"patch": "top"}},
                 {"finger": "index", "region": {"patch": "bottom"}},
                 {"finger": "middle", "region": {"patch": "bottom"}}],
    "joint_stiffness": {"thumb_j0": 400, "thumb_j1": 300, "thumb_j2": 200, "thumb_j3": 100,
                        "index_j1": 300, "index_j2": 200, "index_j3": 100,
                        "middle_j1": 300, "middle_j2": 200, "middle_j3": 100},
    "torque_limits": {"min": 10, "max": 1000},
    "solver": {"starts": 8, "seed": 1, "max_seconds_per_start": 600}})";
  const GraspProblem mesh =
      parseProblem(text, dir / "example2_mesh.json", plugin::defaultHandRegistry(), {{kRoot}});
  const auto t1 = std::chrono::steady_clock::now();
  const SynthesisResult rm = synthesizeGrasps(mesh);
  const double mesh_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t1).count();
  fs::remove_all(dir);
  ASSERT_FALSE(rm.solutions.empty());
  const double ep = rp.solutions.front().energy, em = rm.solutions.front().energy;
  const double ep_best = rp_many.solutions.front().energy;
  std::printf(
      "[ mesh     ] example 2: parametric best %.2f N mm (%.0f ms per start), mesh best "
      "%.2f N mm (%.0f ms per start), %d threads\n",
      ep, param_ms * rp.stats.threads / param.solver.starts, em,
      mesh_ms * rm.stats.threads / mesh.solver.starts, rm.stats.threads);
  // Tolerance: the mesh's insideOutside is the exact signed distance, the ellipsoid's an
  // algebraic one that underestimates distance off the surface (8.3 instead of 10 at 10 mm
  // off the flat face), so the phalanx-clearance rows are stricter on the parametric object
  // and mesh grasps may be cheaper, but not far below the parametric optimum; a mesh grasp far
  // dearer than the parametric one of the same eight starts would be an error of the charts.
  EXPECT_GT(em, 0.90 * ep_best);
  EXPECT_LT(em, 1.03 * ep);
  for (const GraspSolution& s : rm.solutions) expectGraspOnMesh(mesh, s, "ellipsoid mesh");
}

TEST(MeshGrasp, HandSelfClearanceOnlyWhenComputed) {
  GraspProblem p = test_support::untimed(
      readProblemFile(kRoot / "objects/box/box.json", plugin::defaultHandRegistry(), {{kRoot}}));
  p.solver.starts = 2;
  SynthesisOptions off;
  off.compute_clearance = false;
  const SynthesisResult r = synthesizeGrasps(p, off);
  ASSERT_FALSE(r.solutions.empty());
  for (const GraspSolution& s : r.solutions) {
    EXPECT_TRUE(std::isnan(s.clearance_finger_finger));
    EXPECT_TRUE(std::isnan(s.clearance_finger_palm));
  }
  for (const GraspSolution& s : synthesizeGrasps(p).solutions) {
    EXPECT_FALSE(std::isnan(s.clearance_finger_finger));
    EXPECT_FALSE(std::isnan(s.clearance_finger_palm));
  }
}

class ShippedObject : public ::testing::TestWithParam<const char*> {};

// The problem files ask for fingertip pads; they solve with the fixed fingertip points too.
TEST_P(ShippedObject, SahFindsFeasibleGraspOnTheMesh) {
  const std::string name = GetParam();
  GraspProblem p = test_support::untimed(readProblemFile(
      kRoot / "objects" / name / (name + ".json"), plugin::defaultHandRegistry(), {{kRoot}}));
  p.solver.starts = 4;  // the files ask for 32; each of these 4 was feasible
  const SynthesisResult r = synthesizeGrasps(p);
  ASSERT_FALSE(r.solutions.empty()) << name << ": no feasible grasp";
  expectGraspOnMesh(p, r.solutions.front(), name);
}

INSTANTIATE_TEST_SUITE_P(Objects, ShippedObject,
                         ::testing::Values("mug", "tool_handle", "box", "blob"));

}  // namespace
}  // namespace prehensile
