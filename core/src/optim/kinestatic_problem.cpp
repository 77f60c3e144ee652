#include "prehensile/core/optim/kinestatic_problem.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "internal/rotation.hpp"
#include "kinematics/shape_cut.hpp"
#include "optim/penetration_constraints.hpp"
#include "prehensile/core/clearance/clearance.hpp"
#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/object/mesh_distance_grid.hpp"
#include "prehensile/core/object/mesh_surface.hpp"

namespace prehensile {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;
using internal::PathJoint;
using internal::skew;

std::string toString(ConstraintGroup group) {
  switch (group) {
    case ConstraintGroup::kReachability:
      return "reachability (1)";
    case ConstraintGroup::kAlignment:
      return "normal alignment (2)";
    case ConstraintGroup::kPenetration:
      return "no interpenetration (3)";
    case ConstraintGroup::kSelfCollision:
      return "no self-collision";
    case ConstraintGroup::kObjectBalance:
      return "object equilibrium (9)";
    case ConstraintGroup::kFrictionCone:
      return "friction cone (10)";
    case ConstraintGroup::kHandBalance:
      return "hand equilibrium (13)";
    case ConstraintGroup::kTorqueMax:
      return "torque max (15)";
    case ConstraintGroup::kTorqueMin:
      return "torque min (16)";
    case ConstraintGroup::kJointLimits:
      return "joint limits (4, 14)";
    case ConstraintGroup::kSurfaceRegion:
      return "contact region";
  }
  return "unknown";
}

namespace {

/// Smallest normal force of a contact, in force-scale units: (10) asks f_n > 0.
constexpr double kMinNormalForce = 1e-3;

/// The tangent-plane test of the paper's (3): joint origin on the outer side of the
/// tangent plane at its finger's contact.
struct PlaneTest {
  int contact = -1;
  int link = -1;  ///< the joint's child link; its origin is the joint origin
  std::string name;
};

struct ContactData {
  int finger = -1;
  int tip_link = -1;
  int patch = 0;
  Vector3d p_T, n_T;
  std::array<Vector3d, 2> u_T;  ///< tip tangent axes, perpendicular to n_T
  ContactModel model = ContactModel::kPCWF;
  double kn = 1, kt = 1, ktheta = 0, mu = 0.5, nu = 0.1;
  bool align = false;
  bool use_pad = false;
  FingertipPad pad;
  std::vector<PathJoint> path;  ///< revolute joints root -> tip
};

/// The contact point, outward normal and tangents on the fingertip, in the tip frame, with
/// their derivatives with respect to the pad parameters beta (zero for a fixed point).
struct TipGeometry {
  Vector3d p, n;
  std::array<Vector3d, 2> t;  ///< span the tangent plane at p (not unit in general)
  Eigen::Matrix<double, 3, 2> dp = Eigen::Matrix<double, 3, 2>::Zero();
  Eigen::Matrix<double, 3, 2> dn = Eigen::Matrix<double, 3, 2>::Zero();
  std::array<Eigen::Matrix<double, 3, 2>, 2> dt{Eigen::Matrix<double, 3, 2>::Zero(),
                                                Eigen::Matrix<double, 3, 2>::Zero()};
};

/// World position of a link point and its derivatives.
struct PointEval {
  Vector3d p_P;                   ///< palm frame
  Vector3d x;                     ///< world
  MatrixXd J;                     ///< 3 x m, world, dof level
  Eigen::Matrix<double, 3, 6> P;  ///< 3 x palm_size (first columns used)
};

}  // namespace

struct KinestaticProblem::Impl {
  std::shared_ptr<const GraspProblem> problem;
  const HandModel* hand = nullptr;
  const ParametricSurface* object = nullptr;
  bool planar = false;
  int D = 3;  ///< positional rows per vector constraint (2 planar)
  int m = 0;
  VariableLayout L;
  ProblemScales S;
  std::vector<ContactData> contacts;
  std::vector<std::vector<PathJoint>> link_path;  ///< revolute joints root -> link
  std::vector<PlaneTest> plane_tests;
  /// (3) for the whole hand and the hand's self-collision (penetration_constraints.hpp).
  internal::PenetrationConstraints penetration;
  std::vector<bool> dof_active;  ///< dof moves a contact's finger
  VectorXd kq, tau_min, tau_max;
  VectorXd lb, ub;
  std::vector<ConstraintRow> eq_rows, in_rows;
  Matrix3d R_base = Matrix3d::Identity();
  double finger_reach = 0;  ///< Longest palm-to-fingertip chain length at q = 0.

  // Evaluation buffers.
  struct Workspace {
    VectorXd qr, qg, qt;
    MatrixXd dsum_f, dsum_m, djtf, Jw_t, df, dmom, dxg, dfP, dmP, dft;
    std::vector<Vector3d> cj, aj;
    PointEval et, eg;
  } ws;
  HandState st_t, st_g;
  VectorXd cached_y;
  bool cached_grad = false;
  bool cache_valid = false;
  Matrix3d R;
  Vector3d t;
  std::array<Matrix3d, 3> dR;  ///< dR/drot_i
  int n_rot = 0;
  VectorXd eq, in;
  MatrixXd eq_jac, in_jac;
  double obj = 0;
  VectorXd obj_grad;

  explicit Impl(std::shared_ptr<const GraspProblem> p);
  void buildLayout();
  void buildPlaneTests();
  void buildPenetration();
  void buildRows();
  void buildBounds();
  void evaluate(const VectorXd& y, bool grad);
  void palmFromY(const VectorXd& y);
  TipGeometry tipGeometry(std::size_t contact, const VectorXd& y) const;
  void pointEval(const HandState& st, int link, const Vector3d& p_L, bool grad,
                 PointEval& out) const;
  /// d(R v_P)/d palm columns for a palm-frame vector v_P (rotation part only).
  void palmRotationColumns(const Vector3d& v_P, Eigen::Matrix<double, 3, 6>& P) const;
};

KinestaticProblem::Impl::Impl(std::shared_ptr<const GraspProblem> p) : problem(std::move(p)) {
  if (!problem || !problem->hand || !problem->object)
    throw std::invalid_argument("KinestaticProblem: problem without hand or object");
  hand = problem->hand.get();
  object = problem->object.get();
  planar = hand->planar;
  if (planar != object->planar())
    throw std::invalid_argument(planar ? "a planar hand needs a planar object"
                                       : "a spatial hand needs a spatial object");
  D = planar ? 2 : 3;
  m = hand->dofCount();
  kq = problem->joint_stiffness;
  tau_min = problem->torque_min;
  tau_max = problem->torque_max;

  // Revolute path of every link, root first.
  link_path.assign(hand->links.size(), {});
  for (std::size_t l = 0; l < hand->links.size(); ++l) {
    std::vector<PathJoint> path;
    int link = static_cast<int>(l);
    while (link >= 0 && hand->links[link].parent_joint >= 0) {
      const Joint& j = hand->joints[hand->links[link].parent_joint];
      if (j.type == JointType::kRevolute)
        path.push_back({hand->links[link].parent_joint, j.dof, j.multiplier});
      link = j.parent_link;
    }
    std::reverse(path.begin(), path.end());
    link_path[l] = std::move(path);
  }

  dof_active.assign(m, false);
  for (const ContactSpec& cs : problem->contacts) {
    const Finger& f = hand->fingers.at(cs.finger);
    ContactData c;
    c.finger = cs.finger;
    c.tip_link = f.tip_link;
    c.patch = cs.patch;
    c.p_T = f.contact.p_T;
    c.n_T = f.contact.n_T.normalized();
    // Tangents of the fixed normal (the pad's axis for a pad, its normal at the pole).
    const Vector3d n0 = cs.use_pad && f.contact.pad.enabled ? f.contact.pad.axis_T : c.n_T;
    if (planar) {
      c.u_T[0] = Vector3d::UnitZ().cross(n0).normalized();
      c.u_T[1] = Vector3d::UnitZ();
    } else {
      Vector3d a = std::abs(n0.x()) < 0.9 ? Vector3d::UnitX() : Vector3d::UnitY();
      c.u_T[0] = n0.cross(a).normalized();
      c.u_T[1] = n0.cross(c.u_T[0]).normalized();
    }
    c.model = cs.model;
    c.kn = cs.stiffness(0);
    c.kt = cs.model == ContactModel::kPC ? 0.0 : cs.stiffness(1);
    c.ktheta = cs.model == ContactModel::kSF ? cs.stiffness(cs.stiffness.size() - 1) : 0.0;
    c.mu = cs.friction;
    c.nu = cs.torsional_friction;
    c.align = cs.align_normal;
    c.use_pad = cs.use_pad && f.contact.pad.enabled;
    // A rounded pad that touches a smooth surface shares its tangent plane there: without (2)
    // the pad sphere would cut into the object beside the contact point. (A pad of no extent
    // is the fixed point at its pole and keeps the problem's choice.)
    c.pad = f.contact.pad;
    if (c.use_pad && c.pad.max_angle > 0) c.align = true;
    c.path = link_path[c.tip_link];
    for (const PathJoint& pj : c.path) dof_active[pj.dof] = true;
    contacts.push_back(c);
  }

  // Scales: length from the object, torque from the limits, force = torque / finger length.
  S.length = object->boundingRadius();
  double tmin = 0, tmax = 0;
  int n_active = 0;
  for (int k = 0; k < m; ++k) {
    if (!dof_active[k]) continue;
    tmin += tau_min(k);
    tmax += tau_max(k);
    ++n_active;
  }
  n_active = std::max(n_active, 1);
  tmin /= n_active;
  tmax /= n_active;
  S.torque = tmin > 0 ? std::sqrt(tmin * tmax) : 0.1 * tmax;
  double reach = 0;
  {
    HandState st(*hand);
    forwardKinematics(*hand, VectorXd::Zero(m), st);
    for (const ContactData& c : contacts) {
      double len = 0;
      Vector3d prev = Vector3d::Zero();
      bool first = true;
      for (const PathJoint& pj : c.path) {
        const Vector3d o = st.origin_P[pj.joint];
        if (!first) len += (o - prev).norm();
        prev = o;
        first = false;
      }
      len += (st.X_PL[c.tip_link] * c.p_T - prev).norm();
      reach = std::max(reach, len);
    }
  }
  if (reach <= 0) reach = S.length;
  finger_reach = reach;
  S.force = S.torque / reach;
  double kmean = 0;
  for (int k = 0; k < m; ++k) kmean += kq(k);
  kmean /= std::max(m, 1);
  S.energy = S.torque * S.torque / std::max(kmean, 1e-12);

  buildLayout();
  buildPlaneTests();
  buildPenetration();
  buildRows();
  buildBounds();
  st_t = HandState(*hand);
  st_g = HandState(*hand);
  eq.resize(eq_rows.size());
  in.resize(in_rows.size());
  eq_jac.setZero(eq_rows.size(), L.size);
  in_jac.setZero(in_rows.size(), L.size);
  obj_grad.setZero(L.size);
}

void KinestaticProblem::Impl::buildLayout() {
  L.dofs = m;
  L.q_reference = 0;
  L.q_grasping = m;
  L.q_touching = 2 * m;
  L.palm = 3 * m;
  L.palm_size = planar ? 3 : 6;
  n_rot = planar ? 1 : 3;
  L.gamma = L.palm + L.palm_size;
  int off = L.gamma;
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const int a = object->parameterCount();
    L.gamma_offset.push_back(off);
    L.gamma_size.push_back(a);
    off += a;
  }
  L.beta = off;
  for (const ContactData& c : contacts) {
    // A pad of no extent is a fixed point at its pole: no unknowns.
    const int b = c.use_pad && c.pad.max_angle > 0 ? (planar ? 1 : 2) : 0;
    L.beta_offset.push_back(off);
    L.beta_size.push_back(b);
    off += b;
  }
  L.size = off;
}

void KinestaticProblem::Impl::buildPlaneTests() {
  // The paper's tangent-plane test (3) at every joint origin of a contact's finger, fixed
  // joints included: a knuckle mounted on the palm is as much a part of the finger. A fixed
  // joint whose origin is that of a revolute joint of the same finger in every posture (the
  // SAH's base frames, at zero offset: checked in two postures) adds no test, only a copy of
  // a row, and copies change the search's steps (least-squares weights, SLSQP's active
  // sets): it is left out.
  HandState st_a(*hand), st_b(*hand);
  forwardKinematics(*hand, VectorXd::Zero(m).cwiseMax(hand->dof_lower).cwiseMin(hand->dof_upper),
                    st_a);
  forwardKinematics(
      *hand, 0.5 * (hand->dof_lower + hand->dof_upper) + 0.1 * (hand->dof_upper - hand->dof_lower),
      st_b);
  const double same = 1e-9 * S.length;
  for (std::size_t ci = 0; ci < contacts.size(); ++ci) {
    const Finger& f = hand->fingers[contacts[ci].finger];
    for (const int link : f.links) {
      const int pj = hand->links[link].parent_joint;
      if (pj < 0) continue;
      bool copy = false;
      if (hand->joints[pj].type != JointType::kRevolute)
        for (const int other : f.links) {
          const int oj = hand->links[other].parent_joint;
          if (other == link || oj < 0 || hand->joints[oj].type != JointType::kRevolute) continue;
          copy = copy ||
                 ((st_a.X_PL[link].translation() - st_a.X_PL[other].translation()).norm() <= same &&
                  (st_b.X_PL[link].translation() - st_b.X_PL[other].translation()).norm() <= same);
        }
      if (!copy)
        plane_tests.push_back(
            {static_cast<int>(ci), link, f.name + "/" + hand->links[link].name + " origin"});
    }
  }
}

void KinestaticProblem::Impl::buildPenetration() {
  using internal::HandSphere;
  using internal::PenetrationRow;
  // Edge points and object samples: a thirtieth of the object's size, and no coarser than the
  // hand's thinnest rounded part.
  double r_min = std::numeric_limits<double>::infinity();
  for (const Link& link : hand->links)
    for (const LinkShape& s : link.collisions)
      if (s.kind != LinkShape::Kind::kBox && s.kind != LinkShape::Kind::kMesh)
        r_min = std::min(r_min, s.size.x());
  const double spacing = std::min(S.length / 30.0, std::isfinite(r_min) ? r_min : S.length);
  std::vector<internal::LinkCollision> links = internal::buildLinkCollisions(*hand, spacing);

  // The fingertip region each contact leaves out: the part of its tip link beyond a plane
  // normal to the phalanx, defaultTipExclusion before the contact point (clearance.hpp).
  struct Exclusion {
    Vector3d axis;
    double keep_below;
  };
  std::vector<std::optional<Exclusion>> exclusion(hand->links.size());
  for (const ContactData& c : contacts) {
    const Vector3d p_ref =
        c.use_pad ? Vector3d(c.pad.center_T + c.pad.radius * c.pad.axis_T) : c.p_T;
    const double len = p_ref.norm();
    if (len <= 0) continue;
    const double ex = defaultTipExclusion(len, linkRadius(hand->links[c.tip_link]));
    exclusion[c.tip_link] = Exclusion{p_ref / len, len - ex};
  }
  std::vector<PenetrationRow> rows;
  std::vector<internal::LinkCollision> cut_links;
  cut_links.reserve(hand->links.size());  // rows point into it: no reallocation
  for (std::size_t l = 0; l < links.size(); ++l) {
    if (links[l].empty()) continue;
    const bool moves = !link_path[l].empty();
    for (const bool touching : {true, false}) {
      if (!touching && !moves) continue;  // the palm and what is fixed to it: one pose
      // At grasping the contact's tip link is pushed into the object by the contact spring,
      // which stands for the pad's deformation (kinestatic-model.md, (3)): it is left out.
      if (!touching && exclusion[l]) continue;
      const internal::LinkCollision* lc = &links[l];
      if (exclusion[l]) {
        cut_links.push_back(internal::buildLinkCollision(
            internal::cutShapesAtPlane(hand->links[l].collisions, exclusion[l]->axis,
                                       exclusion[l]->keep_below),
            static_cast<int>(l), spacing));
        lc = &cut_links.back();
      }
      PenetrationRow row;
      row.kind = PenetrationRow::Kind::kObject;
      row.touching = touching;
      row.spheres_a = lc->spheres;
      for (const internal::ConvexPiece& p : lc->pieces) row.pieces_a.push_back(&p);
      if (row.spheres_a.empty() && row.pieces_a.empty()) continue;
      row.name = hand->links[l].name + (moves ? (touching ? " (touching)" : " (grasping)") : "");
      rows.push_back(std::move(row));
    }
  }

  // Self-collision: each pair of fingers, and each finger against the palm and what is fixed
  // to it, links mounted on the palm excepted (adjacent in the tree: one revolute joint from
  // it; pairs overlapping at rest are left out later, excludeOverlapping).
  // Capsules meet capsules; edge points and spheres meet the other side's solids.
  auto addSide = [&](const std::vector<int>& side_links, std::vector<HandSphere>& spheres,
                     std::vector<const internal::ConvexPiece*>& pieces,
                     std::vector<internal::HandCapsule>& capsules) {
    for (const int l : side_links) {
      for (const HandSphere& s : links[l].spheres) spheres.push_back(s);
      for (const internal::ConvexPiece& p : links[l].pieces) pieces.push_back(&p);
      for (const internal::HandCapsule& c : links[l].capsules) capsules.push_back(c);
    }
  };
  std::vector<std::vector<int>> finger_links(hand->fingers.size());
  std::vector<int> fixed_links;
  for (std::size_t l = 0; l < links.size(); ++l)
    if (!links[l].empty() && link_path[l].empty()) fixed_links.push_back(static_cast<int>(l));
  for (std::size_t fi = 0; fi < hand->fingers.size(); ++fi)
    for (const int l : hand->fingers[fi].links)
      if (!links[l].empty() && !link_path[l].empty()) finger_links[fi].push_back(l);
  for (const bool touching : {true, false}) {
    const std::string when = touching ? " (touching)" : " (grasping)";
    for (std::size_t fa = 0; fa < finger_links.size(); ++fa) {
      for (std::size_t fb = fa + 1; fb < finger_links.size(); ++fb) {
        PenetrationRow row;
        row.kind = PenetrationRow::Kind::kSelf;
        row.touching = touching;
        addSide(finger_links[fa], row.spheres_a, row.pieces_a, row.capsules_a);
        addSide(finger_links[fb], row.spheres_b, row.pieces_b, row.capsules_b);
        if (row.spheres_a.empty() || row.spheres_b.empty()) continue;
        row.name = "fingers " + hand->fingers[fa].name + " and " + hand->fingers[fb].name + when;
        rows.push_back(std::move(row));
      }
      std::vector<int> away_from_palm;
      for (const int l : finger_links[fa])
        if (!hand->mountedOnPalm(l)) away_from_palm.push_back(l);
      if (away_from_palm.empty() || fixed_links.empty()) continue;
      PenetrationRow row;
      row.kind = PenetrationRow::Kind::kSelf;
      row.touching = touching;
      addSide(away_from_palm, row.spheres_a, row.pieces_a, row.capsules_a);
      addSide(fixed_links, row.spheres_b, row.pieces_b, row.capsules_b);
      row.name = "finger " + hand->fingers[fa].name + " and palm" + when;
      rows.push_back(std::move(row));
    }
  }

  bool any_piece = false;
  for (const internal::LinkCollision& lc : links) any_piece = any_piece || !lc.pieces.empty();
  for (const internal::LinkCollision& lc : cut_links) any_piece = any_piece || !lc.pieces.empty();
  const MeshDistanceGrid* mesh_grid = nullptr;
  if (const auto* mesh = dynamic_cast<const MeshSurface*>(object)) {
    // Exact within a spacing or two of where a row can be active (mesh_distance_grid.hpp);
    // padded past the thickest sphere so that every query beyond it is proven clear.
    double r_max = 0.0;
    for (const internal::LinkCollision& lc : links)
      for (const HandSphere& s : lc.spheres) r_max = std::max(r_max, s.radius);
    const double grid_spacing = 0.5 * (std::isfinite(r_min) ? r_min : spacing);
    mesh_grid = &mesh->field()->grid(grid_spacing, r_max + 0.1 * S.length + 2.0 * grid_spacing);
  }
  internal::PenetrationConstraints::Settings settings;
  // The soft minimum stays within t log(N) of the true minimum (a fraction of a millimetre
  // for a hand of a few centimetres beside its object); past B a term counts for nothing.
  settings.temperature = 2e-3 * S.length;
  settings.band = 0.1 * S.length;
  std::vector<std::vector<PathJoint>> paths = link_path;
  penetration = internal::PenetrationConstraints(
      *hand, *object, mesh_grid, std::move(paths), std::move(links), std::move(cut_links),
      std::move(rows),
      any_piece ? internal::ObjectSamples(*object, S.length / 15.0) : internal::ObjectSamples(),
      settings);
  // Pairs that overlap at the rest pose (clamped into the limits) never count.
  HandState rest(*hand);
  VectorXd q0 = VectorXd::Zero(m).cwiseMax(hand->dof_lower).cwiseMin(hand->dof_upper);
  forwardKinematics(*hand, q0, rest);
  penetration.excludeOverlapping(rest);
}

void KinestaticProblem::Impl::buildRows() {
  const char* axes[] = {"x", "y", "z"};
  const std::string len_unit = hand->length_unit;
  const std::string force_unit = "N";
  const std::string torque_unit = "N " + len_unit;
  for (const ContactData& c : contacts) {
    const std::string fname = hand->fingers[c.finger].name;
    for (int d = 0; d < D; ++d)
      eq_rows.push_back({ConstraintGroup::kReachability, S.length, len_unit,
                         "contact " + fname + ", " + axes[d], true});
    if (c.align)
      for (int d = 0; d < D - 1; ++d)
        eq_rows.push_back({ConstraintGroup::kAlignment, 1.0, "",
                           "contact " + fname + ", tangent " + std::to_string(d + 1), true});
  }
  for (int d = 0; d < D; ++d)
    eq_rows.push_back(
        {ConstraintGroup::kObjectBalance, S.force, force_unit, std::string("force ") + axes[d]});
  for (int d = planar ? 2 : 0; d < 3; ++d)
    eq_rows.push_back({ConstraintGroup::kObjectBalance, S.force * S.length,
                       force_unit + " " + len_unit, std::string("moment ") + axes[d]});
  // (13) at every joint: a finger without a contact has J^T f = 0, so it carries no torque
  // (q_r = q_g); nor does it move between touching and grasping (q_t = q_g). It is passive:
  // held at the rest posture (the bounds fix it), or with passive_fingers "free" in any
  // posture its limits and the collision rows allow.
  for (int k = 0; k < m; ++k)
    eq_rows.push_back({ConstraintGroup::kHandBalance, S.torque, torque_unit,
                       "joint " + hand->dof_names[k] + (dof_active[k] ? "" : " (no contact)")});
  for (int k = 0; k < m; ++k)
    if (!dof_active[k])
      eq_rows.push_back({ConstraintGroup::kHandBalance, 1.0, "rad",
                         "joint " + hand->dof_names[k] + " (no contact): touching = grasping"});

  for (const ContactData& c : contacts) {
    const std::string fname = hand->fingers[c.finger].name;
    if (c.align)
      in_rows.push_back({ConstraintGroup::kAlignment, 1.0, "",
                         "contact " + fname + ": fingertip normal must oppose the object's", true});
    in_rows.push_back({ConstraintGroup::kFrictionCone, S.force, force_unit,
                       "contact " + fname + ": normal force must push"});
    if (c.model != ContactModel::kPC)
      in_rows.push_back({ConstraintGroup::kFrictionCone, S.force, force_unit,
                         "contact " + fname + ": tangential force outside the cone"});
  }
  for (int k = 0; k < m; ++k) {
    if (!dof_active[k]) continue;
    in_rows.push_back({ConstraintGroup::kTorqueMax, S.torque, torque_unit,
                       "joint " + hand->dof_names[k] + ": tau above max"});
    in_rows.push_back({ConstraintGroup::kTorqueMax, S.torque, torque_unit,
                       "joint " + hand->dof_names[k] + ": -tau above max"});
    if (tau_min(k) > 0)
      in_rows.push_back({ConstraintGroup::kTorqueMin, S.torque, torque_unit,
                         "joint " + hand->dof_names[k] + ": |tau| below min"});
  }
  for (const PlaneTest& p : plane_tests)
    in_rows.push_back({ConstraintGroup::kPenetration, S.length, len_unit,
                       p.name + " behind the tangent plane (touching)", true});
  for (const internal::PenetrationRow& row : penetration.rows())
    in_rows.push_back(
        {row.kind == internal::PenetrationRow::Kind::kObject ? ConstraintGroup::kPenetration
                                                             : ConstraintGroup::kSelfCollision,
         S.length, len_unit,
         row.name + (row.kind == internal::PenetrationRow::Kind::kObject ? " inside the object"
                                                                         : " overlap"),
         row.touching});
}

void KinestaticProblem::Impl::buildBounds() {
  lb.resize(L.size);
  ub.resize(L.size);
  VectorXd qlo = hand->dof_lower, qhi = hand->dof_upper;
  // A mimic joint's own limits bound the dof it follows too.
  for (const Joint& j : hand->joints) {
    if (j.type != JointType::kRevolute || j.dof < 0) continue;
    if (j.multiplier == 0) continue;
    double lo = (j.lower - j.offset) / j.multiplier;
    double hi = (j.upper - j.offset) / j.multiplier;
    if (lo > hi) std::swap(lo, hi);
    qlo(j.dof) = std::max(qlo(j.dof), lo);
    qhi(j.dof) = std::min(qhi(j.dof), hi);
  }
  const VectorXd rest = restPosture(*problem);
  for (int k = 0; k < m; ++k) {
    const double span = std::min(tau_max(k) / kq(k), std::numbers::pi);
    lb(L.q_reference + k) = qlo(k) - span;
    ub(L.q_reference + k) = qhi(k) + span;
    lb(L.q_grasping + k) = lb(L.q_touching + k) = qlo(k);
    ub(L.q_grasping + k) = ub(L.q_touching + k) = qhi(k);
    if (!dof_active[k] && problem->passive_fingers == PassiveFingers::kRest) {
      // A finger without a contact stays where it rests, in all three configurations (it
      // carries no torque, so q_r = q_g): equal bounds fix it.
      const double q = std::clamp(rest(k), qlo(k), qhi(k));
      for (const int at : {L.q_reference, L.q_grasping, L.q_touching}) lb(at + k) = ub(at + k) = q;
    }
  }
  // Palm position: within reach of the object unless the problem bounds it.
  const double box = object->boundingRadius() + finger_reach;
  for (int d = 0; d < (planar ? 2 : 3); ++d) {
    lb(L.palm + d) = problem->has_palm_bounds ? problem->palm_bounds.lower(d) : -box;
    ub(L.palm + d) = problem->has_palm_bounds ? problem->palm_bounds.upper(d) : box;
  }
  for (int r = 0; r < n_rot; ++r) {
    lb(L.palm + L.palm_size - n_rot + r) = -std::numbers::pi;
    ub(L.palm + L.palm_size - n_rot + r) = std::numbers::pi;
  }
  for (std::size_t c = 0; c < contacts.size(); ++c)
    for (int b = 0; b < L.beta_size[c]; ++b) {
      lb(L.beta_offset[c] + b) = -contacts[c].pad.max_angle;
      ub(L.beta_offset[c] + b) = contacts[c].pad.max_angle;
    }
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const ParameterBox& box_c = problem->contacts[c].region;
    for (int a = 0; a < L.gamma_size[c]; ++a) {
      lb(L.gamma_offset[c] + a) = box_c.lower(a);
      ub(L.gamma_offset[c] + a) = box_c.upper(a);
    }
  }
}

TipGeometry KinestaticProblem::Impl::tipGeometry(std::size_t ci, const VectorXd& y) const {
  const ContactData& c = contacts[ci];
  TipGeometry g;
  if (!c.use_pad) {
    g.p = c.p_T;
    g.n = c.n_T;
    g.t = c.u_T;
    return g;
  }
  if (L.beta_size[ci] == 0) {
    g.p = c.pad.center_T + c.pad.radius * c.pad.axis_T;
    g.n = c.pad.axis_T;
    g.t = c.u_T;  // tangents of the fixed-point model: equal when the pole is that point
    return g;
  }
  // n(beta) = m / |m|, m = axis + tan(b1) u + tan(b2) v; p = centre + r n.
  const int nb = L.beta_size[ci];
  const double b1 = y(L.beta_offset[ci]);
  const double b2 = nb > 1 ? y(L.beta_offset[ci] + 1) : 0.0;
  const Vector3d m = c.pad.axis_T + std::tan(b1) * c.pad.u_T + std::tan(b2) * c.pad.v_T;
  const double len = m.norm();
  g.n = m / len;
  g.p = c.pad.center_T + c.pad.radius * g.n;
  const Matrix3d P = (Matrix3d::Identity() - g.n * g.n.transpose()) / len;
  const double s1 = 1.0 / std::cos(b1), s2 = 1.0 / std::cos(b2);
  g.dn.col(0) = P * (s1 * s1 * c.pad.u_T);
  if (nb > 1) g.dn.col(1) = P * (s2 * s2 * c.pad.v_T);
  g.dp = c.pad.radius * g.dn;
  // Tangents: u and v projected on the tangent plane, t = w - (w . n) n.
  const std::array<Vector3d, 2> w{c.pad.u_T, c.pad.v_T};
  for (int k = 0; k < 2; ++k) {
    g.t[k] = w[k] - w[k].dot(g.n) * g.n;
    for (int b = 0; b < nb; ++b)
      g.dt[k].col(b) = -(w[k].dot(g.dn.col(b))) * g.n - w[k].dot(g.n) * g.dn.col(b);
  }
  return g;
}

void KinestaticProblem::Impl::palmFromY(const VectorXd& y) {
  if (planar) {
    const double th = y(L.palm + 2);
    R = Eigen::AngleAxisd(th, Vector3d::UnitZ()).toRotationMatrix();
    t = Vector3d(y(L.palm), y(L.palm + 1), 0);
    dR[0] = skew(Vector3d::UnitZ()) * R;
  } else {
    const Vector3d r = y.segment<3>(L.palm + 3);
    const Matrix3d E = internal::expSO3(r);
    R = R_base * E;
    t = y.segment<3>(L.palm);
    const auto dE = internal::expSO3Derivatives(r, E);
    for (int i = 0; i < 3; ++i) dR[i] = R_base * dE[i];
  }
}

void KinestaticProblem::Impl::palmRotationColumns(const Vector3d& v_P,
                                                  Eigen::Matrix<double, 3, 6>& P) const {
  const int rot0 = L.palm_size - n_rot;
  for (int i = 0; i < n_rot; ++i) P.col(rot0 + i) = dR[i] * v_P;
}

void KinestaticProblem::Impl::pointEval(const HandState& st, int link, const Vector3d& p_L,
                                        bool grad, PointEval& out) const {
  out.p_P = st.X_PL[link] * p_L;
  out.x = R * out.p_P + t;
  if (!grad) return;
  out.J.setZero(3, m);
  for (const PathJoint& pj : link_path[link]) {
    const Vector3d c = st.axis_P[pj.joint].cross(out.p_P - st.origin_P[pj.joint]);
    out.J.col(pj.dof) += pj.multiplier * (R * c);
  }
  out.P.setZero();
  if (planar) {
    out.P(0, 0) = 1;
    out.P(1, 1) = 1;
  } else {
    out.P.leftCols<3>().setIdentity();
  }
  palmRotationColumns(out.p_P, out.P);
}

void KinestaticProblem::Impl::evaluate(const VectorXd& y, bool grad) {
  if (cache_valid && (cached_grad || !grad) && y.size() == cached_y.size() && y == cached_y) return;
  palmFromY(y);
  // Buffers live in the workspace: an evaluation allocates nothing once sizes are set.
  Workspace& w = ws;
  VectorXd& qr = w.qr;
  VectorXd& qg = w.qg;
  VectorXd& qt = w.qt;
  qr = y.segment(L.q_reference, m);
  qg = y.segment(L.q_grasping, m);
  qt = y.segment(L.q_touching, m);
  forwardKinematics(*hand, qt, st_t);
  forwardKinematics(*hand, qg, st_g);
  const int n = L.size;
  const int rot0 = L.palm + L.palm_size - n_rot;
  if (grad) {
    eq_jac.setZero();
    in_jac.setZero();
    obj_grad.setZero();
  }

  // Objective (19).
  {
    const VectorXd dq = qr - qg;
    obj = 0.5 * dq.dot(kq.cwiseProduct(dq)) / S.energy;
    if (grad) {
      const VectorXd g = kq.cwiseProduct(dq) / S.energy;
      obj_grad.segment(L.q_reference, m) = g;
      obj_grad.segment(L.q_grasping, m) = -g;
    }
  }

  int ie = 0, ii = 0;
  // Sums for the object balance (9).
  Vector3d sum_f = problem->external_wrench.head<3>();
  Vector3d sum_m = problem->external_wrench.tail<3>();
  MatrixXd& dsum_f = w.dsum_f;
  MatrixXd& dsum_m = w.dsum_m;
  if (grad) {
    dsum_f.setZero(3, n);
    dsum_m.setZero(3, n);
  }
  // Per-dof J^T f accumulators for (13).
  VectorXd jtf = VectorXd::Zero(m);
  MatrixXd& djtf = w.djtf;
  if (grad) djtf.setZero(m, n);

  // Friction rows are emitted after all equalities; collect them per contact here.
  struct ConeRow {
    double value;
    Eigen::RowVectorXd grad;
  };
  std::vector<ConeRow> cone_rows;
  std::vector<ConeRow> align_ineq_rows;

  PointEval& et = w.et;
  PointEval& eg = w.eg;
  for (std::size_t ci = 0; ci < contacts.size(); ++ci) {
    const ContactData& c = contacts[ci];
    const int go = L.gamma_offset[ci];
    const int ga = L.gamma_size[ci];
    Eigen::Vector2d gamma = Eigen::Vector2d::Zero();
    for (int a = 0; a < ga; ++a) gamma(a) = y(go + a);
    const SurfacePoint sp = object->evaluate(c.patch, gamma);
    const TipGeometry tg = tipGeometry(ci, y);
    const int bo = L.beta_offset[ci];
    const int nb = L.beta_size[ci];

    pointEval(st_t, c.tip_link, tg.p, grad, et);
    pointEval(st_g, c.tip_link, tg.p, grad, eg);
    // Fingertip frames at touching and grasping, in the world.
    const Matrix3d Rt = R * st_t.X_PL[c.tip_link].linear();
    const Matrix3d Rg = R * st_g.X_PL[c.tip_link].linear();
    // Pad point motion per beta: the same finger-surface point at touching and grasping.
    const Eigen::Matrix<double, 3, 2> Bt = Rt * tg.dp, Bg = Rg * tg.dp;

    // (1) reachability.
    for (int d = 0; d < D; ++d) {
      eq(ie) = (et.x(d) - sp.p(d)) / S.length;
      if (grad) {
        auto row = eq_jac.row(ie);
        row.segment(L.q_touching, m) = et.J.row(d) / S.length;
        row.segment(L.palm, L.palm_size) = et.P.row(d).head(L.palm_size) / S.length;
        for (int a = 0; a < ga; ++a) row(go + a) = -sp.dp(d, a) / S.length;
        for (int b = 0; b < nb; ++b) row(bo + b) = Bt(d, b) / S.length;
      }
      ++ie;
    }

    // Angular Jacobian columns at touching (world, dof level).
    MatrixXd& Jw_t = w.Jw_t;
    if (grad) {
      Jw_t.setZero(3, m);
      for (const PathJoint& pj : c.path)
        Jw_t.col(pj.dof) += pj.multiplier * (R * st_t.axis_P[pj.joint]);
    }
    // Derivative rows of n_obj . v for v = R_t v_T(beta), a tip vector.
    auto dotRow = [&](const Vector3d& v_T, const Eigen::Matrix<double, 3, 2>& dv_T,
                      Eigen::RowVectorXd& g) {
      const Vector3d v = Rt * v_T;
      g.setZero(n);
      for (int k = 0; k < m; ++k) g(L.q_touching + k) = sp.n.dot(Vector3d(Jw_t.col(k)).cross(v));
      const Vector3d v_P = st_t.X_PL[c.tip_link].linear() * v_T;
      for (int i = 0; i < n_rot; ++i) g(rot0 + i) = sp.n.dot(dR[i] * v_P);
      for (int a = 0; a < ga; ++a) g(go + a) = sp.dn.col(a).dot(v);
      for (int b = 0; b < nb; ++b) g(bo + b) = sp.n.dot(Rt * dv_T.col(b));
    };

    // (2) alignment: the object normal is orthogonal to the tip's tangent axes, and opposes
    // the tip normal (an inequality selects that branch).
    if (c.align) {
      Eigen::RowVectorXd g;
      for (int d = 0; d < D - 1; ++d) {
        eq(ie) = sp.n.dot(Rt * tg.t[d]);
        if (grad) {
          dotRow(tg.t[d], tg.dt[d], g);
          eq_jac.row(ie) = g;
        }
        ++ie;
      }
      ConeRow r{sp.n.dot(Rt * tg.n) + 0.5, Eigen::RowVectorXd()};
      if (grad) dotRow(tg.n, tg.dn, r.grad);
      align_ineq_rows.push_back(std::move(r));
    }

    // Spring law: f = K(n_in) (x_g - x_t), K = kt I + (kn - kt) n n^T.
    const Vector3d n_in = -sp.n;
    const Vector3d d = eg.x - et.x;
    const double nd = n_in.dot(d);
    const Vector3d f = c.kt * d + (c.kn - c.kt) * nd * n_in;
    const Matrix3d K = c.kt * Matrix3d::Identity() + (c.kn - c.kt) * n_in * n_in.transpose();
    MatrixXd& df = w.df;  // 3 x n
    if (grad) {
      df.setZero(3, n);
      df.middleCols(L.q_grasping, m) = K * eg.J;
      df.middleCols(L.q_touching, m) = -K * et.J;
      df.middleCols(L.palm, L.palm_size) =
          K * (eg.P.leftCols(L.palm_size) - et.P.leftCols(L.palm_size));
      const Matrix3d dfdn = (c.kn - c.kt) * (n_in * d.transpose() + nd * Matrix3d::Identity());
      for (int a = 0; a < ga; ++a) df.col(go + a) = dfdn * (-sp.dn.col(a));
      for (int b = 0; b < nb; ++b) df.col(bo + b) = K * (Bg.col(b) - Bt.col(b));
    }

    // SF torsion: m = ktheta * s * axis, s = axis . (u_t x u_g) ~ sin(twist).
    Vector3d mom = Vector3d::Zero();
    MatrixXd& dmom = w.dmom;
    if (grad) dmom.setZero(3, n);
    if (c.model == ContactModel::kSF) {
      const Vector3d axis = planar ? Vector3d::UnitZ() : Vector3d(sp.n);
      const Vector3d uT = planar ? c.n_T : c.u_T[0];
      const Vector3d ut = Rt * uT, ug = Rg * uT;
      const Vector3d cr = ut.cross(ug);
      const double s = axis.dot(cr);
      mom = c.ktheta * s * axis;
      if (grad) {
        Eigen::RowVectorXd ds = Eigen::RowVectorXd::Zero(n);
        for (const PathJoint& pj : c.path) {
          const Vector3d wt = pj.multiplier * (R * st_t.axis_P[pj.joint]);
          const Vector3d wg = pj.multiplier * (R * st_g.axis_P[pj.joint]);
          ds(L.q_touching + pj.dof) += axis.dot(wt.cross(ut).cross(ug));
          ds(L.q_grasping + pj.dof) += axis.dot(ut.cross(wg.cross(ug)));
        }
        const Vector3d ut_P = st_t.X_PL[c.tip_link].linear() * uT;
        const Vector3d ug_P = st_g.X_PL[c.tip_link].linear() * uT;
        for (int i = 0; i < n_rot; ++i)
          ds(rot0 + i) = axis.dot((dR[i] * ut_P).cross(ug) + ut.cross(dR[i] * ug_P));
        if (!planar)
          for (int a = 0; a < ga; ++a) ds(go + a) = sp.dn.col(a).dot(cr);
        dmom = c.ktheta * axis * ds;
        if (!planar)
          for (int a = 0; a < ga; ++a) dmom.col(go + a) += c.ktheta * s * sp.dn.col(a);
      }
    }

    // (9) sums: forces, and moments about the origin with arms at x_g.
    sum_f += f;
    sum_m += eg.x.cross(f) + mom;
    if (grad) {
      dsum_f += df;
      MatrixXd& dxg = w.dxg;
      dxg.setZero(3, n);
      dxg.middleCols(L.q_grasping, m) = eg.J;
      dxg.middleCols(L.palm, L.palm_size) = eg.P.leftCols(L.palm_size);
      for (int b = 0; b < nb; ++b) dxg.col(bo + b) = Bg.col(b);
      for (int col = 0; col < n; ++col)
        dsum_m.col(col) +=
            Vector3d(dxg.col(col)).cross(f) + eg.x.cross(Vector3d(df.col(col))) + dmom.col(col);
    }

    // (13) J(q_g)^T f per dof, in the palm frame: column c_j = a_j x (p - o_j).
    {
      const Vector3d f_P = R.transpose() * f;
      const Vector3d m_P = R.transpose() * mom;
      const int np = static_cast<int>(c.path.size());
      std::vector<Vector3d>& cj = w.cj;
      std::vector<Vector3d>& aj = w.aj;
      cj.resize(np);
      aj.resize(np);
      for (int j = 0; j < np; ++j) {
        aj[j] = st_g.axis_P[c.path[j].joint];
        cj[j] = aj[j].cross(eg.p_P - st_g.origin_P[c.path[j].joint]);
        jtf(c.path[j].dof) += c.path[j].multiplier * (cj[j].dot(f_P) + aj[j].dot(m_P));
      }
      if (grad) {
        // d f_P = R^T df + dR^T f (palm rotation).
        MatrixXd& dfP = w.dfP;
        MatrixXd& dmP = w.dmP;
        dfP.noalias() = R.transpose() * df;
        dmP.noalias() = R.transpose() * dmom;
        for (int i = 0; i < n_rot; ++i) {
          dfP.col(rot0 + i) += dR[i].transpose() * f;
          dmP.col(rot0 + i) += dR[i].transpose() * mom;
        }
        for (int j = 0; j < np; ++j) {
          const PathJoint& pj = c.path[j];
          auto row = djtf.row(pj.dof);
          row += pj.multiplier * (cj[j].transpose() * dfP + aj[j].transpose() * dmP);
          // Second-order kinematics: dc_j/dq_i = a_i x c_j (i up to j), a_j x c_i (i after j);
          // da_j/dq_i = a_i x a_j (i before j).
          for (int i = 0; i < np; ++i) {
            const PathJoint& pi = c.path[i];
            const Vector3d dc = i <= j ? aj[i].cross(cj[j]) : aj[j].cross(cj[i]);
            double v = dc.dot(f_P);
            if (i < j) v += aj[i].cross(aj[j]).dot(m_P);
            row(L.q_grasping + pi.dof) += pj.multiplier * pi.multiplier * v;
          }
          // The pad point moves along the phalanx surface: dc_j/dbeta = a_j x (R_PL dp).
          for (int b = 0; b < nb; ++b) {
            const Vector3d dp_P = st_g.X_PL[c.tip_link].linear() * tg.dp.col(b);
            row(bo + b) += pj.multiplier * aj[j].cross(dp_P).dot(f_P);
          }
        }
      }
    }

    // (10) friction cone rows.
    {
      const double fn = f.dot(n_in);
      // f_n > 0 (10), strictly: at least kMinNormalForce of the force scale, so that a grasp
      // with nothing pressing (every force zero) is not called one.
      ConeRow push{kMinNormalForce - fn / S.force, Eigen::RowVectorXd()};
      Eigen::RowVectorXd dfn;
      if (grad) {
        dfn = n_in.transpose() * df;
        for (int a = 0; a < ga; ++a) dfn(go + a) += f.dot(-sp.dn.col(a));
        push.grad = -dfn / S.force;
      }
      cone_rows.push_back(std::move(push));
      if (c.model != ContactModel::kPC) {
        const Vector3d ft = f - fn * n_in;
        const double eps = 1e-6 * S.force;
        const double ftn = std::sqrt(ft.squaredNorm() + eps * eps);
        double value = 0;
        double mn = 0;
        const double eps_m = 1e-6 * S.force * S.length;
        if (c.model == ContactModel::kSF) {
          mn = std::sqrt(mom.squaredNorm() + eps_m * eps_m);
          value = ftn / c.mu + mn / c.nu - fn;
        } else {
          value = ftn - c.mu * fn;
        }
        ConeRow cone{value / S.force, Eigen::RowVectorXd()};
        if (grad) {
          MatrixXd& dft = w.dft;
          dft = df;
          dft.noalias() -= n_in * dfn;
          for (int a = 0; a < ga; ++a) dft.col(go + a) -= fn * (-sp.dn.col(a));
          Eigen::RowVectorXd dftn = (ft.transpose() * dft) / ftn;
          if (c.model == ContactModel::kSF) {
            Eigen::RowVectorXd dmn = (mom.transpose() * dmom) / mn;
            cone.grad = (dftn / c.mu + dmn / c.nu - dfn) / S.force;
          } else {
            cone.grad = (dftn - c.mu * dfn) / S.force;
          }
        }
        cone_rows.push_back(std::move(cone));
      }
    }
  }

  // (9) rows.
  for (int d = 0; d < D; ++d) {
    eq(ie) = sum_f(d) / S.force;
    if (grad) eq_jac.row(ie) = dsum_f.row(d) / S.force;
    ++ie;
  }
  for (int d = planar ? 2 : 0; d < 3; ++d) {
    eq(ie) = sum_m(d) / (S.force * S.length);
    if (grad) eq_jac.row(ie) = dsum_m.row(d) / (S.force * S.length);
    ++ie;
  }
  // (13) rows: K_q (q_r - q_g) - J^T f = 0, at every joint (see buildRows).
  for (int k = 0; k < m; ++k) {
    eq(ie) = (kq(k) * (qr(k) - qg(k)) - jtf(k)) / S.torque;
    if (grad) {
      eq_jac.row(ie) = -djtf.row(k) / S.torque;
      eq_jac(ie, L.q_reference + k) += kq(k) / S.torque;
      eq_jac(ie, L.q_grasping + k) -= kq(k) / S.torque;
    }
    ++ie;
  }
  for (int k = 0; k < m; ++k) {
    if (dof_active[k]) continue;
    eq(ie) = qt(k) - qg(k);
    if (grad) {
      eq_jac.row(ie).setZero();
      eq_jac(ie, L.q_touching + k) = 1.0;
      eq_jac(ie, L.q_grasping + k) = -1.0;
    }
    ++ie;
  }

  // Inequalities, in the order of buildRows().
  std::size_t a_idx = 0, c_idx = 0;
  for (const ContactData& c : contacts) {
    if (c.align) {
      in(ii) = align_ineq_rows[a_idx].value;
      if (grad) in_jac.row(ii) = align_ineq_rows[a_idx].grad;
      ++a_idx;
      ++ii;
    }
    const int rows = c.model == ContactModel::kPC ? 1 : 2;
    for (int r = 0; r < rows; ++r) {
      in(ii) = cone_rows[c_idx].value;
      if (grad) in_jac.row(ii) = cone_rows[c_idx].grad;
      ++c_idx;
      ++ii;
    }
  }
  for (int k = 0; k < m; ++k) {
    if (!dof_active[k]) continue;
    const double tau = kq(k) * (qr(k) - qg(k));
    const double dtau_dqr = kq(k);
    in(ii) = (tau - tau_max(k)) / S.torque;
    if (grad) {
      in_jac(ii, L.q_reference + k) = dtau_dqr / S.torque;
      in_jac(ii, L.q_grasping + k) = -dtau_dqr / S.torque;
    }
    ++ii;
    in(ii) = (-tau - tau_max(k)) / S.torque;
    if (grad) {
      in_jac(ii, L.q_reference + k) = -dtau_dqr / S.torque;
      in_jac(ii, L.q_grasping + k) = dtau_dqr / S.torque;
    }
    ++ii;
    if (tau_min(k) > 0) {
      // (16) as (tau_min^2 - tau^2) / (2 tau_min): smooth, and equal to tau_min - |tau| at the
      // boundary, so its scale is a torque.
      in(ii) = (tau_min(k) * tau_min(k) - tau * tau) / (2 * tau_min(k)) / S.torque;
      if (grad) {
        const double g = -tau / tau_min(k) / S.torque;
        in_jac(ii, L.q_reference + k) = g * dtau_dqr;
        in_jac(ii, L.q_grasping + k) = -g * dtau_dqr;
      }
      ++ii;
    }
  }
  // (3) the paper's tangent-plane test at touching: (s_c - r) . n_in > 0.
  for (const PlaneTest& p : plane_tests) {
    const ContactData& c = contacts[p.contact];
    const int go = L.gamma_offset[p.contact];
    const int ga = L.gamma_size[p.contact];
    Eigen::Vector2d gamma = Eigen::Vector2d::Zero();
    for (int a = 0; a < ga; ++a) gamma(a) = y(go + a);
    const SurfacePoint sp = object->evaluate(c.patch, gamma);
    pointEval(st_t, p.link, Vector3d::Zero(), grad, et);
    // Outside the tangent plane: (r - s) . n_out >= 0, written -(r - s) . n_out <= 0.
    in(ii) = -(et.x - sp.p).dot(sp.n) / S.length;
    if (grad) {
      auto row = in_jac.row(ii);
      row.segment(L.q_touching, m) = -(sp.n.transpose() * et.J) / S.length;
      row.segment(L.palm, L.palm_size) =
          -(sp.n.transpose() * et.P.leftCols(L.palm_size)) / S.length;
      for (int a = 0; a < ga; ++a)
        row(go + a) = -((-sp.dp.col(a)).dot(sp.n) + (et.x - sp.p).dot(sp.dn.col(a))) / S.length;
    }
    ++ii;
  }
  // (3) the whole hand outside the object, and no finger inside another or the palm:
  // soft-minimum clearances >= 0.
  {
    internal::PoseContext pose;
    pose.R = R;
    pose.t = t;
    pose.dR = &dR;
    pose.n_rot = n_rot;
    pose.planar = planar;
    for (int r = 0; r < static_cast<int>(penetration.rows().size()); ++r) {
      const bool touching = penetration.rows()[r].touching;
      pose.state = touching ? &st_t : &st_g;
      const internal::RowColumns cols{touching ? L.q_touching : L.q_grasping, L.palm, L.palm_size};
      const double clearance = penetration.evaluate(r, pose, cols, in_jac.row(ii), grad);
      in(ii) = -clearance / S.length;
      if (grad) in_jac.row(ii) /= -S.length;
      ++ii;
    }
  }

  (void)ii;
  (void)ie;
  cached_y = y;
  cached_grad = grad;
  cache_valid = true;
}

// ---------------------------------------------------------------------------------------

KinestaticProblem::KinestaticProblem(std::shared_ptr<const GraspProblem> problem)
    : impl_(std::make_unique<Impl>(std::move(problem))) {}
KinestaticProblem::~KinestaticProblem() = default;
KinestaticProblem::KinestaticProblem(KinestaticProblem&&) noexcept = default;
KinestaticProblem& KinestaticProblem::operator=(KinestaticProblem&&) noexcept = default;

const GraspProblem& KinestaticProblem::problem() const { return *impl_->problem; }
const VariableLayout& KinestaticProblem::layout() const { return impl_->L; }
const ProblemScales& KinestaticProblem::scales() const { return impl_->S; }
int KinestaticProblem::variableCount() const { return impl_->L.size; }
int KinestaticProblem::equalityCount() const { return static_cast<int>(impl_->eq_rows.size()); }
int KinestaticProblem::inequalityCount() const { return static_cast<int>(impl_->in_rows.size()); }
const std::vector<ConstraintRow>& KinestaticProblem::equalityRows() const { return impl_->eq_rows; }
const std::vector<ConstraintRow>& KinestaticProblem::inequalityRows() const {
  return impl_->in_rows;
}
const VectorXd& KinestaticProblem::lowerBounds() const { return impl_->lb; }
const VectorXd& KinestaticProblem::upperBounds() const { return impl_->ub; }

void KinestaticProblem::setPalmBaseRotation(const Matrix3d& R_base) {
  impl_->R_base = R_base;
  impl_->cache_valid = false;
}
const Matrix3d& KinestaticProblem::palmBaseRotation() const { return impl_->R_base; }

Eigen::Isometry3d KinestaticProblem::palmPose(const VectorXd& y) const {
  const Impl& I = *impl_;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  if (I.planar) {
    X.linear() = Eigen::AngleAxisd(y(I.L.palm + 2), Vector3d::UnitZ()).toRotationMatrix();
    X.translation() = Vector3d(y(I.L.palm), y(I.L.palm + 1), 0);
  } else {
    X.linear() = I.R_base * internal::expSO3(y.segment<3>(I.L.palm + 3));
    X.translation() = y.segment<3>(I.L.palm);
  }
  return X;
}

void KinestaticProblem::setPalmPose(const Eigen::Isometry3d& X_WP, VectorXd& y) const {
  const Impl& I = *impl_;
  if (I.planar) {
    const Matrix3d Rm = X_WP.linear();
    y(I.L.palm) = X_WP.translation().x();
    y(I.L.palm + 1) = X_WP.translation().y();
    y(I.L.palm + 2) = std::atan2(Rm(1, 0), Rm(0, 0));
  } else {
    y.segment<3>(I.L.palm) = X_WP.translation();
    y.segment<3>(I.L.palm + 3) = internal::logSO3(I.R_base.transpose() * X_WP.linear());
  }
}

double KinestaticProblem::objective(const VectorXd& y, VectorXd* grad) {
  impl_->evaluate(y, grad != nullptr);
  if (grad) *grad = impl_->obj_grad;
  return impl_->obj;
}

void KinestaticProblem::equalities(const VectorXd& y, VectorXd& c, MatrixXd* jac) {
  impl_->evaluate(y, jac != nullptr);
  c = impl_->eq;
  if (jac) *jac = impl_->eq_jac;
}

void KinestaticProblem::inequalities(const VectorXd& y, VectorXd& c, MatrixXd* jac) {
  impl_->evaluate(y, jac != nullptr);
  c = impl_->in;
  if (jac) *jac = impl_->in_jac;
}

double KinestaticProblem::maxScaledViolation(const VectorXd& y) {
  Impl& I = *impl_;
  // std::max drops NaN operands, so a point with a NaN anywhere would look feasible: treat it
  // as infinitely violated instead.
  constexpr double kNotANumberPoint = std::numeric_limits<double>::infinity();
  if (!y.allFinite()) return kNotANumberPoint;
  I.evaluate(y, false);
  if (!I.eq.allFinite() || !I.in.allFinite()) return kNotANumberPoint;
  double v = 0;
  if (I.eq.size()) v = std::max(v, I.eq.cwiseAbs().maxCoeff());
  if (I.in.size()) v = std::max(v, I.in.maxCoeff());
  for (int k = 0; k < I.L.size; ++k) {
    // Bounds in scaled units: angles are already O(1); palm and gamma by length.
    const double s = (k >= I.L.palm && k < I.L.palm + (I.planar ? 2 : 3)) ? I.S.length : 1.0;
    v = std::max(v, (I.lb(k) - y(k)) / s);
    v = std::max(v, (y(k) - I.ub(k)) / s);
  }
  return v;
}

std::vector<ConstraintViolation> KinestaticProblem::violations(const VectorXd& y,
                                                               double tolerance) {
  Impl& I = *impl_;
  I.evaluate(y, false);
  // Worst row per group.
  std::map<ConstraintGroup, std::pair<double, ConstraintViolation>> worst;
  auto consider = [&](ConstraintGroup g, double scaled, double own, const std::string& detail) {
    if (scaled <= tolerance) return;
    auto it = worst.find(g);
    if (it == worst.end() || scaled > it->second.first)
      worst[g] = {scaled, ConstraintViolation{toString(g), own, detail}};
  };
  for (int r = 0; r < I.eq.size(); ++r) {
    const ConstraintRow& row = I.eq_rows[r];
    consider(row.group, std::abs(I.eq(r)), std::abs(I.eq(r)) * row.scale,
             row.detail + (row.unit.empty() ? "" : " [" + row.unit + "]"));
  }
  for (int r = 0; r < I.in.size(); ++r) {
    const ConstraintRow& row = I.in_rows[r];
    consider(row.group, I.in(r), I.in(r)*row.scale,
             row.detail + (row.unit.empty() ? "" : " [" + row.unit + "]"));
  }
  for (int k = 0; k < I.L.size; ++k) {
    const double lo = I.lb(k) - y(k), hi = y(k) - I.ub(k);
    const double v = std::max(lo, hi);
    const bool is_q = k < I.L.palm;
    const bool is_gamma = k >= I.L.gamma;
    const ConstraintGroup g =
        is_gamma ? ConstraintGroup::kSurfaceRegion
                 : (is_q ? ConstraintGroup::kJointLimits : ConstraintGroup::kReachability);
    std::string name = "variable " + std::to_string(k);
    if (is_q) {
      const int dof = k % I.m;
      const char* which[] = {"reference", "grasping", "touching"};
      name = std::string(which[k / I.m]) + " " + I.hand->dof_names[dof];
    }
    consider(g, v, v, name + " outside its bounds");
  }
  std::vector<ConstraintViolation> out;
  std::vector<std::pair<double, ConstraintViolation>> sorted;
  for (auto& [g, p] : worst) sorted.push_back(p);
  std::sort(sorted.begin(), sorted.end(),
            [](const auto& a, const auto& b) { return a.first > b.first; });
  for (auto& p : sorted) out.push_back(p.second);
  return out;
}

Vector3d KinestaticProblem::contactPointInTip(const VectorXd& y, int contact) const {
  return impl_->tipGeometry(static_cast<std::size_t>(contact), y).p;
}

GraspSolution KinestaticProblem::decode(const VectorXd& y) {
  Impl& I = *impl_;
  I.evaluate(y, false);
  GraspSolution s;
  s.y = y;
  s.y_palm_base = I.R_base;
  s.X_WP = palmPose(y);
  s.q_reference = y.segment(I.L.q_reference, I.m);
  s.q_grasping = y.segment(I.L.q_grasping, I.m);
  s.q_touching = y.segment(I.L.q_touching, I.m);
  const VectorXd dq = s.q_reference - s.q_grasping;
  s.torques = I.kq.cwiseProduct(dq);
  s.energy = 0.5 * dq.dot(s.torques);
  const double tol = I.problem->solver.feasibility_tolerance;
  s.max_violation = 0;
  s.violations = violations(y, tol);
  // max_violation in the constraint's own unit: the worst row's own value.
  double worst_scaled = maxScaledViolation(y);
  for (const ConstraintViolation& v : s.violations)
    s.max_violation = std::max(s.max_violation, v.value);
  if (s.violations.empty()) {
    // Report the largest residual even below tolerance, in own units.
    double v = 0;
    for (int r = 0; r < I.eq.size(); ++r) v = std::max(v, std::abs(I.eq(r)) * I.eq_rows[r].scale);
    for (int r = 0; r < I.in.size(); ++r) v = std::max(v, I.in(r)*I.in_rows[r].scale);
    s.max_violation = v;
  }
  s.feasible = worst_scaled <= tol && std::isfinite(s.energy);

  PointEval et, eg;
  for (std::size_t ci = 0; ci < I.contacts.size(); ++ci) {
    const ContactData& c = I.contacts[ci];
    SolvedContact sc;
    sc.finger = c.finger;
    sc.link = c.tip_link;
    const TipGeometry tg = I.tipGeometry(ci, y);
    sc.p_T = tg.p;
    sc.n_T = tg.n;
    sc.beta_size = I.L.beta_size[ci];
    for (int b = 0; b < sc.beta_size; ++b) sc.beta(b) = y(I.L.beta_offset[ci] + b);
    sc.gamma_size = I.L.gamma_size[ci];
    for (int a = 0; a < sc.gamma_size; ++a) sc.gamma(a) = y(I.L.gamma_offset[ci] + a);
    const SurfacePoint sp = I.object->evaluate(c.patch, sc.gamma);
    sc.point = sp.p;
    sc.normal = sp.n;
    I.pointEval(I.st_t, c.tip_link, tg.p, false, et);
    I.pointEval(I.st_g, c.tip_link, tg.p, false, eg);
    sc.point_touching = et.x;
    sc.point_grasping = eg.x;
    const Vector3d n_in = -sp.n;
    const Vector3d d = eg.x - et.x;
    sc.force = c.kt * d + (c.kn - c.kt) * n_in.dot(d) * n_in;
    if (c.model == ContactModel::kSF) {
      const Vector3d axis = I.planar ? Vector3d::UnitZ() : Vector3d(sp.n);
      const Vector3d uT = I.planar ? c.n_T : c.u_T[0];
      const Vector3d ut = I.R * I.st_t.X_PL[c.tip_link].linear() * uT;
      const Vector3d ug = I.R * I.st_g.X_PL[c.tip_link].linear() * uT;
      sc.moment = c.ktheta * axis.dot(ut.cross(ug)) * axis;
    }
    s.contacts.push_back(sc);
  }
  return s;
}

}  // namespace prehensile
