// `prehensile-cli batch`: one synthesis per problem file (or per object with one template),
// one solution file each, resumable and shardable (docs/batch.md).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "arguments.hpp"
#include "commands.hpp"
#include "data_paths.hpp"
#include "prehensile/core/analysis/batch.hpp"
#include "prehensile/core/analysis/quality_file.hpp"
#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/io/solution_file.hpp"
#include "prehensile/core/optim/grasp_synthesis.hpp"

namespace prehensile::cli {
namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_batch_cancel{false};

extern "C" void onBatchInterrupt(int) { g_batch_cancel.store(true); }

const char* kBatchHelp =
    "usage: prehensile-cli batch PROBLEM.json... --out-dir DIR [options]\n"
    "       prehensile-cli batch --list FILE --out-dir DIR [options]\n"
    "       prehensile-cli batch --objects DIR --template PROBLEM.json --out-dir DIR [options]\n"
    "\n"
    "Solves every problem and writes DIR/<name>.solution.json for each (<name>: the problem\n"
    "file's stem, or the object file's stem with --objects, whose generated problem is kept\n"
    "as DIR/<name>.problem.json). Files are written atomically; problems whose complete\n"
    "solution file exists are skipped, so rerunning an interrupted batch resumes it.\n"
    "\n"
    "  --out-dir DIR        where solution files go (created if missing)\n"
    "  --list FILE          problem files, one per line (relative to FILE; '#' comments)\n"
    "  --objects DIR        every *.json object file of DIR, with the hand and settings of\n"
    "  --template FILE      this problem file (its \"object\" is replaced)\n"
    "  --shard I/N          run only items k with k mod N == I-1 (I from 1 to N)\n"
    "  --starts N, --threads T, --seed S, --max-seconds X, --package-path NAME=DIR,\n"
    "  --plugin-path DIR    as for solve\n"
    "  --rank-by MEASURE    order of the solutions in each file (default energy): energy,\n"
    "                       epsilon, volume, min-singular-value, stiffness, robustness\n"
    "  --robustness N       also estimate robustness to pose error with N samples\n"
    "  --cone-edges K       friction cone edges for the wrench space (default 8)\n"
    "  --force              solve again even when a complete solution file exists\n"
    "  --no-diagnosis       skip the diagnosis of problems with no feasible grasp\n"
    "  --quiet              no progress lines\n"
    "\n"
    "exit status: 0 every problem has a feasible grasp, 1 some found none (their files hold\n"
    "the best attempt), 2 bad command line (nothing run), 3 some problems could not be read or\n"
    "solved (each named on stderr; the others were done), 130 interrupted (the problem being\n"
    "solved is not written; run the same command again to resume).\n";

int usageError(const std::string& message) {
  std::fprintf(stderr, "prehensile-cli batch: %s\n(see prehensile-cli help batch)\n",
               message.c_str());
  return 2;
}

struct BatchArgs {
  std::vector<std::string> problems;
  PackagePaths packages;
  std::vector<fs::path> plugin_dirs;
  std::string list, objects, templ, out_dir;
  Shard shard;
  std::optional<int> starts, threads;
  std::optional<unsigned long long> seed;
  std::optional<double> max_seconds;
  QualityMeasure rank_by = QualityMeasure::kEnergy;
  QualityOptions quality;
  bool force = false;
  bool quiet = false;
  bool diagnose = true;
};

std::string formatSeconds(double s) {
  char buf[32];
  if (s < 120) {
    std::snprintf(buf, sizeof buf, "%.1f s", s);
  } else {
    std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  }
  return buf;
}

}  // namespace

int runBatch(const std::vector<std::string>& args) {
  BatchArgs a;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--help" || arg == "-h") {
      std::fputs(kBatchHelp, stdout);
      return 0;
    } else if (arg == "--quiet" || arg == "-q") {
      a.quiet = true;
    } else if (arg == "--force") {
      a.force = true;
    } else if (arg == "--no-diagnosis") {
      a.diagnose = false;
    } else if (arg == "--out-dir" || arg == "--list" || arg == "--objects" || arg == "--template" ||
               arg == "--shard" || arg == "--starts" || arg == "--threads" || arg == "--seed" ||
               arg == "--max-seconds" || arg == "--rank-by" || arg == "--robustness" ||
               arg == "--cone-edges" || arg == "--package-path" || arg == "--plugin-path") {
      if (i + 1 >= args.size()) return usageError(arg + " needs a value");
      const std::string v = args[++i];
      if (arg == "--package-path") {
        std::string error;
        if (!addPackagePath(v, a.packages, error)) return usageError(error);
      }
      if (arg == "--plugin-path") a.plugin_dirs.emplace_back(v);
      if (arg == "--out-dir") a.out_dir = v;
      if (arg == "--list") a.list = v;
      if (arg == "--objects") a.objects = v;
      if (arg == "--template") a.templ = v;
      if (arg == "--shard") {
        const auto s = parseShard(v);
        if (!s)
          return usageError("--shard expects I/N with 1 <= I <= N (e.g. 1/4), got '" + v + "'");
        a.shard = *s;
      }
      if (arg == "--starts" || arg == "--threads" || arg == "--robustness" ||
          arg == "--cone-edges") {
        int n = 0;
        const int lo = arg == "--threads" ? 0 : arg == "--cone-edges" ? 3 : 1;
        if (!parseNumber(v, n) || n < lo || n > 1000000) {
          return usageError(arg + " expects a whole number of at least " + std::to_string(lo) +
                            ", got '" + v + "'");
        }
        if (arg == "--starts") a.starts = n;
        if (arg == "--threads") a.threads = n;
        if (arg == "--robustness") {
          a.quality.robustness = true;
          a.quality.robustness_options.samples = n;
        }
        if (arg == "--cone-edges") a.quality.cone_edges = n;
      }
      if (arg == "--seed") {
        unsigned long long s = 0;
        if (!parseNumber(v, s)) return usageError("--seed expects a whole number, got '" + v + "'");
        a.seed = s;
      }
      if (arg == "--max-seconds") {
        double s = 0;
        if (!parseNumber(v, s) || !(s > 0))
          return usageError("--max-seconds expects a positive number, got '" + v + "'");
        a.max_seconds = s;
      }
      if (arg == "--rank-by") {
        const auto m = parseQualityMeasure(v);
        if (!m)
          return usageError("--rank-by expects one of " + qualityMeasureNames() + ", got '" + v +
                            "'");
        a.rank_by = *m;
      }
    } else if (!arg.empty() && arg[0] == '-') {
      return usageError("unknown option '" + arg + "'");
    } else {
      a.problems.push_back(arg);
    }
  }
  const int sources = !a.problems.empty() + !a.list.empty() + !a.objects.empty();
  if (sources != 1)
    return usageError("give problem files, or --list FILE, or --objects DIR --template FILE");
  if (a.objects.empty() != a.templ.empty())
    return usageError("--objects and --template go together");
  if (a.out_dir.empty()) return usageError("--out-dir DIR is required");

  const std::vector<fs::path> dirs = dataDirs();
  const fs::path out_dir = a.out_dir;
  std::vector<BatchItem> items;
  std::vector<fs::path> objects;
  try {
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (!fs::is_directory(out_dir))
      throw std::runtime_error("--out-dir " + out_dir.string() + ": cannot create the folder");
    std::vector<fs::path> problems;
    if (!a.list.empty()) {
      problems = readProblemList(a.list);
    } else if (!a.objects.empty()) {
      if (!fs::is_regular_file(a.templ))
        throw std::runtime_error(a.templ + ": template problem file not found");
      objects = listObjectFiles(a.objects);
      // The generated problems live beside the solutions, named after the objects.
      for (const fs::path& o : objects)
        problems.push_back(out_dir / (o.stem().string() + ".problem.json"));
    } else {
      problems.assign(a.problems.begin(), a.problems.end());
    }
    if (problems.empty()) throw std::runtime_error("the batch is empty");
    items = planBatch(problems, out_dir);
    // Generated problems are named after their objects, not "<object>.problem".
    for (std::size_t k = 0; k < objects.size(); ++k) {
      items[k].name = objects[k].stem().string();
      items[k].solution = out_dir / (items[k].name + ".solution.json");
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prehensile-cli batch: %s\n", e.what());
    return 2;
  }

  const std::vector<std::size_t> mine = shardItems(items.size(), a.shard);
  int done_before = 0;
  std::vector<std::size_t> todo;
  for (const std::size_t k : mine) {
    removeStaleTemporaries(items[k].solution);
    if (!a.force && isCompleteSolutionFile(items[k].solution)) {
      ++done_before;
    } else {
      todo.push_back(k);
    }
  }
  if (!a.quiet) {
    std::fprintf(stderr, "batch: %zu problems", items.size());
    if (a.shard.count > 1)
      std::fprintf(stderr, ", shard %d/%d has %zu", a.shard.index, a.shard.count, mine.size());
    std::fprintf(stderr, "; %d already solved, %zu to run -> %s\n", done_before, todo.size(),
                 out_dir.string().c_str());
  }

  // Scanned once: every problem of the batch resolves its hand against the same hands.
  const plugin::HandRegistry hands = scanHands(a.plugin_dirs);
  std::signal(SIGINT, onBatchInterrupt);
  std::signal(SIGTERM, onBatchInterrupt);
  int infeasible = 0, failed = 0, solved = 0;
  const auto batch_start = std::chrono::steady_clock::now();
  for (std::size_t t = 0; t < todo.size() && !g_batch_cancel.load(); ++t) {
    const BatchItem& item = items[todo[t]];
    const auto t0 = std::chrono::steady_clock::now();
    GraspProblem problem;
    SynthesisResult result;
    RankedSolutionText text;
    try {
      if (!objects.empty()) {
        writeFileAtomically(item.problem,
                            problemFromTemplate(a.templ, objects[todo[t]], item.name));
      }
      problem = readProblemFile(item.problem, hands, ProblemSearchPaths{dirs, a.packages});
      if (a.starts) problem.solver.starts = *a.starts;
      if (a.threads) problem.solver.threads = *a.threads;
      if (a.seed) problem.solver.seed = *a.seed;
      if (a.max_seconds) problem.solver.max_seconds_per_start = *a.max_seconds;
      validate(problem);
      SynthesisOptions options;
      options.diagnose_infeasible = a.diagnose;
      // No time bound on the diagnosis: a batch's files must not depend on the machine's
      // load (a resumed batch gives the same files as one run).
      options.diagnosis_max_seconds = 1e9;
      options.cancel = &g_batch_cancel;
      result = synthesizeGrasps(problem, options);
      // A cancelled solve is incomplete: writing it would make the resume skip it.
      if (result.stats.cancelled || g_batch_cancel.load()) break;
      text = serializeRankedSolution(problem, result, a.rank_by, a.quality, dirs.back());
      writeFileAtomically(item.solution, text.json);
    } catch (const std::exception& e) {
      ++failed;
      // Core errors already name the file they are about; name it only when they do not.
      const std::string what = e.what();
      const std::string file = item.problem.string();
      std::fprintf(stderr, "prehensile-cli batch: %s%s\n",
                   what.find(file) == std::string::npos ? (file + ": ").c_str() : "", what.c_str());
      continue;
    }
    ++solved;
    if (result.solutions.empty()) ++infeasible;
    if (!a.quiet) {
      const double secs =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - batch_start).count();
      const double eta =
          elapsed / static_cast<double>(t + 1) * static_cast<double>(todo.size() - t - 1);
      char best[48] = "no feasible grasp";
      if (!result.solutions.empty()) {
        double e = result.solutions.front().energy;
        for (const GraspSolution& s : result.solutions) e = std::min(e, s.energy);
        std::snprintf(best, sizeof best, "best energy %.6g", e);
      }
      std::fprintf(stderr,
                   "[%zu/%zu] %s: %d/%d starts feasible, %s, %s (quality %.1f ms), eta %s\n", t + 1,
                   todo.size(), item.name.c_str(), result.stats.feasible, result.stats.starts, best,
                   formatSeconds(secs).c_str(), text.quality_ms, formatSeconds(eta).c_str());
    }
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  if (g_batch_cancel.load()) {
    std::fprintf(stderr,
                 "batch interrupted after %d of %zu problems; run the same command again to "
                 "resume\n",
                 solved, todo.size());
    return 130;
  }
  if (!a.quiet) {
    std::fprintf(stderr,
                 "batch done: %d solved (%d without a feasible grasp), %d skipped, %d failed\n",
                 solved, infeasible, done_before, failed);
  }
  if (failed > 0) return 3;
  return infeasible > 0 ? 1 : 0;
}

namespace {
const CommandRegistration kBatch{
    "batch", "solve many problems (or objects), resumable, --shard I/N", 20, &runBatch};
}  // namespace

}  // namespace prehensile::cli
