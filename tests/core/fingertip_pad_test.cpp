// Contacts anywhere on a rounded fingertip pad: derivatives with respect to the pad
// parameters, equivalence with the fixed point when the pad has no extent, and grasps of
// objects the fixed-point model cannot hold, each re-checked by the independent checker.
#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "support/solution_checker.hpp"
#include "support/untimed_problem.hpp"

namespace prehensile {
namespace {

const std::filesystem::path kRoot = PREHENSILE_DATA_DIR;

GraspProblem example(const std::string& file) {
  return test_support::untimed(readProblemFile(kRoot / "resources/problems" / file,
                                               plugin::defaultHandRegistry(),
                                               ProblemSearchPaths{{kRoot}}));
}

GraspProblem withPads(GraspProblem p, double max_angle = -1) {
  if (max_angle >= 0) {
    auto hand = std::make_shared<HandModel>(*p.hand);
    for (Finger& f : hand->fingers) f.contact.pad.max_angle = max_angle;
    p.hand = hand;
  }
  for (ContactSpec& c : p.contacts) c.use_pad = true;
  return p;
}

void expectVerified(const GraspProblem& problem, const SynthesisResult& result,
                    const std::string& name) {
  const auto path = std::filesystem::temp_directory_path() / ("prehensile_pad_" + name + ".json");
  writeFileAtomically(path, serializeSolution(problem, result, kRoot));
  const auto failures = checker::checkSolutionFile(path, kRoot);
  EXPECT_TRUE(failures.empty()) << name << "\n" << checker::formatFailures(failures);
}

TEST(FingertipPad, BetaDerivativesMatchFiniteDifferences) {
  for (const char* file : {"example1.json", "example2.json"}) {
    auto problem = std::make_shared<const GraspProblem>(withPads(example(file)));
    KinestaticProblem p(problem);
    const VariableLayout& L = p.layout();
    ASSERT_GT(L.beta_size[0], 0) << file;
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0.05, 0.95);
    for (int trial = 0; trial < 3; ++trial) {
      Eigen::VectorXd y(p.variableCount());
      for (int k = 0; k < y.size(); ++k)
        y(k) = p.lowerBounds()(k) + (p.upperBounds()(k) - p.lowerBounds()(k)) * u(rng);
      for (int d = 0; d < (problem->hand->planar ? 2 : 3); ++d) y(L.palm + d) *= 0.3;
      if (!problem->hand->planar) y.segment<3>(L.palm + 3) *= 0.2;
      for (int k = 0; k < L.dofs; ++k) y(L.q_grasping + k) = y(L.q_touching + k) + 0.02;
      Eigen::VectorXd ce, ci;
      Eigen::MatrixXd Je, Ji;
      p.equalities(y, ce, &Je);
      p.inequalities(y, ci, &Ji);
      const double h = 1e-6;
      for (std::size_t c = 0; c < L.beta_offset.size(); ++c)
        for (int b = 0; b < L.beta_size[c]; ++b) {
          const int k = L.beta_offset[c] + b;
          Eigen::VectorXd yp = y, ym = y, cp, cm, ip, im;
          yp(k) += h;
          ym(k) -= h;
          p.equalities(yp, cp, nullptr);
          p.equalities(ym, cm, nullptr);
          p.inequalities(yp, ip, nullptr);
          p.inequalities(ym, im, nullptr);
          const Eigen::VectorXd fe = (cp - cm) / (2 * h), fi = (ip - im) / (2 * h);
          for (int r = 0; r < fe.size(); ++r)
            EXPECT_NEAR(Je(r, k), fe(r), 2e-5 * std::max(1.0, std::abs(fe(r))))
                << file << " equality " << p.equalityRows()[r].detail << ", beta " << k;
          for (int r = 0; r < fi.size(); ++r)
            EXPECT_NEAR(Ji(r, k), fi(r), 2e-5 * std::max(1.0, std::abs(fi(r))))
                << file << " inequality " << p.inequalityRows()[r].detail << ", beta " << k;
        }
    }
  }
}

TEST(FingertipPad, ZeroExtentPadEqualsTheFixedPoint) {
  // The shipped pads have their pole at the fixed fingertip point.
  for (const char* file : {"example1.json", "example2.json"}) {
    GraspProblem fixed = example(file);
    fixed.solver.starts = 4;
    fixed.solver.threads = 1;
    const SynthesisResult a = synthesizeGrasps(fixed);
    const SynthesisResult b = synthesizeGrasps(withPads(fixed, 0.0));
    ASSERT_EQ(a.solutions.size(), b.solutions.size()) << file;
    ASSERT_FALSE(a.solutions.empty()) << file;
    for (std::size_t i = 0; i < a.solutions.size(); ++i)
      EXPECT_NEAR(a.solutions[i].energy, b.solutions[i].energy,
                  1e-6 * std::max(1.0, a.solutions[i].energy))
          << file;
  }
}

SynthesisResult solveSah(const std::string& type,
                         const std::vector<std::pair<std::string, std::vector<double>>>& dims,
                         bool pads, const std::string& name) {
  GraspProblem p = example("sah_sphere40_pads.json");
  p.object = makeParametricSurface(type, dims);
  for (ContactSpec& c : p.contacts) {
    c.region = p.object->domain(0);
    c.use_pad = pads;
  }
  p.solver.starts = 6;
  p.solver.threads = 2;
  p.name = name;
  SynthesisOptions options;
  options.diagnose_infeasible = false;
  const SynthesisResult r = synthesizeGrasps(p, options);
  if (!r.solutions.empty()) expectVerified(p, r, name);
  return r;
}

TEST(FingertipPad, SahWithPadsGraspsSpheres) {
  for (double radius : {30.0, 40.0, 60.0}) {
    const SynthesisResult r =
        solveSah("sphere", {{"radius", {radius}}}, true, "sphere" + std::to_string(int(radius)));
    EXPECT_FALSE(r.solutions.empty()) << "sphere of radius " << radius;
    for (const GraspSolution& s : r.solutions)
      for (const SolvedContact& c : s.contacts) EXPECT_EQ(c.beta_size, 2);
  }
}

TEST(FingertipPad, SahWithPadsGraspsACylinderOnItsSide) {
  // Axis along world z; the palm pose is free, so "on its side" is the grasp's choice: the
  // contacts are restricted to the curved side.
  const SynthesisResult r =
      solveSah("cylinder", {{"radius", {30.0}}, {"length", {140.0}}}, true, "cylinder");
  EXPECT_FALSE(r.solutions.empty());
}

TEST(FingertipPad, FixedPointsCannotGraspTheSphere) {
  // kinestatic-model.md: with fixed points the SAH grasps no sphere from 35 to 70 mm.
  const SynthesisResult r = solveSah("sphere", {{"radius", {40.0}}}, false, "sphere40_fixed");
  EXPECT_TRUE(r.solutions.empty());
}

}  // namespace
}  // namespace prehensile
