// Forward kinematics and Jacobians of the shipped hands: closed forms for the planar hand,
// finite differences for both, the SAH frame conventions of docs/hand-format.md.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <random>
#include <string>

#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"

namespace prehensile {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot(PREHENSILE_DATA_DIR);
const fs::path kPlanar = kRoot / "hands/planar_two_finger/planar_two_finger.hand.json";
const fs::path kSah = kRoot / "hands/schunk_sah/schunk_sah.hand.json";

constexpr double kPi = std::numbers::pi;
double deg(double d) { return d * kPi / 180.0; }

Eigen::VectorXd randomWithinLimits(const HandModel& hand, std::mt19937& rng) {
  Eigen::VectorXd q(hand.dofCount());
  for (int i = 0; i < hand.dofCount(); ++i) {
    q[i] = std::uniform_real_distribution<double>(hand.dof_lower[i], hand.dof_upper[i])(rng);
  }
  return q;
}

Eigen::Vector3d tipPoint(const HandModel& hand, const HandState& state, int finger) {
  const Finger& f = hand.fingers[finger];
  return state.X_PL[f.tip_link] * f.contact.p_T;
}

/// Angular velocity from d R / d q = [w]x R, by central differences.
Eigen::Vector3d vee(const Eigen::Matrix3d& S) {
  return 0.5 * Eigen::Vector3d(S(2, 1) - S(1, 2), S(0, 2) - S(2, 0), S(1, 0) - S(0, 1));
}

void checkJacobiansByFiniteDifferences(const fs::path& sidecar, unsigned seed) {
  const HandModel hand = loadHand(sidecar);
  HandState state(hand), plus(hand), minus(hand);
  std::mt19937 rng(seed);
  const int m = hand.dofCount();
  Eigen::MatrixXd J(3, m), Jw(3, m), J_fd(3, m), Jw_fd(3, m);
  constexpr double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = randomWithinLimits(hand, rng);
    forwardKinematics(hand, q, state);
    for (int f = 0; f < hand.fingerCount(); ++f) {
      const Finger& finger = hand.fingers[f];
      pointJacobian(hand, state, finger.tip_link, finger.contact.p_T, J);
      rotationalJacobian(hand, state, finger.tip_link, Jw);
      const Eigen::Matrix3d R = state.X_PL[finger.tip_link].linear();
      for (int i = 0; i < m; ++i) {
        Eigen::VectorXd qp = q, qm = q;
        qp[i] += h;
        qm[i] -= h;
        forwardKinematics(hand, qp, plus);
        forwardKinematics(hand, qm, minus);
        J_fd.col(i) = (tipPoint(hand, plus, f) - tipPoint(hand, minus, f)) / (2 * h);
        const Eigen::Matrix3d dR =
            (plus.X_PL[finger.tip_link].linear() - minus.X_PL[finger.tip_link].linear()) / (2 * h);
        Jw_fd.col(i) = vee(dR * R.transpose());
      }
      EXPECT_LE((J - J_fd).norm(), 1e-6 * std::max(1.0, J.norm()))
          << sidecar.filename() << " trial " << trial << " finger " << finger.name << "\nJ\n"
          << J << "\nJ_fd\n"
          << J_fd;
      EXPECT_LE((Jw - Jw_fd).norm(), 1e-6 * std::max(1.0, Jw.norm()))
          << sidecar.filename() << " trial " << trial << " finger " << finger.name;
      // Columns of dofs that do not move this finger are exactly zero.
      for (int i = 0; i < m; ++i) {
        if (std::find(finger.dofs.begin(), finger.dofs.end(), i) == finger.dofs.end()) {
          EXPECT_EQ(J.col(i).norm(), 0.0);
          EXPECT_EQ(Jw.col(i).norm(), 0.0);
        }
      }
    }
  }
}

TEST(Kinematics, PlanarJacobiansMatchFiniteDifferences) {
  checkJacobiansByFiniteDifferences(kPlanar, 11);
}

TEST(Kinematics, SahJacobiansMatchFiniteDifferences) {
  checkJacobiansByFiniteDifferences(kSah, 12);
}

TEST(Kinematics, PlanarClosedForm) {
  const HandModel hand = loadHand(kPlanar);
  HandState state(hand);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(4);
  forwardKinematics(hand, q, state);
  EXPECT_TRUE(tipPoint(hand, state, 0).isApprox(Eigen::Vector3d(1, 2, 0)));
  EXPECT_TRUE(tipPoint(hand, state, 1).isApprox(Eigen::Vector3d(-1, 2, 0)));

  // q1 = 90 deg folds either finger flat towards the centre line: the tips swap sides.
  q << deg(90), 0, deg(90), 0;
  forwardKinematics(hand, q, state);
  EXPECT_LE((tipPoint(hand, state, 0) - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
  EXPECT_LE((tipPoint(hand, state, 1) - Eigen::Vector3d(1, 0, 0)).norm(), 1e-12);

  // q2 = 90 deg bends the distal phalanx towards the centre.
  q << 0, deg(90), 0, deg(90);
  forwardKinematics(hand, q, state);
  EXPECT_LE((tipPoint(hand, state, 0) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12);
  EXPECT_LE((tipPoint(hand, state, 1) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12);

  // General closed form: base + R(q1) (0,1) + R(q1+q2) (0,1), mirrored for finger 2.
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    q = randomWithinLimits(hand, rng);
    forwardKinematics(hand, q, state);
    const Eigen::Vector3d f1(1 - std::sin(q[0]) - std::sin(q[0] + q[1]),
                             std::cos(q[0]) + std::cos(q[0] + q[1]), 0);
    const Eigen::Vector3d f2(-1 + std::sin(q[2]) + std::sin(q[2] + q[3]),
                             std::cos(q[2]) + std::cos(q[2] + q[3]), 0);
    EXPECT_LE((tipPoint(hand, state, 0) - f1).norm(), 1e-12);
    EXPECT_LE((tipPoint(hand, state, 1) - f2).norm(), 1e-12);
    // The contact normal is the distal direction.
    const Eigen::Vector3d n1 =
        state.X_PL[hand.fingers[0].tip_link].linear() * hand.fingers[0].contact.n_T;
    EXPECT_LE((n1 - Eigen::Vector3d(-std::sin(q[0] + q[1]), std::cos(q[0] + q[1]), 0)).norm(),
              1e-12);
  }
}

TEST(Kinematics, PlanarHandStaysInPlane) {
  const HandModel hand = loadHand(kPlanar);
  HandState state(hand);
  std::mt19937 rng(5);
  for (int trial = 0; trial < 20; ++trial) {
    forwardKinematics(hand, randomWithinLimits(hand, rng), state);
    for (const Eigen::Isometry3d& X : state.X_PL) {
      EXPECT_NEAR(X.translation().z(), 0.0, 1e-14);
      EXPECT_NEAR(std::abs((X.linear() * Eigen::Vector3d::UnitZ()).z()), 1.0, 1e-14);
    }
    for (std::size_t j = 0; j < hand.joints.size(); ++j) {
      EXPECT_NEAR(std::abs(state.axis_P[j].z()), 1.0, 1e-14);
    }
  }
}

TEST(Kinematics, MimicJointFollowsItsDof) {
  const HandModel hand = loadHand(kSah);
  HandState state(hand), moved(hand);
  const int j3 = hand.findJoint("index_j3");
  const int j4 = hand.findJoint("index_j4");
  const int dof = hand.joints[j3].dof;
  ASSERT_EQ(dof, 6);
  ASSERT_EQ(hand.joints[j4].dof, dof);

  std::mt19937 rng(7);
  const Eigen::VectorXd q = randomWithinLimits(hand, rng);
  EXPECT_DOUBLE_EQ(jointValue(hand.joints[j4], q), q[dof]);
  forwardKinematics(hand, q, state);
  Eigen::VectorXd q2 = q;
  q2[dof] += 0.1;
  forwardKinematics(hand, q2, moved);
  // Both index_l3 (after j3) and index_l4 (after j4) turn by 0.1 relative to their parents.
  for (const char* name : {"index_l3", "index_l4"}) {
    const int l = hand.findLink(name);
    const int parent = hand.joints[hand.links[l].parent_joint].parent_link;
    const Eigen::Matrix3d R_before =
        state.X_PL[parent].linear().transpose() * state.X_PL[l].linear();
    const Eigen::Matrix3d R_after =
        moved.X_PL[parent].linear().transpose() * moved.X_PL[l].linear();
    EXPECT_NEAR(Eigen::AngleAxisd(R_before.transpose() * R_after).angle(), 0.1, 1e-12) << name;
  }
  // The dof's column holds both joints' contributions.
  const Finger& index = hand.fingers[hand.findFinger("index")];
  Eigen::MatrixXd J(3, hand.dofCount());
  pointJacobian(hand, state, index.tip_link, index.contact.p_T, J);
  const Eigen::Vector3d p = tipPoint(hand, state, 1);
  const Eigen::Vector3d expected = state.axis_P[j3].cross(p - state.origin_P[j3]) +
                                   state.axis_P[j4].cross(p - state.origin_P[j4]);
  EXPECT_LE((J.col(dof) - expected).norm(), 1e-12);
  EXPECT_GT(state.axis_P[j4].cross(p - state.origin_P[j4]).norm(), 1.0);
}

TEST(Kinematics, SahFrameConventions) {
  const HandModel hand = loadHand(kSah);
  HandState state(hand);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(10);
  q[0] = deg(90);  // thumb_j0: thumb opposed
  forwardKinematics(hand, q, state);
  auto tipDirection = [&](const char* finger) {
    const Finger& f = hand.fingers[hand.findFinger(finger)];
    return Eigen::Vector3d(state.X_PL[f.tip_link].linear() * f.contact.n_T);
  };
  EXPECT_LE((tipDirection("thumb") - Eigen::Vector3d(-1, 0, 0)).norm(), 1e-12);
  EXPECT_LE((tipDirection("middle") - Eigen::Vector3d(0, 0, 1)).norm(), 1e-12);
  EXPECT_GT(tipDirection("index").z(), 0.999);
  // Straight fingers: tip = base + (67.8 + 30 + 29.5) along the finger.
  EXPECT_LE((tipPoint(hand, state, 2) - Eigen::Vector3d(-4.3, 0, 145.43 + 127.3)).norm(), 1e-9);
  EXPECT_LE((tipPoint(hand, state, 0) - Eigen::Vector3d(-3 - 127.3, 27.1, 0)).norm(), 1e-9);

  // Positive flexion moves the fingertips to the palm's front (-x), the thumb's up (+z).
  Eigen::MatrixXd J(3, 10);
  const Finger& index = hand.fingers[1];
  pointJacobian(hand, state, index.tip_link, index.contact.p_T, J);
  for (int dof : {5, 6}) EXPECT_LT(J(0, dof), -50.0) << hand.dof_names[dof];
  const Finger& thumb = hand.fingers[0];
  pointJacobian(hand, state, thumb.tip_link, thumb.contact.p_T, J);
  for (int dof : {2, 3}) EXPECT_GT(J(2, dof), 20.0) << hand.dof_names[dof];

  // At thumb_j0 = 0 the thumb lies beside the palm, along palm +y.
  q[0] = 0;
  forwardKinematics(hand, q, state);
  EXPECT_LE((tipDirection("thumb") - Eigen::Vector3d(0, 1, 0)).norm(), 1e-12);
}

TEST(Kinematics, RejectsWrongSizes) {
  const HandModel hand = loadHand(kPlanar);
  HandState state(hand);
  EXPECT_THROW(forwardKinematics(hand, Eigen::VectorXd::Zero(3), state), std::invalid_argument);
  forwardKinematics(hand, Eigen::VectorXd::Zero(4), state);
  Eigen::MatrixXd J(3, 3);
  EXPECT_THROW(pointJacobian(hand, state, 1, Eigen::Vector3d::Zero(), J), std::invalid_argument);
  J.resize(3, 4);
  EXPECT_THROW(rotationalJacobian(hand, state, 99, J), std::invalid_argument);
}

}  // namespace
}  // namespace prehensile
