#include "optim/kinestatic_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include "kinematics/shape_cut.hpp"
#include "prehensile/core/clearance/clearance.hpp"
#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/object/mesh_distance_grid.hpp"
#include "prehensile/core/object/mesh_surface.hpp"

namespace prehensile::internal {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

KinestaticModel::KinestaticModel(std::shared_ptr<const GraspProblem> p) : problem(std::move(p)) {
  if (!problem || !problem->hand || !problem->object)
    throw std::invalid_argument("KinestaticProblem: problem without hand or object");
  hand = problem->hand.get();
  object = problem->object.get();
  if (!problem->synergies.empty()) synergies = &problem->synergies;
  planar = hand->planar;
  if (planar != object->planar())
    throw std::invalid_argument(planar ? "a planar hand needs a planar object"
                                       : "a spatial hand needs a spatial object");
  D = planar ? 2 : 3;
  n_rot = planar ? 1 : 3;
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
    const FingertipContact& geometry = contactGeometry(*hand, cs);
    ContactData c;
    c.name = contactName(*hand, cs);
    c.finger = cs.finger;
    c.site = cs.site;
    c.tip_link = contactLink(*hand, cs);
    c.rigid = isRigidContact(*hand, cs);
    c.patch = cs.patch;
    c.p_T = geometry.p_T;
    c.n_T = geometry.n_T.normalized();
    // Tangents of the fixed normal (the pad's axis for a pad, its normal at the pole).
    const Vector3d n0 = cs.use_pad && geometry.pad.enabled ? geometry.pad.axis_T : c.n_T;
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
    c.use_pad = cs.use_pad && geometry.pad.enabled;
    // A rounded pad that touches a smooth surface shares its tangent plane there: without (2)
    // the pad sphere would cut into the object beside the contact point. (A pad of no extent
    // is the fixed point at its pole and keeps the problem's choice.)
    c.pad = geometry.pad;
    if (c.use_pad && c.pad.max_angle > 0) c.align = true;
    // A site on a phalanx or the palm touches with the side of its link, whose collision
    // geometry the rows leave out (buildPenetration): sharing the object's tangent plane there
    // is what keeps that link outside a convex object.
    if (c.site >= 0) {
      c.align = true;
      c.slide = geometry.slide;
    }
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
  buildBounds();
  buildBlocks();
}

void KinestaticModel::buildLayout() {
  L.dofs = m;
  L.synergies = synergies ? synergies->count() : 0;
  L.reference_size = synergies ? L.synergies : m;
  L.q_reference = 0;
  L.q_grasping = L.reference_size;
  L.q_touching = L.q_grasping + m;
  L.palm = L.q_touching + m;
  L.palm_size = planar ? 3 : 6;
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
    const int b = c.use_pad && c.pad.max_angle > 0 ? (planar ? 1 : 2) : c.slide.count;
    L.beta_offset.push_back(off);
    L.beta_size.push_back(b);
    off += b;
  }
  // Last, so that a problem without palm sites keeps its layout. A frictionless (PC) palm
  // site pushes along the object's normal only: its one unknown is that force's magnitude.
  for (const ContactData& c : contacts) {
    const int f = !c.rigid ? 0 : c.model == ContactModel::kPC ? 1 : D;
    L.force_offset.push_back(off);
    L.force_size.push_back(f);
    off += f;
  }
  L.size = off;
}

void KinestaticModel::buildPlaneTests() {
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
  // Only for fingertip grasps: a grasp that also touches with a phalanx or the palm wraps
  // the object, and the joints then lie on the object's side of a fingertip's tangent plane
  // by design (the whole-hand rows keep them outside).
  for (const ContactData& c : contacts)
    if (c.site >= 0) return;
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

void KinestaticModel::buildPenetration() {
  // Edge points and object samples: a thirtieth of the object's size, and no coarser than the
  // hand's thinnest rounded part.
  double r_min = std::numeric_limits<double>::infinity();
  for (const Link& link : hand->links)
    for (const LinkShape& s : link.collisions)
      if (s.kind != LinkShape::Kind::kBox && s.kind != LinkShape::Kind::kMesh)
        r_min = std::min(r_min, s.size.x());
  const double spacing = std::min(S.length / 30.0, std::isfinite(r_min) ? r_min : S.length);
  std::vector<LinkCollision> links = buildLinkCollisions(*hand, spacing);

  // The fingertip region each contact leaves out: the part of its tip link beyond a plane
  // normal to the phalanx, defaultTipExclusion before the contact point (clearance.hpp).
  struct Exclusion {
    Vector3d axis;
    double keep_below;
  };
  std::vector<std::optional<Exclusion>> exclusion(hand->links.size());
  // A site's link touches the object with its side: it is left out whole, in both
  // configurations (its contact aligns its normal, (2)).
  std::vector<bool> site_link(hand->links.size(), false);
  for (const ContactData& c : contacts) {
    if (c.site >= 0) {
      site_link[static_cast<std::size_t>(c.tip_link)] = true;
      continue;
    }
    const Vector3d p_ref =
        c.use_pad ? Vector3d(c.pad.center_T + c.pad.radius * c.pad.axis_T) : c.p_T;
    const double len = p_ref.norm();
    if (len <= 0) continue;
    const double ex = defaultTipExclusion(len, linkRadius(hand->links[c.tip_link]));
    exclusion[c.tip_link] = Exclusion{p_ref / len, len - ex};
  }
  std::vector<PenetrationRow> rows;
  std::vector<LinkCollision> cut_links;
  cut_links.reserve(hand->links.size());  // rows point into it: no reallocation
  for (std::size_t l = 0; l < links.size(); ++l) {
    if (links[l].empty() || site_link[l]) continue;
    const bool moves = !link_path[l].empty();
    for (const bool touching : {true, false}) {
      if (!touching && !moves) continue;  // the palm and what is fixed to it: one pose
      // At grasping the contact's tip link is pushed into the object by the contact spring,
      // which stands for the pad's deformation (kinestatic-model.md, (3)): it is left out.
      if (!touching && exclusion[l]) continue;
      const LinkCollision* lc = &links[l];
      if (exclusion[l]) {
        cut_links.push_back(
            buildLinkCollision(cutShapesAtPlane(hand->links[l].collisions, exclusion[l]->axis,
                                                exclusion[l]->keep_below),
                               static_cast<int>(l), spacing));
        lc = &cut_links.back();
      }
      PenetrationRow row;
      row.kind = PenetrationRow::Kind::kObject;
      row.touching = touching;
      row.spheres_a = lc->spheres;
      for (const ConvexPiece& p : lc->pieces) row.pieces_a.push_back(&p);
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
                     std::vector<const ConvexPiece*>& pieces, std::vector<HandCapsule>& capsules) {
    for (const int l : side_links) {
      for (const HandSphere& s : links[l].spheres) spheres.push_back(s);
      for (const ConvexPiece& p : links[l].pieces) pieces.push_back(&p);
      for (const HandCapsule& c : links[l].capsules) capsules.push_back(c);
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
  for (const LinkCollision& lc : links) any_piece = any_piece || !lc.pieces.empty();
  for (const LinkCollision& lc : cut_links) any_piece = any_piece || !lc.pieces.empty();
  const MeshDistanceGrid* mesh_grid = nullptr;
  if (const auto* mesh = dynamic_cast<const MeshSurface*>(object)) {
    // Exact within a spacing or two of where a row can be active (mesh_distance_grid.hpp);
    // padded past the thickest sphere so that every query beyond it is proven clear.
    double r_max = 0.0;
    for (const LinkCollision& lc : links)
      for (const HandSphere& s : lc.spheres) r_max = std::max(r_max, s.radius);
    const double grid_spacing = 0.5 * (std::isfinite(r_min) ? r_min : spacing);
    mesh_grid = &mesh->field()->grid(grid_spacing, r_max + 0.1 * S.length + 2.0 * grid_spacing);
  }
  PenetrationConstraints::Settings settings;
  // The soft minimum stays within t log(N) of the true minimum (a fraction of a millimetre
  // for a hand of a few centimetres beside its object); past B a term counts for nothing.
  settings.temperature = 2e-3 * S.length;
  settings.band = 0.1 * S.length;
  std::vector<std::vector<PathJoint>> paths = link_path;
  penetration = PenetrationConstraints(
      *hand, *object, mesh_grid, std::move(paths), std::move(links), std::move(cut_links),
      std::move(rows), any_piece ? ObjectSamples(*object, S.length / 15.0) : ObjectSamples(),
      settings);
  // Pairs that overlap at the rest pose (clamped into the limits) never count.
  HandState rest(*hand);
  VectorXd q0 = VectorXd::Zero(m).cwiseMax(hand->dof_lower).cwiseMin(hand->dof_upper);
  forwardKinematics(*hand, q0, rest);
  penetration.excludeOverlapping(rest);
}

void KinestaticModel::buildBounds() {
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
    lb(L.q_grasping + k) = lb(L.q_touching + k) = qlo(k);
    ub(L.q_grasping + k) = ub(L.q_touching + k) = qhi(k);
    if (synergies) continue;
    const double span = std::min(tau_max(k) / kq(k), std::numbers::pi);
    lb(L.q_reference + k) = qlo(k) - span;
    ub(L.q_reference + k) = qhi(k) + span;
    if (!dof_active[k] && problem->passive_fingers == PassiveFingers::kRest) {
      // A finger without a contact stays where it rests, in all three configurations (it
      // carries no torque, so q_r = q_g): equal bounds fix it. With synergies it follows the
      // reference instead (q_t = q_g = q_r), which the synergy coordinates move.
      const double q = std::clamp(rest(k), qlo(k), qhi(k));
      for (const int at : {L.q_reference, L.q_grasping, L.q_touching}) lb(at + k) = ub(at + k) = q;
    }
  }
  for (int j = 0; j < L.synergies; ++j) {
    lb(L.q_reference + j) = synergies->z_lower(j);
    ub(L.q_reference + j) = synergies->z_upper(j);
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
      const ContactSlide& slide = contacts[c].slide;
      lb(L.beta_offset[c] + b) = slide.count ? slide.lower[b] : -contacts[c].pad.max_angle;
      ub(L.beta_offset[c] + b) = slide.count ? slide.upper[b] : contacts[c].pad.max_angle;
    }
  // A palm site's force, in force-scale units: as far as the stage-2 search may go.
  for (std::size_t c = 0; c < contacts.size(); ++c)
    for (int k = 0; k < L.force_size[c]; ++k) {
      lb(L.force_offset[c] + k) = -1e3;
      ub(L.force_offset[c] + k) = 1e3;
    }
  for (std::size_t c = 0; c < contacts.size(); ++c) {
    const ParameterBox& box_c = problem->contacts[c].region;
    for (int a = 0; a < L.gamma_size[c]; ++a) {
      lb(L.gamma_offset[c] + a) = box_c.lower(a);
      ub(L.gamma_offset[c] + a) = box_c.upper(a);
    }
  }
}

TipGeometry KinestaticModel::tipGeometry(std::size_t ci, const VectorXd& y) const {
  const ContactData& c = contacts[ci];
  TipGeometry g;
  if (c.slide.count > 0) {
    // A flat stretch: the point slides, the normal and tangents stay.
    g.p = c.p_T;
    for (int b = 0; b < c.slide.count; ++b) {
      g.p += y(L.beta_offset[ci] + b) * c.slide.direction[b];
      g.dp.col(b) = c.slide.direction[b];
    }
    g.n = c.n_T;
    g.t = c.u_T;
    return g;
  }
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

void KinestaticModel::buildBlocks() {
  blocks = makeConstraintBlocks(*this);
  for (int s = 0; s < 2; ++s) {
    BlockSet& set = sets[s];
    for (const std::unique_ptr<ConstraintBlock>& b : blocks) {
      if (s == 1 && !b->touchingOnly()) continue;
      const bool eq = b->sense() == RowSense::kEquality;
      (eq ? set.equalities : set.inequalities).push_back(b.get());
      std::vector<ConstraintRow>& rows = eq ? set.equality_rows : set.inequality_rows;
      rows.insert(rows.end(), b->rows().begin(), b->rows().end());
      set.needs |= b->needs();
    }
  }
}

}  // namespace prehensile::internal
