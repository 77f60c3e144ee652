#include "support/urdf_model.hpp"

#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <fstream>
#include <sstream>

namespace prehensile::checker {

namespace fs = std::filesystem;
using Eigen::Isometry3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

namespace {

Isometry3d toIsometry(const urdf::Pose& pose) {
  Isometry3d X = Isometry3d::Identity();
  X.translation() = Vector3d(pose.position.x, pose.position.y, pose.position.z);
  X.linear() =
      Eigen::Quaterniond(pose.rotation.w, pose.rotation.x, pose.rotation.y, pose.rotation.z)
          .normalized()
          .toRotationMatrix();
  return X;
}

// False for a geometry the checkers do not know; the caller skips it.
bool readShape(const urdf::Collision& c, UShape& out) {
  if (!c.geometry) return false;
  out.origin = toIsometry(c.origin);
  switch (c.geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& b = static_cast<const urdf::Box&>(*c.geometry);
      out.kind = UShape::Kind::kBox;
      out.size = Vector3d(b.dim.x, b.dim.y, b.dim.z);
      return true;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& y = static_cast<const urdf::Cylinder&>(*c.geometry);
      out.kind = UShape::Kind::kCylinder;
      out.size = Vector3d(y.radius, y.length, 0.0);
      return true;
    }
    case urdf::Geometry::SPHERE: {
      const auto& s = static_cast<const urdf::Sphere&>(*c.geometry);
      out.kind = UShape::Kind::kSphere;
      out.size = Vector3d(s.radius, 0.0, 0.0);
      return true;
    }
    case urdf::Geometry::MESH: {
      const auto& m = static_cast<const urdf::Mesh&>(*c.geometry);
      out.kind = UShape::Kind::kMesh;
      out.mesh_uri = m.filename;
      out.mesh_scale = Vector3d(m.scale.x, m.scale.y, m.scale.z);
      return true;
    }
  }
  return false;
}

}  // namespace

Kinematics::Kinematics(const fs::path& urdf, const std::vector<std::string>& dofs)
    : urdf_(urdf), dofs_(dofs) {
  std::ifstream in(urdf);
  if (!in) throw UrdfError("cannot read the URDF " + urdf.string());
  std::stringstream text;
  text << in.rdbuf();
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(text.str());
  if (!model) throw UrdfError("cannot parse the URDF " + urdf.string());
  root_ = model->getRoot()->name;
  for (const auto& [name, j] : model->joints_) {
    UJoint u;
    u.name = name;
    u.parent = j->parent_link_name;
    u.child = j->child_link_name;
    switch (j->type) {
      case urdf::Joint::REVOLUTE:
        u.type = UJoint::Type::kRevolute;
        break;
      case urdf::Joint::CONTINUOUS:
        u.type = UJoint::Type::kContinuous;
        break;
      case urdf::Joint::PRISMATIC:
        u.type = UJoint::Type::kPrismatic;
        break;
      case urdf::Joint::FIXED:
        u.type = UJoint::Type::kFixed;
        break;
      default:
        throw UrdfError("joint " + name + ": unsupported URDF joint type");
    }
    u.origin = toIsometry(j->parent_to_joint_origin_transform);
    u.axis = Vector3d(j->axis.x, j->axis.y, j->axis.z);
    if (u.type != UJoint::Type::kFixed) {
      if (u.axis.norm() == 0.0) throw UrdfError("joint " + name + ": zero axis");
      u.axis.normalize();
    }
    if (j->limits && (u.type == UJoint::Type::kRevolute || u.type == UJoint::Type::kPrismatic)) {
      u.limited = true;
      u.lower = j->limits->lower;
      u.upper = j->limits->upper;
    }
    if (j->mimic) {
      u.mimic = j->mimic->joint_name;
      u.multiplier = j->mimic->multiplier;
      u.offset = j->mimic->offset;
    }
    parent_joint_[u.child] = name;
    joints_[name] = u;
  }
  for (const auto& d : dofs_) {
    if (!joints_.count(d)) throw UrdfError("hand.dofs names " + d + ", not a URDF joint");
  }
  for (const auto& [name, link] : model->links_) {
    std::vector<urdf::CollisionSharedPtr> elements = link->collision_array;
    if (elements.empty() && link->collision) elements.push_back(link->collision);
    for (const auto& c : elements) {
      UShape s;
      if (c && readShape(*c, s)) collisions_[name].push_back(s);
    }
  }
}

std::vector<std::string> Kinematics::links() const {
  std::vector<std::string> out{root_};
  for (const auto& [child, joint] : parent_joint_) out.push_back(child);
  return out;
}

const UJoint* Kinematics::parentJoint(const std::string& link) const {
  auto it = parent_joint_.find(link);
  return it == parent_joint_.end() ? nullptr : &joints_.at(it->second);
}

const std::vector<UShape>& Kinematics::collisions(const std::string& link) const {
  static const std::vector<UShape> kNone;
  auto it = collisions_.find(link);
  return it == collisions_.end() ? kNone : it->second;
}

std::vector<const UJoint*> Kinematics::chain(const std::string& link) const {
  std::vector<const UJoint*> out;
  std::string at = link;
  while (at != root_) {
    auto it = parent_joint_.find(at);
    if (it == parent_joint_.end()) throw UrdfError("link " + link + " is not below the root");
    const UJoint& j = joints_.at(it->second);
    out.push_back(&j);
    at = j.parent;
    if (out.size() > joints_.size()) throw UrdfError("the URDF has a loop");
  }
  std::reverse(out.begin(), out.end());
  return out;
}

double Kinematics::value(const UJoint& j, const VectorXd& q, int depth) const {
  if (depth > 32) throw UrdfError("mimic chain too deep at joint " + j.name);
  for (std::size_t i = 0; i < dofs_.size(); ++i) {
    if (dofs_[i] == j.name) return q[static_cast<Eigen::Index>(i)];
  }
  if (!j.mimic.empty()) {
    auto it = joints_.find(j.mimic);
    if (it == joints_.end()) throw UrdfError("joint " + j.name + " mimics unknown " + j.mimic);
    return j.multiplier * value(it->second, q, depth + 1) + j.offset;
  }
  if (j.type == UJoint::Type::kFixed) return 0.0;
  throw UrdfError("joint " + j.name + " moves but is neither in hand.dofs nor a mimic");
}

Isometry3d Kinematics::motion(const UJoint& j, double v) {
  Isometry3d m = Isometry3d::Identity();
  if (j.type == UJoint::Type::kRevolute || j.type == UJoint::Type::kContinuous) {
    m.linear() = Eigen::AngleAxisd(v, j.axis).toRotationMatrix();
  } else if (j.type == UJoint::Type::kPrismatic) {
    m.translation() = v * j.axis;
  }
  return m;
}

Isometry3d Kinematics::pose(const std::string& link, const VectorXd& q,
                            std::vector<Vector3d>* joint_origins) const {
  Isometry3d X = Isometry3d::Identity();
  for (const UJoint* j : chain(link)) {
    X = X * j->origin;
    if (joint_origins) joint_origins->push_back(X.translation());
    X = X * motion(*j, value(*j, q));
  }
  return X;
}

}  // namespace prehensile::checker
