// URDF reading through urdfdom. urdfdom reports parse failures only through console_bridge,
// so the reason is captured with a temporary OutputHandler and put into the exception.

#include "kinematics/urdf_loader.hpp"

#include <console_bridge/console.h>

#include <urdf_parser/urdf_parser.h>
#include <cmath>
#include <fstream>
#include <mutex>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace prehensile::internal {
namespace {

namespace fs = std::filesystem;

/// Collects what urdfdom logs while a parse runs.
class CapturingHandler final : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/,
           int /*line*/) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) {
      errors.push_back(text);
    } else if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) {
      warnings.push_back(text);
    }
  }
  std::vector<std::string> errors;
  std::vector<std::string> warnings;
};

// console_bridge's handler and level are process-wide; loads from several threads must not
// interleave their handlers.
std::mutex& consoleMutex() {
  static std::mutex m;
  return m;
}

urdf::ModelInterfaceSharedPtr parseCapturingErrors(const std::string& xml, std::string& reason) {
  std::lock_guard<std::mutex> lock(consoleMutex());
  CapturingHandler handler;
  const console_bridge::LogLevel old_level = console_bridge::getLogLevel();
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    // urdfdom throws for a few malformed numbers instead of logging.
    handler.errors.push_back(e.what());
  }
  console_bridge::restorePreviousOutputHandler();
  console_bridge::setLogLevel(old_level);
  const auto& lines = handler.errors.empty() ? handler.warnings : handler.errors;
  for (const auto& l : lines) {
    if (!reason.empty()) reason += "; ";
    reason += l;
  }
  return model;
}

bool finite(const urdf::Vector3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose, const std::string& where) {
  const urdf::Rotation& r = pose.rotation;
  if (!finite(pose.position) || !std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.z) ||
      !std::isfinite(r.w)) {
    throw std::runtime_error(where + ": origin is not finite");
  }
  Eigen::Quaterniond quat(r.w, r.x, r.y, r.z);
  if (quat.norm() < 1e-12) throw std::runtime_error(where + ": origin rotation is degenerate");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = quat.normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

fs::path resolveMesh(const std::string& filename, const fs::path& urdf_dir,
                     const std::string& where) {
  std::string name = filename;
  if (name.rfind("package://", 0) == 0) {
    throw std::runtime_error(where + ": mesh '" + filename +
                             "': package:// URIs are not supported; use a path relative to the "
                             "URDF");
  }
  if (name.rfind("file://", 0) == 0) name = name.substr(7);
  fs::path p(name);
  if (p.is_relative()) p = urdf_dir / p;
  p = fs::absolute(p).lexically_normal();
  if (!fs::exists(p)) {
    throw std::runtime_error(where + ": mesh file '" + p.string() + "' does not exist");
  }
  return p;
}

LinkShape toShape(const urdf::GeometrySharedPtr& geometry, const urdf::Pose& origin,
                  const fs::path& urdf_dir, const std::string& where) {
  if (!geometry) throw std::runtime_error(where + ": has no geometry");
  LinkShape shape;
  shape.X_LS = toIsometry(origin, where);
  switch (geometry->type) {
    case urdf::Geometry::BOX: {
      const auto& box = static_cast<const urdf::Box&>(*geometry);
      shape.kind = LinkShape::Kind::kBox;
      shape.size = Eigen::Vector3d(box.dim.x, box.dim.y, box.dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& cyl = static_cast<const urdf::Cylinder&>(*geometry);
      shape.kind = LinkShape::Kind::kCylinder;
      shape.size = Eigen::Vector3d(cyl.radius, cyl.length, 0.0);
      break;
    }
    case urdf::Geometry::SPHERE: {
      const auto& sphere = static_cast<const urdf::Sphere&>(*geometry);
      shape.kind = LinkShape::Kind::kSphere;
      shape.size = Eigen::Vector3d(sphere.radius, 0.0, 0.0);
      break;
    }
    case urdf::Geometry::MESH: {
      const auto& mesh = static_cast<const urdf::Mesh&>(*geometry);
      shape.kind = LinkShape::Kind::kMesh;
      shape.mesh_path = resolveMesh(mesh.filename, urdf_dir, where);
      if (!finite(mesh.scale)) throw std::runtime_error(where + ": mesh scale is not finite");
      shape.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      break;
    }
  }
  if (!shape.size.allFinite() || (shape.kind != LinkShape::Kind::kMesh && shape.size.x() <= 0.0)) {
    throw std::runtime_error(where + ": geometry size must be finite and positive");
  }
  return shape;
}

std::string jointTypeName(int type) {
  switch (type) {
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    default:
      return "unknown";
  }
}

struct TreeBuilder {
  const fs::path& urdf_dir;
  const std::string& display;
  UrdfTree tree;

  void addLink(const urdf::Link& ulink, int parent_joint) {
    Link link;
    link.name = ulink.name;
    link.parent_joint = parent_joint;
    const std::string where = display + ": link '" + ulink.name + "'";
    for (std::size_t i = 0; i < ulink.collision_array.size(); ++i) {
      const auto& c = ulink.collision_array[i];
      link.collisions.push_back(toShape(c->geometry, c->origin, urdf_dir,
                                        where + " collision[" + std::to_string(i) + "]"));
    }
    for (std::size_t i = 0; i < ulink.visual_array.size(); ++i) {
      const auto& v = ulink.visual_array[i];
      link.visuals.push_back(
          toShape(v->geometry, v->origin, urdf_dir, where + " visual[" + std::to_string(i) + "]"));
    }
    const int link_index = static_cast<int>(tree.links.size());
    tree.links.push_back(std::move(link));
    if (parent_joint >= 0) tree.joints[parent_joint].child_link = link_index;
    for (const auto& ujoint : ulink.child_joints) {
      const int j = addJoint(*ujoint, link_index);
      for (const auto& child : ulink.child_links) {
        if (child->name == ujoint->child_link_name) addLink(*child, j);
      }
    }
  }

  int addJoint(const urdf::Joint& ujoint, int parent_link) {
    const std::string where = display + ": joint '" + ujoint.name + "'";
    Joint joint;
    joint.name = ujoint.name;
    joint.parent_link = parent_link;
    joint.X_PJ = toIsometry(ujoint.parent_to_joint_origin_transform, where);
    std::optional<UrdfMimic> mimic;
    bool continuous = false;
    switch (ujoint.type) {
      case urdf::Joint::FIXED:
        joint.type = JointType::kFixed;
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: {
        joint.type = JointType::kRevolute;
        if (!finite(ujoint.axis)) throw std::runtime_error(where + ": axis is not finite");
        const Eigen::Vector3d axis(ujoint.axis.x, ujoint.axis.y, ujoint.axis.z);
        if (axis.norm() < 1e-9) throw std::runtime_error(where + ": axis has zero length");
        joint.axis = axis.normalized();
        continuous = ujoint.type == urdf::Joint::CONTINUOUS;
        if (continuous) {
          // A full turn either way covers every pose; callers may narrow it.
          joint.lower = -std::numbers::pi;
          joint.upper = std::numbers::pi;
        } else {
          if (!ujoint.limits) throw std::runtime_error(where + ": limit: missing");
          joint.lower = ujoint.limits->lower;
          joint.upper = ujoint.limits->upper;
          if (!std::isfinite(joint.lower) || !std::isfinite(joint.upper)) {
            throw std::runtime_error(where + ": limit: lower/upper are not finite");
          }
          if (joint.lower > joint.upper) {
            throw std::runtime_error(where + ": limit: lower > upper");
          }
        }
        if (ujoint.mimic) {
          const auto& m = *ujoint.mimic;
          if (!std::isfinite(m.multiplier) || !std::isfinite(m.offset)) {
            throw std::runtime_error(where + ": mimic: multiplier/offset are not finite");
          }
          mimic = UrdfMimic{m.joint_name, m.multiplier, m.offset};
        }
        break;
      }
      default:
        throw std::runtime_error(where + ": type " + jointTypeName(ujoint.type) +
                                 " is not supported (only revolute, continuous and fixed)");
    }
    tree.joints.push_back(std::move(joint));
    tree.mimic.push_back(std::move(mimic));
    tree.continuous.push_back(continuous);
    return static_cast<int>(tree.joints.size()) - 1;
  }
};

}  // namespace

UrdfTree readUrdf(const fs::path& urdf_path, const std::string& display_path) {
  std::ifstream in(urdf_path, std::ios::binary);
  if (!in) throw std::runtime_error(display_path + ": cannot open file");
  std::ostringstream buffer;
  buffer << in.rdbuf();

  std::string reason;
  const urdf::ModelInterfaceSharedPtr model = parseCapturingErrors(buffer.str(), reason);
  if (!model) {
    throw std::runtime_error(display_path + ": malformed URDF: " +
                             (reason.empty() ? std::string("urdfdom gave no reason") : reason));
  }
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw std::runtime_error(display_path + ": URDF has no root link");

  TreeBuilder builder{urdf_path.parent_path(), display_path, {}};
  builder.addLink(*root, -1);
  return std::move(builder.tree);
}

}  // namespace prehensile::internal
