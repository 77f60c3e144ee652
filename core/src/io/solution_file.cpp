#include "prehensile/core/io/solution_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <stdexcept>
#include <system_error>
#include <utility>
#include <vector>

#include "analysis/quality_json.hpp"
#include "internal/json_helpers.hpp"
#include "internal/object_json.hpp"
#include "internal/synergy_json.hpp"
#include "prehensile/core/analysis/quality_file.hpp"
#include "prehensile/core/plugin/hand_registry.hpp"

namespace prehensile {
namespace {

using internal::Json;
using internal::JsonReader;
using internal::Pointer;
namespace fs = std::filesystem;

constexpr const char* kFormat = "prehensile-solution/1";

// `path` relative to `root` when it lies below it, else absolute (generic separators).
std::string pathBelow(const fs::path& path, const fs::path& root) {
  std::error_code ec;
  fs::path abs = fs::weakly_canonical(fs::absolute(path), ec);
  if (ec) abs = fs::absolute(path).lexically_normal();
  if (root.empty()) return abs.generic_string();
  fs::path abs_root = fs::weakly_canonical(fs::absolute(root), ec);
  if (ec) abs_root = fs::absolute(root).lexically_normal();
  const fs::path rel = abs.lexically_relative(abs_root);
  if (rel.empty() || *rel.begin() == "..") return abs.generic_string();
  return rel.generic_string();
}

std::string linkName(const HandModel& hand, int link) {
  return link >= 0 && link < static_cast<int>(hand.links.size()) ? hand.links[link].name : "";
}

std::string fingerName(const HandModel& hand, int finger) {
  return finger >= 0 && finger < hand.fingerCount() ? hand.fingers[finger].name : "";
}

Json contactJson(const HandModel& hand, const SolvedContact& c) {
  // Planar hands move in z = 0; write exact zeros rather than round-off.
  const auto flat = [&](Eigen::Vector3d v) {
    if (hand.planar) v.z() = 0.0;
    return internal::vector3Json(v);
  };
  Json j;
  j["finger"] = fingerName(hand, c.finger);
  if (c.site >= 0 && c.site < static_cast<int>(hand.sites.size()))
    j["site"] = hand.sites[static_cast<std::size_t>(c.site)].name;
  j["link"] = linkName(hand, c.link);
  j["local_point"] = internal::vector3Json(c.p_T);
  j["local_normal"] = internal::vector3Json(c.n_T);
  j["gamma"] = internal::vectorJson(c.gamma.head(std::clamp(c.gamma_size, 0, 2)));
  if (c.beta_size > 0) j["beta"] = internal::vectorJson(c.beta.head(std::clamp(c.beta_size, 0, 2)));
  j["point"] = flat(c.point);
  j["normal"] = flat(c.normal);
  j["point_touching"] = flat(c.point_touching);
  j["point_grasping"] = flat(c.point_grasping);
  j["force"] = flat(c.force);
  j["moment"] = internal::vector3Json(c.moment);
  return j;
}

// One written solution's measures: computed, or why they could not be.
struct QualityEntry {
  std::optional<GraspQuality> quality;
  std::string error;
};

// Every field of one solution: the solution file's entry and the session's are this one, so a
// field of GraspSolution is written here and read back in SolutionReader::readSolution.
// `copy_of_rank`: the rank its symmetric original has in the same list, or -1.
Json solutionJson(const HandModel& hand, const GraspSolution& s, int rank, bool best_infeasible,
                  const QualityEntry* quality, int copy_of_rank) {
  Json j;
  j["rank"] = rank;
  j["feasible"] = s.feasible;
  j["energy"] = internal::numberJson(s.energy);
  j["max_violation"] = internal::numberJson(s.max_violation);
  j["palm_pose"] = internal::matrixJson(s.X_WP.matrix());
  j["q_touching"] = internal::vectorJson(s.q_touching);
  j["q_grasping"] = internal::vectorJson(s.q_grasping);
  j["q_reference"] = internal::vectorJson(s.q_reference);
  // With synergies the controller commands z; q_reference = mean + S z (the problem's basis).
  if (s.synergy_z.size()) j["synergy_z"] = internal::vectorJson(s.synergy_z);
  j["torques"] = internal::vectorJson(s.torques);
  j["clearance"] = internal::numberJson(s.clearance);
  j["clearance_grasping"] = internal::numberJson(s.clearance_grasping);
  // Hand self-clearance, the smaller of touching and grasping: absent when not computed,
  // null when the hand has no such pair of links.
  if (!std::isnan(s.clearance_finger_finger))
    j["clearance_finger_finger"] = internal::numberJson(s.clearance_finger_finger);
  if (!std::isnan(s.clearance_finger_palm))
    j["clearance_finger_palm"] = internal::numberJson(s.clearance_finger_palm);
  Json contacts = Json::array();
  for (const SolvedContact& c : s.contacts) contacts.push_back(contactJson(hand, c));
  j["contacts"] = contacts;
  Json violations = Json::array();
  for (const ConstraintViolation& v : s.violations) {
    violations.push_back(
        {{"group", v.group}, {"value", internal::numberJson(v.value)}, {"detail", v.detail}});
  }
  j["violations"] = violations;
  j["iterations"] = s.iterations;
  j["stop_reason"] = toString(s.stop_reason);
  j["solve_time_ms"] = internal::numberJson(s.solve_time_ms);
  j["start_index"] = s.start_index;
  j["best_infeasible"] = best_infeasible;
  if (quality && quality->quality) j["quality"] = analysis::qualityJson(*quality->quality);
  if (quality && !quality->error.empty()) j["quality_error"] = quality->error;
  if (copy_of_rank >= 0) j["symmetric_copy_of"] = copy_of_rank;
  // The optimiser's variables and the palm rotation they are relative to, so that the grasp
  // re-evaluates (KinestaticProblem::setPalmBaseRotation).
  j["y"] = internal::vectorJson(s.y);
  j["y_palm_base"] = internal::matrixJson(s.y_palm_base);
  return j;
}

Json statsJson(const SynthesisStats& st) {
  return {{"starts", st.starts},
          {"feasible", st.feasible},
          {"distinct", st.distinct},
          {"symmetric_copies", st.symmetric_copies},
          {"wall_time_ms", internal::numberJson(st.wall_time_ms)},
          {"threads", st.threads},
          {"seed", st.seed},
          {"cancelled", st.cancelled},
          {"rejected_for_clearance", st.rejected_for_clearance},
          {"stopped_by_budget", st.stopped_by_budget}};
}

Json diagnosisJson(const InfeasibilityDiagnosis& d) {
  Json j = {{"blocking", d.blocking}, {"summary", d.summary}};
  if (d.torque_min_tested) {
    j["torque_min_fraction"] = internal::numberJson(d.torque_min_fraction);
    j["smallest_torque"] = internal::numberJson(d.smallest_torque);
    j["smallest_torque_min"] = internal::numberJson(d.smallest_torque_min);
  }
  j["missed_feasible"] = d.missed_feasible;
  return j;
}

// The result set: "solutions" in `order` (indices into result.solutions, feasible first),
// then the best infeasible attempt; "diagnosis" when one ran; "stats". `quality` holds one
// entry per solution (and `best_quality` the best infeasible attempt's), or is null for none.
Json resultSetJson(const HandModel& hand, const SynthesisResult& result,
                   const std::vector<std::size_t>& order, const std::vector<QualityEntry>* quality,
                   const QualityEntry* best_quality) {
  // A symmetric copy names its original by the rank the original has in this list, which a
  // ranking other than energy changes.
  std::vector<int> rank_of(result.solutions.size(), -1);
  for (std::size_t r = 0; r < order.size(); ++r) rank_of[order[r]] = static_cast<int>(r);
  Json solutions = Json::array();
  for (const std::size_t i : order) {
    const GraspSolution& s = result.solutions[i];
    const int original = s.symmetric_copy_of;
    const int copy_of_rank = original >= 0 && static_cast<std::size_t>(original) < rank_of.size()
                                 ? rank_of[static_cast<std::size_t>(original)]
                                 : -1;
    solutions.push_back(solutionJson(hand, s, static_cast<int>(solutions.size()), false,
                                     quality ? &(*quality)[i] : nullptr, copy_of_rank));
  }
  if (result.has_best_infeasible) {
    GraspSolution best = result.best_infeasible;
    best.feasible = false;
    solutions.push_back(
        solutionJson(hand, best, static_cast<int>(solutions.size()), true, best_quality, -1));
  }
  Json j;
  j["solutions"] = solutions;
  if (result.diagnosis.ran) j["diagnosis"] = diagnosisJson(result.diagnosis);
  j["stats"] = statsJson(result.stats);
  return j;
}

Json problemJson(const GraspProblem& p) {
  const HandModel& hand = *p.hand;
  const int dims = p.object->parameterCount();
  Json j;
  j["name"] = p.name;
  bool same_model = true;
  for (const ContactSpec& c : p.contacts) same_model = same_model && c.model == p.contacts[0].model;
  if (same_model && !p.contacts.empty()) {
    j["contact_model"] = std::string(toString(p.contacts[0].model));
  } else {
    Json models = Json::array();
    for (const ContactSpec& c : p.contacts) models.push_back(std::string(toString(c.model)));
    j["contact_model"] = models;
  }
  Json fingers = Json::array(), friction = Json::array(), torsional = Json::array(),
       stiffness = Json::array(), align = Json::array(), regions = Json::array();
  for (const ContactSpec& c : p.contacts) {
    // A contact site by its own name (finger and site names never coincide).
    fingers.push_back(c.site >= 0 && c.site < static_cast<int>(hand.sites.size())
                          ? hand.sites[static_cast<std::size_t>(c.site)].name
                          : fingerName(hand, c.finger));
    friction.push_back(internal::numberJson(c.friction));
    torsional.push_back(internal::numberJson(c.torsional_friction));
    stiffness.push_back(internal::vectorJson(c.stiffness));
    align.push_back(c.align_normal);
    regions.push_back({{"patch", c.patch},
                       {"lower", internal::vectorJson(c.region.lower.head(dims))},
                       {"upper", internal::vectorJson(c.region.upper.head(dims))}});
  }
  j["fingers"] = fingers;
  j["friction"] = friction;
  j["torsional_friction"] = torsional;
  j["joint_stiffness"] = internal::vectorJson(p.joint_stiffness);
  j["contact_stiffness"] = stiffness;
  j["torque_min"] = internal::vectorJson(p.torque_min);
  j["torque_max"] = internal::vectorJson(p.torque_max);
  j["align_normals"] = align;
  j["regions"] = regions;
  j["external_wrench"] = internal::vectorJson(p.external_wrench);
  // Where the fingers without a contact were held (or "free"), so that the file re-evaluates.
  j["passive_fingers"] = std::string(toString(p.passive_fingers));
  j["rest_posture"] = internal::vectorJson(restPosture(p));
  // The reference's synergy basis, so that the file re-evaluates and names each z.
  if (!p.synergies.empty()) j["synergies"] = internal::synergyBasisJson(p.synergies, hand);
  return j;
}

QualityEntry measure(const GraspProblem& problem, const GraspSolution& s,
                     const QualityOptions& options) {
  QualityEntry e;
  try {
    e.quality = computeGraspQuality(problem, s, options);
  } catch (const std::exception& ex) {
    // A grasp the analysis cannot measure is still a grasp: write it, say why.
    e.error = ex.what();
  }
  return e;
}

// The document with solutions in `order` (indices into result.solutions) and their measures.
std::string serializeDocument(const GraspProblem& problem, const SynthesisResult& result,
                              const std::vector<std::size_t>& order,
                              const std::vector<QualityEntry>& quality,
                              const QualityEntry& best_quality,
                              const std::filesystem::path& repository_root) {
  if (!problem.hand || !problem.object) {
    throw std::invalid_argument("serializeSolution: the problem has no hand or object");
  }
  const HandModel& hand = *problem.hand;
  Json root;
  root["format"] = kFormat;
  root["hand"] = {{"name", hand.name},
                  {"description", pathBelow(hand.urdf_path, repository_root)},
                  {"sidecar", pathBelow(hand.sidecar_path, repository_root)},
                  {"length_unit", hand.length_unit},
                  {"planar", hand.planar},
                  {"dofs", hand.dof_names}};
  const Json object = internal::objectJson(*problem.object);
  root["object"] = object;
  root["problem"] = problemJson(problem);
  Json set = resultSetJson(hand, result, order, &quality, &best_quality);
  for (auto it = set.begin(); it != set.end(); ++it) root[it.key()] = std::move(it.value());
  return internal::prettyJson(root);
}

struct MeasuredResult {
  std::vector<QualityEntry> quality;
  std::vector<std::optional<GraspQuality>> known;
  QualityEntry best;
  int measured = 0;
};

MeasuredResult measureAll(const GraspProblem& problem, const SynthesisResult& result,
                          const QualityOptions& options) {
  MeasuredResult m;
  for (const GraspSolution& s : result.solutions) {
    m.quality.push_back(measure(problem, s, options));
    m.known.push_back(m.quality.back().quality);
    m.measured += m.known.back().has_value();
  }
  if (result.has_best_infeasible) {
    m.best = measure(problem, result.best_infeasible, options);
    m.measured += m.best.quality.has_value();
  }
  return m;
}

}  // namespace

std::string serializeSolution(const GraspProblem& problem, const SynthesisResult& result,
                              const std::filesystem::path& repository_root) {
  if (!problem.hand || !problem.object) {
    throw std::invalid_argument("serializeSolution: the problem has no hand or object");
  }
  // Best (lowest energy) first, as the contract says; the default measures ride along.
  const MeasuredResult m = measureAll(problem, result, QualityOptions{});
  return serializeDocument(problem, result,
                           rankSolutions(result.solutions, m.known, QualityMeasure::kEnergy),
                           m.quality, m.best, repository_root);
}

RankedSolutionText serializeRankedSolution(const GraspProblem& problem,
                                           const SynthesisResult& result, QualityMeasure rank_by,
                                           const QualityOptions& options,
                                           const std::filesystem::path& repository_root) {
  if (!problem.hand || !problem.object) {
    throw std::invalid_argument("serializeSolution: the problem has no hand or object");
  }
  QualityOptions used = options;
  if (rank_by == QualityMeasure::kRobustness) used.robustness = true;
  const auto t0 = std::chrono::steady_clock::now();
  const MeasuredResult m = measureAll(problem, result, used);
  RankedSolutionText out;
  out.quality_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  out.measured = m.measured;
  out.json = serializeDocument(problem, result, rankSolutions(result.solutions, m.known, rank_by),
                               m.quality, m.best, repository_root);
  return out;
}

std::string serializeResultSet(const GraspProblem& problem, const SynthesisResult& result) {
  if (!problem.hand) throw std::invalid_argument("serializeResultSet: the problem has no hand");
  std::vector<std::size_t> order(result.solutions.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  return internal::prettyJson(resultSetJson(*problem.hand, result, order, nullptr, nullptr));
}

std::string serializeStats(const SynthesisStats& stats) {
  return internal::prettyJson(statsJson(stats));
}

void writeFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const fs::path target = path.empty() ? path : fs::absolute(path);
  const auto fail = [&](const std::string& what, int err) {
    throw std::runtime_error(path.string() + ": " + what + " (" + std::strerror(err) + ")");
  };
  if (path.empty()) throw std::runtime_error("writeFileAtomically: empty path");
  // Same folder as the target, so that rename() is atomic (no cross-device move).
  const fs::path tmp =
      target.parent_path() / (target.filename().string() + ".tmp-" + std::to_string(::getpid()));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail("cannot create " + tmp.string(), errno);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const int err = errno;
      ::close(fd);
      ::unlink(tmp.c_str());
      fail("cannot write " + tmp.string(), err);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(tmp.c_str());
    fail("cannot flush " + tmp.string(), err);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail("cannot close " + tmp.string(), err);
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    fail("cannot rename " + tmp.string() + " onto it", err);
  }
}

namespace {

// The repository root relative paths in a solution file refer to.
std::vector<fs::path> rootCandidates(const fs::path& solution_file) {
  std::vector<fs::path> roots;
  if (const char* env = std::getenv("PREHENSILE_DATA_DIR"); env && *env) roots.emplace_back(env);
  for (fs::path& d : plugin::defaultDataDirs()) roots.push_back(std::move(d));
  roots.push_back(solution_file.parent_path());
  return roots;
}

// The first regular file `p` names below one of `roots` (or `p` itself when absolute).
fs::path resolve(const fs::path& p, const std::vector<fs::path>& roots) {
  std::error_code ec;
  if (p.empty()) return {};
  if (p.is_absolute()) return fs::is_regular_file(p, ec) ? p : fs::path();
  for (const auto& r : roots) {
    if (fs::is_regular_file(r / p, ec)) return fs::absolute(r / p).lexically_normal();
  }
  return {};
}

// validate() names fields of the problem file; the same settings sit elsewhere in a
// solution file. Maps "/contacts/N/<field>..." and friends to their place here.
std::string solutionPointer(const std::string& problem_pointer) {
  static const std::vector<std::pair<std::string, std::string>> kContactFields = {
      {"finger", "/problem/fingers/"},
      {"friction", "/problem/friction/"},
      {"torsional_friction", "/problem/torsional_friction/"},
      {"stiffness", "/problem/contact_stiffness/"},
      {"region", "/problem/regions/"},
      {"fingertip", "/problem/fingers/"}};
  const std::string contacts = "/contacts/";
  if (problem_pointer.rfind(contacts, 0) == 0) {
    const std::size_t slash = problem_pointer.find('/', contacts.size());
    const std::string index = problem_pointer.substr(contacts.size(), slash - contacts.size());
    if (slash == std::string::npos) return "/problem/fingers/" + index;
    const std::string rest = problem_pointer.substr(slash + 1);
    for (const auto& [field, target] : kContactFields) {
      if (rest == field || rest.rfind(field + "/", 0) == 0) {
        return target + index + rest.substr(field.size());
      }
    }
    return "/problem/fingers/" + index;
  }
  if (problem_pointer.rfind("/torque_limits/min", 0) == 0) {
    return "/problem/torque_min" + problem_pointer.substr(18);
  }
  if (problem_pointer.rfind("/torque_limits/max", 0) == 0) {
    return "/problem/torque_max" + problem_pointer.substr(18);
  }
  if (problem_pointer == "/contacts") return "/problem/friction";
  if (problem_pointer.rfind("/object", 0) == 0 || problem_pointer.rfind("/hand", 0) == 0) {
    return problem_pointer;
  }
  return "/problem" + problem_pointer;
}

class SolutionReader {
 public:
  explicit SolutionReader(const fs::path& origin) : origin_(origin), r_(origin.string()) {}

  SolutionDocument read(const std::string& text) {
    const Json root = internal::parseJsonText(text, r_.origin());
    const Pointer top;
    if (!root.is_object()) r_.failValue(top, "an object", root);
    const Json& format = r_.member(root, top, "format", Json(kFormat).dump());
    if (!format.is_string() || format.get<std::string>() != kFormat) {
      r_.failValue(top / "format", Json(kFormat).dump(), format);
    }
    SolutionDocument doc;
    GraspProblem& p = doc.problem;
    readHand(r_.member(root, top, "hand", "the hand description"), p);
    readObject(r_.member(root, top, "object", "the object"), p);
    readProblem(r_.member(root, top, "problem", "the problem settings"), p);
    try {
      validate(p);
    } catch (const std::invalid_argument& e) {
      // "<problem-file pointer>: <what>": restate the pointer as this file's.
      const std::string msg = e.what();
      const std::size_t colon = msg.find(": ");
      if (colon == std::string::npos || msg.empty() || msg[0] != '/') {
        r_.failMessage(Pointer("/problem"), msg);
      }
      throw std::runtime_error(r_.origin() + ": " + solutionPointer(msg.substr(0, colon)) + ": " +
                               msg.substr(colon + 2));
    }
    doc.result = readResultSet(root, top, p);
    return doc;
  }

  // A result set alone (serializeResultSet's text) at pointer `at` of its document.
  SynthesisResult readResultSetText(const std::string& text, const Pointer& at,
                                    const GraspProblem& p) {
    const Json root = internal::parseJsonText(text, r_.origin());
    return readResultSet(root, at, p);
  }

 private:
  // "solutions" (the best infeasible attempt flagged among them), "diagnosis" and "stats" of
  // `set`, which sits at `at`.
  SynthesisResult readResultSet(const Json& set, const Pointer& at, const GraspProblem& p) {
    if (!set.is_object()) r_.failValue(at, "an object", set);
    SynthesisResult result;
    const Json& solutions = r_.member(set, at, "solutions", "an array of solutions");
    if (!solutions.is_array()) r_.failValue(at / "solutions", "an array", solutions);
    for (std::size_t i = 0; i < solutions.size(); ++i) {
      const Json& s = solutions[i];
      const Pointer sat = at / "solutions" / i;
      GraspSolution sol = readSolution(s, sat, p);
      if (s.contains("best_infeasible") &&
          r_.boolean(s["best_infeasible"], sat / "best_infeasible")) {
        if (result.has_best_infeasible) {
          r_.failMessage(sat / "best_infeasible",
                         "only one solution may be the best infeasible attempt");
        }
        result.has_best_infeasible = true;
        result.best_infeasible = std::move(sol);
      } else {
        result.solutions.push_back(std::move(sol));
      }
    }
    if (set.contains("diagnosis"))
      readDiagnosis(set["diagnosis"], at / "diagnosis", result.diagnosis);
    if (set.contains("stats")) readStats(set["stats"], at / "stats", result.stats);
    return result;
  }

  void readHand(const Json& h, GraspProblem& p) {
    const Pointer at = Pointer("/hand");
    if (!h.is_object()) r_.failValue(at, "an object", h);
    const auto roots = rootCandidates(origin_);
    fs::path sidecar;
    Pointer where = at / "sidecar";
    if (h.contains("sidecar")) {
      sidecar = resolve(r_.path(h["sidecar"], where), roots);
    } else {
      // Older or foreign files: the sidecar beside the URDF, named after it.
      where = at / "description";
      const fs::path urdf =
          resolve(r_.path(r_.member(h, at, "description", "the URDF path"), where), roots);
      if (!urdf.empty()) sidecar = urdf.parent_path() / (urdf.stem().string() + ".hand.json");
    }
    std::error_code ec;
    if (sidecar.empty() || !fs::is_regular_file(sidecar, ec)) {
      std::string looked;
      for (const auto& r : roots) looked += (looked.empty() ? "" : ", ") + r.string();
      r_.fail(where, "a hand sidecar below the repository root (" + looked + ") or absolute",
              where == at / "sidecar" ? h["sidecar"].dump() : h["description"].dump());
    }
    try {
      p.hand = std::make_shared<const HandModel>(loadHand(sidecar));
    } catch (const std::exception& e) {
      r_.failMessage(where, std::string("cannot load the hand: ") + e.what());
    }
    if (h.contains("dofs")) {
      const Json& dofs = h["dofs"];
      if (!dofs.is_array() || dofs.size() != p.hand->dof_names.size()) {
        r_.failValue(at / "dofs", "the " + std::to_string(p.hand->dofCount()) + " dofs of the hand",
                     dofs);
      }
      for (std::size_t i = 0; i < dofs.size(); ++i) {
        if (r_.string(dofs[i], at / "dofs" / i) != p.hand->dof_names[i]) {
          r_.failValue(at / "dofs" / i,
                       Json(p.hand->dof_names[i]).dump() + " (the hand's dof order)", dofs[i]);
        }
      }
    }
  }

  void readObject(const Json& o, GraspProblem& p) {
    internal::ObjectReadContext context;
    context.mesh_dirs = rootCandidates(origin_);
    context.hand_length_unit = p.hand->length_unit;
    p.object = internal::readObjectJson(o, Pointer("/object"), r_, context);
  }

  void readProblem(const Json& j, GraspProblem& p) {
    const Pointer at = Pointer("/problem");
    if (!j.is_object()) r_.failValue(at, "an object", j);
    const HandModel& hand = *p.hand;
    const int m = hand.dofCount();
    if (j.contains("name")) p.name = r_.string(j["name"], at / "name");
    const Json& friction = r_.member(j, at, "friction", "an array, one per contact");
    const Eigen::VectorXd mu = r_.vector(friction, at / "friction");
    const auto n = static_cast<std::size_t>(mu.size());
    const auto perContact = [&](const char* key) -> const Json& {
      const Json& v = r_.member(j, at, key, "an array of " + std::to_string(n) + " entries");
      if (!v.is_array() || v.size() != n) {
        r_.failValue(at / key, "an array of " + std::to_string(n) + " entries (one per contact)",
                     v);
      }
      return v;
    };
    const Json& stiffness = perContact("contact_stiffness");
    const Json& align = perContact("align_normals");
    const Json& model = r_.member(j, at, "contact_model", "a contact model or one per contact");
    for (std::size_t c = 0; c < n; ++c) {
      ContactSpec s;
      s.finger = static_cast<int>(c);
      if (j.contains("fingers")) {
        const Pointer fat = at / "fingers" / c;
        const Json& names = perContact("fingers");
        const std::string name = r_.string(names[c], fat);
        s.finger = hand.findFinger(name);
        if (s.finger < 0) {
          s.site = hand.findSite(name);
          if (s.site < 0)
            r_.failValue(fat, "a finger or contact site of hand '" + hand.name + "'", names[c]);
          s.finger = hand.sites[static_cast<std::size_t>(s.site)].finger;
        }
      }
      if (model.is_array() && model.size() != n) {
        r_.failValue(at / "contact_model",
                     "a contact model, or an array of " + std::to_string(n) + " (one per contact)",
                     model);
      }
      const Json& mj = model.is_array() ? model[c] : model;
      const Pointer mat = model.is_array() ? at / "contact_model" / c : at / "contact_model";
      const auto cm = parseContactModel(r_.string(mj, mat));
      if (!cm) r_.failValue(mat, "\"PC\", \"PCWF\" or \"SF\"", mj);
      s.model = *cm;
      s.friction = mu[static_cast<Eigen::Index>(c)];
      if (j.contains("torsional_friction")) {
        const Json& nu = perContact("torsional_friction");
        s.torsional_friction = r_.number(nu[c], at / "torsional_friction" / c, true);
      }
      s.stiffness = r_.vector(stiffness[c], at / "contact_stiffness" / c);
      s.align_normal = r_.boolean(align[c], at / "align_normals" / c);
      s.region = p.object->domain(0);
      if (j.contains("regions")) {
        const Json& reg = perContact("regions")[c];
        const Pointer rat = at / "regions" / c;
        if (!reg.is_object()) r_.failValue(rat, "an object", reg);
        const int dims = p.object->parameterCount();
        if (reg.contains("patch")) {
          s.patch = static_cast<int>(
              r_.integer(reg["patch"], rat / "patch", 0, p.object->patchCount() - 1));
        }
        s.region = p.object->domain(s.patch);
        if (reg.contains("lower")) {
          s.region.lower.head(dims) = r_.vector(reg["lower"], rat / "lower", dims);
        }
        if (reg.contains("upper")) {
          s.region.upper.head(dims) = r_.vector(reg["upper"], rat / "upper", dims);
        }
      }
      p.contacts.push_back(s);
    }
    p.joint_stiffness =
        r_.vector(r_.member(j, at, "joint_stiffness", "one per dof"), at / "joint_stiffness", m);
    p.torque_min = r_.vector(r_.member(j, at, "torque_min", "one per dof"), at / "torque_min", m);
    p.torque_max = r_.vector(r_.member(j, at, "torque_max", "one per dof"), at / "torque_max", m);
    if (j.contains("external_wrench")) {
      p.external_wrench = r_.vector(j["external_wrench"], at / "external_wrench", 6);
    }
    // Files written before passive fingers were held at rest had them free.
    p.passive_fingers = PassiveFingers::kFree;
    if (j.contains("passive_fingers")) {
      const Json& v = j["passive_fingers"];
      const auto passive = v.is_string() ? parsePassiveFingers(v.get<std::string>()) : std::nullopt;
      if (!passive) r_.failValue(at / "passive_fingers", "\"rest\" or \"free\"", v);
      p.passive_fingers = *passive;
    }
    if (j.contains("rest_posture"))
      p.rest_posture = r_.vector(j["rest_posture"], at / "rest_posture", m);
    if (j.contains("synergies"))
      p.synergies =
          internal::readSynergyBasis(j["synergies"], at / "synergies", r_, hand, hand.rest_posture);
  }

  Eigen::Vector3d vec3(const Json& parent, const Pointer& at, const char* key) {
    return r_.vector(r_.member(parent, at, key, "an array of 3 numbers"), at / key, 3);
  }

  GraspSolution readSolution(const Json& j, const Pointer& at, const GraspProblem& p) {
    if (!j.is_object()) r_.failValue(at, "a solution object", j);
    const HandModel& hand = *p.hand;
    const int m = hand.dofCount();
    GraspSolution s;
    s.feasible = r_.boolean(r_.member(j, at, "feasible", "true or false"), at / "feasible");
    s.energy = r_.number(r_.member(j, at, "energy", "a number"), at / "energy", true);
    s.max_violation =
        r_.number(r_.member(j, at, "max_violation", "a number"), at / "max_violation", true);
    const Eigen::MatrixXd X =
        r_.matrix(r_.member(j, at, "palm_pose", "a 4x4 matrix"), at / "palm_pose", 4, 4);
    // Consumers take the pose as a rigid motion (rotation, translation).
    const Eigen::Matrix3d R = X.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
        R.determinant() < 0.0 || !X.row(3).isApprox(Eigen::RowVector4d(0, 0, 0, 1), 1e-12)) {
      r_.failMessage(at / "palm_pose",
                     "expected a rigid transform (orthonormal rotation, last row 0 0 0 1)");
    }
    s.X_WP.matrix() = X;
    const auto dofVector = [&](const char* key) {
      return r_.vector(r_.member(j, at, key, "one number per dof"), at / key, m);
    };
    s.q_touching = dofVector("q_touching");
    s.q_grasping = dofVector("q_grasping");
    s.q_reference = dofVector("q_reference");
    if (j.contains("synergy_z")) s.synergy_z = r_.vector(j["synergy_z"], at / "synergy_z");
    s.torques = dofVector("torques");
    s.clearance = r_.number(r_.member(j, at, "clearance", "a number"), at / "clearance", true);
    if (j.contains("clearance_grasping")) {
      s.clearance_grasping = r_.number(j["clearance_grasping"], at / "clearance_grasping", true);
    }
    for (auto [key, field] : {std::pair{"clearance_finger_finger", &s.clearance_finger_finger},
                              std::pair{"clearance_finger_palm", &s.clearance_finger_palm}}) {
      if (!j.contains(key)) continue;  // not computed: stays NaN
      *field =
          j[key].is_null() ? std::numeric_limits<double>::infinity() : r_.number(j[key], at / key);
    }
    const Json& contacts = r_.member(j, at, "contacts", "an array of contacts");
    if (!contacts.is_array()) r_.failValue(at / "contacts", "an array", contacts);
    for (std::size_t c = 0; c < contacts.size(); ++c) {
      const Json& cj = contacts[c];
      const Pointer cat = at / "contacts" / c;
      if (!cj.is_object()) r_.failValue(cat, "a contact object", cj);
      SolvedContact sc;
      if (cj.contains("site")) {
        sc.site = hand.findSite(r_.string(cj["site"], cat / "site"));
        if (sc.site < 0) r_.failValue(cat / "site", "a contact site of the hand", cj["site"]);
        sc.finger = hand.sites[static_cast<std::size_t>(sc.site)].finger;
      } else {
        const Json& finger = r_.member(cj, cat, "finger", "a finger name");
        sc.finger = hand.findFinger(r_.string(finger, cat / "finger"));
        if (sc.finger < 0) r_.failValue(cat / "finger", "a finger of the hand", finger);
      }
      const Json& link = r_.member(cj, cat, "link", "a link name");
      sc.link = hand.findLink(r_.string(link, cat / "link"));
      if (sc.link < 0) r_.failValue(cat / "link", "a link of the hand", link);
      sc.p_T = vec3(cj, cat, "local_point");
      sc.n_T = vec3(cj, cat, "local_normal");
      const Eigen::VectorXd gamma =
          r_.vector(r_.member(cj, cat, "gamma", "0 to 2 parameters"), cat / "gamma");
      if (gamma.size() > 2) r_.failValue(cat / "gamma", "0 to 2 parameters", cj["gamma"]);
      sc.gamma_size = static_cast<int>(gamma.size());
      sc.gamma.head(gamma.size()) = gamma;
      if (cj.contains("beta")) {
        const Eigen::VectorXd beta = r_.vector(cj["beta"], cat / "beta");
        if (beta.size() > 2) r_.failValue(cat / "beta", "0 to 2 parameters", cj["beta"]);
        sc.beta_size = static_cast<int>(beta.size());
        sc.beta.head(beta.size()) = beta;
      }
      sc.point = vec3(cj, cat, "point");
      sc.normal = vec3(cj, cat, "normal");
      sc.point_touching = vec3(cj, cat, "point_touching");
      sc.point_grasping = vec3(cj, cat, "point_grasping");
      sc.force = vec3(cj, cat, "force");
      sc.moment = vec3(cj, cat, "moment");
      s.contacts.push_back(sc);
    }
    if (j.contains("violations")) {
      const Json& vs = j["violations"];
      if (!vs.is_array()) r_.failValue(at / "violations", "an array", vs);
      for (std::size_t i = 0; i < vs.size(); ++i) {
        const Pointer vat = at / "violations" / i;
        if (!vs[i].is_object()) r_.failValue(vat, "an object", vs[i]);
        ConstraintViolation v;
        v.group = r_.string(r_.member(vs[i], vat, "group", "a string"), vat / "group");
        v.value = r_.number(r_.member(vs[i], vat, "value", "a number"), vat / "value", true);
        if (vs[i].contains("detail")) v.detail = r_.string(vs[i]["detail"], vat / "detail");
        s.violations.push_back(v);
      }
    }
    if (j.contains("iterations")) {
      s.iterations = static_cast<int>(r_.integer(j["iterations"], at / "iterations", 0, 1 << 30));
    }
    if (j.contains("stop_reason")) {
      const std::string text = r_.string(j["stop_reason"], at / "stop_reason");
      if (!parseStopReason(text, s.stop_reason))
        r_.failMessage(at / "stop_reason",
                       "expected " + stopReasonChoices() + ", found \"" + text + "\"");
    }
    if (j.contains("solve_time_ms")) {
      s.solve_time_ms = r_.number(j["solve_time_ms"], at / "solve_time_ms", true);
    }
    if (j.contains("start_index")) {
      s.start_index =
          static_cast<int>(r_.integer(j["start_index"], at / "start_index", -1, 1 << 30));
    }
    if (j.contains("symmetric_copy_of")) {
      s.symmetric_copy_of = static_cast<int>(
          r_.integer(j["symmetric_copy_of"], at / "symmetric_copy_of", 0, 1 << 30));
    }
    // Files written before the optimiser's variables were kept have none: y stays empty.
    if (j.contains("y")) s.y = r_.vector(j["y"], at / "y", -1, false, true);
    if (j.contains("y_palm_base")) {
      const Eigen::Matrix3d B = r_.matrix(j["y_palm_base"], at / "y_palm_base", 3, 3);
      if ((B.transpose() * B - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6 ||
          B.determinant() < 0.0)
        r_.failMessage(at / "y_palm_base", "expected a rotation matrix (orthonormal, det 1)");
      s.y_palm_base = B;
    }
    return s;
  }

  void readDiagnosis(const Json& j, const Pointer& at, InfeasibilityDiagnosis& d) {
    if (!j.is_object()) r_.failValue(at, "an object", j);
    d.ran = true;
    const Json& blocking = r_.member(j, at, "blocking", "an array of constraint groups");
    if (!blocking.is_array()) r_.failValue(at / "blocking", "an array of strings", blocking);
    for (std::size_t i = 0; i < blocking.size(); ++i)
      d.blocking.push_back(r_.string(blocking[i], at / "blocking" / i));
    d.summary = r_.string(r_.member(j, at, "summary", "a sentence"), at / "summary");
    d.torque_min_tested = j.contains("torque_min_fraction");
    for (auto [key, field] : {std::pair{"torque_min_fraction", &d.torque_min_fraction},
                              std::pair{"smallest_torque", &d.smallest_torque},
                              std::pair{"smallest_torque_min", &d.smallest_torque_min}}) {
      if (j.contains(key)) *field = r_.number(j[key], at / key, true);
    }
    if (j.contains("missed_feasible"))
      d.missed_feasible = r_.boolean(j["missed_feasible"], at / "missed_feasible");
  }

  void readStats(const Json& j, const Pointer& at, SynthesisStats& st) {
    if (!j.is_object()) r_.failValue(at, "an object", j);
    const auto count = [&](const char* key, int& out) {
      if (j.contains(key)) out = static_cast<int>(r_.integer(j[key], at / key, 0, 1 << 30));
    };
    count("starts", st.starts);
    count("feasible", st.feasible);
    count("distinct", st.distinct);
    count("symmetric_copies", st.symmetric_copies);
    count("threads", st.threads);
    count("rejected_for_clearance", st.rejected_for_clearance);
    count("stopped_by_budget", st.stopped_by_budget);
    if (j.contains("wall_time_ms"))
      st.wall_time_ms = r_.number(j["wall_time_ms"], at / "wall_time_ms", true);
    if (j.contains("seed")) {
      st.seed = static_cast<unsigned long long>(
          r_.integer(j["seed"], at / "seed", 0, std::numeric_limits<long long>::max()));
    }
    if (j.contains("cancelled")) st.cancelled = r_.boolean(j["cancelled"], at / "cancelled");
  }

  fs::path origin_;
  JsonReader r_;
};

}  // namespace

SolutionDocument parseSolution(const std::string& text, const std::filesystem::path& origin) {
  return SolutionReader(origin).read(text);
}

SolutionDocument readSolutionFile(const std::filesystem::path& path) {
  return parseSolution(internal::readTextFile(path), path);
}

SynthesisResult parseResultSet(const std::string& json_text, const std::filesystem::path& origin,
                               const GraspProblem& problem, const std::string& at) {
  if (!problem.hand) throw std::invalid_argument("parseResultSet: the problem has no hand");
  return SolutionReader(origin).readResultSetText(json_text, Pointer(at), problem);
}

SolutionQualities readSolutionQualities(const std::filesystem::path& path) {
  const JsonReader r(path.string());
  const Json root = internal::parseJsonText(internal::readTextFile(path), r.origin());
  const Pointer top;
  if (!root.is_object()) r.failValue(top, "an object", root);
  const Json& solutions = r.member(root, top, "solutions", "an array of solutions");
  if (!solutions.is_array()) r.failValue(top / "solutions", "an array", solutions);
  SolutionQualities out;
  for (std::size_t i = 0; i < solutions.size(); ++i) {
    const Json& s = solutions[i];
    const Pointer at = top / "solutions" / i;
    if (!s.is_object()) r.failValue(at, "a solution object", s);
    std::optional<GraspQuality> q;
    if (s.contains("quality")) q = analysis::readQualityJson(s["quality"], at / "quality", r);
    if (s.contains("best_infeasible") && r.boolean(s["best_infeasible"], at / "best_infeasible")) {
      out.best_infeasible = q;
    } else {
      out.solutions.push_back(q);
    }
  }
  return out;
}

}  // namespace prehensile
