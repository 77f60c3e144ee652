// Regressions found by the solver property runner (tests/property, docs/fuzzing.md): each
// problem is a shrunk reproducer, and each test checks the property that failed, by a route
// of its own (the independent checkers, or the solution's own numbers recomputed).

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "prehensile/core/clearance/clearance.hpp"
#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "prehensile/core/optim/kinestatic_problem.hpp"
#include "support/geometry_checker.hpp"
#include "support/independent_checks.hpp"
#include "support/solution_checker.hpp"
#include "support/untimed_problem.hpp"

namespace prehensile {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = PREHENSILE_DATA_DIR;

GraspProblem problem(const std::string& json) {
  return test_support::untimed(parseProblem(json, kRoot / "finding.json",
                                            plugin::defaultHandRegistry(),
                                            ProblemSearchPaths{{kRoot}, {}}));
}

/// Solves, writes the solution file and runs both independent checkers on it.
SynthesisResult solveAndCheck(const GraspProblem& p, const std::string& name) {
  SynthesisOptions options;
  options.diagnose_infeasible = false;
  SynthesisResult r = synthesizeGrasps(p, options);
  const fs::path out = fs::temp_directory_path() /
                       ("prehensile_finding_" + name + "_" + std::to_string(::getpid()) + ".json");
  writeFileAtomically(out, serializeSolution(p, r, kRoot));
  test_support::expectIndependentChecksPass(out, kRoot);
  fs::remove(out);
  return r;
}

int feasibleCount(const SynthesisResult& r) {
  int n = 0;
  for (const GraspSolution& s : r.solutions) n += s.feasible ? 1 : 0;
  return n;
}

// A rounded pad with align_normal false still shares the surface's tangent plane: the pad
// sphere of the middle finger cut 13 mm into the ellipsoid at touching.
TEST(SolverFindings, PadWithoutAlignmentStillTouchesTangentially) {
  const GraspProblem p = problem(R"({"format": "prehensile-problem/1",
    "hand": "hands/schunk_sah/schunk_sah.hand.json",
    "object": {"type": "ellipsoid", "semi_axes": [19.59, 24.28, 22.88]},
    "contact_defaults": {"friction": 0.351, "align_normal": true, "fingertip": "pad"},
    "contacts": [{"finger": "index"}, {"finger": "middle", "align_normal": false}],
    "solver": {"starts": 4, "seed": 971309, "threads": 1}})");
  // The geometry checker counts a rounded pad whole at touching: a pad not tangent to the
  // surface cuts into it and fails there.
  const SynthesisResult r = solveAndCheck(p, "pad_tangency");
  EXPECT_GE(feasibleCount(r), 1);
}

// A finger without a contact is passive: no torque, one posture for touching, grasping and
// reference.
TEST(SolverFindings, FingerWithoutContactCarriesNoTorque) {
  const GraspProblem p = problem(R"({"format": "prehensile-problem/1",
    "hand": "hands/schunk_sah/schunk_sah.hand.json",
    "object": {"type": "ellipsoid", "semi_axes": [22, 26, 27]},
    "contacts": [{"finger": "index"}, {"finger": "middle"}],
    "solver": {"starts": 4, "seed": 270715, "threads": 1}})");
  const SynthesisResult r = solveAndCheck(p, "free_finger");
  ASSERT_GE(feasibleCount(r), 1);
  const HandModel& hand = *p.hand;
  const Finger& thumb = hand.fingers[static_cast<std::size_t>(hand.findFinger("thumb"))];
  for (const GraspSolution& s : r.solutions) {
    if (!s.feasible) continue;
    for (const int j : thumb.joints) {
      const int k = hand.joints[static_cast<std::size_t>(j)].dof;
      if (k < 0) continue;
      EXPECT_NEAR(s.torques(k), 0.0, 1e-6 * p.torque_max(k)) << hand.dof_names[k];
      EXPECT_NEAR(s.q_touching(k), s.q_grasping(k), 1e-7) << hand.dof_names[k];
      EXPECT_NEAR(s.q_reference(k), s.q_grasping(k), 1e-7) << hand.dof_names[k];
    }
  }
}

// With no torque minimum and no external wrench nothing makes the hand squeeze: a "grasp"
// with every contact force zero was called feasible; (10) asks f_n > 0.
TEST(SolverFindings, EveryContactPushes) {
  const GraspProblem p = problem(R"({"format": "prehensile-problem/1",
    "hand": "hands/barrett_bh/barrett_bh.hand.json",
    "object": {"type": "superquadric", "semi_axes": [20.06, 23.87, 31.51], "exponents": [1.31, 1.14]},
    "contact_defaults": {"model": "PC", "friction": 0.107, "stiffness": 10.38, "align_normal": false,
                         "fingertip": "point"},
    "joint_stiffness": 243.4, "torque_limits": {"min": [0, 0, 0, 0, 0, 0, 0]},
    "solver": {"starts": 4, "seed": 336634, "threads": 1}})");
  const SynthesisResult r = solveAndCheck(p, "zero_force");
  for (const GraspSolution& s : r.solutions) {
    if (!s.feasible) continue;
    for (const SolvedContact& c : s.contacts) {
      // Force on the object, object outward normal: pushing means -f . n > 0.
      EXPECT_GT(-c.force.dot(c.normal), 1e-6) << "finger " << c.finger;
    }
  }
}

// The SAH thumb's proximal phalanx, three joints from the palm, passed 2 mm into the palm:
// only the links mounted on the palm are exempt from the finger-palm rows.
TEST(SolverFindings, ThumbStaysOutOfThePalm) {
  const GraspProblem p =
      problem(R"({"format": "prehensile-problem/1", "hand": "hands/schunk_sah/schunk_sah.hand.json",
    "object": {"type": "cylinder", "radius": 11.69, "length": 109.1},
    "contacts": [{"finger": "thumb"}, {"finger": "index"}, {"finger": "middle"}],
    "solver": {"starts": 4, "seed": 175887, "threads": 1}})");
  solveAndCheck(p, "thumb_palm");
}

// A finger without a contact keeps its whole tip in the post-check: the index fingertip
// passed 2 mm into a large cylinder while the middle finger and the thumb held it.
TEST(SolverFindings, FreeFingertipStaysOutOfTheObject) {
  const GraspProblem p = problem(R"({"format": "prehensile-problem/1",
    "hand": "hands/schunk_sah/schunk_sah.hand.json",
    "object": {"type": "cylinder", "radius": 50.12, "length": 68.93},
    "contact_defaults": {"model": "PCWF", "friction": 0.829, "stiffness": [19.78, 23.06, 23.06],
                         "align_normal": true, "fingertip": "point"},
    "contacts": [{"finger": "middle"},
                 {"finger": "thumb", "region": {"patch": "side"}, "friction": 0.47, "fingertip": "pad"}],
    "torque_limits": {"min": 0.0, "max": 543.2},
    "solver": {"starts": 4, "seed": 568670, "threads": 1, "staged_attempts": 4}})");
  solveAndCheck(p, "free_fingertip");
}

// The diagnosis's weakest joint is a joint the minimum binds (a finger in contact), and the
// sentence agrees with its numbers: at fraction x of torque_min it carries at least x of its
// own minimum.
TEST(SolverFindings, DiagnosisWeakestJointIsInContact) {
  GraspProblem p =
      problem(R"({"format": "prehensile-problem/1", "hand": "hands/schunk_sah/schunk_sah.hand.json",
    "object": {"type": "ellipsoid", "semi_axes": [28, 15, 13]},
    "contacts": [{"finger": "thumb"},
                 {"finger": "middle", "region": {"patch": 0, "lower": [0.87, 0.86], "upper": [1.9, 2.0]}}],
    "external_wrench": [-0.00093, 0.41, -0.43, 2.3, 2.2, 2.1],
    "solver": {"starts": 1, "seed": 667278, "threads": 1}})");
  const SynthesisResult r = synthesizeGrasps(p);
  if (feasibleCount(r) > 0) GTEST_SKIP() << "feasible now: nothing to diagnose";
  const InfeasibilityDiagnosis& d = r.diagnosis;
  ASSERT_TRUE(d.ran);
  if (!d.torque_min_tested || d.blocking.empty() || d.blocking.front() != "torque min (16)")
    GTEST_SKIP() << "the minimum torque does not block: " << d.summary;
  EXPECT_GT(d.smallest_torque_min, 0.0) << d.summary;
  EXPECT_GE(d.smallest_torque, d.torque_min_fraction * d.smallest_torque_min * (1 - 1e-6))
      << d.summary;
}

TEST(SolverFindings, FrictionlessPalmSitePushesAlongTheNormal) {
  // F17: a frictionless (PC) contact at the SAH's palm site pressed on the ellipsoid with
  // 0.13 N of tangential force, as its force, an unknown of its own, had no row keeping it
  // normal. Its one unknown is now the normal force's magnitude.
  const fs::path dir =
      kRoot / "tests/data/property-corpus/F17-frictionless-palm-site-pulls-sideways";
  const GraspProblem p = test_support::untimed(readProblemFile(
      dir / "problem.json", plugin::defaultHandRegistry(), ProblemSearchPaths{{kRoot}, {}}));
  ASSERT_EQ(p.contacts.back().model, ContactModel::kPC);
  EXPECT_EQ(KinestaticProblem(std::make_shared<const GraspProblem>(p)).layout().force_size.back(),
            1);
  const SynthesisResult r = solveAndCheck(p, "frictionless_palm");
  ASSERT_GE(feasibleCount(r), 1);
  for (const GraspSolution& s : r.solutions) {
    const SolvedContact& palm = s.contacts.back();
    ASSERT_EQ(palm.finger, -1);
    // Along the inward normal, to rounding, and pushing.
    const Eigen::Vector3d tangential = palm.force - palm.force.dot(palm.normal) * palm.normal;
    EXPECT_LT(tangential.norm(), 1e-9 * (1.0 + palm.force.norm()));
    EXPECT_LT(palm.force.dot(palm.normal), 0.0);
  }
}

TEST(SolverFindings, SuperquadricPoleDepthIsMeasuredInFull) {
  // F12 on a superquadric: the Barrett's tip link 0.25 mm inside a pointed pole (exponent
  // 1.47) at touching, which core's post-check once read as 0.075 mm (its tessellation of
  // the object, 96 x 48, lies inside the surface by more than the tolerance there) and passed.
  // The grasp as it was found, re-measured by core: as deep as the independent check says,
  // to within the checker's own tessellation, and so beyond the tolerance.
  const fs::path dir = kRoot / "tests/data/property-corpus/F12-superquadric-pole-depth";
  const fs::path file = dir / "solution-before-fix.json";
  const checker::GeometryReport g = checker::checkSolutionGeometry(file, kRoot);
  ASSERT_EQ(g.solutions.size(), 1u);
  const double exact = g.solutions[0].min_touching;
  ASSERT_LT(exact, -2e-4);
  const GraspProblem p = readProblemFile(dir / "problem.json", plugin::defaultHandRegistry(),
                                         ProblemSearchPaths{{kRoot}, {}});
  std::ifstream in(file);
  const nlohmann::json s = nlohmann::json::parse(in).at("solutions").at(0);
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = s.at("palm_pose").at(r).at(c).get<double>();
  Eigen::Isometry3d X_WP(T);
  Eigen::VectorXd q(p.hand->dofCount());
  for (int k = 0; k < q.size(); ++k) q(k) = s.at("q_touching").at(k).get<double>();
  HandState st(*p.hand);
  forwardKinematics(*p.hand, q, st);
  ClearanceRequest request;
  for (const Finger& f : p.hand->fingers) request.p_T_contacts.push_back(f.contact.p_T);
  request.include_hand_pairs = false;
  const ClearanceResult r = ClearanceChecker(*p.hand, *p.object).compute(st, X_WP, request);
  EXPECT_NEAR(r.min_distance, exact, 3e-5);
  EXPECT_LT(r.min_distance, -clearanceTolerance(*p.hand));
}

}  // namespace
}  // namespace prehensile
