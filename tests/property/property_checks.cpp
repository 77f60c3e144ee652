#include "property/property_checks.hpp"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>

#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/object/mesh_surface.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "support/geometry_checker.hpp"
#include "support/solution_checker.hpp"

namespace prehensile::property {
namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string num(double v, int digits = 6) {
  std::ostringstream s;
  s.precision(digits);
  s << v;
  return s.str();
}

void add(std::vector<PropertyFailure>& out, const char* property, const std::string& detail) {
  out.push_back({property, detail});
}

// ---- No NaN, no infinity: the writer turns them into null ----

bool nullAllowed(const std::string& key) {
  // Documented: null when the hand has no finger-finger (or finger-palm) pair.
  return key == "clearance_finger_finger" || key == "clearance_finger_palm";
}

void findNulls(const Json& j, const std::string& path, const std::string& key,
               std::vector<PropertyFailure>& out) {
  if (j.is_null()) {
    if (!nullAllowed(key)) add(out, kNonFinite, path + " is null (a NaN or an infinity)");
  } else if (j.is_number_float()) {
    if (!std::isfinite(j.get<double>())) add(out, kNonFinite, path + " is not finite");
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      findNulls(it.value(), path + "/" + it.key(), it.key(), out);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      findNulls(j[i], path + "/" + std::to_string(i), key, out);
  }
}

double vmin(const Json& a) {
  double m = HUGE_VAL;
  for (const auto& x : a) m = std::min(m, x.get<double>());
  return m;
}
double vmax(const Json& a) {
  double m = -HUGE_VAL;
  for (const auto& x : a) m = std::max(m, x.get<double>());
  return m;
}

// ---- Counts ----

Eigen::Matrix4d matrix4(const Json& m) {
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) T(r, c) = m.at(r).at(c).get<double>();
  return T;
}

Eigen::Vector3d vector3(const Json& v) {
  return {v.at(0).get<double>(), v.at(1).get<double>(), v.at(2).get<double>()};
}

// A grasp marked as another's symmetric copy must be that grasp turned about the object's
// origin: the same energy, and the rotation between the two palms carries the palm position
// and every contact point of the original onto the copy's.
void checkSymmetricCopies(const Json& doc, std::vector<PropertyFailure>& out) {
  const Json& sols = doc.at("solutions");
  int copies = 0;
  for (std::size_t i = 0; i < sols.size(); ++i) {
    const Json& b = sols[i];
    if (!b.contains("symmetric_copy_of")) continue;
    ++copies;
    const int k = b.at("symmetric_copy_of").get<int>();
    const std::string who =
        "solution " + std::to_string(i) + " (copy of " + std::to_string(k) + ")";
    if (k < 0 || static_cast<std::size_t>(k) >= i || !b.at("feasible").get<bool>() ||
        !sols[k].at("feasible").get<bool>() || sols[k].contains("symmetric_copy_of")) {
      add(out, kStats, who + ": a copy must follow a feasible original that is no copy itself");
      continue;
    }
    const Json& a = sols[k];
    const double ea = a.at("energy").get<double>(), eb = b.at("energy").get<double>();
    if (std::abs(ea - eb) > 1e-6 * std::max(1.0, std::abs(ea)))
      add(out, kStats, who + ": energies " + num(ea) + " and " + num(eb) + " differ");
    const Eigen::Matrix4d Ta = matrix4(a.at("palm_pose")), Tb = matrix4(b.at("palm_pose"));
    const Eigen::Matrix3d S = Tb.topLeftCorner<3, 3>() * Ta.topLeftCorner<3, 3>().transpose();
    const double size = std::max(1.0, Ta.topRightCorner<3, 1>().norm());
    double off = (S * Ta.topRightCorner<3, 1>() - Tb.topRightCorner<3, 1>()).norm();
    for (std::size_t c = 0; c < a.at("contacts").size(); ++c)
      off = std::max(off, (S * vector3(a.at("contacts")[c].at("point")) -
                           vector3(b.at("contacts")[c].at("point")))
                              .norm());
    if (off > 1e-2 * size)
      add(out, kStats,
          who + ": the palms' relative rotation does not carry the original onto it (off by " +
              num(off) + ")");
  }
  // A capped list may leave copies out; it never holds more than the count.
  const Json& st = doc.at("stats");
  const int counted = st.value("symmetric_copies", 0);
  const bool whole = st.at("distinct").get<int>() <= static_cast<int>(sols.size());
  if (copies > counted || (whole && copies != counted))
    add(out, kStats,
        "stats.symmetric_copies is " + std::to_string(counted) + " but " + std::to_string(copies) +
            " listed solutions are marked");
}

void checkStats(const Json& doc, std::vector<PropertyFailure>& out) {
  const Json& st = doc.at("stats");
  int feasible_in_file = 0, best = 0;
  for (const Json& s : doc.at("solutions")) {
    feasible_in_file += s.at("feasible").get<bool>();
    best += s.value("best_infeasible", false);
  }
  const int starts = st.at("starts"), feasible = st.at("feasible"), distinct = st.at("distinct");
  const int rejected = st.at("rejected_for_clearance");
  if (!(feasible_in_file <= distinct && distinct <= feasible && feasible <= starts))
    add(out, kStats,
        "expected feasible in the file (" + std::to_string(feasible_in_file) + ") <= distinct (" +
            std::to_string(distinct) + ") <= feasible (" + std::to_string(feasible) +
            ") <= starts (" + std::to_string(starts) + ")");
  if (rejected < 0 || rejected + feasible > starts)
    add(out, kStats,
        "rejected_for_clearance " + std::to_string(rejected) + " + feasible " +
            std::to_string(feasible) + " > starts " + std::to_string(starts));
  if (best > 1 || (best == 1 && feasible_in_file > 0))
    add(out, kStats, "a best infeasible attempt beside feasible grasps, or more than one");
  checkSymmetricCopies(doc, out);
}

// ---- Infeasible results: the best attempt and the diagnosis ----

void checkBestAttempt(const Json& s, std::vector<PropertyFailure>& out) {
  const Json& v = s.at("violations");
  if (v.empty()) {
    add(out, kDiagnosis, "the best infeasible attempt lists no violated constraint");
    return;
  }
  double largest = 0.0;
  for (const Json& x : v) {
    const double value = x.at("value").is_number() ? x.at("value").get<double>() : NAN;
    if (!(value > 0.0)) {
      add(out, kDiagnosis,
          "violation of " + x.at("group").get<std::string>() + " is " + num(value) +
              ", not positive");
    }
    largest = std::max(largest, value);
  }
  const Json& mv = s.at("max_violation");
  const double max_violation = mv.is_number() ? mv.get<double>() : NAN;
  if (!(std::abs(max_violation - largest) <= 1e-9 * std::max(1.0, largest)))
    add(out, kDiagnosis,
        "max_violation " + num(max_violation, 17) + " is not the largest listed violation " +
            num(largest, 17));
}

}  // namespace

std::vector<PropertyFailure> checkDiagnosis(const Json& doc) {
  std::vector<PropertyFailure> out;
  bool any_feasible = false;
  for (const Json& s : doc.at("solutions")) {
    any_feasible |= s.at("feasible").get<bool>();
    if (s.value("best_infeasible", false)) checkBestAttempt(s, out);
  }
  if (!doc.contains("diagnosis")) return out;
  const Json& d = doc.at("diagnosis");
  if (any_feasible) add(out, kDiagnosis, "a diagnosis beside feasible grasps");
  static const std::vector<std::string> kGroups = {"torque min (16)", "friction cone (10)",
                                                   "torque max (15)", "normal alignment (2)"};
  std::vector<std::string> blocking;
  int last = -1;
  for (const Json& b : d.at("blocking")) {
    const std::string g = b.get<std::string>();
    const auto it = std::find(kGroups.begin(), kGroups.end(), g);
    const int k = static_cast<int>(it - kGroups.begin());
    if (it == kGroups.end())
      add(out, kDiagnosis, "unknown blocking group \"" + g + "\"");
    else if (k <= last)
      add(out, kDiagnosis, "blocking group \"" + g + "\" repeated or out of order");
    last = std::max(last, k);
    blocking.push_back(g);
  }
  const Json& p = doc.at("problem");
  auto has = [&](const std::string& g) {
    return std::find(blocking.begin(), blocking.end(), g) != blocking.end();
  };
  bool any_aligned = false;
  for (const Json& a : p.at("align_normals")) any_aligned |= a.get<bool>();
  if (has("normal alignment (2)") && !any_aligned)
    add(out, kDiagnosis, "blocked by normal alignment (2), but no contact aligns its normal");

  const Json& tau_min = p.at("torque_min");
  const bool tested = !tau_min.empty() && vmax(tau_min) > 0;
  const bool has_numbers = d.contains("torque_min_fraction") && d.contains("smallest_torque");
  if (tested != has_numbers)
    add(out, kDiagnosis,
        std::string("torque_min ") + (tested ? "> 0" : "= 0") + " but the diagnosis " +
            (has_numbers ? "has" : "lacks") + " torque_min_fraction and smallest_torque");
  double fraction = 0, smallest = 0;
  if (has_numbers && d["torque_min_fraction"].is_number() && d["smallest_torque"].is_number()) {
    fraction = d["torque_min_fraction"].get<double>();
    smallest = d["smallest_torque"].get<double>();
    const double torque_tol = 1e-6 * std::max(1.0, vmax(p.at("torque_max")));
    if (has("torque min (16)")) {
      // Bisection from [0, 1] in 6 halvings: a multiple of 1/64 below 1.
      if (!(fraction >= 0 && fraction < 1 && std::floor(fraction * 64) == fraction * 64))
        add(out, kDiagnosis,
            "torque_min_fraction " + num(fraction, 17) + " is not a bisection point in [0, 1)");
      // The grasp found at that fraction meets it at every joint...
      if (tested && smallest < fraction * vmin(tau_min) - torque_tol)
        add(out, kDiagnosis,
            "smallest joint torque " + num(smallest) + " is below the fraction " + num(fraction) +
                " of the smallest torque_min " + num(vmin(tau_min)) +
                " that its grasp is said to meet");
      // ... and cannot meet the whole torque_min at every joint, or a larger fraction would
      // have been met.
      if (tested && smallest > vmax(tau_min) + torque_tol)
        add(out, kDiagnosis,
            "the largest fraction met is said to be " + num(fraction) +
                " of torque_min, but its grasp's smallest joint torque " + num(smallest) +
                " is above torque_min (" + num(vmax(tau_min)) + ") at every joint");
    } else if ((fraction != 0 || smallest != 0) &&
               !(fraction == 1 &&
                 d.at("summary").get<std::string>().rfind("a relaxed re-solve found", 0) == 0)) {
      add(out, kDiagnosis,
          "torque min (16) does not block, yet torque_min_fraction " + num(fraction) +
              " and smallest_torque " + num(smallest) + " are set");
    }
  }
  // The sentence: exactly what the numbers and the groups say. With no time bound (the
  // runner sets none) it never mentions one.
  const std::string summary = d.at("summary").get<std::string>();
  std::string expected;
  if (blocking.empty()) {
    const std::string none =
        "no single relaxation (torque min, 4x friction, 10x torque max, no alignment) made the "
        "problem feasible: check reachability of the regions and the joint limits";
    const std::string missed =
        "a relaxed re-solve found a grasp that meets every constraint, torque minimum included: "
        "the search's starts missed feasible grasps; run more starts";
    if (summary != none && summary != missed)
      add(out, kDiagnosis,
          "summary \"" + summary + "\" is neither \"" + none + "\" nor \"" + missed +
              "\", with nothing blocking");
    return out;
  }
  expected = "feasible once relaxed: ";
  for (std::size_t i = 0; i < blocking.size(); ++i) expected += (i ? ", " : "") + blocking[i];
  if (has_numbers && blocking.front() == "torque min (16)") {
    char buffer[256];
    std::snprintf(buffer, sizeof buffer,
                  "; the largest minimum torque met is %.3g of torque_min (its weakest joint "
                  "then carries %.4g against a minimum of ",
                  fraction, smallest);
    expected += buffer;
    // The weakest joint's own minimum: one of the problem's, and the grasp met the fraction of
    // it that the sentence says.
    const bool prefix = summary.compare(0, expected.size(), expected) == 0;
    if (!prefix) {
      add(out, kDiagnosis,
          "summary \"" + summary + "\" does not say what its fields say: \"" + expected + "...\"");
      return out;
    }
    const double minimum = std::strtod(summary.c_str() + expected.size(), nullptr);
    bool listed = false;
    for (const Json& t : tau_min)
      listed = listed || std::abs(t.get<double>() - minimum) <= 1e-3 * std::max(1.0, minimum);
    if (!listed)
      add(out, kDiagnosis,
          "the weakest joint's minimum " + num(minimum) +
              " is none of the problem's torque_min values");
    if (smallest < fraction * minimum * (1 - 1e-3) - 1e-9)
      add(out, kDiagnosis,
          "the weakest joint carries " + num(smallest) + ", below the fraction " + num(fraction) +
              " of its minimum " + num(minimum));
    return out;
  }
  if (summary != expected)
    add(out, kDiagnosis,
        "summary \"" + summary + "\" does not say what its fields say: \"" + expected + "\"");
  return out;
}

std::string firstDifference(const Json& a, const Json& b) {
  static const std::vector<std::string> kIgnored = {"wall_time_ms", "solve_time_ms", "threads"};
  std::string where;
  const std::function<bool(const Json&, const Json&, const std::string&)> same =
      [&](const Json& x, const Json& y, const std::string& path) {
        if (x.type() != y.type() && !(x.is_number() && y.is_number())) {
          where = path + ": " + x.dump() + " vs " + y.dump();
          return false;
        }
        if (x.is_object()) {
          for (auto it = x.begin(); it != x.end(); ++it) {
            if (std::find(kIgnored.begin(), kIgnored.end(), it.key()) != kIgnored.end()) continue;
            if (!y.contains(it.key())) {
              where = path + "/" + it.key() + ": missing in the second";
              return false;
            }
            if (!same(it.value(), y.at(it.key()), path + "/" + it.key())) return false;
          }
          for (auto it = y.begin(); it != y.end(); ++it)
            if (!x.contains(it.key())) {
              where = path + "/" + it.key() + ": missing in the first";
              return false;
            }
          return true;
        }
        if (x.is_array()) {
          if (x.size() != y.size()) {
            where = path + ": " + std::to_string(x.size()) + " vs " + std::to_string(y.size()) +
                    " elements";
            return false;
          }
          for (std::size_t i = 0; i < x.size(); ++i)
            if (!same(x[i], y[i], path + "/" + std::to_string(i))) return false;
          return true;
        }
        if (x != y) {
          where = path + ": " + x.dump() + " vs " + y.dump();
          return false;
        }
        return true;
      };
  same(a, b, "");
  return where;
}

std::vector<PropertyFailure> checkSolutionText(const std::string& text, const fs::path& file,
                                               const fs::path& repo_root) {
  std::vector<PropertyFailure> out;
  Json doc;
  try {
    doc = Json::parse(text);
  } catch (const std::exception& e) {
    add(out, kNonFinite, std::string("the solution is not JSON: ") + e.what());
    return out;
  }
  findNulls(doc, "", "", out);
  try {
    checkStats(doc, out);
    for (PropertyFailure& f : checkDiagnosis(doc)) out.push_back(std::move(f));
  } catch (const std::exception& e) {
    add(out, kStats, std::string("unexpected solution layout: ") + e.what());
  }
  try {
    (void)readSolutionFile(file);
  } catch (const std::exception& e) {
    add(out, kReadBack, e.what());
  }
  for (const checker::CheckFailure& f : checker::checkSolutionFile(file, repo_root)) {
    add(out, kStatics,
        "solution " + std::to_string(f.solution) + ": " + f.constraint + ": " + f.detail +
            " (violation " + num(f.value) + ", tolerance " + num(f.tolerance) + ")");
  }
  const checker::GeometryReport g = checker::checkSolutionGeometry(file, repo_root);
  for (const checker::GeometryFailure& f : g.failures) {
    add(out, kGeometry,
        "solution " + std::to_string(f.solution) + ": " + f.check + ": " + f.link +
            (f.other.empty() ? "" : " vs " + f.other) + " depth " + num(f.depth) + " (tolerance " +
            num(f.tolerance) + ")" + (f.detail.empty() ? "" : ": " + f.detail));
  }
  return out;
}

namespace {

void checkMeshContacts(const GraspProblem& p, const SynthesisResult& r,
                       std::vector<PropertyFailure>& out) {
  const auto* mesh = dynamic_cast<const MeshSurface*>(p.object.get());
  if (!mesh) return;
  for (std::size_t i = 0; i < r.solutions.size(); ++i) {
    const GraspSolution& s = r.solutions[i];
    if (!s.feasible) continue;
    for (std::size_t k = 0; k < s.contacts.size() && k < p.contacts.size(); ++k) {
      const auto patch = static_cast<std::size_t>(p.contacts[k].patch);
      const double radius = mesh->spec().regions.at(patch).radius;
      // docs/objects.md: every contact within 2% of its region's radius of the mesh and
      // within 0.15 rad of the mesh normal.
      const MeshContactCheck c = checkMeshContact(*mesh->field(), s.contacts[k].point,
                                                  s.contacts[k].normal, 0.02 * radius, 0.15);
      if (!c.ok)
        add(out, kMeshContact,
            "solution " + std::to_string(i) + " contact " + std::to_string(k) + ": " +
                num(c.distance) + " from the mesh (tolerance " + num(0.02 * radius) + "), normal " +
                num(c.normal_angle) + " rad off");
    }
  }
}

/// Open findings, recognised by their signature so that a long run keeps looking for new ones
/// (docs/fuzzing.md, "Open findings"): a signature sets `f.known` to the finding's id. Each
/// entry goes when its fix lands. None is open (F12, the last, no longer reproduces).
void classifyKnown(const GraspProblem&, const SynthesisResult&, std::vector<PropertyFailure>&) {}

std::string resultLine(const SynthesisResult& r) {
  int feasible = 0;
  for (const GraspSolution& s : r.solutions) feasible += s.feasible;
  if (feasible) return std::to_string(feasible) + " feasible";
  std::string line = "infeasible";
  if (r.stats.rejected_for_clearance)
    line += ", " + std::to_string(r.stats.rejected_for_clearance) + " rejected for clearance";
  if (r.diagnosis.ran) {
    line += " (";
    for (std::size_t i = 0; i < r.diagnosis.blocking.size(); ++i)
      line += (i ? ", " : "") + r.diagnosis.blocking[i];
    line += r.diagnosis.blocking.empty() ? "nothing relaxes it)" : ")";
  }
  return line;
}

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

}  // namespace

CheckOutcome checkProblem(const fs::path& problem_file, const CheckOptions& options) {
  CheckOutcome o;
  const ProblemSearchPaths search{{options.repo_root}};
  GraspProblem p;
  try {
    p = readProblemFile(problem_file, plugin::defaultHandRegistry(), search);
  } catch (const std::exception& e) {
    add(o.failures, kRejected, e.what());
    return o;
  }
  o.accepted = true;
  SynthesisOptions so;
  so.diagnose_infeasible = options.diagnose;
  // No time bound on the diagnosis: its sentences are checked, and two runs are compared.
  so.diagnosis_max_seconds = 1e9;
  SynthesisResult r;
  std::string text;
  const fs::path solution = problem_file.parent_path() / "solution.json";
  try {
    p.solver.threads = 1;
    r = synthesizeGrasps(p, so);
    text = serializeSolution(p, r, options.repo_root);
    writeText(solution, text);
  } catch (const std::exception& e) {
    add(o.failures, kException, std::string(e.what()));
    return o;
  } catch (...) {
    add(o.failures, kException, "an exception that is not a std::exception");
    return o;
  }
  o.solved = true;
  o.result = resultLine(r);
  for (const GraspSolution& s : r.solutions) o.feasible_grasps += s.feasible;
  o.diagnosed = r.diagnosis.ran;
  try {
    for (PropertyFailure& f : checkSolutionText(text, solution, options.repo_root))
      o.failures.push_back(std::move(f));
    checkMeshContacts(p, r, o.failures);
    classifyKnown(p, r, o.failures);
  } catch (const std::exception& e) {
    add(o.failures, kException, std::string("while checking: ") + e.what());
  }
  if (options.determinism) {
    try {
      GraspProblem p2 = p;
      p2.solver.threads = 2;
      const SynthesisResult r2 = synthesizeGrasps(p2, so);
      const std::string text2 = serializeSolution(p2, r2, options.repo_root);
      writeText(problem_file.parent_path() / "solution-2threads.json", text2);
      const std::string d = firstDifference(Json::parse(text), Json::parse(text2));
      if (!d.empty()) add(o.failures, kDeterminism, "1 thread vs 2 threads differ at " + d);
      o.compared = true;
    } catch (const std::exception& e) {
      add(o.failures, kException, std::string("on 2 threads: ") + e.what());
    }
  }
  return o;
}

Json toJson(const CheckOutcome& o) {
  Json f = Json::array();
  for (const PropertyFailure& x : o.failures)
    f.push_back({{"property", x.property}, {"detail", x.detail}, {"known", x.known}});
  return {{"accepted", o.accepted},
          {"solved", o.solved},
          {"feasible_grasps", o.feasible_grasps},
          {"diagnosed", o.diagnosed},
          {"compared", o.compared},
          {"result", o.result},
          {"failures", f}};
}

CheckOutcome outcomeFromJson(const Json& j) {
  CheckOutcome o;
  o.accepted = j.at("accepted");
  o.solved = j.at("solved");
  o.feasible_grasps = j.at("feasible_grasps");
  o.diagnosed = j.at("diagnosed");
  o.compared = j.at("compared");
  o.result = j.at("result");
  for (const Json& f : j.at("failures"))
    o.failures.push_back({f.at("property"), f.at("detail"), f.value("known", "")});
  return o;
}

}  // namespace prehensile::property
