// The kinestatic program's analytic gradients against central finite differences, at random
// points of both paper examples and of variants exercising PC, SF and planar/spatial paths.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "prehensile/core/optim/kinestatic_problem.hpp"
#include "support/untimed_problem.hpp"

namespace prehensile {
namespace {

const std::filesystem::path kRoot = PREHENSILE_DATA_DIR;

std::shared_ptr<const GraspProblem> loadExample(const std::string& file) {
  return std::make_shared<const GraspProblem>(readProblemFile(kRoot / "resources/problems" / file,
                                                              plugin::defaultHandRegistry(),
                                                              ProblemSearchPaths{{kRoot}}));
}

Eigen::VectorXd randomPoint(KinestaticProblem& p, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::VectorXd& lb = p.lowerBounds();
  const Eigen::VectorXd& ub = p.upperBounds();
  Eigen::VectorXd y(p.variableCount());
  for (int k = 0; k < y.size(); ++k) y(k) = lb(k) + (ub(k) - lb(k)) * (0.05 + 0.9 * u(rng));
  // Keep the palm within a few object sizes, where the rows are of ordinary magnitude.
  const VariableLayout& L = p.layout();
  for (int d = 0; d < (p.problem().hand->planar ? 2 : 3); ++d) y(L.palm + d) *= 0.3;
  // Grasping close to touching, so that forces are of ordinary size.
  for (int k = 0; k < L.dofs; ++k)
    y(L.q_grasping + k) = y(L.q_touching + k) + 0.05 * (u(rng) - 0.5);
  return y;
}

/// Central differences of the rows at y along variable k, with step h.
Eigen::VectorXd centralDifference(KinestaticProblem& p, const Eigen::VectorXd& y, int k, double h,
                                  bool equality) {
  Eigen::VectorXd yp = y, ym = y, cp, cm;
  yp(k) += h;
  ym(k) -= h;
  if (equality) {
    p.equalities(yp, cp, nullptr);
    p.equalities(ym, cm, nullptr);
  } else {
    p.inequalities(yp, cp, nullptr);
    p.inequalities(ym, cm, nullptr);
  }
  return (cp - cm) / (2 * h);
}

/// Relative error of an analytic Jacobian against central differences. The collision rows are
/// piecewise smooth (a polytope's distance is its largest face distance; a cylinder's inside
/// distance has creases): where a mismatch appears, the differences are taken again with a
/// step eight times smaller, and if the two disagree with each other the step straddles a
/// crease there. Such entries are counted, not compared; they must stay rare.
void expectJacobianMatches(KinestaticProblem& p, const Eigen::VectorXd& y, bool equality) {
  Eigen::VectorXd c0;
  Eigen::MatrixXd J;
  if (equality)
    p.equalities(y, c0, &J);
  else
    p.inequalities(y, c0, &J);
  const double h = 1e-6;
  const auto& rows = equality ? p.equalityRows() : p.inequalityRows();
  int creases = 0;
  for (int k = 0; k < y.size(); ++k) {
    const Eigen::VectorXd fd = centralDifference(p, y, k, h, equality);
    Eigen::VectorXd fd_fine;
    for (int r = 0; r < fd.size(); ++r) {
      const bool crease = rows[r].group == ConstraintGroup::kPenetration ||
                          rows[r].group == ConstraintGroup::kSelfCollision;
      // The collision rows' distances come out of iterative solves (the ellipsoid's closest
      // point, to a relative 1e-10 or so), whose error the differences amplify: 1e-4 there.
      const double tolerance = (crease ? 1e-4 : 2e-5) * std::max(1.0, std::abs(fd(r)));
      if (std::abs(J(r, k) - fd(r)) <= tolerance) continue;
      if (fd_fine.size() == 0) fd_fine = centralDifference(p, y, k, h / 8, equality);
      if (crease && std::abs(fd_fine(r) - fd(r)) > tolerance) {
        ++creases;
        continue;
      }
      ADD_FAILURE() << (equality ? "equality" : "inequality") << " row " << r << " ("
                    << toString(rows[r].group) << ", " << rows[r].detail << "), variable " << k
                    << ": analytic " << J(r, k) << ", central difference " << fd(r) << " (step "
                    << h << "), " << fd_fine(r) << " (step " << h / 8 << ")";
    }
  }
  // A crease meets a handful of entries at most (one row, the few variables that move it).
  EXPECT_LE(creases, 6) << "entries where the differences straddle a crease";
  if (creases > 0) std::printf("[ creases  ] %d entries straddle a crease\n", creases);
}

void checkGradientsAt(KinestaticProblem& p, const Eigen::VectorXd& y) {
  Eigen::VectorXd g;
  p.objective(y, &g);
  const double h = 1e-6;
  for (int k = 0; k < y.size(); ++k) {
    Eigen::VectorXd yp = y, ym = y;
    yp(k) += h;
    ym(k) -= h;
    const double fd = (p.objective(yp, nullptr) - p.objective(ym, nullptr)) / (2 * h);
    EXPECT_NEAR(g(k), fd, 1e-5 * std::max(1.0, std::abs(fd))) << "objective, variable " << k;
  }
  expectJacobianMatches(p, y, true);
  expectJacobianMatches(p, y, false);
}

void checkGradients(const std::shared_ptr<const GraspProblem>& problem, int points) {
  KinestaticProblem p(problem);
  std::mt19937_64 rng(42);
  for (int i = 0; i < points; ++i) {
    if (!problem->hand->planar) {
      std::normal_distribution<double> n(0, 1);
      Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
      p.setPalmBaseRotation(q.normalized().toRotationMatrix());
    }
    Eigen::VectorXd y = randomPoint(p, rng);
    // Small rotation parameters, as during a solve (the base rotation carries the rest).
    const VariableLayout& L = p.layout();
    if (!problem->hand->planar) y.segment<3>(L.palm + 3) *= 0.2;
    checkGradientsAt(p, y);
  }
}

/// Near the grasps (and the closest attempt) `starts` starts of `problem` find, not at them:
/// there a contact's tangential force can be nil, where the cone's smoothed norm bends within
/// 1e-6 of the force scale, finer than the differences. Each point is the grasp's y moved by
/// 1e-3 of every variable's range (seeded), within the bounds.
void checkGradientsNearGrasps(GraspProblem problem, int starts, std::uint64_t seed) {
  problem.solver.starts = starts;
  problem.solver.threads = 1;
  problem = test_support::untimed(problem);
  const SynthesisResult result = synthesizeGrasps(problem, SynthesisOptions{});
  std::vector<GraspSolution> grasps = result.solutions;
  if (result.has_best_infeasible) grasps.push_back(result.best_infeasible);
  ASSERT_FALSE(grasps.empty());
  KinestaticProblem p(std::make_shared<const GraspProblem>(problem));
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1e-3);
  for (const GraspSolution& s : grasps) {
    p.setPalmBaseRotation(s.y_palm_base);
    Eigen::VectorXd y = s.y;
    for (int k = 0; k < y.size(); ++k) y(k) += n(rng) * (p.upperBounds()(k) - p.lowerBounds()(k));
    checkGradientsAt(p, y.cwiseMax(p.lowerBounds()).cwiseMin(p.upperBounds()));
  }
}

TEST(KinestaticProblem, Example1GradientsMatchFiniteDifferences) {
  checkGradients(loadExample("example1.json"), 5);
}

TEST(KinestaticProblem, Example2GradientsMatchFiniteDifferences) {
  checkGradients(loadExample("example2.json"), 5);
}

// Four fingers on pads, a hand in metres whose first finger joints turn about the finger's
// own axis, and fingers side by side (self-collision rows active): near the grasps of two
// starts. (At random points this hand lies deep inside its sphere, where the
// inside distance of a cylinder has creases that central differences straddle.)
TEST(KinestaticProblem, FourFingerPadGradientsMatchFiniteDifferences) {
  GraspProblem problem = *loadExample("allegro_sphere40_pads.json");
  checkGradientsNearGrasps(problem, 2, 7);
}

// A power grasp: a palm site (its force an unknown of y, its point sliding over the face) and
// phalanx sites (sliding along the phalanx), at random points and near the solver's grasps.
TEST(KinestaticProblem, PowerGraspGradientsMatchFiniteDifferences) {
  GraspProblem problem = *loadExample("sah_cylinder_power.json");
  const auto shared = std::make_shared<const GraspProblem>(problem);
  {
    KinestaticProblem p(shared);
    // The palm's force: 3 unknowns; palm slide 2, phalanx slides 1 each, pads 2 each.
    EXPECT_EQ(p.layout().force_size[0], 3);
    EXPECT_EQ(p.layout().beta_size[0], 2);
    EXPECT_EQ(p.layout().beta_size[1], 1);
    EXPECT_EQ(p.layout().force_size[1], 0);
  }
  checkGradients(shared, 3);
  checkGradientsNearGrasps(problem, 4, 11);
  // A frictionless palm: one unknown, the force's magnitude along the object's normal at the
  // contact, whose direction turns with the contact's surface parameters.
  GraspProblem frictionless = problem;
  frictionless.contacts[0].model = ContactModel::kPC;
  const auto shared_pc = std::make_shared<const GraspProblem>(frictionless);
  EXPECT_EQ(KinestaticProblem(shared_pc).layout().force_size[0], 1);
  checkGradients(shared_pc, 5);
}

TEST(KinestaticProblem, SoftFingerAndFrictionlessGradientsMatchFiniteDifferences) {
  for (const char* file : {"example1.json", "example2.json"}) {
    GraspProblem sf = *loadExample(file);
    const bool planar = sf.hand->planar;
    for (std::size_t c = 0; c < sf.contacts.size(); ++c) {
      ContactSpec& spec = sf.contacts[c];
      if (c == 0) {
        spec.model = ContactModel::kPC;
        spec.stiffness = Eigen::VectorXd::Constant(1, spec.stiffness(0));
      } else {
        spec.model = ContactModel::kSF;
        Eigen::VectorXd k(planar ? 3 : 4);
        k.setConstant(spec.stiffness(0));
        k(k.size() - 1) = 0.7 * spec.stiffness(0) * sf.object->boundingRadius();
        spec.stiffness = k;
      }
    }
    checkGradients(std::make_shared<const GraspProblem>(sf), 3);
  }
}

TEST(KinestaticProblem, LayoutMatchesThePaperDimensions) {
  // Example 1: 3m + sum a_c = 12 + 2 unknowns plus the SE(2) palm; Example 2: 30 + 6 + 6.
  KinestaticProblem p1(loadExample("example1.json"));
  EXPECT_EQ(p1.variableCount(), 3 * 4 + 3 + 2);
  KinestaticProblem p2(loadExample("example2.json"));
  EXPECT_EQ(p2.variableCount(), 3 * 10 + 6 + 6);
  // Equalities: reachability D n, alignment (D - 1) n when aligned, object balance D, hand m.
  EXPECT_EQ(p1.equalityCount(), 2 * 2 + 3 + 4);
  EXPECT_EQ(p2.equalityCount(), 3 * 3 + 2 * 3 + 6 + 10);
}

}  // namespace
}  // namespace prehensile

namespace prehensile {
namespace {

// A solution's y, with the palm base rotation it is relative to, decodes on a fresh
// formulation to the same poses, violation and energy, for a spatial example and a mesh
// problem.
TEST(KinestaticProblem, SolutionsReEvaluateFromTheirVariables) {
  for (const char* file : {"resources/problems/example2.json", "objects/box/box.json"}) {
    SCOPED_TRACE(file);
    GraspProblem problem = readProblemFile(kRoot / file, plugin::defaultHandRegistry(),
                                           ProblemSearchPaths{{kRoot}, {}});
    problem.solver.starts = 4;
    problem = test_support::untimed(problem);
    SynthesisOptions options;
    options.diagnose_infeasible = false;
    const SynthesisResult r = synthesizeGrasps(problem, options);
    ASSERT_FALSE(r.solutions.empty());
    KinestaticProblem fresh(std::make_shared<const GraspProblem>(problem));
    for (const GraspSolution& s : r.solutions) {
      fresh.setPalmBaseRotation(s.y_palm_base);
      const GraspSolution d = fresh.decode(s.y);
      EXPECT_TRUE(d.X_WP.isApprox(s.X_WP, 1e-12)) << "start " << s.start_index;
      EXPECT_TRUE(d.q_touching.isApprox(s.q_touching, 1e-12));
      EXPECT_TRUE(d.q_grasping.isApprox(s.q_grasping, 1e-12));
      EXPECT_TRUE(d.q_reference.isApprox(s.q_reference, 1e-12));
      EXPECT_NEAR(d.energy, s.energy, 1e-9 * std::max(1.0, s.energy));
      EXPECT_NEAR(d.max_violation, s.max_violation, 1e-9);
      // Without its base rotation the same y is another palm pose (unless the base was I).
      if (!s.y_palm_base.isApprox(Eigen::Matrix3d::Identity(), 1e-9)) {
        fresh.setPalmBaseRotation(Eigen::Matrix3d::Identity());
        EXPECT_FALSE(fresh.decode(s.y).X_WP.isApprox(s.X_WP, 1e-6));
      }
    }
  }
}

}  // namespace
}  // namespace prehensile

namespace prehensile {
namespace {

/// Two synergies for the SAH of example 2: the thumb's flexion, and the fingers' flexion.
SynergyBasis twoSahSynergies(const HandModel& hand) {
  SynergyBasis b;
  b.names = {"thumb", "fingers"};
  b.mean = hand.rest_posture;
  b.columns.setZero(hand.dofCount(), 2);
  for (int d = 0; d < hand.dofCount(); ++d) {
    const std::string& n = hand.dof_names[static_cast<std::size_t>(d)];
    const bool thumb = n.rfind("thumb", 0) == 0;
    b.columns(d, thumb ? 0 : 1) = n.back() == '0' ? 0.5 : 0.4;
  }
  b.columns.col(0).normalize();
  b.columns.col(1).normalize();
  b.z_lower = Eigen::Vector2d(-3, -3);
  b.z_upper = Eigen::Vector2d(3, 3);
  return b;
}

// The reference hand on two synergies: y holds z (2 numbers) instead of q_r (10), and the rows
// that read q_r (hand balance, torque limits, the energy) differentiate through q_r = mean + S z.
TEST(KinestaticProblem, SynergyGradientsMatchFiniteDifferences) {
  GraspProblem problem = *loadExample("example2.json");
  problem.synergies = twoSahSynergies(*problem.hand);
  validate(problem);
  const auto shared = std::make_shared<const GraspProblem>(problem);
  KinestaticProblem p(shared);
  EXPECT_EQ(p.variableCount(), 2 + 2 * 10 + 6 + 6);
  EXPECT_EQ(p.layout().synergies, 2);
  checkGradients(shared, 4);
  // y carries z; the reference it encodes is mean + S z.
  Eigen::VectorXd y = 0.5 * (p.lowerBounds() + p.upperBounds());
  y.head<2>() << 0.7, -0.3;
  const Eigen::VectorXd q_r = p.referenceConfiguration(y);
  EXPECT_TRUE(q_r.isApprox(problem.synergies.reference(Eigen::Vector2d(0.7, -0.3)), 1e-12));
  Eigen::VectorXd y2 = y;
  y2.head<2>().setZero();
  p.setReferenceConfiguration(q_r, y2);
  EXPECT_NEAR(y2(0), 0.7, 1e-12);
  EXPECT_NEAR(y2(1), -0.3, 1e-12);
  EXPECT_TRUE(p.decode(y).q_reference.isApprox(q_r, 1e-12));
  EXPECT_TRUE(p.decode(y).synergy_z.isApprox(Eigen::Vector2d(0.7, -0.3), 1e-12));
}

}  // namespace
}  // namespace prehensile
