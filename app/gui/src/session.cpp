#include "session.hpp"

#include <QSaveFile>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace prehensile::gui {

namespace fs = std::filesystem;
using Json = nlohmann::json;

namespace {

// Non-finite numbers (the energy of a failed start) are not JSON: null stands for NaN.
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }
double number(const Json& j) {
  return j.is_null() ? std::numeric_limits<double>::quiet_NaN() : j.get<double>();
}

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

template <typename Derived>
Json vec(const Eigen::MatrixBase<Derived>& v) {
  Json a = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(number(v(i)));
  return a;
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

Json contactJson(const SolvedContact& c) {
  return {{"finger", c.finger},
          {"link", c.link},
          {"p_T", vec(c.p_T)},
          {"n_T", vec(c.n_T)},
          {"gamma", vec(c.gamma)},
          {"gamma_size", c.gamma_size},
          {"beta", vec(c.beta)},
          {"beta_size", c.beta_size},
          {"point", vec(c.point)},
          {"normal", vec(c.normal)},
          {"point_touching", vec(c.point_touching)},
          {"point_grasping", vec(c.point_grasping)},
          {"force", vec(c.force)},
          {"moment", vec(c.moment)}};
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

Json solutionJson(const GraspSolution& s) {
  Json contacts = Json::array();
  for (const auto& c : s.contacts) contacts.push_back(contactJson(c));
  Json violations = Json::array();
  for (const auto& v : s.violations) {
    violations.push_back({{"group", v.group}, {"value", number(v.value)}, {"detail", v.detail}});
  }
  const Eigen::Matrix4d pose = s.X_WP.matrix();
  return {{"feasible", s.feasible},
          {"energy", number(s.energy)},
          {"max_violation", number(s.max_violation)},
          {"violations", violations},
          {"palm_pose", vec(pose.reshaped())},
          {"q_touching", vec(s.q_touching)},
          {"q_grasping", vec(s.q_grasping)},
          {"q_reference", vec(s.q_reference)},
          {"torques", vec(s.torques)},
          {"clearance", number(s.clearance)},
          {"clearance_grasping", number(s.clearance_grasping)},
          {"clearance_finger_finger", number(s.clearance_finger_finger)},
          {"clearance_finger_palm", number(s.clearance_finger_palm)},
          {"contacts", contacts},
          {"iterations", s.iterations},
          {"stop_reason", toString(s.stop_reason)},
          {"solve_time_ms", number(s.solve_time_ms)},
          {"start_index", s.start_index},
          {"symmetric_copy_of", s.symmetric_copy_of},
          {"y", vec(s.y)}};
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

Json resultJson(const SynthesisResult& r) {
  Json solutions = Json::array();
  for (const auto& s : r.solutions) solutions.push_back(solutionJson(s));
  const SynthesisStats& st = r.stats;
  Json j = {{"solutions", solutions},
            {"stats",
             {{"starts", st.starts},
              {"feasible", st.feasible},
              {"distinct", st.distinct},
              {"wall_time_ms", number(st.wall_time_ms)},
              {"threads", st.threads},
              {"seed", st.seed},
              {"cancelled", st.cancelled},
              {"rejected_for_clearance", st.rejected_for_clearance},
              {"stopped_by_budget", st.stopped_by_budget},
              {"symmetric_copies", st.symmetric_copies}}},
            {"has_best_infeasible", r.has_best_infeasible}};
  if (r.has_best_infeasible) j["best_infeasible"] = solutionJson(r.best_infeasible);
  const InfeasibilityDiagnosis& d = r.diagnosis;
  j["diagnosis"] = {{"ran", d.ran},
                    {"blocking", d.blocking},
                    {"torque_min_tested", d.torque_min_tested},
                    {"torque_min_fraction", number(d.torque_min_fraction)},
                    {"smallest_torque", number(d.smallest_torque)},
                    {"summary", d.summary}};
  return j;
}

SynthesisResult resultFrom(const Json& j) {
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
  r.diagnosis.blocking = d.at("blocking").get<std::vector<std::string>>();
  r.diagnosis.torque_min_tested = d.at("torque_min_tested").get<bool>();
  r.diagnosis.torque_min_fraction = number(d.at("torque_min_fraction"));
  r.diagnosis.smallest_torque = number(d.at("smallest_torque"));
  r.diagnosis.summary = d.at("summary").get<std::string>();
  return r;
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
  if (session.has_result) j["results"] = resultJson(session.result);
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
  if (!j.is_object() || j.value("format", std::string()) != kSessionFormat) {
    throw std::runtime_error(where + "expected a session file (\"format\": \"" +
                             std::string(kSessionFormat) + "\")");
  }
  if (!j.contains("problem")) throw std::runtime_error(where + "/problem is missing");
  Session session;
  // parseProblem names `origin` in its own messages and resolves the hand beside it.
  session.problem = parseProblem(j["problem"].dump(), origin, hands, search);
  try {
    if (j.contains("results")) {
      session.result = resultFrom(j["results"]);
      session.has_result = true;
    }
    session.selected = j.contains("selected") ? integer(j["selected"], "selected", -1) : -1;
  } catch (const Json::exception& e) {
    throw std::runtime_error(where + "/results: " + e.what());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(where + "/results: " + e.what());
  }
  const int dofs = session.problem.hand->dofCount();
  for (const GraspSolution* s : listedSolutions(session.result)) {
    if (s->q_touching.size() != dofs || s->q_grasping.size() != dofs ||
        s->q_reference.size() != dofs || s->torques.size() != dofs) {
      throw std::runtime_error(where + "/results: joint vectors do not match the hand's " +
                               std::to_string(dofs) + " dofs");
    }
    for (const SolvedContact& c : s->contacts) {
      if (c.finger >= session.problem.hand->fingerCount()) {
        throw std::runtime_error(where + "/results: a contact names finger " +
                                 std::to_string(c.finger) + ", but the hand has " +
                                 std::to_string(session.problem.hand->fingerCount()));
      }
    }
  }
  const int listed = static_cast<int>(listedSolutions(session.result).size());
  if (session.selected < -1 || session.selected >= listed) session.selected = -1;
  return session;
}

std::string sniffFileKind(const fs::path& path) {
  try {
    const Json j = Json::parse(readTextFile(path));
    const std::string format = j.is_object() ? j.value("format", std::string()) : std::string();
    if (format == kSessionFormat) return "session";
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
