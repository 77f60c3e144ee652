// URDF reading through urdfdom. urdfdom reports parse failures only through console_bridge,
// so the reason is captured with a temporary OutputHandler and put into the exception.

#include "kinematics/urdf_loader.hpp"

#include "internal/json_helpers.hpp"
#include "kinematics/convex_hull.hpp"
#include "kinematics/package_uri.hpp"
#include "prehensile/core/object/mesh.hpp"

#include <console_bridge/console.h>

#include <urdf_parser/urdf_parser.h>
#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <system_error>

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

bool within(const urdf::Vector3& v, double limit) {
  return std::abs(v.x) <= limit && std::abs(v.y) <= limit && std::abs(v.z) <= limit;
}

// Names end up in JSON files (solution links, dofs), which must be UTF-8: checked by the
// same rules the JSON writer applies.
bool validUtf8(const std::string& s) {
  try {
    (void)nlohmann::json(s).dump();
    return true;
  } catch (const nlohmann::json::type_error&) {
    return false;
  }
}

/// Where the text stops being XML characters in UTF-8: the offset of the first byte that
/// starts no valid UTF-8 sequence (or a truncated one), or a control character XML forbids;
/// npos if there is none. TinyXML 2.6, under urdfdom, steps over a multi-byte character by
/// its lead byte's length and so read past the end of a text that ends inside one.
std::size_t firstNonXmlByte(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x80) {
      if (c < 0x20 && c != '\t' && c != '\n' && c != '\r') return i;
      ++i;
      continue;
    }
    // Lead byte: its length and the range its first continuation byte must lie in (which
    // excludes overlong forms, surrogates and code points above U+10FFFF).
    std::size_t n = 0;
    unsigned char lo = 0x80, hi = 0xbf;
    if (c >= 0xc2 && c <= 0xdf) {
      n = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
      n = 3;
      if (c == 0xe0) lo = 0xa0;
      if (c == 0xed) hi = 0x9f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      n = 4;
      if (c == 0xf0) lo = 0x90;
      if (c == 0xf4) hi = 0x8f;
    } else {
      return i;
    }
    if (i + n > s.size()) return i;
    for (std::size_t k = 1; k < n; ++k) {
      const auto b = static_cast<unsigned char>(s[i + k]);
      const unsigned char first_lo = k == 1 ? lo : 0x80, first_hi = k == 1 ? hi : 0xbf;
      if (b < first_lo || b > first_hi) return i;
    }
    i += n;
  }
  return std::string_view::npos;
}

void checkName(const std::string& name, const std::string& display, const char* kind) {
  if (name.empty()) throw std::runtime_error(display + ": a " + kind + " has an empty name");
  if (!validUtf8(name)) {
    throw std::runtime_error(display + ": " + kind + " name '" + name + "' is not valid UTF-8");
  }
}

std::string lengthLimitText() {
  std::ostringstream s;
  s << kMaxUrdfLength;
  return s.str();
}

Eigen::Isometry3d toIsometry(const urdf::Pose& pose, const std::string& where) {
  const urdf::Rotation& r = pose.rotation;
  if (!finite(pose.position) || !std::isfinite(r.x) || !std::isfinite(r.y) || !std::isfinite(r.z) ||
      !std::isfinite(r.w)) {
    throw std::runtime_error(where + ": origin is not finite");
  }
  if (!within(pose.position, kMaxUrdfLength)) {
    throw std::runtime_error(where + ": origin xyz: a coordinate exceeds " + lengthLimitText() +
                             " in magnitude");
  }
  Eigen::Quaterniond quat(r.w, r.x, r.y, r.z);
  if (quat.norm() < 1e-12) throw std::runtime_error(where + ": origin rotation is degenerate");
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = quat.normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(pose.position.x, pose.position.y, pose.position.z);
  return X;
}

fs::path resolveMesh(const std::string& filename, const fs::path& urdf_dir,
                     const PackagePaths& packages, const std::string& where) {
  std::string name = filename;
  if (name.empty()) throw std::runtime_error(where + ": mesh has an empty file name");
  if (name.rfind("package://", 0) == 0) {
    try {
      name = resolvePackageUri(name, urdf_dir, packages).string();
    } catch (const std::exception& e) {
      throw std::runtime_error(where + ": " + e.what());
    }
  }
  if (name.rfind("file://", 0) == 0) name = name.substr(7);
  fs::path p(name);
  if (p.is_relative()) p = urdf_dir / p;
  std::error_code ec;
  const fs::path absolute = fs::absolute(p, ec);
  if (!ec) p = absolute;
  p = p.lexically_normal();
  const fs::file_status st = fs::status(p, ec);
  if (!fs::exists(st)) {
    throw std::runtime_error(where + ": mesh file '" + p.string() + "' does not exist" +
                             (ec && ec != std::errc::no_such_file_or_directory
                                  ? " (" + ec.message() + ")"
                                  : std::string()));
  }
  if (!fs::is_regular_file(st)) {
    throw std::runtime_error(where + ": mesh file '" + p.string() + "' is not a regular file");
  }
  return p;
}

// A collision mesh's convex hull, scale applied: the solver's in-loop geometry for it.
void addHull(LinkShape& shape, const std::string& where) {
  Mesh mesh;
  try {
    mesh = loadMesh(shape.mesh_path);
  } catch (const std::exception& e) {
    throw std::runtime_error(where + ": collision mesh: " + e.what());
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices) points.push_back(v.cwiseProduct(shape.mesh_scale));
  internal::ConvexHull hull = internal::convexHull(points);
  if (hull.vertices.empty())
    throw std::runtime_error(where + ": collision mesh '" + shape.mesh_path.string() +
                             "' spans no volume (flat or degenerate)");
  shape.hull_vertices = std::move(hull.vertices);
  shape.hull_planes = std::move(hull.planes);
  shape.hull_edges = std::move(hull.edges);
  shape.hull_triangles = std::move(hull.triangles);
}

LinkShape toShape(const urdf::GeometrySharedPtr& geometry, const urdf::Pose& origin,
                  const fs::path& urdf_dir, const PackagePaths& packages,
                  const std::string& where) {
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
      shape.mesh_path = resolveMesh(mesh.filename, urdf_dir, packages, where);
      if (!finite(mesh.scale)) throw std::runtime_error(where + ": mesh scale is not finite");
      if (mesh.scale.x == 0.0 || mesh.scale.y == 0.0 || mesh.scale.z == 0.0 ||
          !within(mesh.scale, kMaxUrdfLength)) {
        throw std::runtime_error(where + ": mesh scale: each factor must be non-zero and at most " +
                                 lengthLimitText() + " in magnitude");
      }
      shape.mesh_scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
      break;
    }
  }
  // The components a kind uses: box x y z, cylinder radius and length, sphere radius.
  const int used = shape.kind == LinkShape::Kind::kBox        ? 3
                   : shape.kind == LinkShape::Kind::kCylinder ? 2
                   : shape.kind == LinkShape::Kind::kSphere   ? 1
                                                              : 0;
  for (int i = 0; i < used; ++i) {
    if (!std::isfinite(shape.size[i]) || !(shape.size[i] > 0.0) || shape.size[i] > kMaxUrdfLength) {
      throw std::runtime_error(where + ": geometry size must be finite, positive and at most " +
                               lengthLimitText());
    }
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
  const PackagePaths& packages;
  const std::string& display;
  UrdfTree tree;
  std::set<std::string> visited;

  void addLink(const urdf::Link& ulink, int parent_joint) {
    if (!visited.insert(ulink.name).second) {
      // urdfdom keeps the last parent it reads, so a joint back to an ancestor makes a cycle.
      throw std::runtime_error(display + ": joint '" +
                               tree.joints[static_cast<std::size_t>(parent_joint)].name +
                               "': link '" + ulink.name +
                               "' is reached twice from the root (a joint loop; a URDF must be a "
                               "tree)");
    }
    checkName(ulink.name, display, "link");
    Link link;
    link.name = ulink.name;
    link.parent_joint = parent_joint;
    const std::string where = display + ": link '" + ulink.name + "'";
    for (std::size_t i = 0; i < ulink.collision_array.size(); ++i) {
      const auto& c = ulink.collision_array[i];
      const std::string at = where + " collision[" + std::to_string(i) + "]";
      link.collisions.push_back(toShape(c->geometry, c->origin, urdf_dir, packages, at));
      if (link.collisions.back().kind == LinkShape::Kind::kMesh)
        addHull(link.collisions.back(), at);
    }
    for (std::size_t i = 0; i < ulink.visual_array.size(); ++i) {
      const auto& v = ulink.visual_array[i];
      link.visuals.push_back(toShape(v->geometry, v->origin, urdf_dir, packages,
                                     where + " visual[" + std::to_string(i) + "]"));
    }
    const int link_index = static_cast<int>(tree.links.size());
    tree.links.push_back(std::move(link));
    if (parent_joint >= 0) tree.joints[parent_joint].child_link = link_index;
    for (const auto& ujoint : ulink.child_joints) {
      if (!ujoint) continue;
      const int j = addJoint(*ujoint, link_index);
      for (const auto& child : ulink.child_links) {
        if (child && child->name == ujoint->child_link_name) {
          addLink(*child, j);
          break;
        }
      }
    }
  }

  int addJoint(const urdf::Joint& ujoint, int parent_link) {
    checkName(ujoint.name, display, "joint");
    const std::string where = display + ": joint '" + ujoint.name + "'";
    Joint joint;
    joint.name = ujoint.name;
    joint.parent_link = parent_link;
    joint.X_PJ = toIsometry(ujoint.parent_to_joint_origin_transform, where);
    std::optional<UrdfMimic> mimic;
    bool continuous = false;
    double effort = 0.0;
    if (ujoint.limits && std::isfinite(ujoint.limits->effort) && ujoint.limits->effort > 0)
      effort = ujoint.limits->effort;
    switch (ujoint.type) {
      case urdf::Joint::FIXED:
        joint.type = JointType::kFixed;
        break;
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS: {
        joint.type = JointType::kRevolute;
        if (!finite(ujoint.axis)) throw std::runtime_error(where + ": axis is not finite");
        const Eigen::Vector3d axis(ujoint.axis.x, ujoint.axis.y, ujoint.axis.z);
        // Stable norm: "1e308 0 1" is a direction, and its plain norm overflows to infinity.
        if (axis.stableNorm() < 1e-9) throw std::runtime_error(where + ": axis has zero length");
        joint.axis = axis.stableNormalized();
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
    tree.effort.push_back(effort);
    return static_cast<int>(tree.joints.size()) - 1;
  }
};

}  // namespace

UrdfTree parseUrdf(const std::string& xml, const fs::path& urdf_dir,
                   const std::string& display_path, const PackagePaths& packages) {
  if (xml.size() > kMaxInputFileBytes) {
    throw std::runtime_error(display_path + ": is " + std::to_string(xml.size()) +
                             " bytes; files over " + std::to_string(kMaxInputFileBytes >> 20) +
                             " MiB are refused");
  }
  if (const std::size_t bad = firstNonXmlByte(xml); bad != std::string_view::npos) {
    const auto before = xml.begin() + static_cast<std::ptrdiff_t>(bad);
    const std::size_t newline = bad == 0 ? std::string::npos : xml.rfind('\n', bad - 1);
    const std::size_t column = newline == std::string::npos ? bad + 1 : bad - newline;
    throw std::runtime_error(display_path + ": line " +
                             std::to_string(1 + std::count(xml.begin(), before, '\n')) +
                             ", column " + std::to_string(column) + ": byte " +
                             std::to_string(static_cast<unsigned char>(xml[bad])) +
                             " is not UTF-8 text, or is a control character XML does not allow");
  }
  std::string reason;
  const urdf::ModelInterfaceSharedPtr model = parseCapturingErrors(xml, reason);
  if (!model) {
    throw std::runtime_error(display_path + ": malformed URDF: " +
                             (reason.empty() ? std::string("urdfdom gave no reason") : reason));
  }
  // Links hold their children by shared_ptr, so a joint loop (which urdfdom accepts, see
  // below) is a reference cycle: break every link's child list when the model goes.
  struct BreakCycles {
    const urdf::ModelInterface& m;
    ~BreakCycles() {
      for (const auto& [name, link] : m.links_) {
        if (!link) continue;
        link->child_links.clear();
        link->child_joints.clear();
      }
    }
  } break_cycles{*model};
  if (model->links_.size() > kMaxUrdfLinks || model->joints_.size() > kMaxUrdfLinks) {
    throw std::runtime_error(display_path + ": " + std::to_string(model->links_.size()) +
                             " links and " + std::to_string(model->joints_.size()) +
                             " joints; at most " + std::to_string(kMaxUrdfLinks) +
                             " of each are accepted");
  }
  // urdfdom accepts a link that is the child of two joints (the last one wins), and a joint
  // from a link to itself; neither is a tree.
  std::map<std::string, std::string> parent_joint_of;
  for (const auto& [name, joint] : model->joints_) {
    if (!joint) continue;
    if (joint->child_link_name == joint->parent_link_name) {
      throw std::runtime_error(display_path + ": joint '" + name + "': link '" +
                               joint->child_link_name + "' is both its parent and its child");
    }
    const auto [it, inserted] = parent_joint_of.emplace(joint->child_link_name, name);
    if (!inserted) {
      throw std::runtime_error(display_path + ": joint '" + name + "': link '" +
                               joint->child_link_name + "' is already the child of joint '" +
                               it->second + "' (a link has one parent)");
    }
  }
  const urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw std::runtime_error(display_path + ": URDF has no root link");

  TreeBuilder builder{urdf_dir, packages, display_path, {}, {}};
  builder.addLink(*root, -1);
  return std::move(builder.tree);
}

UrdfTree readUrdf(const fs::path& urdf_path, const std::string& display_path,
                  const PackagePaths& packages) {
  std::string xml;
  try {
    xml = readTextFile(urdf_path);
  } catch (const std::runtime_error& e) {
    // readTextFile names the resolved path; keep the name the caller uses.
    const std::string msg = e.what();
    const std::string prefix = urdf_path.string() + ": ";
    throw std::runtime_error(display_path + ": " +
                             (msg.rfind(prefix, 0) == 0 ? msg.substr(prefix.size()) : msg));
  }
  return parseUrdf(xml, urdf_path.parent_path(), display_path, packages);
}

}  // namespace prehensile::internal
