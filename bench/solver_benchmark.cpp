// Solver benchmark on the paper's examples, the real solve path end to end:
//  - per-start time on one thread (median, p90), feasible fraction, distinct grasps;
//  - feasible grasps per second with every thread.
// usage: prehensile-bench [--example 1|2|all|objects] [--starts N] [--method slsqp|auglag]
//                         [--no-staged] [--threads T]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"

namespace {

using namespace prehensile;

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
  GraspProblem problem = readProblemFile(path, ProblemSearchPaths{{root}});
  problem.solver.method = method;
  problem.solver.staged_initialisation = staged;
  if (starts > 0) problem.solver.starts = starts;
  auto shared = std::make_shared<const GraspProblem>(problem);

  // One thread: each start timed alone.
  KinestaticProblem formulation(shared);
  std::vector<double> times;
  int feasible = 0;
  for (int i = 0; i < problem.solver.starts; ++i) {
    const StartOutcome o = runStart(formulation, i);
    times.push_back(o.time_ms);
    feasible += o.solution.feasible;
  }
  // All threads: the whole synthesis as the command runs it (clearance included).
  problem.solver.threads = threads;
  const SynthesisResult r = synthesizeGrasps(problem);
  const double per_second = r.stats.feasible / (r.stats.wall_time_ms / 1000.0);
  std::printf(
      "%-22s %-7s %-6s starts %4d | per start (1 thread): median %8.2f ms, p90 %8.2f ms"
      " | feasible %5.1f %% | distinct %3d | best energy %9.4g | %d threads: %7.1f "
      "feasible/s (%.0f ms)\n",
      problem.name.c_str(), method == OptimizerMethod::kSlsqp ? "slsqp" : "auglag",
      staged ? "staged" : "plain", problem.solver.starts, percentile(times, 0.5),
      percentile(times, 0.9), 100.0 * feasible / problem.solver.starts, r.stats.distinct,
      r.solutions.empty() ? 0.0 : r.solutions.front().energy, r.stats.threads, per_second,
      r.stats.wall_time_ms);
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  std::string example = "all";
  int starts = 0;
  int threads = 0;
  std::vector<OptimizerMethod> methods{OptimizerMethod::kSlsqp};
  std::vector<bool> staged{true};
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
    } else {
      std::fprintf(
          stderr,
          "usage: prehensile-bench [--example 1|2|all|objects] [--starts N] [--threads T]\n"
          "       [--method slsqp|auglag|both] [--no-staged | --compare-staging]\n");
      return 2;
    }
  }
  std::printf("machine: %u hardware threads\n", std::thread::hardware_concurrency());
  for (OptimizerMethod m : methods)
    for (bool s : staged) {
      if (example == "1" || example == "all") run("example1.json", starts, m, s, threads);
      if (example == "2" || example == "all" || example == "objects")
        run("example2.json", starts, m, s, threads);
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
  return 0;
}
