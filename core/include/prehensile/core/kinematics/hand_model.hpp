#pragma once
// The immutable description of a hand: links, joints, couplings, fingers and
// fingertip contacts. Per-evaluation buffers live in HandState (forward_kinematics.hpp),
// so one HandModel can be shared read-only by many solver threads.

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "prehensile/core/kinematics/synergies.hpp"

namespace prehensile {

/// A collision or visual shape attached to a link, in the link's frame.
struct LinkShape {
  enum class Kind { kBox, kCylinder, kSphere, kCapsule, kMesh };
  Kind kind = Kind::kBox;
  /// Box: full extents (x, y, z). Cylinder and capsule: (radius, length, 0), axis along the
  /// shape frame's z, centred on its origin. Sphere: (radius, 0, 0).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::filesystem::path mesh_path;  ///< Absolute path, for Kind::kMesh.
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
  /// Kind::kMesh: the mesh's convex hull in the shape frame (scale applied), which the
  /// solver's non-penetration rows and the clearance post-check use: its vertices, its faces
  /// as planes (outward unit normal n, offset h: inside where n.x <= h), its edges (vertex
  /// pairs) and its faces triangulated (counter-clockwise from outside).
  /// Empty when the mesh could not be read or spans no volume.
  std::vector<Eigen::Vector3d> hull_vertices;
  std::vector<Eigen::Vector4d> hull_planes;
  std::vector<std::pair<int, int>> hull_edges;
  std::vector<Eigen::Vector3i> hull_triangles;
  Eigen::Isometry3d X_LS = Eigen::Isometry3d::Identity();  ///< Shape pose in the link frame.
};

struct Link {
  std::string name;
  int parent_joint = -1;  ///< Joint whose child this link is; -1 for the root (the palm).
  std::vector<LinkShape> collisions;
  std::vector<LinkShape> visuals;
};

enum class JointType { kRevolute, kFixed };

/// A joint between two links. Its value is q_joint = multiplier * q[dof] + offset; an
/// independent joint has multiplier 1 and offset 0, a URDF <mimic> joint points at the
/// dof of the joint it follows.
struct Joint {
  std::string name;
  JointType type = JointType::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Eigen::Isometry3d X_PJ = Eigen::Isometry3d::Identity();  ///< Joint frame in parent link frame.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();         ///< Unit axis in the joint frame.
  int dof = -1;  ///< Independent dof that drives it; -1 for a fixed joint.
  double multiplier = 1.0;
  double offset = 0.0;
  double lower = 0.0;  ///< rad; limits of the joint itself (mimic joints included).
  double upper = 0.0;
};

/// A rounded fingertip pad, in the tip link's frame: the cap of the sphere (centre, radius)
/// around the outward axis whose normals tilt from the axis by at most max_angle. A contact
/// anywhere on it is p(beta) = centre + radius n(beta), with
/// n(beta) = normalize(axis + tan(beta_1) u + tan(beta_2) v), (u, v) a fixed basis
/// perpendicular to the axis, |beta_i| <= max_angle. The tilt parametrisation is smooth
/// through the pole (beta = 0), where polar angles would not be. Planar hands use beta_1
/// only, with u in the plane. A capsule end is the cap of its end sphere.
struct FingertipPad {
  bool enabled = false;
  Eigen::Vector3d center_T = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_T = Eigen::Vector3d::UnitX();  ///< Unit; the pole is centre + r axis.
  double radius = 0.0;                                ///< Hand length unit.
  double max_angle = 0.0;                             ///< rad, in [0, pi/2); 0: the pole only
  Eigen::Vector3d u_T = Eigen::Vector3d::UnitY();     ///< Tilt directions, unit, orthogonal.
  Eigen::Vector3d v_T = Eigen::Vector3d::UnitZ();
};

/// A flat stretch of a link's surface a contact point may slide over, normal fixed: along a
/// phalanx's side (one direction) or over the palm's face (two). p = point + sum_i b_i d_i,
/// b_i in [lower_i, upper_i] (sidecar key `slide` of a contact site).
struct ContactSlide {
  int count = 0;  ///< 0: none; 1 or 2 directions.
  std::array<Eigen::Vector3d, 2> direction{Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()};
  std::array<double, 2> lower{0.0, 0.0}, upper{0.0, 0.0};  ///< Hand length unit.
};

/// The contact point and outward normal on a fingertip, in the tip link's frame
/// (the paper's fixed contact point x_c), and optionally a pad around it.
struct FingertipContact {
  Eigen::Vector3d p_T = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_T = Eigen::Vector3d::UnitX();  ///< Unit outward normal.
  FingertipPad pad;                                ///< Used by contacts that ask for it.
  ContactSlide slide;                              ///< Contact sites only.
};

/// One finger: a chain of joints from the palm to the tip link.
struct Finger {
  std::string name;
  std::vector<int> joints;  ///< Every joint of the chain, palm to tip (fixed ones included).
  std::vector<int> links;   ///< Child link of each joint in `joints`, in the same order.
  std::vector<int> dofs;    ///< Independent dofs that move this finger, ascending.
  int tip_link = -1;
  FingertipContact contact;
};

/// A contact point on a link other than a fingertip: an inner phalanx, or the palm and what is
/// fixed to it (sidecar key `contact_sites`). Power grasps touch the object with these besides
/// the fingertips. The point and normal lie on the link's collision surface, in its frame.
struct ContactSite {
  std::string name;
  int link = -1;    ///< Index into HandModel::links.
  int finger = -1;  ///< The finger whose chain holds the link; -1 for the palm (rigid).
  FingertipContact contact;
};

/// Immutable hand description, loaded from a URDF plus its sidecar file.
///
/// Invariants: links[0] is the palm (root); joints are ordered so that a joint's parent link
/// is the palm or the child of an earlier joint; every dof index is < dofCount().
struct HandModel {
  std::string name;
  std::filesystem::path urdf_path;     ///< As given in the sidecar, resolved to absolute.
  std::filesystem::path sidecar_path;  ///< Absolute.
  /// A problem file known to solve with this hand (sidecar key `default_problem`), absolute;
  /// empty when the sidecar names none. What the workbench starts from (defaultProblem()).
  std::filesystem::path default_problem;
  std::string length_unit = "m";
  bool planar = false;  ///< Planar hands move in the palm's x-y plane, joint axes along z.
  std::vector<Link> links;
  std::vector<Joint> joints;
  std::vector<std::string> dof_names;       ///< Names of the independent joints, in dof order.
  Eigen::VectorXd dof_lower, dof_upper;     ///< rad
  Eigen::VectorXd default_joint_stiffness;  ///< torque per rad, in dof order
  Eigen::VectorXd default_torque_min, default_torque_max;  ///< in dof order
  /// rad, in dof order: where a finger without a contact is held (GraspProblem::passive_fingers).
  /// Zero clamped into the limits unless the sidecar's `rest_posture` names a value.
  Eigen::VectorXd rest_posture;
  /// The sidecar's postural synergies (empty when it names none); a problem may use the first
  /// few (GraspProblem::synergies).
  SynergyBasis synergies;
  std::vector<Finger> fingers;
  std::vector<ContactSite> sites;
  /// What loading noticed but did not refuse, one sentence each (e.g. a phalanx with no
  /// collision geometry, which the solver then cannot keep out of the object).
  std::vector<std::string> warnings;

  int dofCount() const { return static_cast<int>(dof_names.size()); }
  int fingerCount() const { return static_cast<int>(fingers.size()); }
  /// Index of the link or joint with that name, or -1.
  int findLink(const std::string& link_name) const;
  int findJoint(const std::string& joint_name) const;
  int findFinger(const std::string& finger_name) const;
  int findSite(const std::string& site_name) const;
  /// Whether a revolute joint lies between the palm and the link (else it is fixed to it).
  bool movesOnPalm(int link) const;
  /// Whether the link is mounted on the palm: its parent joint's parent is fixed to the palm
  /// (one revolute joint from it; fixed joints merge links). Such a link touches the palm by
  /// construction, so finger-palm collision leaves it out.
  bool mountedOnPalm(int link) const;
};

/// Where a URDF's `package://NAME/path` URIs point (ROS packages). Searched in this order:
/// `packages`; the folders listed in the environment variable ROS_PACKAGE_PATH (each folder
/// itself if it is NAME, else a folder NAME holding a package.xml found at most three levels
/// below it); then the folders above the URDF, nearest first (one named NAME or holding a
/// package.xml whose <name> is NAME, or one holding a folder NAME).
struct PackagePaths {
  std::map<std::string, std::filesystem::path> packages;  ///< NAME -> the package's folder
  bool use_ros_package_path = true;
};

/// Adds "NAME=DIR" (a ROS package name and its folder, made absolute) to `packages`, as the
/// command line's --package-path and the workbench's setting give it. False, with `error`
/// saying what was expected, when either part is empty or there is no '='.
bool addPackagePath(PackagePaths& packages, const std::string& name_eq_dir, std::string& error);

/// Loads a hand from its sidecar file (JSON, format "prehensile-hand/1"), which names the
/// URDF beside it. See docs/hand-format.md.
/// @throws std::runtime_error naming the file and the field that is wrong or missing.
HandModel loadHand(const std::filesystem::path& sidecar_path, const PackagePaths& packages = {});

}  // namespace prehensile
