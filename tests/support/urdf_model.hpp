#pragma once
// The test checkers' own reading of a hand URDF (urdfdom) and their own forward kinematics,
// shared by solution_checker.cpp (statics) and geometry_checker.cpp (interpenetration). Like
// them it shares no code with core's kinematics, so a bug there cannot hide itself here.

#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace prehensile::checker {

/// A URDF that cannot be read or used; the checkers turn it into a "file" failure.
struct UrdfError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct UJoint {
  std::string name, parent, child;
  enum class Type { kFixed, kRevolute, kContinuous, kPrismatic } type = Type::kFixed;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // Joint frame in the parent link.
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  bool limited = false;
  double lower = 0.0, upper = 0.0;
  std::string mimic;  // Master joint name, if any.
  double multiplier = 1.0, offset = 0.0;
};

/// One <collision> element of a link, as the URDF states it.
struct UShape {
  enum class Kind { kBox, kCylinder, kSphere, kMesh } kind = Kind::kBox;
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();  // Shape frame in the link frame.
  /// Box: full sides; cylinder: (radius, length, 0), axis z, centred; sphere: (radius, 0, 0).
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  std::string mesh_uri;  // Mesh filename as written (unresolved).
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
};

class Kinematics {
 public:
  /// @throws UrdfError for an unreadable URDF, an unsupported joint type, a zero axis or a
  /// dof that is not a joint. Mesh files are not opened here.
  Kinematics(const std::filesystem::path& urdf, const std::vector<std::string>& dofs);

  const std::map<std::string, UJoint>& joints() const { return joints_; }
  const std::string& root() const { return root_; }
  const std::filesystem::path& urdfPath() const { return urdf_; }
  const std::vector<std::string>& dofs() const { return dofs_; }
  bool hasLink(const std::string& link) const {
    return link == root_ || parent_joint_.count(link) > 0;
  }
  /// Every link, the root first, then in name order.
  std::vector<std::string> links() const;
  /// The joint whose child is `link`; nullptr for the root.
  const UJoint* parentJoint(const std::string& link) const;
  /// Collision elements of `link` (empty when it has none).
  const std::vector<UShape>& collisions(const std::string& link) const;

  /// Joints from the root to `link`, root first.
  std::vector<const UJoint*> chain(const std::string& link) const;

  /// Value of a joint at dof values q: a dof itself, a mimic of another joint, or 0 (fixed).
  double value(const UJoint& j, const Eigen::VectorXd& q, int depth = 0) const;

  static Eigen::Isometry3d motion(const UJoint& j, double v);

  /// Pose of `link` in the root (palm) frame, and the origin of every chain joint.
  Eigen::Isometry3d pose(const std::string& link, const Eigen::VectorXd& q,
                         std::vector<Eigen::Vector3d>* joint_origins = nullptr) const;

 private:
  std::filesystem::path urdf_;
  std::vector<std::string> dofs_;
  std::string root_;
  std::map<std::string, UJoint> joints_;
  std::map<std::string, std::string> parent_joint_;  // child link -> joint
  std::map<std::string, std::vector<UShape>> collisions_;
};

}  // namespace prehensile::checker
