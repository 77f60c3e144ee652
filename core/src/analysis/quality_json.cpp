#include "analysis/quality_json.hpp"

#include <limits>

namespace prehensile::analysis {

using internal::Json;
using internal::Pointer;

Json qualityJson(const GraspQuality& q) {
  Json j;
  j["epsilon"] = internal::numberJson(q.epsilon);
  j["volume"] = internal::numberJson(q.volume);
  j["force_closure"] = q.force_closure;
  j["grasp_matrix_min_singular_value"] = internal::numberJson(q.grasp_matrix_min_singular_value);
  j["stiffness"] = internal::matrixJson(q.stiffness);
  j["stiffness_eigenvalues"] = internal::vectorJson(q.stiffness_eigenvalues);
  j["cone_edges"] = q.cone_edges;
  j["torque_length"] = internal::numberJson(q.torque_length);
  j["torque_length_source"] = q.torque_length_source;
  j["wrench_space"] = q.wrench_dim == 6 ? "L1 union, 6-D (force, moment / torque_length)"
                                        : "L1 union, 3-D (fx, fy, mz / torque_length)";
  if (q.robustness) {
    const RobustnessResult& r = *q.robustness;
    j["robustness"] = {{"fraction", internal::numberJson(r.fraction)},
                       {"samples", r.samples},
                       {"prehensile", r.prehensile},
                       {"not_converged", r.not_converged},
                       {"position_spread", internal::numberJson(r.position_spread)},
                       {"angle_spread", internal::numberJson(r.angle_spread)},
                       {"seed", r.seed},
                       {"mean_residual_wrench", internal::numberJson(r.mean_residual_wrench)}};
  }
  // No timing here: the same grasp must serialise to the same text (files are compared and
  // round-tripped); solve and batch report the time on the terminal instead.
  return j;
}

GraspQuality readQualityJson(const Json& j, const Pointer& at, const internal::JsonReader& r) {
  if (!j.is_object()) r.failValue(at, "a quality object", j);
  GraspQuality q;
  const auto num = [&](const char* key) {
    return r.number(r.member(j, at, key, "a number"), at / key, true);
  };
  q.epsilon = num("epsilon");
  q.volume = num("volume");
  q.force_closure =
      r.boolean(r.member(j, at, "force_closure", "true or false"), at / "force_closure");
  q.grasp_matrix_min_singular_value = num("grasp_matrix_min_singular_value");
  q.stiffness_eigenvalues =
      r.vector(r.member(j, at, "stiffness_eigenvalues", "an array of numbers"),
               at / "stiffness_eigenvalues");
  const int dim = static_cast<int>(q.stiffness_eigenvalues.size());
  if (dim != 3 && dim != 6)
    r.failValue(at / "stiffness_eigenvalues", "3 or 6 eigenvalues", j["stiffness_eigenvalues"]);
  q.wrench_dim = dim;
  q.stiffness =
      r.matrix(r.member(j, at, "stiffness", "a square matrix"), at / "stiffness", dim, dim);
  q.cone_edges = static_cast<int>(
      r.integer(r.member(j, at, "cone_edges", "a whole number"), at / "cone_edges", 1, 1 << 20));
  q.torque_length = num("torque_length");
  if (j.contains("torque_length_source"))
    q.torque_length_source = r.string(j["torque_length_source"], at / "torque_length_source");
  if (j.contains("robustness")) {
    const Json& rj = j["robustness"];
    const Pointer rat = at / "robustness";
    if (!rj.is_object()) r.failValue(rat, "an object", rj);
    RobustnessResult rr;
    rr.fraction = r.number(r.member(rj, rat, "fraction", "a number"), rat / "fraction");
    const auto count = [&](const char* key, int& out) {
      if (rj.contains(key)) out = static_cast<int>(r.integer(rj[key], rat / key, 0, 1 << 30));
    };
    count("samples", rr.samples);
    count("prehensile", rr.prehensile);
    count("not_converged", rr.not_converged);
    if (rj.contains("position_spread"))
      rr.position_spread = r.number(rj["position_spread"], rat / "position_spread");
    if (rj.contains("angle_spread"))
      rr.angle_spread = r.number(rj["angle_spread"], rat / "angle_spread");
    if (rj.contains("seed")) {
      rr.seed = static_cast<std::uint64_t>(
          r.integer(rj["seed"], rat / "seed", 0, std::numeric_limits<long long>::max()));
    }
    if (rj.contains("mean_residual_wrench"))
      rr.mean_residual_wrench =
          r.number(rj["mean_residual_wrench"], rat / "mean_residual_wrench", true);
    q.robustness = rr;
  }
  if (j.contains("compute_time_ms"))
    q.compute_time_ms = r.number(j["compute_time_ms"], at / "compute_time_ms", true);
  return q;
}

}  // namespace prehensile::analysis
