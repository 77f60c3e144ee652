// The Python module `prehensile`: problems, hands, the multi-start solve, solution files and
// pictures, with numpy arrays for every vector. A thin layer over the core and the renderer;
// the signatures and docstrings are mirrored in prehensile.pyi.
#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <filesystem>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "prehensile/core/analysis/grasp_quality.hpp"
#include "prehensile/core/analysis/quality_file.hpp"
#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "prehensile/core/plugin/hand_registry.hpp"
#ifdef PREHENSILE_HAS_RENDER
#include "prehensile/render/camera.hpp"
#include "prehensile/render/renderer.hpp"
#include "prehensile/render/scene_builder.hpp"
#endif

namespace py = pybind11;
namespace fs = std::filesystem;

namespace prehensile::python {
namespace {

using ProblemPtr = std::shared_ptr<const GraspProblem>;

/// A problem as Python holds it: shared, so that results keep the problem they belong to.
struct Problem {
  ProblemPtr problem;
};

/// One grasp, with the problem it solves (for its quality and its picture).
struct Solution {
  ProblemPtr problem;
  GraspSolution solution;
  std::optional<GraspQuality> quality;  ///< As read from a file, else computed on demand.
};

struct Result {
  ProblemPtr problem;
  SynthesisResult result;
  SolutionQualities qualities;  ///< From a file read back; empty after a solve.
};

std::vector<fs::path> dataDirs() { return plugin::defaultDataDirs(); }

// The hands problems resolve against and hands() lists: the standard registry, scanned on
// first use.
const plugin::HandRegistry& moduleHands() { return plugin::defaultHandRegistry(); }

Problem loadProblem(const fs::path& path) {
  return {std::make_shared<const GraspProblem>(
      readProblemFile(path, moduleHands(), ProblemSearchPaths{dataDirs()}))};
}

Problem problemFromDict(const py::dict& document, const fs::path& base_dir) {
  const std::string text = py::module_::import("json").attr("dumps")(document).cast<std::string>();
  // The origin names the document in messages and anchors its relative paths.
  const fs::path origin = fs::absolute(base_dir) / "<dict>";
  return {std::make_shared<const GraspProblem>(
      parseProblem(text, origin, moduleHands(), ProblemSearchPaths{dataDirs()}))};
}

py::list hands() {
  py::list out;
  const plugin::HandRegistry& registry = moduleHands();
  for (const plugin::HandEntry& e : registry.hands()) {
    py::dict d;
    d["id"] = e.id;
    d["name"] = e.display_name;
    d["version"] = e.version;
    d["description"] = e.description;
    d["source"] = e.source == plugin::HandSource::kPlugin ? "plugin" : "data";
    d["file"] = e.file.string();
    d["fingers"] = e.hand ? e.hand->fingerCount() : 0;
    d["dofs"] = e.hand ? e.hand->dofCount() : 0;
    std::vector<std::string> fingers;
    if (e.hand)
      for (const Finger& f : e.hand->fingers) fingers.push_back(f.name);
    d["finger_names"] = fingers;
    out.append(d);
  }
  return out;
}

Eigen::Matrix4d poseMatrix(const Eigen::Isometry3d& x) { return x.matrix(); }

template <typename F>
Eigen::MatrixXd contactRows(const GraspSolution& s, F field) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(s.contacts.size()), 3);
  for (std::size_t i = 0; i < s.contacts.size(); ++i)
    m.row(static_cast<Eigen::Index>(i)) = field(s.contacts[i]).transpose();
  return m;
}

py::dict qualityDict(const GraspQuality& q) {
  py::dict d;
  d["epsilon"] = q.epsilon;
  d["volume"] = q.volume;
  d["force_closure"] = q.force_closure;
  d["grasp_matrix_min_singular_value"] = q.grasp_matrix_min_singular_value;
  d["torque_length"] = q.torque_length;
  d["stiffness"] = q.stiffness;
  d["stiffness_eigenvalues"] = q.stiffness_eigenvalues;
  d["wrench_dim"] = q.wrench_dim;
  return d;
}

// The solution file's "stats" object, so that the dict has its fields, names and values.
py::dict statsDict(const SynthesisStats& s) {
  return py::module_::import("json").attr("loads")(serializeStats(s));
}

py::dict progressDict(const SynthesisProgress& p) {
  py::dict d;
  d["starts_done"] = p.starts_done;
  d["starts_total"] = p.starts_total;
  d["feasible"] = p.feasible;
  d["best_energy"] = p.best_energy;
  return d;
}

// Runs the search on a worker thread while this one, without the GIL, waits for it; every
// tenth of a second it takes the GIL back to let Python see signals (Ctrl-C cancels the search)
// and to call `progress` with the latest report, so the callback runs on the caller's thread.
Result solve(const Problem& problem, std::optional<int> starts, std::optional<int> threads,
             std::optional<unsigned long long> seed, std::optional<double> max_seconds,
             const py::object& progress, bool diagnose) {
  if (!problem.problem) throw std::invalid_argument("solve: the problem is empty");
  auto p = std::make_shared<GraspProblem>(*problem.problem);
  if (starts) {
    if (*starts < 1 || *starts > 1000000)
      throw std::invalid_argument("solve: starts must be from 1 to 1000000, got " +
                                  std::to_string(*starts));
    p->solver.starts = *starts;
  }
  if (threads) {
    if (*threads < 0 || *threads > 1024)
      throw std::invalid_argument("solve: threads must be from 0 to 1024, got " +
                                  std::to_string(*threads));
    p->solver.threads = *threads;
  }
  if (seed) p->solver.seed = *seed;
  if (max_seconds) {
    if (!(*max_seconds > 0)) throw std::invalid_argument("solve: max_seconds must be positive");
    p->solver.max_seconds_per_start = *max_seconds;
  }
  validate(*p);

  std::mutex mutex;
  std::condition_variable changed;
  bool done = false;
  bool fresh = false;
  SynthesisProgress latest;
  std::atomic<bool> cancel{false};
  SynthesisResult result;
  std::exception_ptr failure;

  SynthesisOptions options;
  options.cancel = &cancel;
  options.diagnose_infeasible = diagnose;
  options.progress = [&](const SynthesisProgress& r) {
    std::lock_guard<std::mutex> lock(mutex);
    latest = r;
    latest.latest_best = nullptr;  // valid during the report only
    fresh = true;
    changed.notify_all();
  };
  std::thread worker([&] {
    try {
      result = synthesizeGrasps(*p, options);
    } catch (...) {
      failure = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex);
    done = true;
    changed.notify_all();
  });

  std::optional<py::error_already_set> interrupted;
  std::optional<py::error_already_set> callback_error;
  for (;;) {
    bool finished = false;
    std::optional<SynthesisProgress> report;
    {
      py::gil_scoped_release release;
      std::unique_lock<std::mutex> lock(mutex);
      changed.wait_for(lock, std::chrono::milliseconds(100), [&] { return done || fresh; });
      finished = done;
      if (fresh) report = latest;
      fresh = false;
    }
    if (!interrupted && PyErr_CheckSignals() != 0) {
      interrupted.emplace();  // fetches the KeyboardInterrupt
      cancel = true;
    }
    if (report && !progress.is_none() && !interrupted && !callback_error) {
      try {
        progress(progressDict(*report));
      } catch (py::error_already_set& e) {
        // A failing callback stops the search; its exception is raised once the workers end.
        callback_error.emplace(std::move(e));
        cancel = true;
      }
    }
    if (finished) break;
  }
  {
    py::gil_scoped_release release;
    worker.join();
  }
  if (interrupted) throw std::move(*interrupted);
  if (callback_error) throw std::move(*callback_error);
  if (failure) std::rethrow_exception(failure);
  return {p, std::move(result), {}};
}

py::list solutionsOf(const Result& r) {
  py::list out;
  for (std::size_t i = 0; i < r.result.solutions.size(); ++i) {
    std::optional<GraspQuality> q;
    if (i < r.qualities.solutions.size()) q = r.qualities.solutions[i];
    out.append(Solution{r.problem, r.result.solutions[i], q});
  }
  return out;
}

std::optional<QualityMeasure> rankMeasure(const std::string& rank_by) {
  const auto m = parseQualityMeasure(rank_by);
  if (!m)
    throw std::invalid_argument("rank_by expects one of " + qualityMeasureNames() + ", got '" +
                                rank_by + "'");
  return m;
}

void writeSolution(const fs::path& path, const Result& r, const std::string& rank_by,
                   std::optional<int> max_solutions) {
  const QualityMeasure measure = *rankMeasure(rank_by);
  if (max_solutions && *max_solutions < 0)
    throw std::invalid_argument("write_solution: max_solutions must be >= 0");
  SynthesisResult kept = r.result;
  // The best by energy are kept (the solver's order), then ranked by the measure asked for.
  if (max_solutions && kept.solutions.size() > static_cast<std::size_t>(*max_solutions))
    kept.solutions.resize(static_cast<std::size_t>(*max_solutions));
  const std::vector<fs::path> dirs = dataDirs();
  // The data root, as prehensile-cli solve --out writes it: hand paths relative to it.
  const RankedSolutionText text =
      serializeRankedSolution(*r.problem, kept, measure, QualityOptions{}, dirs.back());
  writeFileAtomically(path, text.json);
}

Result readSolution(const fs::path& path) {
  SolutionDocument doc = readSolutionFile(path);
  Result r;
  r.problem = std::make_shared<const GraspProblem>(std::move(doc.problem));
  r.result = std::move(doc.result);
  r.qualities = readSolutionQualities(path);
  return r;
}

#ifdef PREHENSILE_HAS_RENDER
py::array_t<std::uint8_t> renderSolution(const Solution& s, std::pair<int, int> size,
                                         const std::string& view) {
  render::GraspSceneOptions options;
  options.camera.preset = render::parseViewPreset(view);
  render::Image image;
  {
    py::gil_scoped_release release;
    const render::Scene scene = render::buildGraspScene(*s.problem, s.solution, options);
    image = render::makeOsMesaRenderer()->render(scene, size.first, size.second);
  }
  py::array_t<std::uint8_t> out({image.height, image.width, 4});
  std::copy(image.rgba.begin(), image.rgba.end(), out.mutable_data());
  return out;
}
#endif

}  // namespace
}  // namespace prehensile::python

PYBIND11_MODULE(prehensile, m) {
  using namespace prehensile;
  using namespace prehensile::python;
  m.doc() =
      "Kinestatic grasp synthesis: load a problem, solve it, inspect, write and draw the "
      "grasps.";
  m.attr("__version__") = PREHENSILE_VERSION;

  py::class_<Problem>(m, "Problem", "A grasp synthesis problem: hand, object, contacts, solver.")
      .def_property_readonly("name", [](const Problem& p) { return p.problem->name; })
      .def_property_readonly(
          "hand", [](const Problem& p) { return p.problem->hand->name; }, "The hand's name.")
      .def_property_readonly("dofs", [](const Problem& p) { return p.problem->hand->dofCount(); })
      .def_property_readonly(
          "dof_names", [](const Problem& p) { return p.problem->hand->dof_names; },
          "The independent joints' names, in the order of q_t, q_g and q_r.")
      .def_property_readonly("contacts",
                             [](const Problem& p) { return p.problem->contacts.size(); })
      .def_property_readonly("starts", [](const Problem& p) { return p.problem->solver.starts; })
      .def_property_readonly("seed", [](const Problem& p) { return p.problem->solver.seed; })
      .def_property_readonly("source_path",
                             [](const Problem& p) { return p.problem->source_path.string(); })
      .def(
          "to_json", [](const Problem& p) { return serializeProblem(*p.problem, moduleHands()); },
          "The problem file's JSON text.")
      .def("__repr__", [](const Problem& p) {
        return "<prehensile.Problem '" + p.problem->name + "', hand '" + p.problem->hand->name +
               "'>";
      });

  py::class_<Solution>(m, "Solution", "One grasp: configurations, palm pose, contacts, forces.")
      .def_property_readonly("feasible", [](const Solution& s) { return s.solution.feasible; })
      .def_property_readonly("energy", [](const Solution& s) { return s.solution.energy; })
      .def_property_readonly("max_violation",
                             [](const Solution& s) { return s.solution.max_violation; })
      .def_property_readonly(
          "q_t", [](const Solution& s) { return s.solution.q_touching; },
          "Touching configuration (rad or length), dof order.")
      .def_property_readonly(
          "q_g", [](const Solution& s) { return s.solution.q_grasping; },
          "Grasping configuration, dof order.")
      .def_property_readonly(
          "q_r", [](const Solution& s) { return s.solution.q_reference; },
          "Reference configuration (the commanded one), dof order.")
      .def_property_readonly(
          "z", [](const Solution& s) { return s.solution.synergy_z; },
          "Synergy coordinates (q_r = mean + S z) when the problem uses synergies, else empty.")
      .def_property_readonly("torques", [](const Solution& s) { return s.solution.torques; })
      .def_property_readonly(
          "palm_pose", [](const Solution& s) { return poseMatrix(s.solution.X_WP); },
          "4x4 homogeneous palm pose in the object frame.")
      .def_property_readonly("contact_fingers",
                             [](const Solution& s) {
                               std::vector<int> f;
                               for (const auto& c : s.solution.contacts) f.push_back(c.finger);
                               return f;
                             })
      .def_property_readonly(
          "contact_points",
          [](const Solution& s) {
            return contactRows(s.solution, [](const SolvedContact& c) { return c.point; });
          },
          "(n, 3) contact points on the object, object frame.")
      .def_property_readonly(
          "contact_normals",
          [](const Solution& s) {
            return contactRows(s.solution, [](const SolvedContact& c) { return c.normal; });
          },
          "(n, 3) outward object normals at the contacts.")
      .def_property_readonly(
          "forces",
          [](const Solution& s) {
            return contactRows(s.solution, [](const SolvedContact& c) { return c.force; });
          },
          "(n, 3) finger forces on the object.")
      .def_property_readonly(
          "moments",
          [](const Solution& s) {
            return contactRows(s.solution, [](const SolvedContact& c) { return c.moment; });
          },
          "(n, 3) contact moments (soft fingers), about the grasping points.")
      .def_property_readonly("clearance", [](const Solution& s) { return s.solution.clearance; })
      .def_property_readonly("clearance_grasping",
                             [](const Solution& s) { return s.solution.clearance_grasping; })
      .def_property_readonly("clearance_finger_finger",
                             [](const Solution& s) { return s.solution.clearance_finger_finger; })
      .def_property_readonly("clearance_finger_palm",
                             [](const Solution& s) { return s.solution.clearance_finger_palm; })
      .def_property_readonly(
          "stop_reason",
          [](const Solution& s) { return std::string(toString(s.solution.stop_reason)); })
      .def_property_readonly("start_index",
                             [](const Solution& s) { return s.solution.start_index; })
      .def_property_readonly(
          "symmetric_copy_of",
          [](const Solution& s) -> std::optional<int> {
            if (s.solution.symmetric_copy_of < 0) return std::nullopt;
            return s.solution.symmetric_copy_of;
          },
          "Index in the same result of the grasp this one equals turned by a symmetry of the "
          "object and load; None when it is no copy.")
      .def_property_readonly(
          "quality",
          [](Solution& s) {
            if (!s.quality) s.quality = computeGraspQuality(*s.problem, s.solution);
            return qualityDict(*s.quality);
          },
          "Grasp quality measures (epsilon, volume, force closure, stiffness).")
      .def("__repr__", [](const Solution& s) {
        return std::string("<prehensile.Solution ") +
               (s.solution.feasible ? "feasible" : "infeasible") + ", energy " +
               std::to_string(s.solution.energy) + ">";
      });

  py::class_<Result>(m, "Result", "What a solve found (or a solution file holds).")
      .def_property_readonly("problem", [](const Result& r) { return Problem{r.problem}; })
      .def_property_readonly("solutions", &solutionsOf, "Feasible grasps, best first.")
      .def_property_readonly(
          "best_infeasible",
          [](const Result& r) -> std::optional<Solution> {
            if (!r.result.has_best_infeasible) return std::nullopt;
            return Solution{r.problem, r.result.best_infeasible, r.qualities.best_infeasible};
          })
      .def_property_readonly(
          "stats", [](const Result& r) { return statsDict(r.result.stats); },
          "The search statistics, as the solution file's \"stats\" object.")
      .def_property_readonly("diagnosis",
                             [](const Result& r) { return r.result.diagnosis.summary; })
      .def("__len__", [](const Result& r) { return r.result.solutions.size(); })
      .def("__repr__", [](const Result& r) {
        return "<prehensile.Result " + std::to_string(r.result.solutions.size()) +
               " solutions of " + std::to_string(r.result.stats.starts) + " starts>";
      });

  m.def("load_problem", &loadProblem, py::arg("path"),
        "Reads a problem file (docs/problem-format.md). Raises RuntimeError naming the file "
        "and the field.");
  m.def("problem_from_dict", &problemFromDict, py::arg("document"), py::arg("base_dir") = ".",
        "Builds a problem from a dict in the problem file's format; relative paths are looked "
        "up from base_dir, then the data folders.");
  m.def("hands", &hands, "Every usable hand: compiled plugins and data-only hands, as dicts.");
  m.def("data_dirs", &dataDirs, "The folders hands, objects and problems are looked up in.");
  m.def("solve", &solve, py::arg("problem"), py::kw_only(), py::arg("starts") = py::none(),
        py::arg("threads") = py::none(), py::arg("seed") = py::none(),
        py::arg("max_seconds") = py::none(), py::arg("progress") = py::none(),
        py::arg("diagnose") = true,
        "Multi-start grasp synthesis. starts/threads/seed/max_seconds override the problem's "
        "solver settings; progress(dict) is called on this thread as starts finish. Runs "
        "without the GIL; Ctrl-C cancels the search and raises KeyboardInterrupt.");
  m.def("write_solution", &writeSolution, py::arg("path"), py::arg("result"),
        py::arg("rank_by") = "energy", py::arg("max_solutions") = py::none(),
        "Writes a solution file (the format prehensile-cli solve --out writes), atomically. "
        "max_solutions keeps only the best that many (by energy) before ranking.");
  m.def("read_solution", &readSolution, py::arg("path"),
        "Reads a solution file back into a Result.");
#ifdef PREHENSILE_HAS_RENDER
  m.def("render", &renderSolution, py::arg("solution"), py::kw_only(),
        py::arg("size") = std::pair<int, int>(800, 600), py::arg("view") = "grasp",
        "Draws a grasp headless (OSMesa): an (height, width, 4) uint8 RGBA array. view: "
        "front, side, top, iso or grasp.");
#endif
}
