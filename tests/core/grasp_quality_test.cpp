// Grasp quality measures: wrench space epsilon and volume against hand-computed values, grasp
// stiffness against finite differences of the hand equilibrium, robustness, ranking, and the
// quality fields of the solution file.
#include "prehensile/core/analysis/grasp_quality.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <numbers>

#include "prehensile/core/analysis/quality_file.hpp"
#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "support/untimed_problem.hpp"

namespace {

namespace fs = std::filesystem;
using namespace prehensile;
using Eigen::Vector3d;

const fs::path kRoot = PREHENSILE_DATA_DIR;

// A problem with only what the wrench space needs: a hand flagged planar or not, an object
// for the torque length, and one contact spec per point.
struct Synthetic {
  GraspProblem problem;
  GraspSolution solution;
};

Synthetic contactsOn(bool planar, double radius, const std::vector<double>& angles,
                     ContactModel model, double mu, double nu = 0.1) {
  Synthetic s;
  auto hand = std::make_shared<HandModel>();
  hand->planar = planar;
  s.problem.hand = hand;
  s.problem.object = planar ? makeParametricSurface("ellipse", {{"semi_axes", {radius, radius}}})
                            : makeParametricSurface("sphere", {{"radius", {radius}}});
  for (const double a : angles) {
    ContactSpec spec;
    spec.model = model;
    spec.friction = mu;
    spec.torsional_friction = nu;
    s.problem.contacts.push_back(spec);
    SolvedContact c;
    c.normal = Vector3d(std::cos(a), std::sin(a), 0.0);
    c.point = radius * c.normal;
    c.point_grasping = c.point;
    s.solution.contacts.push_back(c);
  }
  return s;
}

WrenchSpace space(const Synthetic& s, int edges = 8) {
  return wrenchSpace(
      primitiveWrenches(s.problem, s.solution, edges, torqueLength(s.problem, QualityOptions{})));
}

TEST(WrenchSpace, PlanarAntipodalPairMatchesTheHandComputedTetrahedron) {
  // Contacts at (+-r, 0): the four primitive wrenches (fx, fy, mz/r) are (-1, +-mu, +-mu) and
  // (1, +-mu, -+mu), a tetrahedron whose faces all lie mu / sqrt(mu^2 + 2) from the origin
  // and whose volume is 16 mu^2 / 6. r = 2 checks that moments are divided by L = r.
  const double mu = 0.5;
  const Synthetic s = contactsOn(true, 2.0, {0.0, std::numbers::pi}, ContactModel::kPCWF, mu);
  const WrenchSpace ws = space(s);
  EXPECT_TRUE(ws.force_closure);
  EXPECT_NEAR(ws.epsilon, mu / std::sqrt(mu * mu + 2.0), 1e-12);
  EXPECT_NEAR(ws.volume, 8.0 * mu * mu / 3.0, 1e-12);
}

TEST(WrenchSpace, ThreePlanarContactsAt120DegreesMatchTheAntiprism) {
  // With mu = 1/sqrt(3) the wrenches of +mz and -mz form two equilateral triangles (side 2)
  // at mz = +-mu, rotated 60 degrees: an octahedron. Nearest faces: the two triangles at
  // distance mu (the side faces lie sqrt(3/5) away); volume (prismatoid) H sqrt(3) s^2 / 3
  // = 8/3 with H = 2 mu, s = 2.
  const double mu = 1.0 / std::sqrt(3.0);
  const double third = 2.0 * std::numbers::pi / 3.0;
  const Synthetic s = contactsOn(true, 1.0, {0.0, third, 2 * third}, ContactModel::kPCWF, mu);
  const WrenchSpace ws = space(s);
  EXPECT_TRUE(ws.force_closure);
  EXPECT_NEAR(ws.epsilon, mu, 1e-12);
  EXPECT_NEAR(ws.volume, 8.0 / 3.0, 1e-12);
}

TEST(WrenchSpace, AntipodalPointContactsOnASphereAreNotForceClosure) {
  // Two frictional points cannot resist a moment about the line through them: the wrenches
  // lie in the hyperplane mx = 0, so epsilon and volume are zero.
  const Synthetic s = contactsOn(false, 0.03, {0.0, std::numbers::pi}, ContactModel::kPCWF, 0.5);
  const WrenchSpace ws = space(s);
  EXPECT_FALSE(ws.force_closure);
  EXPECT_EQ(ws.epsilon, 0.0);
  EXPECT_EQ(ws.volume, 0.0);
  // Soft fingers add the torsion about that line: now force closure.
  const Synthetic sf = contactsOn(false, 0.03, {0.0, std::numbers::pi}, ContactModel::kSF, 0.5);
  EXPECT_TRUE(space(sf).force_closure);
  EXPECT_GT(space(sf).epsilon, 0.0);
}

TEST(WrenchSpace, FrictionlessOrOneSidedGraspsHaveZeroEpsilon) {
  const double third = 2.0 * std::numbers::pi / 3.0;
  // Frictionless normals all pass through the centre: no moment at all.
  const WrenchSpace pc =
      space(contactsOn(false, 1.0, {0.0, third, 2 * third}, ContactModel::kPC, 0.0));
  EXPECT_FALSE(pc.force_closure);
  EXPECT_EQ(pc.epsilon, 0.0);
  // Two frictional contacts on the same side of a disc: full-dimensional hull, but the
  // origin is outside (nothing pushes from the other side).
  const WrenchSpace side = space(contactsOn(true, 1.0, {0.0, 0.5}, ContactModel::kPCWF, 0.5));
  EXPECT_FALSE(side.force_closure);
  EXPECT_EQ(side.epsilon, 0.0);
  EXPECT_GT(side.volume, 0.0);
}

TEST(WrenchSpace, EpsilonGrowsWithConeEdgesTowardsTheExactCone) {
  // Doubling the edges gives nested inscribed cones, so epsilon cannot decrease.
  const double third = 2.0 * std::numbers::pi / 3.0;
  const Synthetic s = contactsOn(false, 1.0, {0.0, third, 2 * third}, ContactModel::kPCWF, 0.5);
  const double e4 = space(s, 4).epsilon, e8 = space(s, 8).epsilon, e16 = space(s, 16).epsilon;
  EXPECT_GT(e4, 0.0);
  EXPECT_LE(e4, e8 + 1e-12);
  EXPECT_LE(e8, e16 + 1e-12);
  EXPECT_LT(e16 - e8, e8 - e4 + 1e-12);
}

// Real solutions from the shipped examples, solved once per test binary.
struct Solved {
  GraspProblem problem;
  SynthesisResult result;
};

const Solved& solvedExample(const char* file, int starts) {
  static std::map<std::string, Solved> cache;
  auto it = cache.find(file);
  if (it == cache.end()) {
    Solved s;
    s.problem = test_support::untimed(readProblemFile(kRoot / "resources/problems" / file,
                                                      plugin::defaultHandRegistry(), {{kRoot}}));
    s.problem.solver.starts = starts;
    s.problem.solver.seed = 3;
    SynthesisOptions options;
    options.compute_clearance = false;
    s.result = synthesizeGrasps(s.problem, options);
    it = cache.emplace(file, std::move(s)).first;
  }
  return it->second;
}

// Restoring wrench per unit object displacement by central differences of the re-solved
// hand equilibrium: column j of -dW/du, u = (translation, rotation).
Eigen::MatrixXd finiteDifferenceStiffness(const GraspProblem& p, const GraspSolution& s, double h) {
  const bool planar = p.hand->planar;
  const int dim = planar ? 3 : 6;
  Eigen::MatrixXd K(dim, dim);
  for (int j = 0; j < dim; ++j) {
    Eigen::Matrix<double, 6, 1> w[2];
    for (int side = 0; side < 2; ++side) {
      const double d = side == 0 ? h : -h;
      Vector3d dp = Vector3d::Zero(), dth = Vector3d::Zero();
      if (planar) {
        (j < 2 ? dp(j) : dth(2)) = d;
      } else {
        (j < 3 ? dp(j) : dth(j - 3)) = d;
      }
      const Eigen::Matrix3d R =
          dth.norm() > 0 ? Eigen::AngleAxisd(dth.norm(), dth.normalized()).toRotationMatrix()
                         : Eigen::Matrix3d::Identity();
      const PerturbedEquilibrium eq = solveHandEquilibrium(p, s, R, dp);
      EXPECT_TRUE(eq.converged);
      // Moments about the fixed world origin, as K's columns are.
      w[side] = eq.wrench;
      w[side].tail<3>() += dp.cross(eq.wrench.head<3>());
    }
    const Eigen::Matrix<double, 6, 1> dw = -(w[0] - w[1]) / (2 * h);
    if (planar) {
      K.col(j) << dw(0), dw(1), dw(5);
    } else {
      K.col(j) = dw;
    }
  }
  return K;
}

// The grasp without preload: q_r = q_g = q_t, so the geometric (force-dependent) stiffness
// terms the formula leaves out vanish and the comparison is exact to first order.
GraspSolution unloaded(const GraspSolution& s) {
  GraspSolution u = s;
  u.q_grasping = s.q_touching;
  u.q_reference = s.q_touching;
  for (SolvedContact& c : u.contacts) c.point_grasping = c.point_touching;
  return u;
}

void expectStiffnessMatchesFiniteDifferences(const char* file, int starts, double h) {
  const Solved& ex = solvedExample(file, starts);
  ASSERT_FALSE(ex.result.solutions.empty());
  const GraspSolution s = unloaded(ex.result.solutions.front());
  const Eigen::MatrixXd K = graspStiffness(ex.problem, s);
  const Eigen::MatrixXd K_fd = finiteDifferenceStiffness(ex.problem, s, h);
  EXPECT_LT((K - K_fd).norm(), 1e-5 * K.norm()) << "K\n" << K << "\nfinite differences\n" << K_fd;
  EXPECT_LT((K - K.transpose()).norm(), 1e-12 * K.norm());
}

TEST(GraspStiffness, PlanarExampleMatchesFiniteDifferencesOfTheHandEquilibrium) {
  expectStiffnessMatchesFiniteDifferences("example1.json", 8, 1e-4);
}

TEST(GraspStiffness, SahExampleMatchesFiniteDifferencesOfTheHandEquilibrium) {
  expectStiffnessMatchesFiniteDifferences("example2.json", 4, 1e-4);
}

TEST(GraspStiffness, PreloadedGraspIsCloseToTheFormula) {
  // With the real preload the re-solved equilibrium also feels the forces turning with the
  // fingers (geometric stiffness), which SynGrasp's formula leaves out; it stays a correction.
  const Solved& ex = solvedExample("example1.json", 8);
  ASSERT_FALSE(ex.result.solutions.empty());
  const GraspSolution& s = ex.result.solutions.front();
  const Eigen::MatrixXd K = graspStiffness(ex.problem, s);
  const Eigen::MatrixXd K_fd = finiteDifferenceStiffness(ex.problem, s, 1e-5);
  EXPECT_LT((K - K_fd).norm(), 0.5 * K.norm()) << "K\n" << K << "\nfinite differences\n" << K_fd;
  std::printf("preloaded example 1: |K - K_fd| / |K| = %.3g\n", (K - K_fd).norm() / K.norm());
}

TEST(GraspQuality, RealSolutionsHaveEveryMeasure) {
  for (const auto& [file, starts] :
       {std::pair{"example1.json", 8}, std::pair{"example2.json", 4}}) {
    const Solved& ex = solvedExample(file, starts);
    ASSERT_FALSE(ex.result.solutions.empty()) << file;
    const GraspSolution& s = ex.result.solutions.front();
    const GraspQuality q = computeGraspQuality(ex.problem, s);
    const int dim = ex.problem.hand->planar ? 3 : 6;
    EXPECT_EQ(q.wrench_dim, dim);
    EXPECT_EQ(q.stiffness.rows(), dim);
    EXPECT_EQ(q.torque_length, ex.problem.object->boundingRadius());
    EXPECT_EQ(q.force_closure, q.epsilon > 0) << file;
    EXPECT_GE(q.volume, 0.0);
    // Every stiffness eigenvalue is >= 0: K is a congruence of a positive definite matrix.
    EXPECT_GE(q.stiffness_eigenvalues.minCoeff(), -1e-9 * q.stiffness_eigenvalues.maxCoeff());
    // Its cost is measured by `prehensile-bench --example responsiveness`, not asserted here.
    std::printf("%s: epsilon %.4g, volume %.4g, sigma_min %.4g, k_min %.4g, %.2f ms\n", file,
                q.epsilon, q.volume, q.grasp_matrix_min_singular_value,
                q.stiffness_eigenvalues.minCoeff(), q.compute_time_ms);
  }
}

TEST(Robustness, NoPoseErrorKeepsTheGraspAndErrorsAreReproducible) {
  const Solved& ex = solvedExample("example1.json", 8);
  ASSERT_FALSE(ex.result.solutions.empty());
  const GraspSolution& s = ex.result.solutions.front();
  // The unperturbed equilibrium is the solution's own grasping configuration.
  const PerturbedEquilibrium eq =
      solveHandEquilibrium(ex.problem, s, Eigen::Matrix3d::Identity(), Vector3d::Zero());
  ASSERT_TRUE(eq.converged);
  EXPECT_LT((eq.q_grasping - s.q_grasping).norm(), 1e-5);
  const double L = ex.problem.object->boundingRadius();
  RobustnessOptions none{.samples = 8, .position_spread = 1e-12, .angle_spread = 0.0};
  EXPECT_EQ(estimateRobustness(ex.problem, s, none, L).fraction, 1.0);
  // Errors as large as the object itself lose the grasp in some samples.
  RobustnessOptions big{.samples = 32, .position_spread = 0.5 * L, .angle_spread = 0.5, .seed = 7};
  const RobustnessResult r1 = estimateRobustness(ex.problem, s, big, L);
  EXPECT_LT(r1.fraction, 1.0);
  EXPECT_EQ(r1.samples, 32);
  const RobustnessResult r2 = estimateRobustness(ex.problem, s, big, L);
  EXPECT_EQ(r1.prehensile, r2.prehensile);
  EXPECT_EQ(r1.mean_residual_wrench, r2.mean_residual_wrench);
}

TEST(Ranking, OrdersByTheChosenMeasureFeasibleFirst) {
  std::vector<GraspSolution> sols(4);
  std::vector<std::optional<GraspQuality>> q(4);
  const double energy[] = {3.0, 1.0, 2.0, 0.5};
  const double eps[] = {0.2, 0.1, 0.3, 0.9};
  for (int i = 0; i < 4; ++i) {
    sols[i].feasible = i != 3;
    sols[i].energy = energy[i];
    q[i] = GraspQuality{};
    q[i]->epsilon = eps[i];
  }
  q[1]->robustness = RobustnessResult{.fraction = 0.5};
  EXPECT_EQ(rankSolutions(sols, q, QualityMeasure::kEnergy),
            (std::vector<std::size_t>{1, 2, 0, 3}));
  EXPECT_EQ(rankSolutions(sols, q, QualityMeasure::kEpsilon),
            (std::vector<std::size_t>{2, 0, 1, 3}));
  // Only solution 1 has a robustness estimate: it leads, the rest keep energy order.
  EXPECT_EQ(rankSolutions(sols, q, QualityMeasure::kRobustness),
            (std::vector<std::size_t>{1, 2, 0, 3}));
  EXPECT_EQ(parseQualityMeasure("min-singular-value"), QualityMeasure::kMinSingularValue);
  EXPECT_FALSE(parseQualityMeasure("epsilon2").has_value());
}

TEST(QualityFile, EverySolutionCarriesItsMeasuresAndReadsThemBack) {
  const Solved& ex = solvedExample("example1.json", 8);
  ASSERT_GE(ex.result.solutions.size(), 2u);
  QualityOptions options;
  options.robustness = true;
  options.robustness_options.samples = 8;
  const RankedSolutionText text =
      serializeRankedSolution(ex.problem, ex.result, QualityMeasure::kEpsilon, options, kRoot);
  EXPECT_EQ(text.measured, static_cast<int>(ex.result.solutions.size()));
  const fs::path path = fs::temp_directory_path() / "prehensile_quality_test.json";
  writeFileAtomically(path, text.json);

  const nlohmann::json j = nlohmann::json::parse(text.json);
  double previous = std::numeric_limits<double>::infinity();
  for (const auto& s : j["solutions"]) {
    ASSERT_TRUE(s.contains("quality"));
    const auto& q = s["quality"];
    for (const char* key :
         {"epsilon", "volume", "force_closure", "grasp_matrix_min_singular_value", "stiffness",
          "stiffness_eigenvalues", "cone_edges", "torque_length", "robustness"})
      EXPECT_TRUE(q.contains(key)) << key;
    EXPECT_TRUE(s.contains("energy"));
    if (!s["feasible"].get<bool>()) continue;
    EXPECT_LE(q["epsilon"].get<double>(), previous);  // ranked by epsilon, best first
    previous = q["epsilon"].get<double>();
  }

  const SolutionQualities back = readSolutionQualities(path);
  const SolutionDocument doc = readSolutionFile(path);
  ASSERT_EQ(back.solutions.size(), doc.result.solutions.size());
  for (std::size_t i = 0; i < back.solutions.size(); ++i) {
    ASSERT_TRUE(back.solutions[i].has_value());
    const GraspQuality recomputed = computeGraspQuality(doc.problem, doc.result.solutions[i]);
    EXPECT_NEAR(back.solutions[i]->epsilon, recomputed.epsilon, 1e-9);
    EXPECT_NEAR(back.solutions[i]->volume, recomputed.volume, 1e-9 * (1 + recomputed.volume));
    EXPECT_TRUE(back.solutions[i]->stiffness.isApprox(recomputed.stiffness, 1e-9));
    ASSERT_TRUE(back.solutions[i]->robustness.has_value());
    EXPECT_EQ(back.solutions[i]->robustness->samples, 8);
  }
  // The plain writer carries the default measures too.
  const nlohmann::json plain =
      nlohmann::json::parse(serializeSolution(ex.problem, ex.result, kRoot));
  EXPECT_TRUE(plain["solutions"][0].contains("quality"));
  EXPECT_FALSE(plain["solutions"][0]["quality"].contains("robustness"));
  fs::remove(path);
}

}  // namespace
