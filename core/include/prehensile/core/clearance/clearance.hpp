#pragma once
// Exact clearance between the hand's collision geometry and the object, through FCL.
// FCL stays inside clearance.cpp; this header only speaks Eigen and core types.

#include <Eigen/Geometry>
#include <memory>
#include <vector>

#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/kinematics/hand_model.hpp"
#include "prehensile/core/object/parametric_surface.hpp"

namespace prehensile {

/// Options of a clearance query.
struct ClearanceRequest {
  /// Contact point of each finger in its tip link frame (hand.fingers order). Geometry of the
  /// tip link closer than `tip_exclusion_radius` to that point is not counted: the fingertip
  /// is meant to touch. Empty: each finger's FingertipContact::p_T.
  std::vector<Eigen::Vector3d> p_T_contacts;
  /// Length (hand unit). Negative: 0.35 of the tip link's length (joint to contact point).
  double tip_exclusion_radius = -1.0;
  bool include_palm = true;
};

/// Distance of one link to the object.
struct LinkClearance {
  int link = -1;
  double distance = 0.0;  ///< Hand length unit; negative (-1 or a depth estimate) when colliding.
  Eigen::Vector3d p_W_link = Eigen::Vector3d::Zero();    ///< Nearest point on the link.
  Eigen::Vector3d p_W_object = Eigen::Vector3d::Zero();  ///< Nearest point on the object.
};

/// Result of a clearance query.
struct ClearanceResult {
  double min_distance = 0.0;  ///< Smallest LinkClearance::distance.
  int closest_link = -1;
  std::vector<LinkClearance> links;  ///< Every link that has collision geometry.
};

/// Caches the FCL geometry of one hand and one object; queries are const and thread-safe.
class ClearanceChecker {
 public:
  ClearanceChecker(const HandModel& hand, const ParametricSurface& object);
  ~ClearanceChecker();
  ClearanceChecker(const ClearanceChecker&) = delete;
  ClearanceChecker& operator=(const ClearanceChecker&) = delete;
  ClearanceChecker(ClearanceChecker&&) noexcept;
  ClearanceChecker& operator=(ClearanceChecker&&) noexcept;

  /// Clearance of the hand at `state` (forward kinematics done) with palm pose X_WP.
  ClearanceResult compute(const HandState& state, const Eigen::Isometry3d& X_WP,
                          const ClearanceRequest& request = {}) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace prehensile
