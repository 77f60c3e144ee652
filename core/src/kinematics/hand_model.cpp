// loadHand: the sidecar (JSON) names the URDF and adds what URDF cannot say: fingers,
// fingertip contacts, joint stiffness and torque limits. Format: docs/hand-format.md.

#include "prehensile/core/kinematics/hand_model.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <unordered_map>

#include "internal/json_helpers.hpp"
#include "internal/synergy_json.hpp"
#include "kinematics/urdf_loader.hpp"
#include "prehensile/core/kinematics/forward_kinematics.hpp"

namespace prehensile {

int HandModel::findLink(const std::string& link_name) const {
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name == link_name) return static_cast<int>(i);
  }
  return -1;
}

int HandModel::findJoint(const std::string& joint_name) const {
  for (std::size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == joint_name) return static_cast<int>(i);
  }
  return -1;
}

int HandModel::findFinger(const std::string& finger_name) const {
  for (std::size_t i = 0; i < fingers.size(); ++i) {
    if (fingers[i].name == finger_name) return static_cast<int>(i);
  }
  return -1;
}

int HandModel::findSite(const std::string& site_name) const {
  for (std::size_t i = 0; i < sites.size(); ++i) {
    if (sites[i].name == site_name) return static_cast<int>(i);
  }
  return -1;
}

bool HandModel::movesOnPalm(int link) const {
  for (int l = link; l > 0;) {
    const int j = links[static_cast<std::size_t>(l)].parent_joint;
    if (j < 0) return false;
    if (joints[static_cast<std::size_t>(j)].type == JointType::kRevolute) return true;
    l = joints[static_cast<std::size_t>(j)].parent_link;
  }
  return false;
}

bool HandModel::mountedOnPalm(int link) const {
  const int j = links[static_cast<std::size_t>(link)].parent_joint;
  return j >= 0 && !movesOnPalm(joints[static_cast<std::size_t>(j)].parent_link);
}

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr const char* kFormat = "prehensile-hand/1";

/// Typed access to the sidecar, every failure reported as "<file>: <field>: <what>".
class Sidecar {
 public:
  explicit Sidecar(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& field, const std::string& what) const {
    throw std::runtime_error(file_ + ": " + field + ": " + what);
  }

  const std::string& file() const { return file_; }

  const json& member(const json& obj, const std::string& key, const std::string& field) const {
    const auto it = obj.find(key);
    if (it == obj.end()) fail(field, "missing");
    return *it;
  }

  void requireObject(const json& v, const std::string& field) const {
    if (!v.is_object()) fail(field, std::string("expected an object, got ") + v.type_name());
  }

  /// Rejects keys outside `allowed`, so that a misspelt field is not silently ignored.
  void checkKeys(const json& obj, std::initializer_list<const char*> allowed,
                 const std::string& prefix) const {
    for (const auto& item : obj.items()) {
      // item.key(), not a structured binding: clang 14 cannot capture those in a lambda.
      const std::string& key = item.key();
      const bool known =
          std::any_of(allowed.begin(), allowed.end(), [&key](const char* a) { return key == a; });
      if (!known) fail(prefix + key, "unknown field");
    }
  }

  std::string string(const json& v, const std::string& field) const {
    if (!v.is_string()) fail(field, std::string("expected a string, got ") + v.type_name());
    return v.get<std::string>();
  }

  double number(const json& v, const std::string& field) const {
    // nlohmann reads out-of-range literals such as 1e999 as infinity.
    if (!v.is_number()) fail(field, std::string("expected a number, got ") + v.type_name());
    const double x = v.get<double>();
    if (!std::isfinite(x)) fail(field, "must be finite");
    return x;
  }

  Eigen::Vector3d vector3(const json& v, const std::string& field) const {
    if (!v.is_array() || v.size() != 3) fail(field, "expected an array of 3 numbers");
    Eigen::Vector3d out;
    for (int i = 0; i < 3; ++i) {
      out[i] = number(v[static_cast<std::size_t>(i)], field + "[" + std::to_string(i) + "]");
    }
    return out;
  }

 private:
  std::string file_;
};

/// The dof a per-joint table's key names: an independent joint of the hand. A fixed or mimic
/// joint, or a name the URDF does not have, fails naming `field`.
std::size_t dofNamed(const Sidecar& sc, const HandModel& hand, const std::string& key,
                     const std::string& field, const std::string& urdf_name) {
  const auto it = std::find(hand.dof_names.begin(), hand.dof_names.end(), key);
  if (it != hand.dof_names.end()) return static_cast<std::size_t>(it - hand.dof_names.begin());
  const int j = hand.findJoint(key);
  if (j < 0) sc.fail(field, "no joint '" + key + "' in " + urdf_name);
  const Joint& joint = hand.joints[static_cast<std::size_t>(j)];
  if (joint.type == JointType::kFixed) sc.fail(field, "joint '" + key + "' is fixed");
  sc.fail(field, "joint '" + key + "' is a mimic joint; give the value of '" +
                     hand.dof_names[static_cast<std::size_t>(joint.dof)] + "' instead");
}

/// Reads a per-dof table: either one number for every dof or an object keyed by dof name
/// that must name every dof exactly. `check` validates each value.
template <typename Check>
Eigen::VectorXd perDof(const Sidecar& sc, const json& v, const std::string& field,
                       const HandModel& hand, const std::string& urdf_name, Check check) {
  const int m = hand.dofCount();
  Eigen::VectorXd out(m);
  if (v.is_number()) {
    const double x = sc.number(v, field);
    check(x, field);
    out.setConstant(x);
    return out;
  }
  if (!v.is_object()) {
    sc.fail(field, std::string("expected a number or an object keyed by joint name, got ") +
                       v.type_name());
  }
  std::vector<bool> seen(static_cast<std::size_t>(m), false);
  for (const auto& [key, value] : v.items()) {
    const std::string f = field + "." + key;
    const std::size_t d = dofNamed(sc, hand, key, f, urdf_name);
    out[static_cast<Eigen::Index>(d)] = sc.number(value, f);
    check(out[static_cast<Eigen::Index>(d)], f);
    seen[d] = true;
  }
  for (int d = 0; d < m; ++d) {
    if (!seen[static_cast<std::size_t>(d)]) {
      sc.fail(field + "." + hand.dof_names[static_cast<std::size_t>(d)],
              "missing (every independent joint needs a value)");
    }
  }
  return out;
}

std::string formatNumber(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

/// q_joint = multiplier * q_target + offset, following mimic chains to an independent joint.
void resolveMimic(const internal::UrdfTree& tree,
                  const std::unordered_map<std::string, int>& tree_joint_index, int j,
                  const std::string& urdf_name, int& independent, double& multiplier,
                  double& offset) {
  multiplier = 1.0;
  offset = 0.0;
  int current = j;
  for (std::size_t steps = 0; tree.mimic[static_cast<std::size_t>(current)]; ++steps) {
    const internal::UrdfMimic& m = *tree.mimic[static_cast<std::size_t>(current)];
    const std::string where =
        urdf_name + ": joint '" + tree.joints[static_cast<std::size_t>(j)].name + "': mimic";
    if (steps > tree.joints.size()) throw std::runtime_error(where + ": mimic chain is a cycle");
    const auto it = tree_joint_index.find(m.joint);
    if (it == tree_joint_index.end()) {
      throw std::runtime_error(where + ": joint '" + m.joint + "' does not exist");
    }
    if (tree.joints[static_cast<std::size_t>(it->second)].type != JointType::kRevolute) {
      throw std::runtime_error(where + ": joint '" + m.joint + "' is not revolute");
    }
    // Compose: q_j = multiplier * (m.multiplier * q_next + m.offset) + offset.
    offset += multiplier * m.offset;
    multiplier *= m.multiplier;
    current = it->second;
  }
  independent = current;
}

void checkPlanar(const Sidecar& sc, const HandModel& hand) {
  HandState state(hand);
  forwardKinematics(hand, Eigen::VectorXd::Zero(hand.dofCount()), state);
  // With every axis along palm z (checked joint by joint, root first), the hand moves in
  // planes z = const, so checking at q = 0 holds for every q.
  constexpr double kTol = 1e-9;
  for (std::size_t j = 0; j < hand.joints.size(); ++j) {
    if (hand.joints[j].type != JointType::kRevolute) continue;
    if (state.axis_P[j].head<2>().norm() > kTol) {
      sc.fail("planar", "joint '" + hand.joints[j].name +
                            "' does not turn about the palm z axis, so the hand is not planar");
    }
  }
  for (std::size_t f = 0; f < hand.fingers.size(); ++f) {
    const Finger& finger = hand.fingers[f];
    const Eigen::Isometry3d& X = state.X_PL[static_cast<std::size_t>(finger.tip_link)];
    const Eigen::Vector3d p = X * finger.contact.p_T;
    const Eigen::Vector3d n = X.linear() * finger.contact.n_T;
    const std::string field = "fingers[" + std::to_string(f) + "].contact";
    if (std::abs(p.z()) > kTol) sc.fail(field + ".point", "is off the palm's z = 0 plane");
    if (std::abs(n.z()) > kTol) sc.fail(field + ".normal", "is not in the palm's x-y plane");
  }
}

/// A contact point, its outward normal and optional pad (a finger's "contact" or a
/// contact site), in its link's frame.
FingertipContact readContactGeometry(const Sidecar& sc, const json& cj, const std::string& prefix,
                                     bool planar) {
  FingertipContact contact;
  sc.requireObject(cj, prefix);
  sc.checkKeys(cj, {"point", "normal", "pad"}, prefix + ".");
  contact.p_T = sc.vector3(sc.member(cj, "point", prefix + ".point"), prefix + ".point");
  const Eigen::Vector3d n =
      sc.vector3(sc.member(cj, "normal", prefix + ".normal"), prefix + ".normal");
  // Stable norms: a component near 1e308 must not overflow the length to infinity.
  if (n.stableNorm() < 1e-12) sc.fail(prefix + ".normal", "has zero length");
  contact.n_T = n.stableNormalized();
  if (cj.contains("pad")) {
    const std::string at = prefix + ".pad";
    const json& pj = cj["pad"];
    sc.requireObject(pj, at);
    sc.checkKeys(pj, {"center", "radius", "axis", "max_angle_deg"}, at + ".");
    FingertipPad& pad = contact.pad;
    pad.enabled = true;
    pad.center_T = sc.vector3(sc.member(pj, "center", at + ".center"), at + ".center");
    pad.radius = sc.number(sc.member(pj, "radius", at + ".radius"), at + ".radius");
    if (!(pad.radius > 0)) sc.fail(at + ".radius", "must be positive");
    pad.axis_T = pj.contains("axis") ? sc.vector3(pj["axis"], at + ".axis") : contact.n_T;
    if (pad.axis_T.stableNorm() < 1e-12) sc.fail(at + ".axis", "has zero length");
    pad.axis_T.stableNormalize();
    const double max_deg =
        sc.number(sc.member(pj, "max_angle_deg", at + ".max_angle_deg"), at + ".max_angle_deg");
    if (!(max_deg >= 0 && max_deg < 90)) sc.fail(at + ".max_angle_deg", "must lie in [0, 90)");
    pad.max_angle = max_deg * std::numbers::pi / 180.0;
    // Tilt directions: in the plane for planar hands (v is the plane normal, unused).
    if (planar) {
      pad.u_T = Eigen::Vector3d::UnitZ().cross(pad.axis_T).normalized();
      pad.v_T = Eigen::Vector3d::UnitZ();
    } else {
      pad.u_T = pad.axis_T.unitOrthogonal();
      pad.v_T = pad.axis_T.cross(pad.u_T).normalized();
    }
  }
  return contact;
}

}  // namespace

HandModel loadHand(const fs::path& sidecar_path, const PackagePaths& packages) {
  const Sidecar sc(sidecar_path.string());
  std::string text;
  {
    internal::checkInputFile(sidecar_path);
    std::ifstream in(sidecar_path, std::ios::binary);
    if (!in) throw std::runtime_error(sc.file() + ": cannot open file");
    std::ostringstream buffer;
    buffer << in.rdbuf();
    text = buffer.str();
  }
  const json doc = internal::parsePlainJsonText(text, sc.file());
  if (!doc.is_object()) {
    throw std::runtime_error(sc.file() + ": expected a JSON object at the top level, got " +
                             doc.type_name());
  }
  sc.checkKeys(doc,
               {"format", "name", "description", "urdf", "length_unit", "planar", "fingers",
                "joint_stiffness", "torque_limits", "rest_posture", "synergies", "default_problem",
                "contact_sites"},
               "");
  const std::string format = sc.string(sc.member(doc, "format", "format"), "format");
  if (format != kFormat) {
    sc.fail("format", "expected \"" + std::string(kFormat) + "\", got \"" + format + "\"");
  }

  HandModel hand;
  hand.sidecar_path = fs::absolute(sidecar_path).lexically_normal();
  if (doc.contains("default_problem")) {
    // A copied sidecar may leave its problem behind: the hand still loads, and starts from the
    // generic problem, with a warning.
    const std::string rel = sc.string(doc["default_problem"], "default_problem");
    const fs::path path = (hand.sidecar_path.parent_path() / rel).lexically_normal();
    std::error_code ec;
    if (!rel.empty() && fs::is_regular_file(path, ec))
      hand.default_problem = path;
    else
      hand.warnings.push_back("default_problem \"" + rel + "\" is not a file beside the sidecar (" +
                              path.string() + "): the hand starts from the generic problem");
  }
  hand.name = sc.string(sc.member(doc, "name", "name"), "name");
  if (hand.name.empty()) sc.fail("name", "must not be empty");
  if (const auto it = doc.find("description"); it != doc.end()) sc.string(*it, "description");

  const std::string urdf_rel = sc.string(sc.member(doc, "urdf", "urdf"), "urdf");
  if (urdf_rel.empty()) sc.fail("urdf", "must not be empty");
  // The file system would cut the name at the NUL and open another file.
  if (urdf_rel.find('\0') != std::string::npos) sc.fail("urdf", "must not contain a NUL character");
  hand.urdf_path = (hand.sidecar_path.parent_path() / urdf_rel).lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(hand.urdf_path, ec)) {
    sc.fail("urdf",
            "cannot open '" + hand.urdf_path.string() + "'" +
                (ec && ec != std::errc::no_such_file_or_directory ? " (" + ec.message() + ")"
                                                                  : std::string()));
  }
  const std::string urdf_display =
      (sidecar_path.parent_path() / urdf_rel).lexically_normal().string();
  const std::string urdf_name = fs::path(urdf_rel).filename().string();

  hand.length_unit = sc.string(sc.member(doc, "length_unit", "length_unit"), "length_unit");
  if (hand.length_unit != "m" && hand.length_unit != "cm" && hand.length_unit != "mm") {
    sc.fail("length_unit", "expected \"m\", \"cm\" or \"mm\", got \"" + hand.length_unit + "\"");
  }
  if (const auto it = doc.find("planar"); it != doc.end()) {
    if (!it->is_boolean())
      sc.fail("planar", std::string("expected a boolean, got ") + it->type_name());
    hand.planar = it->get<bool>();
  }

  const internal::UrdfTree tree = internal::readUrdf(hand.urdf_path, urdf_display, packages);
  std::unordered_map<std::string, int> tree_link_index, tree_joint_index;
  for (std::size_t i = 0; i < tree.links.size(); ++i) {
    tree_link_index[tree.links[i].name] = static_cast<int>(i);
  }
  for (std::size_t i = 0; i < tree.joints.size(); ++i) {
    tree_joint_index[tree.joints[i].name] = static_cast<int>(i);
  }

  // Fingers, with their chains as tree joint indices, palm to tip.
  const json& fingers_json = sc.member(doc, "fingers", "fingers");
  if (!fingers_json.is_array() || fingers_json.empty()) {
    sc.fail("fingers", "expected a non-empty array");
  }
  std::vector<std::vector<int>> chains;
  std::vector<int> tips;
  for (std::size_t f = 0; f < fingers_json.size(); ++f) {
    const std::string prefix = "fingers[" + std::to_string(f) + "]";
    const json& fj = fingers_json[f];
    sc.requireObject(fj, prefix);
    sc.checkKeys(fj, {"name", "tip_link", "contact"}, prefix + ".");
    Finger finger;
    finger.name = sc.string(sc.member(fj, "name", prefix + ".name"), prefix + ".name");
    if (finger.name.empty()) sc.fail(prefix + ".name", "must not be empty");
    for (const Finger& other : hand.fingers) {
      if (other.name == finger.name)
        sc.fail(prefix + ".name", "duplicate finger '" + finger.name + "'");
    }
    const std::string tip =
        sc.string(sc.member(fj, "tip_link", prefix + ".tip_link"), prefix + ".tip_link");
    const auto tip_it = tree_link_index.find(tip);
    if (tip_it == tree_link_index.end()) {
      sc.fail(prefix + ".tip_link", "link '" + tip + "' is not in " + urdf_name);
    }
    if (tip_it->second == 0) {
      sc.fail(prefix + ".tip_link", "link '" + tip + "' is the palm (the URDF root)");
    }
    if (std::find(tips.begin(), tips.end(), tip_it->second) != tips.end()) {
      sc.fail(prefix + ".tip_link", "link '" + tip + "' is already another finger's tip");
    }
    finger.contact = readContactGeometry(sc, sc.member(fj, "contact", prefix + ".contact"),
                                         prefix + ".contact", hand.planar);
    std::vector<int> chain;
    for (int l = tip_it->second; tree.links[static_cast<std::size_t>(l)].parent_joint >= 0;) {
      const int j = tree.links[static_cast<std::size_t>(l)].parent_joint;
      chain.push_back(j);
      l = tree.joints[static_cast<std::size_t>(j)].parent_link;
    }
    std::reverse(chain.begin(), chain.end());
    chains.push_back(std::move(chain));
    tips.push_back(tip_it->second);
    hand.fingers.push_back(std::move(finger));
  }

  // Joint order: finger chains in sidecar order (so dofs come out by finger, then chain),
  // then the remaining joints depth first. Both keep every parent link ahead of its joint.
  const std::size_t nj = tree.joints.size();
  std::vector<int> order;
  std::vector<int> new_joint(nj, -1);
  for (const auto& chain : chains) {
    for (int j : chain) {
      if (new_joint[static_cast<std::size_t>(j)] < 0) {
        new_joint[static_cast<std::size_t>(j)] = static_cast<int>(order.size());
        order.push_back(j);
      }
    }
  }
  for (std::size_t j = 0; j < nj; ++j) {
    if (new_joint[j] >= 0) continue;
    // An independent joint off every finger would be an unknown that no constraint touches.
    if (tree.joints[j].type == JointType::kRevolute && !tree.mimic[j]) {
      sc.fail("fingers", "revolute joint '" + tree.joints[j].name + "' of " + urdf_name +
                             " is on no finger's chain (make it fixed or add its finger)");
    }
    new_joint[j] = static_cast<int>(order.size());
    order.push_back(static_cast<int>(j));
  }

  std::vector<int> new_link(tree.links.size(), -1);
  new_link[0] = 0;
  hand.links.reserve(tree.links.size());
  hand.links.push_back(tree.links[0]);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const int child = tree.joints[static_cast<std::size_t>(order[k])].child_link;
    new_link[static_cast<std::size_t>(child)] = static_cast<int>(k) + 1;
    Link link = tree.links[static_cast<std::size_t>(child)];
    link.parent_joint = static_cast<int>(k);
    hand.links.push_back(std::move(link));
  }
  hand.joints.reserve(nj);
  for (std::size_t k = 0; k < order.size(); ++k) {
    Joint joint = tree.joints[static_cast<std::size_t>(order[k])];
    joint.parent_link = new_link[static_cast<std::size_t>(joint.parent_link)];
    joint.child_link = static_cast<int>(k) + 1;
    hand.joints.push_back(std::move(joint));
  }

  // Dofs: independent revolute joints in joint order; mimic joints point at theirs.
  for (std::size_t k = 0; k < order.size(); ++k) {
    Joint& joint = hand.joints[k];
    if (joint.type == JointType::kRevolute && !tree.mimic[static_cast<std::size_t>(order[k])]) {
      joint.dof = hand.dofCount();
      hand.dof_names.push_back(joint.name);
    }
  }
  for (std::size_t k = 0; k < order.size(); ++k) {
    const auto tj = static_cast<std::size_t>(order[k]);
    if (hand.joints[k].type != JointType::kRevolute || !tree.mimic[tj]) continue;
    int independent = -1;
    resolveMimic(tree, tree_joint_index, static_cast<int>(tj), urdf_display, independent,
                 hand.joints[k].multiplier, hand.joints[k].offset);
    hand.joints[k].dof =
        hand.joints[static_cast<std::size_t>(new_joint[static_cast<std::size_t>(independent)])].dof;
  }
  const int m = hand.dofCount();
  hand.dof_lower.resize(m);
  hand.dof_upper.resize(m);
  for (const Joint& joint : hand.joints) {
    if (joint.dof >= 0 && hand.dof_names[static_cast<std::size_t>(joint.dof)] == joint.name) {
      hand.dof_lower[joint.dof] = joint.lower;
      hand.dof_upper[joint.dof] = joint.upper;
    }
  }

  for (std::size_t f = 0; f < hand.fingers.size(); ++f) {
    Finger& finger = hand.fingers[f];
    for (int j : chains[f]) {
      const int k = new_joint[static_cast<std::size_t>(j)];
      finger.joints.push_back(k);
      finger.links.push_back(hand.joints[static_cast<std::size_t>(k)].child_link);
      const int dof = hand.joints[static_cast<std::size_t>(k)].dof;
      if (dof >= 0 && std::find(finger.dofs.begin(), finger.dofs.end(), dof) == finger.dofs.end()) {
        finger.dofs.push_back(dof);
      }
    }
    std::sort(finger.dofs.begin(), finger.dofs.end());
    finger.tip_link = new_link[static_cast<std::size_t>(tips[f])];
  }

  if (doc.contains("contact_sites")) {
    const json& sites = doc["contact_sites"];
    if (!sites.is_array()) sc.fail("contact_sites", "expected an array");
    for (std::size_t k = 0; k < sites.size(); ++k) {
      const std::string prefix = "contact_sites[" + std::to_string(k) + "]";
      const json& sj = sites[k];
      sc.requireObject(sj, prefix);
      sc.checkKeys(sj, {"name", "link", "point", "normal", "pad", "slide"}, prefix + ".");
      ContactSite site;
      site.name = sc.string(sc.member(sj, "name", prefix + ".name"), prefix + ".name");
      if (site.name.empty()) sc.fail(prefix + ".name", "must not be empty");
      if (hand.findSite(site.name) >= 0 || hand.findFinger(site.name) >= 0)
        sc.fail(prefix + ".name", "'" + site.name + "' already names a finger or a site");
      const std::string link = sc.string(sc.member(sj, "link", prefix + ".link"), prefix + ".link");
      const auto it = tree_link_index.find(link);
      if (it == tree_link_index.end())
        sc.fail(prefix + ".link", "link '" + link + "' is not in " + urdf_name);
      site.link = new_link[static_cast<std::size_t>(it->second)];
      json geometry = json::object();
      for (const char* key : {"point", "normal", "pad"})
        if (sj.contains(key)) geometry[key] = sj[key];
      site.contact = readContactGeometry(sc, geometry, prefix, hand.planar);
      if (sj.contains("slide")) {
        const std::string at = prefix + ".slide";
        const json& slide = sj["slide"];
        if (!slide.is_array() || slide.empty() || slide.size() > (hand.planar ? 1u : 2u))
          sc.fail(at, hand.planar ? "expected an array of one direction"
                                  : "expected an array of one or two directions");
        ContactSlide& out = site.contact.slide;
        for (std::size_t i = 0; i < slide.size(); ++i) {
          const std::string ai = at + "[" + std::to_string(i) + "]";
          sc.requireObject(slide[i], ai);
          sc.checkKeys(slide[i], {"direction", "range"}, ai + ".");
          Eigen::Vector3d d =
              sc.vector3(sc.member(slide[i], "direction", ai + ".direction"), ai + ".direction");
          if (d.stableNorm() < 1e-12) sc.fail(ai + ".direction", "has zero length");
          d.stableNormalize();
          if (std::abs(d.dot(site.contact.n_T)) > 1e-6)
            sc.fail(ai + ".direction", "must be perpendicular to the normal");
          const json& range = sc.member(slide[i], "range", ai + ".range");
          if (!range.is_array() || range.size() != 2)
            sc.fail(ai + ".range", "expected [lower, upper]");
          const double lo = sc.number(range[0], ai + ".range[0]");
          const double hi = sc.number(range[1], ai + ".range[1]");
          if (!(lo <= hi)) sc.fail(ai + ".range", "lower must not exceed upper");
          out.direction[i] = d;
          out.lower[i] = lo;
          out.upper[i] = hi;
        }
        out.count = static_cast<int>(slide.size());
      }
      // The finger that moves the link: the one whose chain holds it or an ancestor of it.
      if (hand.movesOnPalm(site.link)) {
        for (int l = site.link; l > 0 && site.finger < 0;) {
          for (std::size_t f = 0; f < hand.fingers.size() && site.finger < 0; ++f) {
            const std::vector<int>& fl = hand.fingers[f].links;
            if (std::find(fl.begin(), fl.end(), l) != fl.end()) site.finger = static_cast<int>(f);
          }
          l = hand.joints[static_cast<std::size_t>(
                              hand.links[static_cast<std::size_t>(l)].parent_joint)]
                  .parent_link;
        }
        if (site.finger < 0)
          sc.fail(prefix + ".link", "link '" + link + "' moves but is on no finger's chain");
      }
      hand.sites.push_back(std::move(site));
    }
  }

  hand.default_joint_stiffness =
      perDof(sc, sc.member(doc, "joint_stiffness", "joint_stiffness"), "joint_stiffness", hand,
             urdf_name, [&sc](double k, const std::string& field) {
               if (k <= 0.0) sc.fail(field, "must be positive, got " + formatNumber(k));
             });

  const json& limits = sc.member(doc, "torque_limits", "torque_limits");
  sc.requireObject(limits, "torque_limits");
  sc.checkKeys(limits, {"min", "max"}, "torque_limits.");
  // The model bounds |tau|, so a negative bound means nothing.
  hand.default_torque_min =
      perDof(sc, sc.member(limits, "min", "torque_limits.min"), "torque_limits.min", hand,
             urdf_name, [&sc](double t, const std::string& field) {
               if (t < 0.0)
                 sc.fail(field, "must be >= 0 (it bounds |tau|), got " + formatNumber(t));
             });
  hand.default_torque_max =
      perDof(sc, sc.member(limits, "max", "torque_limits.max"), "torque_limits.max", hand,
             urdf_name, [&sc](double t, const std::string& field) {
               if (t <= 0.0) sc.fail(field, "must be positive, got " + formatNumber(t));
             });
  for (int d = 0; d < m; ++d) {
    if (hand.default_torque_min[d] > hand.default_torque_max[d]) {
      sc.fail("torque_limits", "min " + formatNumber(hand.default_torque_min[d]) + " > max " +
                                   formatNumber(hand.default_torque_max[d]) + " for joint '" +
                                   hand.dof_names[static_cast<std::size_t>(d)] + "'");
    }
  }

  // The posture of a finger without a contact: zero where the limits allow it, else the
  // nearer limit, unless the sidecar names a value (any subset of the independent joints).
  hand.rest_posture = Eigen::VectorXd::Zero(m).cwiseMax(hand.dof_lower).cwiseMin(hand.dof_upper);
  if (doc.contains("rest_posture")) {
    const json& rest = doc["rest_posture"];
    if (!rest.is_object())
      sc.fail("rest_posture",
              std::string("expected an object keyed by joint name, got ") + rest.type_name());
    for (const auto& [key, value] : rest.items()) {
      const std::string f = "rest_posture." + key;
      const std::size_t d = dofNamed(sc, hand, key, f, urdf_name);
      const double q = sc.number(value, f);
      const auto i = static_cast<Eigen::Index>(d);
      if (q < hand.dof_lower[i] || q > hand.dof_upper[i])
        sc.fail(f, formatNumber(q) + " rad is outside the joint's limits [" +
                       formatNumber(hand.dof_lower[i]) + ", " + formatNumber(hand.dof_upper[i]) +
                       "]");
      hand.rest_posture[i] = q;
    }
  }

  if (doc.contains("synergies")) {
    // Read as the problem file's "synergies" are, so that both say the same about an error.
    const internal::Json synergies = internal::Json::parse(doc["synergies"].dump());
    hand.synergies =
        internal::readSynergyBasis(synergies, internal::Pointer("/synergies"),
                                   internal::JsonReader(sc.file()), hand, hand.rest_posture);
  }

  if (hand.planar) checkPlanar(sc, hand);

  // Geometry the non-penetration rows cannot see: the palm, and every finger link that spans a
  // length (to its child joint or its contact point) without collision shapes. Frames between
  // coincident joints carry none by design.
  auto noGeometry = [&](int link) {
    hand.warnings.push_back("link '" + hand.links[static_cast<std::size_t>(link)].name +
                            "' has no collision geometry: the solver cannot keep it out of "
                            "the object or the other fingers");
  };
  if (hand.links.front().collisions.empty()) noGeometry(0);
  for (const Finger& finger : hand.fingers)
    for (std::size_t k = 0; k < finger.links.size(); ++k) {
      const int link = finger.links[k];
      if (!hand.links[static_cast<std::size_t>(link)].collisions.empty()) continue;
      const Eigen::Vector3d end =
          k + 1 < finger.links.size()
              ? hand.joints[static_cast<std::size_t>(finger.joints[k + 1])].X_PJ.translation()
              : Eigen::Vector3d(finger.contact.p_T);
      if (end.norm() > 0.0) noGeometry(link);
    }
  return hand;
}

}  // namespace prehensile
