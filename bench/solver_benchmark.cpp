// Solver benchmark on the paper's examples, the real solve path end to end:
//  - per-start time on one thread (median, p90), feasible fraction, distinct grasps;
//  - feasible grasps per second with every thread;
//  - --example clearance: the clearance post-check (ClearanceChecker) on a 100k-triangle mesh,
//    and the import of a 1M-triangle mesh (time and peak memory).
//  - --example hands: the 16-dof Allegro-class hand on its sphere, on four fingers and three;
//  - --example responsiveness: how long a Cancel takes to return a running search (example 2,
//    two threads, cancelled at staggered moments), and how long the grasp quality measures
//    of a solved grasp take (examples 1 and 2);
//  - --example FILE.json: any problem file.
// --json FILE also writes every printed figure, for tracking across runs.
// usage: prehensile-bench [--example 1|2|all|objects|hands|clearance|FILE] [--starts N]
//                         [--method slsqp|auglag] [--no-staged] [--threads T] [--json FILE]
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <thread>
#include <vector>

#include "prehensile/core/analysis/grasp_quality.hpp"
#include "prehensile/core/clearance/clearance.hpp"
#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/kinematics/forward_kinematics.hpp"
#include "prehensile/core/object/mesh.hpp"
#include "prehensile/core/object/mesh_surface.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"

namespace {

using namespace prehensile;

/// One printed figure, as --json writes it.
struct Figure {
  std::string bench, name, unit;
  double value;
};

std::vector<Figure>& figures() {
  static std::vector<Figure> all;
  return all;
}

void record(const std::string& bench, const std::string& name, double value,
            const std::string& unit) {
  figures().push_back({bench, name, unit, value});
}

/// {"format": "prehensile-bench/1", "hardware_threads", "figures": [{bench, name, value,
/// unit}]}; a non-finite value is written as null.
bool writeFigures(const std::filesystem::path& path) {
  nlohmann::json list = nlohmann::json::array();
  for (const Figure& f : figures())
    list.push_back({{"bench", f.bench},
                    {"name", f.name},
                    {"value", std::isfinite(f.value) ? nlohmann::json(f.value) : nlohmann::json()},
                    {"unit", f.unit}});
  const nlohmann::json doc = {{"format", "prehensile-bench/1"},
                              {"hardware_threads", std::thread::hardware_concurrency()},
                              {"figures", list}};
  std::ofstream out(path);
  out << doc.dump(2) << "\n";
  return static_cast<bool>(out);
}

/// CPU time of the calling thread: steadier than wall time on a shared machine.
double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double idx = p * (v.size() - 1);
  const auto lo = static_cast<std::size_t>(idx);
  const std::size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (idx - lo) * (v[hi] - v[lo]);
}

void run(const std::filesystem::path& file, int starts, OptimizerMethod method, bool staged,
         int threads) {
  const std::filesystem::path root = PREHENSILE_DATA_DIR;
  const std::filesystem::path path = file.is_absolute() ? file : root / "resources/problems" / file;
  GraspProblem problem =
      readProblemFile(path, plugin::defaultHandRegistry(), ProblemSearchPaths{{root}});
  problem.solver.method = method;
  problem.solver.staged_initialisation = staged;
  if (starts > 0) problem.solver.starts = starts;
  auto shared = std::make_shared<const GraspProblem>(problem);

  // One thread: each start timed alone.
  KinestaticProblem formulation(shared);
  std::vector<double> times, cpu_times;
  int feasible = 0;
  for (int i = 0; i < problem.solver.starts; ++i) {
    const double cpu0 = threadCpuMs();
    const StartOutcome o = runStart(formulation, i);
    cpu_times.push_back(threadCpuMs() - cpu0);
    times.push_back(o.time_ms);
    feasible += o.solution.feasible;
  }
  // All threads: the whole synthesis as the command runs it (clearance included).
  problem.solver.threads = threads;
  const SynthesisResult r = synthesizeGrasps(problem);
  const double per_second = r.stats.feasible / (r.stats.wall_time_ms / 1000.0);
  std::printf(
      "%-22s %-7s %-6s starts %4d | per start (1 thread): median %8.2f ms, p90 %8.2f ms"
      " (CPU: median %8.2f ms) | feasible %5.1f %% | distinct %3d | best energy %9.4g | %d "
      "threads: %7.1f feasible/s (%.0f ms)\n",
      problem.name.c_str(), method == OptimizerMethod::kSlsqp ? "slsqp" : "auglag",
      staged ? "staged" : "plain", problem.solver.starts, percentile(times, 0.5),
      percentile(times, 0.9), percentile(cpu_times, 0.5), 100.0 * feasible / problem.solver.starts,
      r.stats.distinct, r.solutions.empty() ? 0.0 : r.solutions.front().energy, r.stats.threads,
      per_second, r.stats.wall_time_ms);
  std::fflush(stdout);
  const std::string bench = problem.name + " " +
                            (method == OptimizerMethod::kSlsqp ? "slsqp" : "auglag") + " " +
                            (staged ? "staged" : "plain");
  record(bench, "starts", problem.solver.starts, "");
  record(bench, "per start median (1 thread)", percentile(times, 0.5), "ms");
  record(bench, "per start p90 (1 thread)", percentile(times, 0.9), "ms");
  record(bench, "per start CPU median (1 thread)", percentile(cpu_times, 0.5), "ms");
  record(bench, "feasible fraction", static_cast<double>(feasible) / problem.solver.starts, "");
  record(bench, "distinct", r.stats.distinct, "");
  record(bench, "symmetric copies", r.stats.symmetric_copies, "");
  record(
      bench, "best energy",
      r.solutions.empty() ? std::numeric_limits<double>::quiet_NaN() : r.solutions.front().energy,
      "N " + problem.hand->length_unit);
  record(bench, "feasible per second", per_second, "1/s");
  record(bench, "threads", r.stats.threads, "");
}

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// Cancel latency and quality-measure cost: the figures the workbench's responsiveness rests
/// on (the tests check what happens, not how fast).
void responsivenessBench() {
  const std::filesystem::path root = PREHENSILE_DATA_DIR;
  GraspProblem p = readProblemFile(root / "resources/problems/example2.json",
                                   plugin::defaultHandRegistry(), ProblemSearchPaths{{root}});
  p.solver.starts = 400;
  p.solver.threads = 2;
  std::vector<double> latency;
  for (int k = 0; k < 10; ++k) {
    std::atomic<bool> cancel{false};
    SynthesisOptions options;
    options.cancel = &cancel;
    options.diagnose_infeasible = false;
    std::chrono::steady_clock::time_point at;
    std::thread stopper([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(100 + 37 * k));
      at = std::chrono::steady_clock::now();
      cancel = true;
    });
    synthesizeGrasps(p, options);
    const auto back = std::chrono::steady_clock::now();
    stopper.join();
    latency.push_back(std::chrono::duration<double, std::milli>(back - at).count());
  }
  std::printf("cancel latency (example 2, 2 threads, 10 cancels): median %.1f ms, max %.1f ms\n",
              percentile(latency, 0.5), *std::max_element(latency.begin(), latency.end()));
  record("responsiveness", "cancel latency median", percentile(latency, 0.5), "ms");
  record("responsiveness", "cancel latency max", *std::max_element(latency.begin(), latency.end()),
         "ms");
  for (const char* file : {"example1.json", "example2.json"}) {
    GraspProblem q = readProblemFile(root / "resources/problems" / file,
                                     plugin::defaultHandRegistry(), ProblemSearchPaths{{root}});
    q.solver.starts = 8;
    const SynthesisResult r = synthesizeGrasps(q);
    if (r.solutions.empty()) continue;
    std::vector<double> ms;
    for (int k = 0; k < 20; ++k) {
      const auto t0 = std::chrono::steady_clock::now();
      computeGraspQuality(q, r.solutions.front());
      ms.push_back(msSince(t0));
    }
    std::printf("grasp quality measures (%s, best grasp, 20 runs): median %.2f ms, max %.2f ms\n",
                file, percentile(ms, 0.5), *std::max_element(ms.begin(), ms.end()));
    record("responsiveness", std::string("grasp quality median, ") + file, percentile(ms, 0.5),
           "ms");
  }
}

/// A closed bumpy ellipsoid (latitude-longitude grid, one vertex per pole): 2 nu (nv - 1)
/// triangles, gentle low-frequency bumps like objects/blob.
Mesh bumpyEllipsoid(const Eigen::Vector3d& axes, int nu, int nv) {
  Mesh m;
  auto point = [&](double theta, double phi) -> Eigen::Vector3d {
    const double bump = 1.0 + 0.03 * std::sin(3 * theta) * std::sin(2 * phi) +
                        0.02 * std::cos(2 * theta + 1.0) * std::sin(3 * phi);
    return Eigen::Vector3d(axes.x() * std::cos(theta) * std::sin(phi),
                           axes.y() * std::sin(theta) * std::sin(phi), axes.z() * std::cos(phi)) *
           bump;
  };
  m.vertices.push_back(point(0.0, 0.0));
  for (int j = 1; j < nv; ++j)
    for (int i = 0; i < nu; ++i)
      m.vertices.push_back(point(2 * std::numbers::pi * i / nu, std::numbers::pi * j / nv));
  m.vertices.push_back(point(0.0, std::numbers::pi));
  const int south = static_cast<int>(m.vertices.size()) - 1;
  auto ring = [&](int j, int i) { return 1 + (j - 1) * nu + (i % nu); };
  for (int i = 0; i < nu; ++i) m.triangles.emplace_back(0, ring(1, i), ring(1, i + 1));
  for (int j = 1; j + 1 < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      m.triangles.emplace_back(ring(j, i), ring(j + 1, i), ring(j + 1, i + 1));
      m.triangles.emplace_back(ring(j, i), ring(j + 1, i + 1), ring(j, i + 1));
    }
  for (int i = 0; i < nu; ++i)
    m.triangles.emplace_back(south, ring(nv - 1, i + 1), ring(nv - 1, i));
  return m;
}

/// Binary STL: a triangle soup, as scanners and CAD exports write it.
void writeBinaryStl(const std::filesystem::path& path, const Mesh& m) {
  std::ofstream f(path, std::ios::binary);
  char header[80] = {};
  f.write(header, 80);
  const auto count = static_cast<std::uint32_t>(m.triangles.size());
  f.write(reinterpret_cast<const char*>(&count), 4);
  for (const Eigen::Vector3i& t : m.triangles) {
    float data[12];
    const Eigen::Vector3d& a = m.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d& b = m.vertices[static_cast<std::size_t>(t[1])];
    const Eigen::Vector3d& c = m.vertices[static_cast<std::size_t>(t[2])];
    const Eigen::Vector3d n = (b - a).cross(c - a).normalized();
    for (int k = 0; k < 3; ++k) {
      data[k] = static_cast<float>(n[k]);
      data[3 + k] = static_cast<float>(a[k]);
      data[6 + k] = static_cast<float>(b[k]);
      data[9 + k] = static_cast<float>(c[k]);
    }
    f.write(reinterpret_cast<const char*>(data), sizeof data);
    const char attr[2] = {};
    f.write(attr, 2);
  }
}

/// A field of /proc/self/status in MB (Linux), or -1.
double statusMb(const char* key) {
  std::ifstream status("/proc/self/status");
  std::string line;
  const std::string k = std::string(key) + ":";
  while (std::getline(status, line))
    if (line.rfind(k, 0) == 0) return std::atof(line.c_str() + k.size()) / 1024.0;
  return -1.0;
}
/// Resets the peak resident size (VmHWM) to the current one (Linux >= 4.0).
void resetPeakMemory() { std::ofstream("/proc/self/clear_refs") << "5"; }

/// The clearance post-check (ClearanceChecker, as synthesizeGrasps runs it on each returned
/// grasp at touching and grasping) on a 100k-triangle mesh, then the import of a 1M-triangle
/// binary STL with its peak memory.
void clearanceBench(int starts) {
  namespace fs = std::filesystem;
  const fs::path root = PREHENSILE_DATA_DIR;
  const fs::path dir =
      fs::temp_directory_path() / ("prehensile_bench_clearance_" + std::to_string(getpid()));
  fs::create_directories(dir);
  {
    const Mesh m = bumpyEllipsoid({50, 42, 36}, 320, 158);
    writeBinaryStl(dir / "bumpy.stl", m);
    const std::size_t triangles = m.triangles.size();
    auto t0 = std::chrono::steady_clock::now();
    auto field = std::make_shared<const MeshDistanceField>(Mesh(m));
    const double field_ms = msSince(t0);
    // The blob's problem (SAH with pads) on this mesh: its configurations are the solver's.
    const std::string text = R"({
      "format": "prehensile-problem/1", "name": "bumpy100k",
      "hand": "hands/schunk_sah/schunk_sah.hand.json",
      "object": {"type": "mesh", "file": "bumpy.stl", "unit": "mm",
                 "regions": [{"name": "thumb_side", "center": [0, -42, 0], "radius": 14},
                             {"name": "finger_side", "center": [0, 42, 0], "radius": 16}]},
      "contact_defaults": {"model": "PCWF", "friction": 0.5, "stiffness": [5, 5, 5],
                           "align_normal": true, "fingertip": "pad"},
      "contacts": [{"finger": "thumb", "region": {"patch": "thumb_side"}},
                   {"finger": "index", "region": {"patch": "finger_side"}},
                   {"finger": "middle", "region": {"patch": "finger_side"}}],
      "torque_limits": {"min": 10, "max": 1000},
      "solver": {"starts": 8, "seed": 1}})";
    t0 = std::chrono::steady_clock::now();
    GraspProblem problem = parseProblem(text, dir / "bumpy.json", plugin::defaultHandRegistry(),
                                        ProblemSearchPaths{{root}});
    const double load_ms = msSince(t0);
    if (starts > 0) problem.solver.starts = starts;
    t0 = std::chrono::steady_clock::now();
    const ClearanceChecker checker(*problem.hand, *problem.object);
    const double checker_ms = msSince(t0);
    std::printf(
        "clearance: %zu-triangle bumpy ellipsoid | problem load (import, repair, distance "
        "field, charts) %.0f ms | distance field alone (the object's box tree, normals, "
        "neighbours) %.0f ms | ClearanceChecker build (its own FCL geometry) %.0f ms\n",
        triangles, load_ms, field_ms, checker_ms);
    std::fflush(stdout);
    record("clearance", "problem load", load_ms, "ms");
    record("clearance", "distance field", field_ms, "ms");
    record("clearance", "checker build", checker_ms, "ms");

    // Configurations from the solver's own starts, feasible or not (all end near the mesh).
    auto shared = std::make_shared<const GraspProblem>(problem);
    KinestaticProblem formulation(shared);
    std::vector<double> start_ms;
    int feasible = 0;
    struct Config {
      Eigen::VectorXd q;
      Eigen::Isometry3d X_WP;
      ClearanceRequest request;
    };
    std::vector<Config> configs;
    for (int i = 0; i < problem.solver.starts; ++i) {
      const StartOutcome o = runStart(formulation, i);
      start_ms.push_back(o.time_ms);
      feasible += o.solution.feasible;
      ClearanceRequest request;  // as synthesizeGrasps builds it
      for (const Finger& f : problem.hand->fingers) request.p_T_contacts.push_back(f.contact.p_T);
      for (const SolvedContact& c : o.solution.contacts)
        if (c.site < 0) request.p_T_contacts[static_cast<std::size_t>(c.finger)] = c.p_T;
      configs.push_back({o.solution.q_touching, o.solution.X_WP, request});
      configs.push_back({o.solution.q_grasping, o.solution.X_WP, request});
    }
    HandState st(*problem.hand);
    std::vector<double> full_ms, object_ms;
    double min_clearance = std::numeric_limits<double>::infinity();
    constexpr int kRepeats = 5;
    for (int rep = 0; rep < kRepeats; ++rep)
      for (const Config& c : configs) {
        forwardKinematics(*problem.hand, c.q, st);
        ClearanceRequest object_only = c.request;
        object_only.include_hand_pairs = false;
        t0 = std::chrono::steady_clock::now();
        (void)checker.compute(st, c.X_WP, object_only);
        object_ms.push_back(msSince(t0));
        t0 = std::chrono::steady_clock::now();
        const ClearanceResult r = checker.compute(st, c.X_WP, c.request);
        full_ms.push_back(msSince(t0));
        min_clearance = std::min(min_clearance, r.min_distance);
      }
    std::printf(
        "clearance: %zu configurations x %d | one query (all links vs object + hand pairs): "
        "median %.3f ms, p90 %.3f ms | links vs object only: median %.3f ms, p90 %.3f ms | "
        "smallest clearance %.3g mm\n",
        configs.size(), kRepeats, percentile(full_ms, 0.5), percentile(full_ms, 0.9),
        percentile(object_ms, 0.5), percentile(object_ms, 0.9), min_clearance);
    record("clearance", "query median (object + hand pairs)", percentile(full_ms, 0.5), "ms");
    record("clearance", "query median (object only)", percentile(object_ms, 0.5), "ms");
    std::printf(
        "clearance: per start on this mesh (1 thread): median %.1f ms, p90 %.1f ms, feasible "
        "%d of %zu\n",
        percentile(start_ms, 0.5), percentile(start_ms, 0.9), feasible, start_ms.size());
    std::fflush(stdout);
    record("clearance", "per start median on the 100k mesh", percentile(start_ms, 0.5), "ms");
  }
  {
    // 1M triangles through the import path: loadMesh (assimp, weld, repair), then the
    // distance field; peak resident memory above the resident size before each step.
    const fs::path stl = dir / "bumpy1m.stl";
    {
      const Mesh m = bumpyEllipsoid({60, 40, 20}, 1000, 501);
      writeBinaryStl(stl, m);
    }
    resetPeakMemory();
    const double rss0 = statusMb("VmRSS");
    auto t0 = std::chrono::steady_clock::now();
    MeshRepairReport report;
    Mesh mesh = loadMesh(stl, {}, &report);
    const double load_s = msSince(t0) / 1000.0;
    const double peak_load = statusMb("VmHWM") - rss0, kept_load = statusMb("VmRSS") - rss0;
    const double mesh_mb = static_cast<double>(mesh.vertices.size() * sizeof(Eigen::Vector3d) +
                                               mesh.triangles.size() * sizeof(Eigen::Vector3i)) /
                           (1024.0 * 1024.0);
    resetPeakMemory();
    const double rss1 = statusMb("VmRSS");
    t0 = std::chrono::steady_clock::now();
    const MeshDistanceField field(std::move(mesh));
    const double field_s = msSince(t0) / 1000.0;
    const double peak_field = statusMb("VmHWM") - rss1, kept_field = statusMb("VmRSS") - rss1;
    std::printf(
        "import: %zu triangles in, %zu vertices, %zu triangles kept | loadMesh %.2f s, peak "
        "+%.0f MB, kept +%.0f MB (the mesh itself %.0f MB) | distance field %.2f s, peak +%.0f "
        "MB, kept +%.0f MB\n",
        report.input_triangles, field.mesh().vertices.size(), field.mesh().triangles.size(), load_s,
        peak_load, kept_load, mesh_mb, field_s, peak_field, kept_field);
    std::fflush(stdout);
    record("import 1M triangles", "loadMesh", load_s, "s");
    record("import 1M triangles", "loadMesh peak memory", peak_load, "MB");
    record("import 1M triangles", "distance field", field_s, "s");
    record("import 1M triangles", "distance field peak memory", peak_field, "MB");
  }
  fs::remove_all(dir);
}

}  // namespace

int main(int argc, char** argv) {
  std::string example = "all";
  int starts = 0;
  int threads = 0;
  std::vector<OptimizerMethod> methods{OptimizerMethod::kSlsqp};
  std::vector<bool> staged{true};
  std::filesystem::path json_out;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--example" && i + 1 < argc) {
      example = argv[++i];
    } else if (a == "--starts" && i + 1 < argc) {
      starts = std::atoi(argv[++i]);
    } else if (a == "--threads" && i + 1 < argc) {
      threads = std::atoi(argv[++i]);
    } else if (a == "--method" && i + 1 < argc) {
      const std::string m = argv[++i];
      if (m == "slsqp")
        methods = {OptimizerMethod::kSlsqp};
      else if (m == "auglag")
        methods = {OptimizerMethod::kAuglag};
      else if (m == "both")
        methods = {OptimizerMethod::kSlsqp, OptimizerMethod::kAuglag};
      else {
        std::fprintf(stderr, "--method: slsqp, auglag or both\n");
        return 2;
      }
    } else if (a == "--no-staged") {
      staged = {false};
    } else if (a == "--compare-staging") {
      staged = {true, false};
    } else if (a == "--json" && i + 1 < argc) {
      json_out = argv[++i];
    } else {
      std::fprintf(
          stderr,
          "usage: prehensile-bench [--example 1|2|all|objects|hands|clearance|responsiveness|\n"
          "                         FILE.json]\n"
          "       [--starts N]\n"
          "       [--threads T] [--method slsqp|auglag|both] [--no-staged | --compare-staging]\n"
          "       [--json FILE]\n");
      return 2;
    }
  }
  std::printf("machine: %u hardware threads\n", std::thread::hardware_concurrency());
  // The figures file is written however the run ends below.
  const auto finish = [&]() -> int {
    if (json_out.empty()) return 0;
    if (writeFigures(json_out)) return 0;
    std::fprintf(stderr, "prehensile-bench: cannot write %s\n", json_out.string().c_str());
    return 1;
  };
  if (example == "clearance") {
    clearanceBench(starts);
    return finish();
  }
  if (example == "responsiveness") {
    responsivenessBench();
    return finish();
  }
  for (OptimizerMethod m : methods)
    for (bool s : staged) {
      if (example == "1" || example == "all") run("example1.json", starts, m, s, threads);
      if (example == "2" || example == "all" || example == "objects")
        run("example2.json", starts, m, s, threads);
      if (example == "hands") {
        run("allegro_sphere40_pads.json", starts, m, s, threads);
        run("allegro_sphere40_three.json", starts, m, s, threads);
      }
      if (example.ends_with(".json"))
        run(std::filesystem::absolute(example), starts, m, s, threads);
      if (example == "objects") {
        // The shipped mesh objects (SAH with pads), next to the parametric ellipsoid above.
        std::vector<std::filesystem::path> files;
        const std::filesystem::path objects =
            std::filesystem::path(PREHENSILE_DATA_DIR) / "objects";
        for (const auto& dir : std::filesystem::directory_iterator(objects))
          if (dir.is_directory())
            for (const auto& f : std::filesystem::directory_iterator(dir.path()))
              if (f.path().extension() == ".json") files.push_back(f.path());
        std::sort(files.begin(), files.end());
        for (const auto& f : files) run(f, starts, m, s, threads);
      }
    }
  return finish();
}
