#pragma once
// Every field of a synthesis result, compared exactly (NaN equal to NaN): what a round trip
// through a solution file or a session must keep. The field counts below fail to compile when
// a struct gains a field, so that it is added to the solution writer and reader
// (core/src/io/solution_file.cpp: solutionJson and SolutionReader) and compared here.

#include <Eigen/Core>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "prehensile/core/optim/grasp_solution.hpp"

namespace prehensile::test_support {

namespace field_count {

// Converts to any member type, so that T{Any{}, ...} tells how many members an aggregate has.
struct Any {
  template <typename T>
  operator T() const;
};

template <typename T, typename... A>
constexpr std::size_t of() {
  if constexpr (requires { T{A{}..., Any{}}; }) {
    return of<T, A..., Any>();
  } else {
    return sizeof...(A);
  }
}

}  // namespace field_count

static_assert(field_count::of<GraspSolution>() == 22,
              "GraspSolution changed: write and read the field in core/src/io/solution_file.cpp, "
              "then compare it in resultDifferences()");
static_assert(field_count::of<SolvedContact>() == 15,
              "SolvedContact changed: write and read the field in core/src/io/solution_file.cpp, "
              "then compare it in resultDifferences()");
static_assert(field_count::of<ConstraintViolation>() == 3, "ConstraintViolation changed");
static_assert(field_count::of<SynthesisStats>() == 10,
              "SynthesisStats changed: write and read the field in core/src/io/solution_file.cpp, "
              "then compare it in resultDifferences()");
static_assert(field_count::of<InfeasibilityDiagnosis>() == 8,
              "InfeasibilityDiagnosis changed: write and read the field in "
              "core/src/io/solution_file.cpp, then compare it in resultDifferences()");
static_assert(field_count::of<SynthesisResult>() == 5, "SynthesisResult changed");

namespace detail {

class Differences {
 public:
  // Numbers bit for bit, NaN equal to NaN; vectors and matrices entry by entry.
  template <typename T>
  void check(const std::string& name, const T& a, const T& b) {
    bool equal = false;
    if constexpr (std::is_floating_point_v<T>) {
      equal = same(a, b);
    } else if constexpr (std::is_base_of_v<Eigen::MatrixBase<T>, T>) {
      equal = a.rows() == b.rows() && a.cols() == b.cols();
      for (Eigen::Index r = 0; equal && r < a.rows(); ++r)
        for (Eigen::Index c = 0; equal && c < a.cols(); ++c) equal = same(a(r, c), b(r, c));
    } else {
      equal = a == b;
    }
    if (!equal) out_.push_back(name);
  }
  std::vector<std::string> take() { return std::move(out_); }

 private:
  static bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

  std::vector<std::string> out_;
};

inline void compare(Differences& d, const std::string& at, const SolvedContact& a,
                    const SolvedContact& b) {
  d.check(at + "finger", a.finger, b.finger);
  d.check(at + "site", a.site, b.site);
  d.check(at + "link", a.link, b.link);
  d.check(at + "p_T", a.p_T, b.p_T);
  d.check(at + "n_T", a.n_T, b.n_T);
  d.check(at + "gamma", a.gamma, b.gamma);
  d.check(at + "gamma_size", a.gamma_size, b.gamma_size);
  d.check(at + "beta", a.beta, b.beta);
  d.check(at + "beta_size", a.beta_size, b.beta_size);
  d.check(at + "point", a.point, b.point);
  d.check(at + "normal", a.normal, b.normal);
  d.check(at + "point_touching", a.point_touching, b.point_touching);
  d.check(at + "point_grasping", a.point_grasping, b.point_grasping);
  d.check(at + "force", a.force, b.force);
  d.check(at + "moment", a.moment, b.moment);
}

inline void compare(Differences& d, const std::string& at, const GraspSolution& a,
                    const GraspSolution& b) {
  d.check(at + "feasible", a.feasible, b.feasible);
  d.check(at + "energy", a.energy, b.energy);
  d.check(at + "max_violation", a.max_violation, b.max_violation);
  d.check(at + "violations.size", a.violations.size(), b.violations.size());
  for (std::size_t i = 0; i < a.violations.size() && i < b.violations.size(); ++i) {
    const std::string v = at + "violations." + std::to_string(i) + ".";
    d.check(v + "group", a.violations[i].group, b.violations[i].group);
    d.check(v + "value", a.violations[i].value, b.violations[i].value);
    d.check(v + "detail", a.violations[i].detail, b.violations[i].detail);
  }
  d.check(at + "X_WP", Eigen::Matrix4d(a.X_WP.matrix()), Eigen::Matrix4d(b.X_WP.matrix()));
  d.check(at + "q_touching", a.q_touching, b.q_touching);
  d.check(at + "q_grasping", a.q_grasping, b.q_grasping);
  d.check(at + "q_reference", a.q_reference, b.q_reference);
  d.check(at + "synergy_z", a.synergy_z, b.synergy_z);
  d.check(at + "torques", a.torques, b.torques);
  d.check(at + "clearance", a.clearance, b.clearance);
  d.check(at + "clearance_grasping", a.clearance_grasping, b.clearance_grasping);
  d.check(at + "clearance_finger_finger", a.clearance_finger_finger, b.clearance_finger_finger);
  d.check(at + "clearance_finger_palm", a.clearance_finger_palm, b.clearance_finger_palm);
  d.check(at + "contacts.size", a.contacts.size(), b.contacts.size());
  for (std::size_t i = 0; i < a.contacts.size() && i < b.contacts.size(); ++i)
    compare(d, at + "contacts." + std::to_string(i) + ".", a.contacts[i], b.contacts[i]);
  d.check(at + "iterations", a.iterations, b.iterations);
  d.check(at + "stop_reason", a.stop_reason, b.stop_reason);
  d.check(at + "solve_time_ms", a.solve_time_ms, b.solve_time_ms);
  d.check(at + "start_index", a.start_index, b.start_index);
  d.check(at + "symmetric_copy_of", a.symmetric_copy_of, b.symmetric_copy_of);
  d.check(at + "y", a.y, b.y);
  d.check(at + "y_palm_base", a.y_palm_base, b.y_palm_base);
}

}  // namespace detail

/// The fields in which two results differ, named like "solutions.1.contacts.0.force"; empty
/// when they are the same.
inline std::vector<std::string> resultDifferences(const SynthesisResult& a,
                                                  const SynthesisResult& b) {
  detail::Differences d;
  d.check("solutions.size", a.solutions.size(), b.solutions.size());
  for (std::size_t i = 0; i < a.solutions.size() && i < b.solutions.size(); ++i)
    detail::compare(d, "solutions." + std::to_string(i) + ".", a.solutions[i], b.solutions[i]);
  const SynthesisStats &s = a.stats, &t = b.stats;
  d.check("stats.starts", s.starts, t.starts);
  d.check("stats.feasible", s.feasible, t.feasible);
  d.check("stats.distinct", s.distinct, t.distinct);
  d.check("stats.wall_time_ms", s.wall_time_ms, t.wall_time_ms);
  d.check("stats.threads", s.threads, t.threads);
  d.check("stats.seed", s.seed, t.seed);
  d.check("stats.cancelled", s.cancelled, t.cancelled);
  d.check("stats.rejected_for_clearance", s.rejected_for_clearance, t.rejected_for_clearance);
  d.check("stats.stopped_by_budget", s.stopped_by_budget, t.stopped_by_budget);
  d.check("stats.symmetric_copies", s.symmetric_copies, t.symmetric_copies);
  d.check("has_best_infeasible", a.has_best_infeasible, b.has_best_infeasible);
  if (a.has_best_infeasible && b.has_best_infeasible)
    detail::compare(d, "best_infeasible.", a.best_infeasible, b.best_infeasible);
  const InfeasibilityDiagnosis &x = a.diagnosis, &y = b.diagnosis;
  d.check("diagnosis.ran", x.ran, y.ran);
  d.check("diagnosis.blocking", x.blocking, y.blocking);
  d.check("diagnosis.torque_min_tested", x.torque_min_tested, y.torque_min_tested);
  d.check("diagnosis.torque_min_fraction", x.torque_min_fraction, y.torque_min_fraction);
  d.check("diagnosis.smallest_torque", x.smallest_torque, y.smallest_torque);
  d.check("diagnosis.smallest_torque_min", x.smallest_torque_min, y.smallest_torque_min);
  d.check("diagnosis.missed_feasible", x.missed_feasible, y.missed_feasible);
  d.check("diagnosis.summary", x.summary, y.summary);
  return d.take();
}

/// A result whose every field holds a value that is not its default, from a solved `result`
/// with at least two feasible grasps (@pre): the second marked a symmetric copy of the first, one
/// self-clearance +infinity (no such pair) and one NaN (not computed), a best infeasible
/// attempt with violations, a diagnosis and distinct statistics. A field a round trip drops
/// or mixes up then shows.
inline SynthesisResult withEveryFieldSet(SynthesisResult result) {
  result.solutions.resize(2);
  GraspSolution& copy = result.solutions[1];
  copy.symmetric_copy_of = 0;
  copy.clearance_finger_finger = std::numeric_limits<double>::infinity();
  copy.clearance_finger_palm = std::numeric_limits<double>::quiet_NaN();
  copy.stop_reason = StopReason::kTimeLimit;
  copy.violations.push_back({"torque min (16)", 0.25, "joint j: |tau| = 0.75 < 1"});
  if (!copy.contacts.empty()) {
    copy.contacts[0].beta_size = 2;
    copy.contacts[0].beta = {0.125, -0.25};
  }
  GraspSolution best = result.solutions[0];
  best.feasible = false;
  best.energy = std::numeric_limits<double>::quiet_NaN();
  best.stop_reason = StopReason::kIterationLimit;
  best.violations.push_back({"friction (10)", 1.5e-3, "contact 1"});
  best.start_index = 7;
  result.has_best_infeasible = true;
  result.best_infeasible = best;
  SynthesisStats& st = result.stats;
  st = {.starts = 3,
        .feasible = 2,
        .distinct = 2,
        .wall_time_ms = 12.5,
        .threads = 2,
        .seed = 11,
        .cancelled = true,
        .rejected_for_clearance = 4,
        .stopped_by_budget = 5,
        .symmetric_copies = 1};
  InfeasibilityDiagnosis& d = result.diagnosis;
  d.ran = true;
  d.blocking = {"torque min (16)", "friction (10)"};
  d.torque_min_tested = true;
  d.torque_min_fraction = 0.625;
  d.smallest_torque = 0.5;
  d.smallest_torque_min = 0.8;
  d.missed_feasible = true;
  d.summary = "feasible once relaxed: torque min (16)";
  return result;
}

}  // namespace prehensile::test_support
