// The whole-hand non-penetration and self-collision rows: analytic gradients against central
// differences where the rows are active, and the rows' conservativeness against the exact
// post-check (ClearanceChecker) at many poses close to the object.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <random>

#include "prehensile/core/clearance/clearance.hpp"
#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "prehensile/core/optim/kinestatic_problem.hpp"
#include "support/untimed_problem.hpp"

namespace prehensile {
namespace {

const std::filesystem::path kRoot = PREHENSILE_DATA_DIR;

std::shared_ptr<const GraspProblem> load(const std::filesystem::path& file) {
  GraspProblem p = test_support::untimed(
      readProblemFile(kRoot / file, plugin::defaultHandRegistry(), ProblemSearchPaths{{kRoot}}));
  p.solver.starts = 4;
  p.solver.threads = 2;
  return std::make_shared<const GraspProblem>(std::move(p));
}

bool isCollisionRow(const ConstraintRow& row) {
  return row.group == ConstraintGroup::kPenetration || row.group == ConstraintGroup::kSelfCollision;
}

// A pose near one of the solver's grasps: the grasp's unknowns, with the formulation's palm
// base rotation set to the grasp's (a solution's own y belongs to its attempt's base), then
// jittered. Leaves p's base rotation at the grasp's.
struct Pose {
  Eigen::Matrix3d base;
  Eigen::VectorXd y;
};

std::vector<Pose> posesNearGrasps(KinestaticProblem& p, double jitter, int per_grasp,
                                  std::mt19937_64& rng) {
  SynthesisOptions quiet;
  quiet.diagnose_infeasible = false;
  const SynthesisResult r = synthesizeGrasps(p.problem(), quiet);
  std::vector<Pose> out;
  std::normal_distribution<double> n(0.0, 1.0);
  const VariableLayout& L = p.layout();
  for (const GraspSolution& s : r.solutions) {
    Eigen::VectorXd y = Eigen::VectorXd::Zero(L.size);
    y.segment(L.q_reference, L.dofs) = s.q_reference;
    y.segment(L.q_grasping, L.dofs) = s.q_grasping;
    y.segment(L.q_touching, L.dofs) = s.q_touching;
    p.setPalmBaseRotation(s.X_WP.linear());
    p.setPalmPose(s.X_WP, y);
    for (std::size_t c = 0; c < s.contacts.size(); ++c) {
      for (int a = 0; a < L.gamma_size[c]; ++a) y(L.gamma_offset[c] + a) = s.contacts[c].gamma(a);
      for (int b = 0; b < L.beta_size[c]; ++b) y(L.beta_offset[c] + b) = s.contacts[c].beta(b);
    }
    for (int k = 0; k < per_grasp; ++k) {
      Eigen::VectorXd yk = y;
      for (int i = 0; i < yk.size(); ++i) yk(i) += jitter * n(rng);
      // The palm pulled towards the object (at the origin) by up to 20 %: links come close.
      const int np = p.problem().hand->planar ? 2 : 3;
      yk.segment(L.palm, np) *= 1.0 - 0.2 * k / std::max(per_grasp - 1, 1);
      out.push_back({s.X_WP.linear(), yk});
    }
  }
  return out;
}

void expectCollisionJacobianMatches(const std::filesystem::path& file) {
  const auto problem = load(file);
  KinestaticProblem p(problem);
  std::mt19937_64 rng(7);
  const auto poses = posesNearGrasps(p, 0.05, 3, rng);
  ASSERT_FALSE(poses.empty()) << file;
  int active = 0;
  for (const Pose& pose : poses) {
    p.setPalmBaseRotation(pose.base);
    const Eigen::VectorXd& y = pose.y;
    Eigen::VectorXd c0;
    Eigen::MatrixXd J;
    p.inequalities(y, c0, &J);
    const double h = 1e-6;
    std::vector<int> rows;
    for (int r = 0; r < c0.size(); ++r) {
      const ConstraintRow& row = p.inequalityRows()[r];
      // Rows whose terms are all beyond the band are constant: nothing to check there.
      if (isCollisionRow(row) && c0(r) > -0.098) rows.push_back(r);
    }
    active += static_cast<int>(rows.size());
    for (int k = 0; k < y.size(); ++k) {
      Eigen::VectorXd yp = y, ym = y, cp, cm;
      yp(k) += h;
      ym(k) -= h;
      p.inequalities(yp, cp, nullptr);
      p.inequalities(ym, cm, nullptr);
      for (const int r : rows) {
        const double fd = (cp(r) - cm(r)) / (2 * h);
        EXPECT_NEAR(J(r, k), fd, 1e-4 * std::max(1.0, std::abs(fd)))
            << file << ": row " << r << " (" << p.inequalityRows()[r].detail << "), variable " << k;
      }
    }
  }
  EXPECT_GT(active, 0) << file << ": no collision row near activity was checked";
}

TEST(PenetrationConstraints, GradientsMatchFiniteDifferencesOnTheEllipsoid) {
  expectCollisionJacobianMatches("resources/problems/example2.json");
}

TEST(PenetrationConstraints, GradientsMatchFiniteDifferencesOnALargeBoxMesh) {
  expectCollisionJacobianMatches("tests/data/problems/sah_large_box.json");
}

TEST(PenetrationConstraints, GradientsMatchFiniteDifferencesOnThePlanarHand) {
  expectCollisionJacobianMatches("resources/problems/example1.json");
}

// A link's touching row never says more than the exact distance of that link, save for what
// the sphere chains leave between spheres (3 % of a radius).
void expectRowsConservative(const std::filesystem::path& file) {
  const auto problem = load(file);
  KinestaticProblem p(problem);
  const ClearanceChecker checker(*problem->hand, *problem->object);
  HandState st(*problem->hand);
  std::mt19937_64 rng(11);
  // Small and large jitter: poses just clear, and poses that cut into the object.
  auto poses = posesNearGrasps(p, 0.05, 6, rng);
  for (const Pose& pose : posesNearGrasps(p, 0.2, 6, rng)) poses.push_back(pose);
  ASSERT_FALSE(poses.empty()) << file;
  std::map<std::string, int> link_of_row;
  // Rows named "<link> (touching) inside the object".
  const std::string suffix = " (touching) inside the object";
  for (int r = 0; r < p.inequalityCount(); ++r) {
    const std::string& detail = p.inequalityRows()[r].detail;
    if (p.inequalityRows()[r].group != ConstraintGroup::kPenetration ||
        detail.size() <= suffix.size() ||
        detail.compare(detail.size() - suffix.size(), suffix.size(), suffix) != 0)
      continue;
    link_of_row[detail] = problem->hand->findLink(detail.substr(0, detail.size() - suffix.size()));
  }
  ASSERT_FALSE(link_of_row.empty());
  int compared = 0, penetrating = 0;
  for (const Pose& pose : poses) {
    p.setPalmBaseRotation(pose.base);
    const Eigen::VectorXd& y = pose.y;
    Eigen::VectorXd c;
    p.inequalities(y, c, nullptr);
    const GraspSolution s = p.decode(y);
    forwardKinematics(*problem->hand, s.q_touching, st);
    ClearanceRequest request;
    for (const Finger& f : problem->hand->fingers) request.p_T_contacts.push_back(f.contact.p_T);
    for (const SolvedContact& sc : s.contacts) {
      const FingertipPad& pad = problem->hand->fingers[sc.finger].contact.pad;
      request.p_T_contacts[sc.finger] =
          sc.beta_size > 0 ? Eigen::Vector3d(pad.center_T + pad.radius * pad.axis_T) : sc.p_T;
    }
    const ClearanceResult exact = checker.compute(st, s.X_WP, request);
    for (const LinkClearance& lc : exact.links) {
      if (lc.distance < 0) ++penetrating;
      for (const auto& [detail, link] : link_of_row) {
        if (link != lc.link) continue;
        int r = 0;
        while (p.inequalityRows()[r].detail != detail) ++r;
        const double row_clearance = -c(r) * p.scales().length;
        // A contact's tip link is cut at the exclusion plane; its last kept sphere may sit up
        // to half a radius before the cut, whose rim it then misses by 0.12 of a radius.
        bool tip = false;
        for (const SolvedContact& sc : s.contacts) tip = tip || sc.link == link;
        const double slack =
            (tip ? 0.15 : 0.03) * linkRadius(problem->hand->links[link]) + 1e-6 * p.scales().length;
        // Depth definitions differ once both say "inside"; what matters is that a row that
        // says "clear" is not wrong about it.
        if (row_clearance < 0.0) continue;
        EXPECT_GE(lc.distance, -slack) << file << ": " << detail << ", row says " << row_clearance
                                       << ", exact " << lc.distance;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 0);
  // The jittered poses must include penetrating ones, or the test shows nothing.
  EXPECT_GT(penetrating, 0) << file;
}

TEST(PenetrationConstraints, RowsNeverClaimMoreClearanceThanTheExactCheckOnTheEllipsoid) {
  expectRowsConservative("resources/problems/example2.json");
}

TEST(PenetrationConstraints, RowsNeverClaimMoreClearanceThanTheExactCheckOnALargeBoxMesh) {
  expectRowsConservative("tests/data/problems/sah_large_box.json");
}

}  // namespace
}  // namespace prehensile
