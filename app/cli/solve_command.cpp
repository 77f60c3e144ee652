// `prehensile-cli solve`: read a problem, run the multi-start synthesis with progress on the
// terminal, write the solution file, print a summary. Ctrl-C stops the search and keeps
// what was found.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "arguments.hpp"
#include "commands.hpp"
#include "data_paths.hpp"
#include "prehensile/core/analysis/quality_file.hpp"
#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"
#include "prehensile/core/plugin/hand_registry.hpp"

namespace prehensile::cli {
namespace {

std::atomic<bool> g_cancel{false};

extern "C" void onInterrupt(int) { g_cancel.store(true); }

const char* kSolveHelp =
    "usage: prehensile-cli solve (PROBLEM.json | --example 1|1-paper|2) [options]\n"
    "\n"
    "  --out SOL.json       write the solution file (prehensile-solution/1; its folder is\n"
    "                       made if missing)\n"
    "  --starts N           number of starts (default: the problem file's)\n"
    "  --threads T          worker threads (default: all cores)\n"
    "  --seed S             random seed (default: the problem file's)\n"
    "  --method M           slsqp (default) or auglag\n"
    "  --no-staged          plain random starts, no staged initialisation\n"
    "  --max-seconds X      time budget per start\n"
    "  --render PNG         also draw the best grasp, or the closest attempt when none is\n"
    "                       feasible (needs the renderer)\n"
    "  --quiet              no progress display\n"
    "  --no-diagnosis       when nothing is feasible, skip the diagnosis (its relaxed re-solves)\n"
    "  --diagnosis-seconds X  time bound of the diagnosis (default: as long as the search took)\n"
    "  --rank-by MEASURE    order of the written solutions (default energy): energy,\n"
    "                       epsilon, volume, min-singular-value, stiffness, robustness\n"
    "  --plugin-path DIR    also load hand plugins from DIR (may be repeated)\n"
    "  --package-path NAME=DIR\n"
    "                       where the hand URDF's package://NAME/ URIs point (may be\n"
    "                       repeated; else ROS_PACKAGE_PATH, then the folders above the URDF)\n"
    "\n"
    "exit status: 0 a feasible grasp was found, 1 none was found (the file then holds the\n"
    "best attempt and the violated constraints), 2 bad input.\n";

struct SolveArgs {
  bool diagnose = true;
  std::optional<double> diagnosis_seconds;
  std::string problem;
  PackagePaths packages;
  std::vector<std::filesystem::path> plugin_dirs;
  std::string example;
  std::string out;
  std::string render;
  std::optional<int> starts, threads;
  std::optional<unsigned long long> seed;
  std::optional<std::string> method;
  std::optional<double> max_seconds;
  bool staged = true;
  bool quiet = false;
  QualityMeasure rank_by = QualityMeasure::kEnergy;
};

int usageError(const std::string& message) {
  std::fprintf(stderr, "prehensile-cli solve: %s\n(see prehensile-cli help solve)\n",
               message.c_str());
  return 2;
}

class ProgressDisplay {
 public:
  explicit ProgressDisplay(bool quiet) : enabled_(!quiet), tty_(isatty(STDERR_FILENO)) {}
  void update(const SynthesisProgress& p) {
    if (!enabled_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    const bool last = p.starts_done == p.starts_total;
    if (!tty_) {
      // Plain lines for logs: every tenth of the run.
      const int step = std::max(1, p.starts_total / 10);
      if (p.starts_done % step != 0 && !last) return;
    } else if (!last && now - last_draw_ < std::chrono::milliseconds(50)) {
      return;
    }
    last_draw_ = now;
    const int width = 30;
    const int filled = p.starts_total ? width * p.starts_done / p.starts_total : width;
    std::string bar(filled, '#');
    bar.append(width - filled, '.');
    char best[32] = "-";
    if (!std::isnan(p.best_energy)) std::snprintf(best, sizeof best, "%.6g", p.best_energy);
    std::fprintf(stderr, "%s[%s] %d/%d starts, %d feasible, best energy %s%s", tty_ ? "\r" : "",
                 bar.c_str(), p.starts_done, p.starts_total, p.feasible, best, tty_ ? "   " : "\n");
    if (tty_ && last) std::fputc('\n', stderr);
    std::fflush(stderr);
  }

 private:
  bool enabled_;
  bool tty_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point last_draw_{};
};

}  // namespace

int runSolve(const std::vector<std::string>& args) {
  SolveArgs a;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    auto value = [&](const char* name) -> std::optional<std::string> {
      if (i + 1 >= args.size()) return std::nullopt;
      (void)name;
      return args[++i];
    };
    if (arg == "--help" || arg == "-h") {
      std::fputs(kSolveHelp, stdout);
      return 0;
    } else if (arg == "--quiet" || arg == "-q") {
      a.quiet = true;
    } else if (arg == "--no-staged") {
      a.staged = false;
    } else if (arg == "--no-diagnosis") {
      a.diagnose = false;
    } else if (arg == "--diagnosis-seconds") {
      const auto v = value(arg.c_str());
      double x = 0;
      if (!v || !parseNumber(*v, x) || !(x > 0))
        return usageError("--diagnosis-seconds expects a positive number of seconds");
      a.diagnosis_seconds = x;
    } else if (arg == "--plugin-path") {
      const auto v = value(arg.c_str());
      if (!v) return usageError(arg + " needs a value");
      a.plugin_dirs.emplace_back(*v);
    } else if (arg == "--package-path") {
      const auto v = value(arg.c_str());
      if (!v) return usageError(arg + " needs a value");
      std::string error;
      if (!addPackagePath(*v, a.packages, error)) return usageError(error);
    } else if (arg == "--out" || arg == "--example" || arg == "--render" || arg == "--method" ||
               arg == "--starts" || arg == "--threads" || arg == "--seed" ||
               arg == "--max-seconds" || arg == "--rank-by") {
      const auto v = value(arg.c_str());
      if (!v) return usageError(arg + " needs a value");
      if (arg == "--out") a.out = *v;
      if (arg == "--example") a.example = *v;
      if (arg == "--render") a.render = *v;
      if (arg == "--method") a.method = *v;
      if (arg == "--rank-by") {
        const auto m = parseQualityMeasure(*v);
        if (!m)
          return usageError("--rank-by expects one of " + qualityMeasureNames() + ", got '" + *v +
                            "'");
        a.rank_by = *m;
      }
      if (arg == "--starts") {
        int n = 0;
        if (!parseNumber(*v, n) || n < 1 || n > 1000000)
          return usageError("--starts expects a whole number from 1 to 1000000, got '" + *v + "'");
        a.starts = n;
      }
      if (arg == "--threads") {
        int n = 0;
        if (!parseNumber(*v, n) || n < 0 || n > 1024)
          return usageError("--threads expects a whole number from 0 to 1024, got '" + *v + "'");
        a.threads = n;
      }
      if (arg == "--seed") {
        unsigned long long s = 0;
        if (!parseNumber(*v, s))
          return usageError("--seed expects a whole number, got '" + *v + "'");
        a.seed = s;
      }
      if (arg == "--max-seconds") {
        double s = 0;
        if (!parseNumber(*v, s) || !(s > 0))
          return usageError("--max-seconds expects a positive number, got '" + *v + "'");
        a.max_seconds = s;
      }
    } else if (!arg.empty() && arg[0] == '-') {
      return usageError("unknown option '" + arg + "'");
    } else if (a.problem.empty()) {
      a.problem = arg;
    } else {
      return usageError("more than one problem file given ('" + a.problem + "', '" + arg + "')");
    }
  }
  if (a.problem.empty() == a.example.empty())
    return usageError("give either a problem file or --example 1|1-paper|2");

  const std::vector<std::filesystem::path> dirs = dataDirs();
  std::filesystem::path problem_path = a.problem;
  if (!a.example.empty()) {
    const char* file = a.example == "1"         ? "example1.json"
                       : a.example == "1-paper" ? "example1_paper.json"
                       : a.example == "2"       ? "example2.json"
                                                : nullptr;
    if (!file) return usageError("--example expects 1, 1-paper or 2, got '" + a.example + "'");
    problem_path.clear();
    for (const auto& d : dirs) {
      const auto candidate = d / "resources" / "problems" / file;
      if (std::filesystem::exists(candidate)) {
        problem_path = candidate;
        break;
      }
    }
    if (problem_path.empty()) {
      std::fprintf(stderr,
                   "prehensile-cli solve: built-in example %s not found in the data "
                   "folders (set PREHENSILE_DATA)\n",
                   file);
      return 2;
    }
  }

  GraspProblem problem;
  try {
    const plugin::HandRegistry hands = scanHands(a.plugin_dirs);
    problem = readProblemFile(problem_path, hands, ProblemSearchPaths{dirs, a.packages});
    if (a.starts) problem.solver.starts = *a.starts;
    if (a.threads) problem.solver.threads = *a.threads;
    if (a.seed) problem.solver.seed = *a.seed;
    if (a.max_seconds) problem.solver.max_seconds_per_start = *a.max_seconds;
    if (!a.staged) problem.solver.staged_initialisation = false;
    if (a.method) {
      if (*a.method == "slsqp") {
        problem.solver.method = OptimizerMethod::kSlsqp;
      } else if (*a.method == "auglag") {
        problem.solver.method = OptimizerMethod::kAuglag;
      } else {
        return usageError("--method expects slsqp or auglag, got '" + *a.method + "'");
      }
    }
    validate(problem);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prehensile-cli solve: %s\n", e.what());
    return 2;
  }
  if (!a.out.empty()) {
    // A missing folder is made (as batch --out-dir does), before the solve, so that a folder
    // that cannot be made is said at once rather than after the search.
    const auto parent = std::filesystem::absolute(a.out).parent_path();
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (!std::filesystem::is_directory(parent)) {
      std::fprintf(stderr, "prehensile-cli solve: --out %s: cannot make folder %s%s%s\n",
                   a.out.c_str(), parent.string().c_str(), ec ? ": " : "",
                   ec ? ec.message().c_str() : "");
      return 2;
    }
  }

  std::signal(SIGINT, onInterrupt);
  std::signal(SIGTERM, onInterrupt);
  ProgressDisplay display(a.quiet);
  SynthesisOptions options;
  options.diagnose_infeasible = a.diagnose;
  if (a.diagnosis_seconds) options.diagnosis_max_seconds = *a.diagnosis_seconds;
  options.cancel = &g_cancel;
  options.progress = [&](const SynthesisProgress& p) { display.update(p); };
  if (!a.quiet) {
    for (const std::string& w : problem.hand->warnings)
      std::fprintf(stderr, "warning: hand %s: %s\n", problem.hand->name.c_str(), w.c_str());
    std::fprintf(stderr, "solving %s: %s, %d starts\n", problem_path.string().c_str(),
                 problem.name.c_str(), problem.solver.starts);
  }

  SynthesisResult result;
  try {
    result = synthesizeGrasps(problem, options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "\nprehensile-cli solve: %s\n", e.what());
    return 2;
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  if (!a.out.empty()) {
    try {
      // Every written solution carries its quality measures, ranked as asked.
      const RankedSolutionText ranked =
          serializeRankedSolution(problem, result, a.rank_by, QualityOptions{}, dirs.back());
      writeFileAtomically(a.out, ranked.json);
      if (!a.quiet)
        std::fprintf(stderr, "quality measures of %d solutions in %.1f ms (ranked by %s)\n",
                     ranked.measured, ranked.quality_ms, std::string(toString(a.rank_by)).c_str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "prehensile-cli solve: %s\n", e.what());
      return 2;
    }
  }

  const SynthesisStats& s = result.stats;
  std::printf("problem        %s\n", problem.name.c_str());
  std::printf("starts         %d%s\n", s.starts, s.cancelled ? " (cancelled)" : "");
  std::printf("feasible       %d (%.0f %%)\n", s.feasible,
              s.starts ? 100.0 * s.feasible / s.starts : 0.0);
  if (s.symmetric_copies > 0)
    std::printf(
        "distinct       %d (%d of them symmetric copies: the object and load turned "
        "onto themselves)\n",
        s.distinct, s.symmetric_copies);
  else
    std::printf("distinct       %d\n", s.distinct);
  if (s.rejected_for_clearance > 0)
    std::printf(
        "rejected       %d (the exact clearance check found the hand inside the object "
        "or itself)\n",
        s.rejected_for_clearance);
  if (s.stopped_by_budget > 0)
    std::printf("out of budget  %d (infeasible when an iteration or time limit ran out)\n",
                s.stopped_by_budget);
  if (!result.solutions.empty()) {
    const GraspSolution& best = result.solutions.front();
    std::printf("best energy    %.6g N %s\n", best.energy, problem.hand->length_unit.c_str());
    std::printf("clearance      %.4g %s\n", best.clearance, problem.hand->length_unit.c_str());
  } else {
    std::printf("best energy    - (no feasible grasp)\n");
  }
  std::printf("wall time      %.1f ms on %d threads\n", s.wall_time_ms, s.threads);
  if (!a.out.empty()) std::printf("solution file  %s\n", a.out.c_str());

  if (result.solutions.empty()) {
    std::printf("\nno feasible grasp found. ");
    if (result.has_best_infeasible) {
      const GraspSolution& b = result.best_infeasible;
      if (stoppedByBudget(b.stop_reason) && !b.violations.empty()) {
        // A budget that ran out says nothing about which constraint blocks: say so first.
        const ConstraintViolation& v = b.violations.front();
        std::printf(
            "Closest attempt (start %d): %s, max violation %.4g in %s (%d evaluations "
            "in the start). Raise %s or run more starts. It still violates:\n",
            b.start_index, toString(b.stop_reason), v.value, v.group.c_str(), b.iterations,
            b.stop_reason == StopReason::kIterationLimit ? "solver.max_iterations"
                                                         : "solver.max_seconds_per_start");
      } else {
        std::printf("Closest attempt (start %d, %s) still violates:\n", b.start_index,
                    toString(b.stop_reason));
      }
      for (const ConstraintViolation& v : b.violations)
        std::printf("  %-26s by %.4g  (%s)\n", v.group.c_str(), v.value, v.detail.c_str());
    } else {
      std::printf("\n");
    }
    if (result.diagnosis.ran) std::printf("diagnosis: %s\n", result.diagnosis.summary.c_str());
    if (!a.render.empty() && !a.out.empty() && result.has_best_infeasible) {
      std::printf("drawing the closest attempt (not feasible) to %s\n", a.render.c_str());
      runCommand("render", {a.out, "--out", a.render, "--solution", "best-attempt"});
    }
    return 1;
  }
  if (!a.render.empty()) {
    if (a.out.empty()) {
      std::fprintf(stderr, "prehensile-cli solve: --render needs --out (it draws that file)\n");
      return 2;
    }
    return runCommand("render", {a.out, "--out", a.render});
  }
  return 0;
}

namespace {
const CommandRegistration kSolve{"solve", "synthesise grasps for a problem file (or --example)", 10,
                                 &runSolve};
}  // namespace

}  // namespace prehensile::cli
