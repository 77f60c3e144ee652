#include "prehensile/core/optim/grasp_problem.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace prehensile {
namespace {

// Field names are JSON pointers into the problem file, so that a message from validate()
// points at the same place as one from the parser.
[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw std::invalid_argument(field + ": " + what);
}

std::string str(double v) {
  std::ostringstream out;
  out.precision(10);
  out << v;
  return out.str();
}

void requireFinite(const std::string& field, const Eigen::VectorXd& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) fail(field + "/" + std::to_string(i), "must be a finite number");
  }
}

}  // namespace

int contactLink(const HandModel& hand, const ContactSpec& contact) {
  return contact.site >= 0 ? hand.sites[static_cast<std::size_t>(contact.site)].link
                           : hand.fingers[static_cast<std::size_t>(contact.finger)].tip_link;
}

const FingertipContact& contactGeometry(const HandModel& hand, const ContactSpec& contact) {
  return contact.site >= 0 ? hand.sites[static_cast<std::size_t>(contact.site)].contact
                           : hand.fingers[static_cast<std::size_t>(contact.finger)].contact;
}

std::string contactName(const HandModel& hand, const ContactSpec& contact) {
  return contact.site >= 0 ? hand.sites[static_cast<std::size_t>(contact.site)].name
                           : hand.fingers[static_cast<std::size_t>(contact.finger)].name;
}

bool isRigidContact(const HandModel& hand, const ContactSpec& contact) {
  return !hand.movesOnPalm(contactLink(hand, contact));
}

namespace {

void requireSize(const std::string& field, const Eigen::VectorXd& v, Eigen::Index n,
                 const std::string& of) {
  if (v.size() != n) {
    fail(field,
         "expected " + std::to_string(n) + " values (" + of + "), got " + std::to_string(v.size()));
  }
}

std::string dofName(const HandModel& hand, int i) {
  return i < static_cast<int>(hand.dof_names.size()) ? hand.dof_names[i] : std::to_string(i);
}

void validateContact(const GraspProblem& p, int c, std::vector<int>& finger_use) {
  const HandModel& hand = *p.hand;
  const ParametricSurface& object = *p.object;
  const ContactSpec& spec = p.contacts[c];
  const std::string base = "/contacts/" + std::to_string(c);

  if (spec.site >= 0) {
    if (spec.site >= static_cast<int>(hand.sites.size()))
      fail(base + "/site", "site index " + std::to_string(spec.site) +
                               " is not a contact site of hand '" + hand.name + "'");
    if (spec.finger != hand.sites[spec.site].finger)
      fail(base + "/finger", "contact site '" + hand.sites[spec.site].name +
                                 "' is not on the finger the contact names");
    for (int other = 0; other < c; ++other)
      if (p.contacts[other].site == spec.site)
        fail(base + "/site", "site '" + hand.sites[spec.site].name +
                                 "' is already used by contact " + std::to_string(other));
  } else {
    if (spec.finger < 0 || spec.finger >= hand.fingerCount()) {
      fail(base + "/finger", "finger index " + std::to_string(spec.finger) +
                                 " is not a finger of hand '" + hand.name + "'");
    }
    if (finger_use[spec.finger] >= 0) {
      fail(base + "/finger", "finger '" + hand.fingers[spec.finger].name +
                                 "' is already used by contact " +
                                 std::to_string(finger_use[spec.finger]));
    }
    finger_use[spec.finger] = c;
  }
  if (spec.use_pad && !contactGeometry(hand, spec).pad.enabled) {
    fail(base + "/fingertip", "'" + contactName(hand, spec) + "' of hand '" + hand.name +
                                  "' has no pad (see contact.pad in its sidecar)");
  }
  if (isRigidContact(hand, spec) && spec.model == ContactModel::kSF) {
    fail(base + "/model", "a palm site carries no torsion spring: use PC or PCWF");
  }

  if (spec.patch < 0 || spec.patch >= object.patchCount()) {
    fail(base + "/region/patch", "object '" + object.type() + "' has " +
                                     std::to_string(object.patchCount()) + " patch(es), got " +
                                     std::to_string(spec.patch));
  }
  const int dims = object.parameterCount();
  for (int i = 0; i < dims; ++i) {
    if (!std::isfinite(spec.region.lower[i]) || !std::isfinite(spec.region.upper[i])) {
      fail(base + "/region", "bounds must be finite numbers");
    }
    if (spec.region.lower[i] > spec.region.upper[i]) {
      fail(base + "/region", "lower[" + std::to_string(i) + "] = " + str(spec.region.lower[i]) +
                                 " exceeds upper[" + std::to_string(i) +
                                 "] = " + str(spec.region.upper[i]));
    }
  }
  const ParameterBox domain = object.domain(spec.patch);
  if (!domain.contains(spec.region, dims, 1e-9)) {
    std::string lo, hi;
    for (int i = 0; i < dims; ++i) {
      lo += (i ? ", " : "") + str(domain.lower[i]);
      hi += (i ? ", " : "") + str(domain.upper[i]);
    }
    fail(base + "/region", "must lie inside the patch domain [" + lo + "] .. [" + hi + "]");
  }

  if (!std::isfinite(spec.friction) || spec.friction <= 0.0) {
    fail(base + "/friction", "must be > 0, got " + str(spec.friction));
  }
  if (spec.model == ContactModel::kSF &&
      (!std::isfinite(spec.torsional_friction) || spec.torsional_friction <= 0.0)) {
    fail(base + "/torsional_friction", "must be > 0 for SF, got " + str(spec.torsional_friction));
  }
  const int springs = springCount(spec.model, hand.planar);
  requireSize(base + "/stiffness", spec.stiffness, springs,
              std::string(toString(spec.model)) + (hand.planar ? ", planar" : ", spatial"));
  requireFinite(base + "/stiffness", spec.stiffness);
  for (int i = 0; i < springs; ++i) {
    if (spec.stiffness[i] <= 0.0) {
      fail(base + "/stiffness/" + std::to_string(i), "must be > 0, got " + str(spec.stiffness[i]));
    }
  }
  // The spring law assumes an isotropic tangent plane: only spatial PCWF/SF have two tangents.
  if (!hand.planar && spec.model != ContactModel::kPC && spec.stiffness[1] != spec.stiffness[2]) {
    fail(base + "/stiffness", "the two tangential springs must be equal, got " +
                                  str(spec.stiffness[1]) + " and " + str(spec.stiffness[2]));
  }
}

}  // namespace

int iterationBudget(const SolverSettings& settings, int unknowns) {
  if (settings.max_iterations > 0) return settings.max_iterations;
  return std::max(400, 8 * unknowns);
}

int attemptBudget(const GraspProblem& problem) {
  if (problem.solver.staged_attempts > 0) return problem.solver.staged_attempts;
  return problem.synergies.empty() ? 6 : 48;
}

void validate(const GraspProblem& p) {
  if (!p.hand) fail("/hand", "no hand loaded");
  if (!p.object) fail("/object", "no object");
  const HandModel& hand = *p.hand;
  const int m = hand.dofCount();

  if (hand.planar != p.object->planar()) {
    fail("/object", std::string("a ") + (hand.planar ? "planar" : "spatial") + " hand needs a " +
                        (hand.planar ? "planar" : "spatial") + " object, got '" + p.object->type() +
                        "'");
  }

  if (p.contacts.empty()) fail("/contacts", "at least one contact is needed");
  std::vector<int> finger_use(hand.fingers.size(), -1);
  for (int c = 0; c < static_cast<int>(p.contacts.size()); ++c) validateContact(p, c, finger_use);

  const std::string dofs = "one per dof of hand '" + hand.name + "'";
  requireSize("/joint_stiffness", p.joint_stiffness, m, dofs);
  requireFinite("/joint_stiffness", p.joint_stiffness);
  for (int i = 0; i < m; ++i) {
    if (p.joint_stiffness[i] <= 0.0) {
      fail("/joint_stiffness/" + std::to_string(i),
           "joint " + dofName(hand, i) + ": must be > 0, got " + str(p.joint_stiffness[i]));
    }
  }
  requireSize("/torque_limits/min", p.torque_min, m, dofs);
  requireSize("/torque_limits/max", p.torque_max, m, dofs);
  requireFinite("/torque_limits/min", p.torque_min);
  requireFinite("/torque_limits/max", p.torque_max);
  for (int i = 0; i < m; ++i) {
    if (p.torque_min[i] < 0.0) {
      fail("/torque_limits/min/" + std::to_string(i),
           "joint " + dofName(hand, i) + ": must be >= 0, got " + str(p.torque_min[i]));
    }
    if (p.torque_max[i] < p.torque_min[i]) {
      fail("/torque_limits/max/" + std::to_string(i),
           "joint " + dofName(hand, i) + ": must be >= min " + str(p.torque_min[i]) + ", got " +
               str(p.torque_max[i]));
    }
  }

  if (p.rest_posture.size()) {
    requireSize("/rest_posture", p.rest_posture, m, dofs);
    requireFinite("/rest_posture", p.rest_posture);
    for (int i = 0; i < m; ++i)
      if (p.rest_posture[i] < hand.dof_lower[i] || p.rest_posture[i] > hand.dof_upper[i])
        fail("/rest_posture/" + std::to_string(i),
             "joint " + dofName(hand, i) + ": " + str(p.rest_posture[i]) +
                 " rad is outside the joint's limits [" + str(hand.dof_lower[i]) + ", " +
                 str(hand.dof_upper[i]) + "]");
  }

  if (!p.synergies.empty()) {
    const SynergyBasis& b = p.synergies;
    const int k = b.count();
    if (k > m)
      fail("/synergies/columns",
           "at most " + std::to_string(m) + " synergies, got " + std::to_string(k));
    requireSize("/synergies/mean", b.mean, m, dofs);
    requireFinite("/synergies/mean", b.mean);
    if (b.columns.rows() != m || b.columns.cols() != k || b.z_lower.size() != k ||
        b.z_upper.size() != k)
      fail("/synergies/columns", "expected " + std::to_string(k) + " columns of " +
                                     std::to_string(m) + " entries and a range for each");
    if (!b.columns.allFinite()) fail("/synergies/columns", "must be finite");
    for (int j = 0; j < k; ++j)
      if (!(b.z_lower(j) < b.z_upper(j)))
        fail("/synergies/columns/" + std::to_string(j) + "/range",
             "expected lower < upper, got [" + str(b.z_lower(j)) + ", " + str(b.z_upper(j)) + "]");
  }

  requireFinite("/external_wrench", p.external_wrench);
  if (p.has_palm_bounds) {
    requireFinite("/palm_bounds/lower", p.palm_bounds.lower);
    requireFinite("/palm_bounds/upper", p.palm_bounds.upper);
    for (int i = 0; i < 3; ++i) {
      if (p.palm_bounds.lower[i] > p.palm_bounds.upper[i]) {
        fail("/palm_bounds", "lower[" + std::to_string(i) + "] = " + str(p.palm_bounds.lower[i]) +
                                 " exceeds upper[" + std::to_string(i) +
                                 "] = " + str(p.palm_bounds.upper[i]));
      }
    }
  }
  if (p.phalanx_samples < 1) {
    fail("/phalanx_samples", "must be >= 1, got " + std::to_string(p.phalanx_samples));
  }

  const SolverSettings& s = p.solver;
  if (s.starts < 1) fail("/solver/starts", "must be >= 1, got " + std::to_string(s.starts));
  if (s.threads < 0) fail("/solver/threads", "must be >= 0, got " + std::to_string(s.threads));
  if (s.staged_attempts < 0) {
    fail("/solver/staged_attempts",
         "must be >= 0 (0: automatic), got " + std::to_string(s.staged_attempts));
  }
  if (s.max_iterations < 0) {
    fail("/solver/max_iterations",
         "must be >= 1, or 0 for a budget from the number of unknowns, got " +
             std::to_string(s.max_iterations));
  }
  if (!std::isfinite(s.max_seconds_per_start) || s.max_seconds_per_start <= 0.0) {
    fail("/solver/max_seconds_per_start", "must be > 0, got " + str(s.max_seconds_per_start));
  }
  if (!std::isfinite(s.feasibility_tolerance) || s.feasibility_tolerance <= 0.0) {
    fail("/solver/feasibility_tolerance", "must be > 0, got " + str(s.feasibility_tolerance));
  }
  if (s.max_solutions < 1) {
    fail("/solver/max_solutions", "must be >= 1, got " + std::to_string(s.max_solutions));
  }
}

std::string_view toString(PassiveFingers passive) {
  return passive == PassiveFingers::kRest ? "rest" : "free";
}

std::optional<PassiveFingers> parsePassiveFingers(std::string_view text) {
  if (text == "rest") return PassiveFingers::kRest;
  if (text == "free") return PassiveFingers::kFree;
  return std::nullopt;
}

Eigen::VectorXd restPosture(const GraspProblem& p) {
  const HandModel& hand = *p.hand;
  const int m = hand.dofCount();
  Eigen::VectorXd q = p.rest_posture.size() == m      ? p.rest_posture
                      : hand.rest_posture.size() == m ? hand.rest_posture
                                                      : Eigen::VectorXd::Zero(m);
  return q.cwiseMax(hand.dof_lower).cwiseMin(hand.dof_upper);
}

}  // namespace prehensile
