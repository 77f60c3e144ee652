#include "prehensile/core/io/problem_file.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <system_error>
#include <utility>

#include "internal/json_helpers.hpp"
#include "internal/object_json.hpp"
#include "internal/synergy_json.hpp"
#include "prehensile/core/object/mesh.hpp"
#include "prehensile/core/plugin/hand_registry.hpp"

namespace prehensile {
namespace {

using internal::Json;
using internal::JsonReader;
using internal::Pointer;
namespace fs = std::filesystem;

constexpr const char* kFormat = "prehensile-problem/1";
// More would never finish (a start takes milliseconds to seconds) or only thrash: refused
// with the limit in the message rather than attempted.
constexpr long long kMaxStarts = 1'000'000;
constexpr long long kMaxThreads = 1024;

// The values of contact_defaults before the file overrides them.
struct ContactDefaults {
  ContactModel model = ContactModel::kPCWF;
  double friction = 0.5;
  double torsional_friction = 0.1;
  bool has_stiffness = false;
  Eigen::VectorXd stiffness;  // Empty: 1 per spring, sized when the model is known.
  bool stiffness_scalar = false;
  Pointer stiffness_at;  // Where the stiffness came from, for size errors.
  bool align_normal = false;
  bool use_pad = false;
};

class ProblemParser {
 public:
  ProblemParser(const fs::path& origin, const plugin::HandRegistry& hands,
                const ProblemSearchPaths& search)
      : origin_(origin), hands_(hands), search_(search), r_(origin.string()) {}

  GraspProblem parse(const std::string& text) {
    const Json root = internal::parseJsonText(text, r_.origin());
    const Pointer top;
    r_.requireObject(
        root, top,
        {"format", "name", "description", "hand", "package_paths", "object", "contact_defaults",
         "contacts", "joint_stiffness", "torque_limits", "external_wrench", "palm_bounds",
         "phalanx_samples", "solver", "passive_fingers", "rest_posture", "synergies"});
    const Json& format = r_.member(root, top, "format", Json(kFormat).dump());
    if (!format.is_string() || format.get<std::string>() != kFormat) {
      r_.failValue(top / "format", Json(kFormat).dump(), format);
    }

    GraspProblem p;
    p.source_path = origin_;
    p.name = root.contains("name") ? r_.string(root["name"], top / "name") : defaultName();
    if (root.contains("description")) r_.string(root["description"], top / "description");

    PackagePaths packages = search_.packages;
    if (root.contains("package_paths")) {
      const Json& paths = root["package_paths"];
      const Pointer at = top / "package_paths";
      if (!paths.is_object())
        r_.failValue(
            at, "an object of package names to folders, e.g. {\"my_hand\": \"../my_hand\"}", paths);
      for (const auto& [name, dir] : paths.items()) {
        const std::string text = r_.string(dir, at / name);
        if (name.empty() || text.empty())
          r_.failValue(at / name, "a package name and a folder", dir);
        p.package_paths[name] = text;
        // A relative folder is relative to the problem file; the command line's come first.
        packages.packages.try_emplace(name, (origin_.parent_path() / text).lexically_normal());
      }
    }
    readHand(r_.member(root, top, "hand", "the path of a hand sidecar (*.hand.json)"), p, packages);
    readObject(r_.member(root, top, "object", "an object such as {\"type\": \"ellipsoid\", ...}"),
               p);
    const HandModel& hand = *p.hand;

    ContactDefaults defaults;
    if (root.contains("contact_defaults")) {
      readContactFields(root["contact_defaults"], top / "contact_defaults", defaults, false);
    }
    if (root.contains("contacts")) {
      const Json& contacts = root["contacts"];
      if (!contacts.is_array() || contacts.empty()) {
        r_.failValue(top / "contacts", "a non-empty array of contacts", contacts);
      }
      for (std::size_t c = 0; c < contacts.size(); ++c) {
        p.contacts.push_back(readContact(contacts[c], top / "contacts" / c, defaults, p));
      }
    } else {
      for (int f = 0; f < hand.fingerCount(); ++f) {
        p.contacts.push_back(makeContact(defaults, f, p));
      }
    }

    p.joint_stiffness = hand.default_joint_stiffness;
    if (root.contains("joint_stiffness")) {
      p.joint_stiffness = readDofVector(root["joint_stiffness"], top / "joint_stiffness", hand,
                                        hand.default_joint_stiffness);
    }
    p.torque_min = hand.default_torque_min;
    p.torque_max = hand.default_torque_max;
    if (root.contains("torque_limits")) {
      const Json& limits = root["torque_limits"];
      const Pointer at = top / "torque_limits";
      r_.requireObject(limits, at, {"min", "max"});
      if (limits.contains("min")) {
        p.torque_min = readDofVector(limits["min"], at / "min", hand, hand.default_torque_min);
      }
      if (limits.contains("max")) {
        p.torque_max = readDofVector(limits["max"], at / "max", hand, hand.default_torque_max);
      }
    }
    if (root.contains("external_wrench")) {
      p.external_wrench = r_.vector(root["external_wrench"], top / "external_wrench", 6);
    }
    if (root.contains("passive_fingers")) {
      const Json& v = root["passive_fingers"];
      const auto passive = v.is_string() ? parsePassiveFingers(v.get<std::string>()) : std::nullopt;
      if (!passive)
        r_.failValue(top / "passive_fingers",
                     "\"rest\" (held at the rest posture) or \"free\" (any posture clear of "
                     "everything)",
                     v);
      p.passive_fingers = *passive;
    }
    if (root.contains("rest_posture")) {
      p.rest_posture =
          readDofVector(root["rest_posture"], top / "rest_posture", hand, hand.rest_posture);
    }
    if (root.contains("synergies"))
      p.synergies = readSynergies(root["synergies"], top / "synergies", hand);
    if (root.contains("palm_bounds")) {
      const Json& b = root["palm_bounds"];
      const Pointer at = top / "palm_bounds";
      r_.requireObject(b, at, {"lower", "upper"});
      p.has_palm_bounds = true;
      p.palm_bounds.lower =
          r_.vector(r_.member(b, at, "lower", "an array of 3 numbers"), at / "lower", 3);
      p.palm_bounds.upper =
          r_.vector(r_.member(b, at, "upper", "an array of 3 numbers"), at / "upper", 3);
    }
    if (root.contains("phalanx_samples")) {
      p.phalanx_samples =
          static_cast<int>(r_.integer(root["phalanx_samples"], top / "phalanx_samples", 1, 1000));
    }
    if (root.contains("solver")) readSolver(root["solver"], top / "solver", p.solver);

    try {
      validate(p);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(r_.origin() + ": " + e.what());
    }
    return p;
  }

 private:
  std::string defaultName() const {
    std::string stem = origin_.filename().string();
    const auto dot = stem.find('.');
    return dot == std::string::npos ? stem : stem.substr(0, dot);
  }

  void readHand(const Json& value, GraspProblem& p, const PackagePaths& packages) {
    const Pointer at = Pointer("/hand");
    const std::string text = r_.path(value, at);
    const fs::path rel = fs::path(text);
    std::vector<fs::path> candidates;
    if (rel.is_absolute()) {
      candidates.push_back(rel);
    } else {
      candidates.push_back(origin_.parent_path() / rel);
      for (const auto& dir : search_.data_dirs) candidates.push_back(dir / rel);
    }
    fs::path found;
    for (const auto& c : candidates) {
      std::error_code ec;
      if (fs::is_regular_file(c, ec)) {
        found = c;
        break;
      }
    }
    // A bare name that is not a file is a hand id: a compiled plugin or a data-only hand.
    const bool id_like =
        !text.empty() && text.find('/') == std::string::npos && !text.ends_with(".json");
    if (found.empty() && id_like) {
      if (const plugin::HandEntry* e = hands_.find(text)) {
        useRegistryHand(*e, p);
        return;
      }
      std::string ids;
      for (const auto& e : hands_.hands()) ids += (ids.empty() ? "" : ", ") + e.id;
      r_.fail(at,
              "a hand id (" + (ids.empty() ? std::string("none found") : ids) +
                  ") or a hand sidecar file",
              value.dump() + ", which is neither (see prehensile-cli hands)");
    }
    if (found.empty()) {
      std::string where;
      for (const auto& c : candidates) where += (where.empty() ? "" : ", ") + c.string();
      r_.fail(at, "an existing hand sidecar file (looked for " + where + ") or a hand id",
              value.dump() + ", which was not found");
    }
    const fs::path sidecar = fs::absolute(found).lexically_normal();
    try {
      p.hand = std::make_shared<const HandModel>(loadHand(sidecar, packages));
    } catch (const std::exception& e) {
      r_.failMessage(at, std::string("cannot load the hand: ") + e.what());
    }
    // The sidecar of a compiled plugin's hand: the plugin's hooks come with it.
    if (const plugin::HandEntry* e = hands_.findBySidecar(sidecar);
        e && e->source == plugin::HandSource::kPlugin)
      useRegistryHand(*e, p);
  }

  static void useRegistryHand(const plugin::HandEntry& e, GraspProblem& p) {
    p.hand = e.hand;
    p.initial_guess = e.initial_guess;
  }

  void readObject(const Json& value, GraspProblem& p) {
    internal::ObjectReadContext context;
    context.mesh_dirs.push_back(origin_.parent_path());
    for (const auto& dir : search_.data_dirs) context.mesh_dirs.push_back(dir);
    context.hand_length_unit = p.hand->length_unit;
    p.object = internal::readObjectJson(value, Pointer("/object"), r_, context);
  }

  // Reads model, friction, torsional_friction, stiffness, align_normal (and, for a contact,
  // finger and region, handled by the caller).
  /// {"count": k}: the first k synergies of the hand's sidecar; else a basis of its own.
  SynergyBasis readSynergies(const Json& value, const Pointer& at, const HandModel& hand) {
    if (value.is_object() && value.contains("count")) {
      r_.requireObject(value, at, {"count"});
      const int available = hand.synergies.count();
      if (available == 0)
        r_.failMessage(at / "count", "hand '" + hand.name +
                                         "' names no synergies in its sidecar: give the "
                                         "columns here (docs/problem-format.md)");
      const auto k = static_cast<int>(r_.integer(value["count"], at / "count", 1, available));
      return hand.synergies.first(k);
    }
    return internal::readSynergyBasis(value, at, r_, hand, hand.rest_posture);
  }

  void readContactFields(const Json& value, const Pointer& at, ContactDefaults& d,
                         bool is_contact) {
    if (is_contact) {
      r_.requireObject(value, at,
                       {"finger", "site", "region", "model", "friction", "torsional_friction",
                        "stiffness", "align_normal", "fingertip"});
    } else {
      r_.requireObject(
          value, at,
          {"model", "friction", "torsional_friction", "stiffness", "align_normal", "fingertip"});
    }
    if (value.contains("model")) {
      const std::string text = r_.string(value["model"], at / "model");
      const auto model = parseContactModel(text);
      if (!model) r_.failValue(at / "model", "\"PC\", \"PCWF\" or \"SF\"", value["model"]);
      d.model = *model;
    }
    if (value.contains("friction")) d.friction = r_.number(value["friction"], at / "friction");
    if (value.contains("torsional_friction")) {
      d.torsional_friction = r_.number(value["torsional_friction"], at / "torsional_friction");
    }
    if (value.contains("stiffness")) {
      d.has_stiffness = true;
      d.stiffness_scalar = value["stiffness"].is_number();
      d.stiffness = r_.vector(value["stiffness"], at / "stiffness", -1, true);
      d.stiffness_at = at / "stiffness";
    }
    if (value.contains("align_normal")) {
      d.align_normal = r_.boolean(value["align_normal"], at / "align_normal");
    }
    if (value.contains("fingertip")) {
      const std::string text = r_.string(value["fingertip"], at / "fingertip");
      if (text != "point" && text != "pad")
        r_.failValue(at / "fingertip", "\"point\" or \"pad\"", value["fingertip"]);
      d.use_pad = text == "pad";
    }
  }

  ContactSpec makeContact(const ContactDefaults& d, int finger, const GraspProblem& p) {
    ContactSpec s;
    s.finger = finger;
    s.patch = 0;
    s.region = p.object->domain(0);
    s.model = d.model;
    s.friction = d.friction;
    s.torsional_friction = d.torsional_friction;
    s.align_normal = d.align_normal;
    s.use_pad = d.use_pad;
    const int springs = springCount(d.model, p.hand->planar);
    if (!d.has_stiffness) {
      s.stiffness = Eigen::VectorXd::Ones(springs);
    } else if (d.stiffness_scalar) {
      s.stiffness = Eigen::VectorXd::Constant(springs, d.stiffness[0]);
    } else {
      if (d.stiffness.size() != springs) {
        r_.fail(d.stiffness_at,
                "an array of " + std::to_string(springs) + " stiffnesses (" +
                    std::string(toString(d.model)) + (p.hand->planar ? ", planar" : ", spatial") +
                    ": normal, tangential..., torsion)",
                "an array of " + std::to_string(d.stiffness.size()) + " elements");
      }
      s.stiffness = d.stiffness;
    }
    return s;
  }

  ContactSpec readContact(const Json& value, const Pointer& at, const ContactDefaults& defaults,
                          const GraspProblem& p) {
    ContactDefaults d = defaults;
    readContactFields(value, at, d, true);
    const HandModel& hand = *p.hand;
    if (value.contains("site")) {
      // A contact on an inner phalanx or the palm: a site the hand's sidecar names.
      if (value.contains("finger"))
        r_.failMessage(at / "finger",
                       "a contact names a \"finger\" (its fingertip) or a "
                       "\"site\", not both");
      std::string names;
      for (const ContactSite& site : hand.sites) names += (names.empty() ? "" : ", ") + site.name;
      const Json& site_json = value["site"];
      const int site = site_json.is_string() ? hand.findSite(site_json.get<std::string>()) : -1;
      if (site < 0)
        r_.failValue(at / "site",
                     "a contact site of hand '" + hand.name + "' (" +
                         (names.empty() ? std::string("it names none") : names) + ")",
                     site_json);
      ContactSpec s = makeContact(d, hand.sites[static_cast<std::size_t>(site)].finger, p);
      s.site = site;
      // contact_defaults' "fingertip" is the fingertips' choice; a site uses a pad of its own
      // only when its contact asks for one.
      if (!value.contains("fingertip")) s.use_pad = false;
      if (value.contains("region")) readRegion(value["region"], at / "region", *p.object, s);
      return s;
    }
    const Json& finger_json = r_.member(value, at, "finger", "a finger name");
    std::string names;
    for (const auto& f : hand.fingers) names += (names.empty() ? "" : ", ") + f.name;
    const int finger =
        finger_json.is_string() ? hand.findFinger(finger_json.get<std::string>()) : -1;
    if (finger < 0) {
      r_.failValue(at / "finger", "a finger of hand '" + hand.name + "' (" + names + ")",
                   finger_json);
    }
    ContactSpec s = makeContact(d, finger, p);
    if (value.contains("region")) readRegion(value["region"], at / "region", *p.object, s);
    return s;
  }

  void readRegion(const Json& value, const Pointer& at, const ParametricSurface& object,
                  ContactSpec& s) {
    r_.requireObject(value, at, {"patch", "lower", "upper"});
    if (value.contains("patch")) {
      const Json& patch = value["patch"];
      std::string names;
      for (int i = 0; i < object.patchCount(); ++i) {
        names += (i ? ", " : "") + Json(object.patchName(i)).dump();
      }
      const std::string expected = "a patch index in [0, " +
                                   std::to_string(object.patchCount() - 1) + "] or name (" + names +
                                   ")";
      s.patch = -1;
      if (patch.is_string()) {
        for (int i = 0; i < object.patchCount(); ++i) {
          if (object.patchName(i) == patch.get<std::string>()) s.patch = i;
        }
      } else if (patch.is_number_integer()) {
        const auto i = patch.get<long long>();
        if (i >= 0 && i < object.patchCount()) s.patch = static_cast<int>(i);
      }
      if (s.patch < 0) r_.failValue(at / "patch", expected, patch);
    }
    const ParameterBox domain = object.domain(s.patch);
    s.region = domain;
    const int dims = object.parameterCount();
    for (const char* key : {"lower", "upper"}) {
      if (!value.contains(key)) continue;
      const Eigen::VectorXd v = r_.vector(value[key], at / key, dims, dims == 1);
      Eigen::Vector2d& target = std::string(key) == "lower" ? s.region.lower : s.region.upper;
      target.head(dims) = v;
    }
    // Checked here, not only in validate(), so that the message points at the bound.
    for (int i = 0; i < dims; ++i) {
      const auto bound = [&](const char* key, double v) {
        r_.fail(at / key / static_cast<std::size_t>(i),
                "a parameter in the patch domain [" + Json(domain.lower[i]).dump() + ", " +
                    Json(domain.upper[i]).dump() + "]",
                Json(v).dump());
      };
      if (s.region.lower[i] < domain.lower[i] - 1e-9) bound("lower", s.region.lower[i]);
      if (s.region.upper[i] > domain.upper[i] + 1e-9) bound("upper", s.region.upper[i]);
      if (s.region.lower[i] > s.region.upper[i]) {
        r_.fail(at / "upper" / static_cast<std::size_t>(i),
                "an upper bound >= lower bound " + Json(s.region.lower[i]).dump(),
                Json(s.region.upper[i]).dump());
      }
    }
  }

  // A number (every dof), an array in dof order, or an object by dof name (others keep
  // `fallback`).
  Eigen::VectorXd readDofVector(const Json& value, const Pointer& at, const HandModel& hand,
                                const Eigen::VectorXd& fallback) {
    const int m = hand.dofCount();
    std::string names;
    for (const auto& n : hand.dof_names) names += (names.empty() ? "" : ", ") + n;
    if (value.is_number()) return Eigen::VectorXd::Constant(m, value.get<double>());
    if (value.is_array()) {
      if (static_cast<int>(value.size()) != m) {
        r_.failValue(at,
                     "a number, or an array of " + std::to_string(m) + " numbers in dof order (" +
                         names + "), or an object by joint name",
                     value);
      }
      return r_.vector(value, at, m);
    }
    if (value.is_object()) {
      Eigen::VectorXd v = fallback.size() == m ? fallback : Eigen::VectorXd::Zero(m);
      for (const auto& item : value.items()) {
        int dof = -1;
        for (int i = 0; i < m; ++i) {
          if (hand.dof_names[i] == item.key()) dof = i;
        }
        if (dof < 0) {
          r_.fail(at / item.key(), "a dof of hand '" + hand.name + "' (" + names + ")",
                  "the unknown joint " + Json(item.key()).dump());
        }
        v[dof] = r_.number(item.value(), at / item.key());
      }
      return v;
    }
    r_.failValue(at, "a number, an array in dof order or an object by joint name", value);
  }

  void readSolver(const Json& value, const Pointer& at, SolverSettings& s) {
    r_.requireObject(
        value, at,
        {"starts", "seed", "threads", "method", "staged_initialisation", "staged_attempts",
         "max_iterations", "max_seconds_per_start", "feasibility_tolerance", "max_solutions"});
    constexpr long long kIntMax = std::numeric_limits<int>::max();
    if (value.contains("starts")) {
      s.starts = static_cast<int>(r_.integer(value["starts"], at / "starts", 1, kMaxStarts));
    }
    if (value.contains("seed")) {
      s.seed = static_cast<std::uint64_t>(
          r_.integer(value["seed"], at / "seed", 0, std::numeric_limits<long long>::max()));
    }
    if (value.contains("threads")) {
      s.threads = static_cast<int>(r_.integer(value["threads"], at / "threads", 0, kMaxThreads));
    }
    if (value.contains("method")) {
      const std::string method = r_.string(value["method"], at / "method");
      if (method == "slsqp") {
        s.method = OptimizerMethod::kSlsqp;
      } else if (method == "auglag") {
        s.method = OptimizerMethod::kAuglag;
      } else {
        r_.failValue(at / "method", "\"slsqp\" or \"auglag\"", value["method"]);
      }
    }
    if (value.contains("staged_initialisation")) {
      s.staged_initialisation =
          r_.boolean(value["staged_initialisation"], at / "staged_initialisation");
    }
    if (value.contains("staged_attempts")) {
      s.staged_attempts =
          static_cast<int>(r_.integer(value["staged_attempts"], at / "staged_attempts", 0, 1000));
    }
    if (value.contains("max_iterations")) {
      s.max_iterations =
          static_cast<int>(r_.integer(value["max_iterations"], at / "max_iterations", 0, kIntMax));
    }
    if (value.contains("max_seconds_per_start")) {
      s.max_seconds_per_start =
          r_.number(value["max_seconds_per_start"], at / "max_seconds_per_start");
    }
    if (value.contains("feasibility_tolerance")) {
      s.feasibility_tolerance =
          r_.number(value["feasibility_tolerance"], at / "feasibility_tolerance");
    }
    if (value.contains("max_solutions")) {
      s.max_solutions =
          static_cast<int>(r_.integer(value["max_solutions"], at / "max_solutions", 1, kIntMax));
    }
  }

  fs::path origin_;
  const plugin::HandRegistry& hands_;
  const ProblemSearchPaths& search_;
  JsonReader r_;
};

// The hand as the file should name it. A registered hand (a plugin's or a data folder's) by its
// id, which resolves on any machine with the hand installed; when the id would resolve to
// another hand, or for a hand from elsewhere, its sidecar path: relative to the problem file's
// folder when the problem has one (so a moved folder keeps working), else absolute.
std::string handText(const GraspProblem& p, const plugin::HandRegistry& registry) {
  const fs::path sidecar = fs::absolute(p.hand->sidecar_path).lexically_normal();
  if (const plugin::HandEntry* e = registry.findBySidecar(sidecar);
      e && registry.find(e->id) == e && e->id.find('/') == std::string::npos &&
      !e->id.ends_with(".json")) {
    // The reader takes a file of that name next to the problem before an id.
    std::error_code ec;
    if (p.source_path.empty() || !fs::exists(fs::absolute(p.source_path).parent_path() / e->id, ec))
      return e->id;
  }
  if (p.source_path.empty()) return sidecar.generic_string();
  const fs::path dir = fs::absolute(p.source_path).lexically_normal().parent_path();
  const fs::path rel = sidecar.lexically_relative(dir);
  return rel.empty() ? sidecar.generic_string() : rel.generic_string();
}

Json regionJson(const ContactSpec& s, int dims) {
  Json r;
  r["patch"] = s.patch;
  r["lower"] = internal::vectorJson(s.region.lower.head(dims));
  r["upper"] = internal::vectorJson(s.region.upper.head(dims));
  return r;
}

}  // namespace

GraspProblem parseProblem(const std::string& json_text, const std::filesystem::path& origin,
                          const plugin::HandRegistry& hands, const ProblemSearchPaths& search) {
  return ProblemParser(origin, hands, search).parse(json_text);
}

GraspProblem readProblemFile(const std::filesystem::path& path, const plugin::HandRegistry& hands,
                             const ProblemSearchPaths& search) {
  return parseProblem(internal::readTextFile(path), path, hands, search);
}

std::string serializeProblem(const GraspProblem& p, const plugin::HandRegistry& hands) {
  if (!p.hand || !p.object) throw std::invalid_argument("serializeProblem: no hand or object");
  const HandModel& hand = *p.hand;
  Json root;
  root["format"] = kFormat;
  root["name"] = p.name;
  root["hand"] = handText(p, hands);
  if (!p.package_paths.empty()) root["package_paths"] = p.package_paths;

  const Json object = internal::objectJson(*p.object);
  root["object"] = object;

  // Every contact spelled out, so that the file round-trips without relying on defaults.
  Json contacts = Json::array();
  const int dims = p.object->parameterCount();
  for (const ContactSpec& s : p.contacts) {
    Json c;
    if (s.site >= 0 && s.site < static_cast<int>(hand.sites.size()))
      c["site"] = hand.sites[static_cast<std::size_t>(s.site)].name;
    else
      c["finger"] = s.finger >= 0 && s.finger < hand.fingerCount()
                        ? Json(hand.fingers[s.finger].name)
                        : Json(s.finger);
    c["region"] = regionJson(s, dims);
    c["model"] = std::string(toString(s.model));
    c["friction"] = s.friction;
    c["torsional_friction"] = s.torsional_friction;
    c["stiffness"] = internal::vectorJson(s.stiffness);
    c["align_normal"] = s.align_normal;
    c["fingertip"] = s.use_pad ? "pad" : "point";
    contacts.push_back(c);
  }
  root["contacts"] = contacts;
  root["joint_stiffness"] = internal::vectorJson(p.joint_stiffness);
  root["torque_limits"] = {{"min", internal::vectorJson(p.torque_min)},
                           {"max", internal::vectorJson(p.torque_max)}};
  root["external_wrench"] = internal::vectorJson(p.external_wrench);
  root["passive_fingers"] = std::string(toString(p.passive_fingers));
  if (p.rest_posture.size()) root["rest_posture"] = internal::vectorJson(p.rest_posture);
  if (!p.synergies.empty()) {
    const int k = p.synergies.count();
    const SynergyBasis& own = hand.synergies;
    const bool hands_first =
        own.count() >= k && own.first(k).mean == p.synergies.mean &&
        own.first(k).columns == p.synergies.columns && own.first(k).names == p.synergies.names &&
        own.first(k).z_lower == p.synergies.z_lower && own.first(k).z_upper == p.synergies.z_upper;
    root["synergies"] =
        hands_first ? Json{{"count", k}} : internal::synergyBasisJson(p.synergies, hand);
  }
  if (p.has_palm_bounds) {
    root["palm_bounds"] = {{"lower", internal::vectorJson(p.palm_bounds.lower)},
                           {"upper", internal::vectorJson(p.palm_bounds.upper)}};
  }
  root["phalanx_samples"] = p.phalanx_samples;
  const SolverSettings& s = p.solver;
  root["solver"] = {{"starts", s.starts},
                    {"seed", s.seed},
                    {"threads", s.threads},
                    {"method", s.method == OptimizerMethod::kSlsqp ? "slsqp" : "auglag"},
                    {"staged_initialisation", s.staged_initialisation},
                    {"staged_attempts", s.staged_attempts},
                    {"max_iterations", s.max_iterations},
                    {"max_seconds_per_start", s.max_seconds_per_start},
                    {"feasibility_tolerance", s.feasibility_tolerance},
                    {"max_solutions", s.max_solutions}};
  return internal::prettyJson(root);
}

GraspProblem defaultProblem(std::shared_ptr<const HandModel> hand,
                            const plugin::HandRegistry& hands, InitialGuessFunction initial_guess) {
  if (!hand) throw std::invalid_argument("defaultProblem: no hand");
  GraspProblem p;
  if (!hand->default_problem.empty()) {
    // The sidecar sits in <data>/hands/<name>/: its data folder resolves the problem's paths.
    const fs::path data = hand->sidecar_path.parent_path().parent_path().parent_path();
    ProblemSearchPaths search;
    search.data_dirs = {data};
    p = readProblemFile(hand->default_problem, hands, search);
    if (p.hand->sidecar_path != hand->sidecar_path)
      throw std::runtime_error(hand->default_problem.string() + ": the default problem of hand '" +
                               hand->name + "' uses another hand (" +
                               p.hand->sidecar_path.string() + ")");
  } else {
    p.name = hand->name + (hand->planar ? "-ellipse" : "-ellipsoid");
    // Hand units are m, cm or mm (checked on load).
    const double k = 1.0 / lengthUnitInMetres(hand->length_unit).value_or(1.0);
    // The paper's objects, scaled to the hand's unit: a planar hand gets Example 1's ellipse
    // (0.8 x 0.7 cm), a spatial one Example 2's ellipsoid (60 x 40 x 20 mm).
    p.object =
        hand->planar
            ? makeParametricSurface("ellipse", {{"semi_axes", {0.008 * k, 0.007 * k}}})
            : makeParametricSurface("ellipsoid", {{"semi_axes", {0.06 * k, 0.04 * k, 0.02 * k}}});
    for (int f = 0; f < hand->fingerCount(); ++f) {
      ContactSpec c;
      c.finger = f;
      c.region = p.object->domain(0);
      c.stiffness = Eigen::VectorXd::Ones(springCount(c.model, hand->planar));
      p.contacts.push_back(c);
    }
    p.joint_stiffness = hand->default_joint_stiffness;
    p.torque_min = hand->default_torque_min;
    p.torque_max = hand->default_torque_max;
  }
  p.hand = std::move(hand);
  p.initial_guess = std::move(initial_guess);
  return p;
}

}  // namespace prehensile
