#include "session.hpp"

#include <QSaveFile>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "prehensile/core/io/solution_file.hpp"

namespace prehensile::gui {

namespace fs = std::filesystem;
// Ordered, so that the embedded problem and results keep their files' field order.
using Json = nlohmann::ordered_json;

namespace {

// A whole number in [lo, hi]. nlohmann's get<int>() of 1e95 is undefined behaviour and of
// 2.5 a silent truncation, so a hand-edited session could smuggle either in.
int integer(const Json& j, const char* field, long long lo = std::numeric_limits<int>::min(),
            long long hi = std::numeric_limits<int>::max()) {
  bool ok = j.is_number_integer();
  long long v = 0;
  if (ok && j.is_number_unsigned()) {
    const unsigned long long u = j.get<unsigned long long>();
    ok = u <= static_cast<unsigned long long>(hi);
    v = ok ? static_cast<long long>(u) : 0;
  } else if (ok) {
    v = j.get<long long>();
  }
  if (!ok || v < lo || v > hi) {
    throw std::runtime_error(std::string(field) + ": expected a whole number from " +
                             std::to_string(lo) + " to " + std::to_string(hi) + ", got " +
                             j.dump());
  }
  return static_cast<int>(v);
}

// Sessions of the first format (prehensile-session/1) hold results in a layout of their own,
// which the workbench wrote before sessions embedded the solution writer's result set. They
// are still read (files on users' disks), never written.

// null stands for NaN (non-finite numbers are not JSON).
double number(const Json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

Eigen::VectorXd vecX(const Json& j) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) v(static_cast<Eigen::Index>(i)) = number(j[i]);
  return v;
}
template <int N>
Eigen::Matrix<double, N, 1> vecN(const Json& j) {
  if (j.size() != N) throw std::runtime_error("expected " + std::to_string(N) + " numbers");
  Eigen::Matrix<double, N, 1> v;
  for (int i = 0; i < N; ++i) v(i) = number(j[static_cast<std::size_t>(i)]);
  return v;
}

SolvedContact contactFrom(const Json& j) {
  SolvedContact c;
  c.finger = integer(j.at("finger"), "finger", 0);
  c.link = integer(j.at("link"), "link", -1);
  c.p_T = vecN<3>(j.at("p_T"));
  c.n_T = vecN<3>(j.at("n_T"));
  c.gamma = vecN<2>(j.at("gamma"));
  c.gamma_size = integer(j.at("gamma_size"), "gamma_size", 0, 2);
  c.beta = vecN<2>(j.at("beta"));
  c.beta_size = integer(j.at("beta_size"), "beta_size", 0, 2);
  c.point = vecN<3>(j.at("point"));
  c.normal = vecN<3>(j.at("normal"));
  c.point_touching = vecN<3>(j.at("point_touching"));
  c.point_grasping = vecN<3>(j.at("point_grasping"));
  c.force = vecN<3>(j.at("force"));
  c.moment = vecN<3>(j.at("moment"));
  return c;
}

GraspSolution solutionFrom(const Json& j) {
  GraspSolution s;
  s.feasible = j.at("feasible").get<bool>();
  s.energy = number(j.at("energy"));
  s.max_violation = number(j.at("max_violation"));
  for (const auto& v : j.at("violations")) {
    s.violations.push_back({v.at("group").get<std::string>(), number(v.at("value")),
                            v.at("detail").get<std::string>()});
  }
  const Json& pose = j.at("palm_pose");
  if (pose.size() != 16) throw std::runtime_error("palm_pose: expected 16 numbers");
  s.X_WP.matrix() = vecX(pose).reshaped(4, 4);
  s.q_touching = vecX(j.at("q_touching"));
  s.q_grasping = vecX(j.at("q_grasping"));
  s.q_reference = vecX(j.at("q_reference"));
  s.torques = vecX(j.at("torques"));
  s.clearance = number(j.at("clearance"));
  s.clearance_grasping = number(j.at("clearance_grasping"));
  // Sessions saved before the self-clearances were kept have none: not computed.
  if (j.contains("clearance_finger_finger"))
    s.clearance_finger_finger = number(j.at("clearance_finger_finger"));
  if (j.contains("clearance_finger_palm"))
    s.clearance_finger_palm = number(j.at("clearance_finger_palm"));
  for (const auto& c : j.at("contacts")) s.contacts.push_back(contactFrom(c));
  s.iterations = integer(j.at("iterations"), "iterations", 0);
  // Sessions saved before the stop reason was kept have none: the optimiser converged.
  if (j.contains("stop_reason") &&
      !parseStopReason(j.at("stop_reason").get<std::string>(), s.stop_reason))
    throw std::runtime_error("stop_reason: expected one of the solution file's stop reasons");
  s.solve_time_ms = number(j.at("solve_time_ms"));
  s.start_index = integer(j.at("start_index"), "start_index", -1);
  if (j.contains("symmetric_copy_of"))
    s.symmetric_copy_of = integer(j.at("symmetric_copy_of"), "symmetric_copy_of", -1);
  s.y = vecX(j.at("y"));
  return s;
}

SynthesisResult legacyResultFrom(const Json& j) {
  SynthesisResult r;
  for (const auto& s : j.at("solutions")) r.solutions.push_back(solutionFrom(s));
  const Json& st = j.at("stats");
  r.stats.starts = integer(st.at("starts"), "stats/starts", 0);
  r.stats.feasible = integer(st.at("feasible"), "stats/feasible", 0);
  r.stats.distinct = integer(st.at("distinct"), "stats/distinct", 0);
  r.stats.wall_time_ms = number(st.at("wall_time_ms"));
  r.stats.threads = integer(st.at("threads"), "stats/threads", 0);
  r.stats.seed = st.at("seed").get<unsigned long long>();
  r.stats.cancelled = st.at("cancelled").get<bool>();
  if (st.contains("rejected_for_clearance"))
    r.stats.rejected_for_clearance =
        integer(st.at("rejected_for_clearance"), "stats/rejected_for_clearance", 0);
  if (st.contains("stopped_by_budget"))
    r.stats.stopped_by_budget = integer(st.at("stopped_by_budget"), "stats/stopped_by_budget", 0);
  if (st.contains("symmetric_copies"))
    r.stats.symmetric_copies = integer(st.at("symmetric_copies"), "stats/symmetric_copies", 0);
  r.has_best_infeasible = j.at("has_best_infeasible").get<bool>();
  if (r.has_best_infeasible) r.best_infeasible = solutionFrom(j.at("best_infeasible"));
  const Json& d = j.at("diagnosis");
  r.diagnosis.ran = d.at("ran").get<bool>();
  if (!r.diagnosis.ran) return r;  // the other fields meant nothing
  r.diagnosis.blocking = d.at("blocking").get<std::vector<std::string>>();
  r.diagnosis.torque_min_tested = d.at("torque_min_tested").get<bool>();
  r.diagnosis.torque_min_fraction = number(d.at("torque_min_fraction"));
  r.diagnosis.smallest_torque = number(d.at("smallest_torque"));
  r.diagnosis.summary = d.at("summary").get<std::string>();
  return r;
}

// The results of a prehensile-session/1 file, checked against the problem's hand.
SynthesisResult legacyResults(const Json& j, const std::string& where,
                              const GraspProblem& problem) {
  SynthesisResult result;
  try {
    result = legacyResultFrom(j);
  } catch (const Json::exception& e) {
    throw std::runtime_error(where + "/results: " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where + "/results: " + e.what());
  }
  const int dofs = problem.hand->dofCount();
  for (const GraspSolution* s : listedSolutions(result)) {
    if (s->q_touching.size() != dofs || s->q_grasping.size() != dofs ||
        s->q_reference.size() != dofs || s->torques.size() != dofs) {
      throw std::runtime_error(where + "/results: joint vectors do not match the hand's " +
                               std::to_string(dofs) + " dofs");
    }
    for (const SolvedContact& c : s->contacts) {
      if (c.finger >= problem.hand->fingerCount()) {
        throw std::runtime_error(where + "/results: a contact names finger " +
                                 std::to_string(c.finger) + ", but the hand has " +
                                 std::to_string(problem.hand->fingerCount()));
      }
    }
  }
  return result;
}

}  // namespace

std::vector<const GraspSolution*> listedSolutions(const SynthesisResult& result) {
  std::vector<const GraspSolution*> list;
  for (const auto& s : result.solutions) list.push_back(&s);
  if (list.empty() && result.has_best_infeasible) list.push_back(&result.best_infeasible);
  return list;
}

std::string serializeSession(const Session& session, const fs::path& session_path,
                             const plugin::HandRegistry& hands) {
  GraspProblem problem = session.problem;
  problem.source_path = session_path;  // hand path written relative to the session's folder
  Json j;
  j["format"] = kSessionFormat;
  j["problem"] = Json::parse(serializeProblem(problem, hands));
  if (session.has_result) j["results"] = Json::parse(serializeResultSet(problem, session.result));
  j["selected"] = session.selected;
  return j.dump(1) + "\n";
}

Session parseSession(const std::string& text, const fs::path& origin,
                     const plugin::HandRegistry& hands, const ProblemSearchPaths& search) {
  const std::string where = origin.string() + ": ";
  Json j;
  try {
    j = Json::parse(text);
  } catch (const Json::parse_error& e) {
    throw std::runtime_error(where + "invalid JSON: " + e.what());
  }
  const std::string format = j.is_object() ? j.value("format", std::string()) : std::string();
  const bool legacy = format == kLegacySessionFormat;
  if (format != kSessionFormat && !legacy) {
    throw std::runtime_error(where + "expected a session file (\"format\": \"" +
                             std::string(kSessionFormat) + "\" or \"" + kLegacySessionFormat +
                             "\")");
  }
  if (!j.contains("problem")) throw std::runtime_error(where + "/problem is missing");
  Session session;
  // parseProblem names `origin` in its own messages and resolves the hand beside it.
  session.problem = parseProblem(j["problem"].dump(), origin, hands, search);
  if (j.contains("results")) {
    // The solution file's reader checks the results against the hand and names the field.
    session.result = legacy
                         ? legacyResults(j["results"], where, session.problem)
                         : parseResultSet(j["results"].dump(), origin, session.problem, "/results");
    session.has_result = true;
  }
  try {
    session.selected = j.contains("selected") ? integer(j["selected"], "selected", -1) : -1;
  } catch (const Json::exception& e) {
    throw std::runtime_error(where + "/selected: " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where + "/" + e.what());
  }
  const int listed = static_cast<int>(listedSolutions(session.result).size());
  if (session.selected < -1 || session.selected >= listed) session.selected = -1;
  return session;
}

std::string sniffFileKind(const fs::path& path) {
  try {
    const Json j = Json::parse(readTextFile(path));
    const std::string format = j.is_object() ? j.value("format", std::string()) : std::string();
    if (format == kSessionFormat || format == kLegacySessionFormat) return "session";
    if (format.starts_with("prehensile-problem/")) return "problem";
  } catch (const std::exception&) {
  }
  return {};
}

std::string readTextFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path.string() + ": cannot open for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void writeTextFileAtomically(const QString& path, const std::string& text) {
  QSaveFile file(path);
  if (!file.open(QIODevice::WriteOnly)) {
    throw std::runtime_error(path.toStdString() + ": " + file.errorString().toStdString());
  }
  file.write(text.data(), static_cast<qint64>(text.size()));
  if (!file.commit()) {
    throw std::runtime_error(path.toStdString() + ": " + file.errorString().toStdString());
  }
}

}  // namespace prehensile::gui
