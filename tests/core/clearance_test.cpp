#include "prehensile/core/clearance/clearance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

namespace prehensile {
namespace {

constexpr double kLinkRadius = 0.1;
constexpr double kLinkLength = 2.0;

/// A palm (with a small box, to test include_palm) and one revolute joint about z at the
/// palm origin driving a single link that extends along its x axis for kLinkLength; the
/// contact point is the link's far end.
HandModel oneLinkHand(LinkShape::Kind kind = LinkShape::Kind::kCylinder) {
  HandModel hand;
  hand.name = "one-link";
  Link palm;
  palm.name = "palm";
  LinkShape palm_box;
  palm_box.kind = LinkShape::Kind::kBox;
  palm_box.size = Eigen::Vector3d(0.2, 0.2, 0.2);
  palm_box.X_LS.translation() = Eigen::Vector3d(-0.3, 0, 0);
  palm.collisions.push_back(palm_box);
  Link link;
  link.name = "phalanx";
  link.parent_joint = 0;
  LinkShape shape;
  shape.kind = kind;
  switch (kind) {
    case LinkShape::Kind::kBox:
      shape.size = Eigen::Vector3d(kLinkLength, 2 * kLinkRadius, 2 * kLinkRadius);
      break;
    case LinkShape::Kind::kCapsule:
      shape.size = Eigen::Vector3d(kLinkRadius, kLinkLength - 2 * kLinkRadius, 0);
      break;
    default:
      shape.size = Eigen::Vector3d(kLinkRadius, kLinkLength, 0);
  }
  if (kind != LinkShape::Kind::kBox) {
    // Cylinder and capsule axes are the shape's z: turn it onto the link's x.
    shape.X_LS.linear() =
        Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
  }
  shape.X_LS.translation() = Eigen::Vector3d(0.5 * kLinkLength, 0, 0);
  link.collisions.push_back(shape);
  hand.links = {palm, link};
  Joint joint;
  joint.name = "j0";
  joint.type = JointType::kRevolute;
  joint.parent_link = 0;
  joint.child_link = 1;
  joint.dof = 0;
  joint.lower = -3;
  joint.upper = 3;
  hand.joints = {joint};
  hand.dof_names = {"j0"};
  hand.dof_lower = Eigen::VectorXd::Constant(1, -3);
  hand.dof_upper = Eigen::VectorXd::Constant(1, 3);
  Finger finger;
  finger.name = "f";
  finger.joints = {0};
  finger.links = {1};
  finger.dofs = {0};
  finger.tip_link = 1;
  finger.contact.p_T = Eigen::Vector3d(kLinkLength, 0, 0);
  hand.fingers = {finger};
  return hand;
}

HandState stateAt(const HandModel& hand, double q0) {
  HandState state(hand);
  forwardKinematics(hand, Eigen::VectorXd::Constant(1, q0), state);
  return state;
}

Eigen::Isometry3d palmAt(double x, double y, double z = 0.0) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

/// A request (GCC's -Wextra warns on designated initialisers that skip a member).
ClearanceRequest requestWith(double tip_exclusion_radius, bool include_palm,
                             std::vector<Eigen::Vector3d> p_T_contacts = {}) {
  ClearanceRequest request;
  request.p_T_contacts = std::move(p_T_contacts);
  request.tip_exclusion_radius = tip_exclusion_radius;
  request.include_palm = include_palm;
  return request;
}

const ClearanceRequest kNoExclusion = requestWith(0.0, false);

TEST(Clearance, SphereAndCylinderLinkAtKnownDistance) {
  const HandModel hand = oneLinkHand();
  const auto sphere = makeParametricSurface("sphere", {{"radius", {1.0}}});
  const ClearanceChecker checker(hand, *sphere);
  // Link along x from (-1, 1.5) to (1, 1.5): its surface is 0.4 above the sphere at x = 0.
  const ClearanceResult r = checker.compute(stateAt(hand, 0.0), palmAt(-1, 1.5), kNoExclusion);
  ASSERT_EQ(r.links.size(), 1u);
  EXPECT_NEAR(r.min_distance, 0.4, 1e-6);
  EXPECT_EQ(r.closest_link, 1);
  EXPECT_LT((r.links[0].p_W_object - Eigen::Vector3d(0, 1, 0)).norm(), 1e-6);
  EXPECT_LT((r.links[0].p_W_link - Eigen::Vector3d(0, 1.4, 0)).norm(), 1e-6);
  // The same through the joint: at q = pi/2 the link points along +y from the palm at
  // (0, 1.2), so its end disc is 0.2 from the sphere.
  const ClearanceResult up =
      checker.compute(stateAt(hand, std::numbers::pi / 2), palmAt(0, 1.2), kNoExclusion);
  EXPECT_NEAR(up.min_distance, 0.2, 1e-6);
}

TEST(Clearance, PenetrationIsNegative) {
  const HandModel hand = oneLinkHand();
  const auto sphere = makeParametricSurface("sphere", {{"radius", {1.0}}});
  const ClearanceChecker checker(hand, *sphere);
  const ClearanceResult r = checker.compute(stateAt(hand, 0.0), palmAt(-1, 0.95), kNoExclusion);
  EXPECT_LT(r.min_distance, 0.0);
  EXPECT_LT(r.links[0].distance, 0.0);
  // The link's underside is at y = 0.85, the sphere's top at 1: lifting the link by 0.15
  // separates them, and nothing shorter does.
  EXPECT_NEAR(r.min_distance, -0.15, 1e-6);
  EXPECT_NEAR(r.links[0].p_W_object.y(), 1.0, 1e-6);
}

TEST(Clearance, SpatialPrimitivePenetrationDepth) {
  const HandModel hand = oneLinkHand(LinkShape::Kind::kCapsule);
  const HandState state = stateAt(hand, 0.0);
  {
    // Capsule axis at z = 0.7 across an ellipsoid whose top is at z = 1: 0.4 deep.
    const auto ellipsoid = makeParametricSurface("ellipsoid", {{"semi_axes", {3, 2, 1}}});
    const ClearanceChecker checker(hand, *ellipsoid);
    EXPECT_NEAR(checker.compute(state, palmAt(-1, 0, 0.7), kNoExclusion).min_distance, -0.4, 1e-6);
  }
  {
    // Capped cylinder (radius 0.5, ends at z = +-1): the capsule 0.15 under its top end.
    const auto cylinder = makeParametricSurface("cylinder", {{"radius", {0.5}}, {"length", {2}}});
    const ClearanceChecker checker(hand, *cylinder);
    EXPECT_NEAR(checker.compute(state, palmAt(-1, 0, 0.95), kNoExclusion).min_distance, -0.15,
                1e-6);
  }
}

/// The planar ellipse of the paper's Example 1.
constexpr double kEllipseA = 0.8, kEllipseB = 0.7;

/// Palm pose that puts the link's joint `gap` outside the ellipse along its outward normal
/// at parameter g, the link pointing outward along that normal.
Eigen::Isometry3d palmOnNormal(double g, double gap) {
  const Eigen::Vector2d p(kEllipseA * std::cos(g), kEllipseB * std::sin(g));
  const Eigen::Vector2d n =
      Eigen::Vector2d(std::cos(g) / kEllipseA, std::sin(g) / kEllipseB).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() =
      Eigen::AngleAxisd(std::atan2(n.y(), n.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() << p + gap * n, 0.0;
  return X;
}

TEST(Clearance, PlanarEllipseExactDistance) {
  const auto ellipse = makeParametricSurface("ellipse", {{"semi_axes", {kEllipseA, kEllipseB}}});
  for (const auto kind : {LinkShape::Kind::kCylinder, LinkShape::Kind::kCapsule}) {
    const HandModel hand = oneLinkHand(kind);
    const ClearanceChecker checker(hand, *ellipse);
    const HandState state = stateAt(hand, 0.0);
    // The link's near end (the cylinder's flat end, the capsule's cap) is `gap` from the
    // curve along its normal; the curve is convex, so that is the distance. Thinner than
    // the link radius (0.1), the old extruded band (+-0.02) gave wrong answers here.
    for (const double g : {0.3, 0.9, 2.0, 4.4}) {
      for (const double gap : {0.03, 0.25}) {
        const ClearanceResult r = checker.compute(state, palmOnNormal(g, gap), kNoExclusion);
        ASSERT_EQ(r.links.size(), 1u);
        EXPECT_NEAR(r.min_distance, gap, 1e-6) << static_cast<int>(kind) << " g " << g;
        const Eigen::Vector3d p(kEllipseA * std::cos(g), kEllipseB * std::sin(g), 0.0);
        EXPECT_LT((r.links[0].p_W_object - p).head<2>().norm(), 1e-6) << g;
      }
    }
  }
  // A link lying across the ellipse, 0.3 above its top.
  const HandModel hand = oneLinkHand();
  const ClearanceChecker checker(hand, *ellipse);
  EXPECT_NEAR(checker.compute(stateAt(hand, 0.0), palmAt(-1, kEllipseB + 0.1 + 0.3), kNoExclusion)
                  .min_distance,
              0.3, 1e-6);
}

TEST(Clearance, PlanarEllipsePenetrationDepth) {
  const auto ellipse = makeParametricSurface("ellipse", {{"semi_axes", {kEllipseA, kEllipseB}}});
  const HandModel hand = oneLinkHand();
  const ClearanceChecker checker(hand, *ellipse);
  const HandState state = stateAt(hand, 0.0);
  // The link (x from -1 to 1, radius 0.1) spans the ellipse; its underside is 0.05, then
  // 0.3, below the top (0, 0.7): lifting it by that much is the shortest way out.
  EXPECT_NEAR(checker.compute(state, palmAt(-1, 0.75), kNoExclusion).min_distance, -0.05, 5e-3);
  EXPECT_NEAR(checker.compute(state, palmAt(-1, 0.5), kNoExclusion).min_distance, -0.3, 0.03);
  // Along the normal, 0.02 deep.
  EXPECT_NEAR(checker.compute(state, palmOnNormal(0.9, -0.02), kNoExclusion).min_distance, -0.02,
              2e-3);
  // A short link wholly inside, at the centre: 0.7 + 0.05 to get it out upwards.
  HandModel small = oneLinkHand();
  small.links[1].collisions[0].size = Eigen::Vector3d(0.05, 0.5, 0);
  small.links[1].collisions[0].X_LS.translation() = Eigen::Vector3d(0.25, 0, 0);
  const ClearanceChecker inner(small, *ellipse);
  EXPECT_NEAR(inner.compute(stateAt(small, 0.0), palmAt(-0.25, 0), kNoExclusion).min_distance,
              -0.75, 0.075);
}

TEST(Clearance, TipExclusionIgnoresTheTouchingTip) {
  const auto sphere = makeParametricSurface("sphere", {{"radius", {1.0}}});
  for (const auto kind :
       {LinkShape::Kind::kCylinder, LinkShape::Kind::kCapsule, LinkShape::Kind::kBox}) {
    const HandModel hand = oneLinkHand(kind);
    const ClearanceChecker checker(hand, *sphere);
    // The link points at the sphere centre and its tip is 0.05 deep in the sphere.
    const HandState state = stateAt(hand, 0.0);
    const Eigen::Isometry3d X_WP = palmAt(-2.95, 0);
    EXPECT_LT(checker.compute(state, X_WP, kNoExclusion).min_distance, 0.0);
    // Default exclusion: the shared rule, max(2 * 0.1, 0.25 * 2) = 0.5 before the contact
    // point, so 0.45 of clearance.
    const double exclusion = defaultTipExclusion(kLinkLength, kLinkRadius);
    EXPECT_DOUBLE_EQ(exclusion, 0.5);
    const ClearanceResult r = checker.compute(state, X_WP, requestWith(-1.0, false));
    EXPECT_NEAR(r.min_distance, exclusion - 0.05, 1e-6) << static_cast<int>(kind);
    // An explicit radius and contact point.
    const ClearanceResult r2 =
        checker.compute(state, X_WP, requestWith(0.3, false, {Eigen::Vector3d(kLinkLength, 0, 0)}));
    EXPECT_NEAR(r2.min_distance, 0.25, 1e-6) << static_cast<int>(kind);
    // Excluding the whole link leaves nothing to measure.
    const ClearanceResult r3 = checker.compute(state, X_WP, requestWith(5.0, false));
    EXPECT_TRUE(r3.links.empty());
    EXPECT_EQ(r3.closest_link, -1);
  }
}

TEST(Clearance, TipExclusionTrimsARoundTip) {
  // A tip sphere of radius 0.2 centred 0.2 before the contact point.
  HandModel hand = oneLinkHand();
  LinkShape& tip = hand.links[1].collisions[0];
  tip.kind = LinkShape::Kind::kSphere;
  tip.size = Eigen::Vector3d(0.2, 0, 0);
  tip.X_LS = Eigen::Isometry3d::Identity();
  tip.X_LS.translation() = Eigen::Vector3d(1.8, 0, 0);
  const auto sphere = makeParametricSurface("sphere", {{"radius", {1.0}}});
  const ClearanceChecker checker(hand, *sphere);
  const HandState state = stateAt(hand, 0.0);
  const Eigen::Isometry3d X_WP = palmAt(-2.95, 0);
  EXPECT_LT(checker.compute(state, X_WP, kNoExclusion).min_distance, 0.0);
  // Cut 0.3 before the contact: the largest sphere left in the cap reaches 1.7 in the link.
  EXPECT_NEAR(checker.compute(state, X_WP, requestWith(0.3, false)).min_distance, 0.25, 1e-6);
  // The default 0.5 removes the whole sphere (1.6 to 2.0 along the link).
  EXPECT_TRUE(checker.compute(state, X_WP, requestWith(-1.0, false)).links.empty());
}

TEST(Clearance, PalmIsIncludedOnRequest) {
  const HandModel hand = oneLinkHand();
  const auto sphere = makeParametricSurface("sphere", {{"radius", {1.0}}});
  const ClearanceChecker checker(hand, *sphere);
  // Palm box centred at (-0.3, 1.5) in the world: its bottom face is 0.4 above the sphere
  // top; the link (along x from (0, 1.5)) is 0.4 away too, so lift the link out of the way.
  const HandState state = stateAt(hand, std::numbers::pi / 2);
  const ClearanceResult with = checker.compute(state, palmAt(0.3, 1.5), {});
  const ClearanceResult without =
      checker.compute(state, palmAt(0.3, 1.5), requestWith(-1.0, false));
  EXPECT_NEAR(with.min_distance, 0.4, 1e-6);
  EXPECT_EQ(with.closest_link, 0);
  EXPECT_EQ(with.links.size(), 2u);
  EXPECT_EQ(without.links.size(), 1u);
  EXPECT_GT(without.min_distance, 0.45);
}

TEST(Clearance, OtherObjects) {
  const HandModel hand = oneLinkHand();
  const HandState state = stateAt(hand, 0.0);
  {
    const auto cylinder = makeParametricSurface("cylinder", {{"radius", {0.5}}, {"length", {2}}});
    const ClearanceChecker checker(hand, *cylinder);
    EXPECT_NEAR(checker.compute(state, palmAt(-1, 0, 1.5), kNoExclusion).min_distance, 0.4, 1e-6);
  }
  {
    const auto ellipsoid = makeParametricSurface("ellipsoid", {{"semi_axes", {3, 2, 1}}});
    const ClearanceChecker checker(hand, *ellipsoid);
    EXPECT_NEAR(checker.compute(state, palmAt(-1, 0, 1.5), kNoExclusion).min_distance, 0.4, 1e-5);
  }
  {
    // Tessellated: a superquadric with unit exponents is the unit sphere; the mesh is inscribed.
    const auto sq =
        makeParametricSurface("superquadric", {{"semi_axes", {1, 1, 1}}, {"exponents", {1, 1}}});
    const ClearanceChecker checker(hand, *sq);
    EXPECT_NEAR(checker.compute(state, palmAt(-1, 1.5), kNoExclusion).min_distance, 0.4, 2e-3);
    EXPECT_LT(checker.compute(state, palmAt(-1, 0.95), kNoExclusion).min_distance, 0.0);
    // A link wholly inside the tessellated surface is inside, not clear.
    HandModel small = oneLinkHand();
    small.links[1].collisions[0].size = Eigen::Vector3d(0.05, 0.5, 0);
    small.links[1].collisions[0].X_LS.translation() = Eigen::Vector3d(0.25, 0, 0);
    const ClearanceChecker inner(small, *sq);
    EXPECT_LT(inner.compute(stateAt(small, 0.0), palmAt(-0.25, 0), kNoExclusion).min_distance, 0.0);
  }
  {
    // Planar ellipse through its extruded band.
    const auto ellipse = makeParametricSurface("ellipse", {{"semi_axes", {0.8, 0.7}}});
    const ClearanceChecker checker(hand, *ellipse);
    EXPECT_NEAR(checker.compute(state, palmAt(-1, 1.2), kNoExclusion).min_distance, 0.4, 1e-3);
  }
}

TEST(Clearance, RejectsMismatchedInputs) {
  const HandModel hand = oneLinkHand();
  const auto sphere = makeParametricSurface("sphere", {{"radius", {1.0}}});
  const ClearanceChecker checker(hand, *sphere);
  EXPECT_THROW(checker.compute(HandState{}, Eigen::Isometry3d::Identity()), std::invalid_argument);
  ClearanceRequest request;
  request.p_T_contacts = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  EXPECT_THROW(checker.compute(stateAt(hand, 0), Eigen::Isometry3d::Identity(), request),
               std::invalid_argument);
}

}  // namespace
}  // namespace prehensile
