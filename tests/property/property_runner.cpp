// prehensile-property: the solver under random valid problems (docs/fuzzing.md, "Solver
// properties"). Generates problems (problem_generator.hpp) or replays a corpus, solves each in
// a child process (so that a crash or a hang is a finding, not the end of the run), checks
// every property (property_checks.hpp), shrinks what fails to a small reproducer and writes it
// where --shrink-to says (the corpus that CI replays).
//
//   prehensile-property --seed 1 --count 300 --starts 2
//   prehensile-property --seconds 3600 --shrink-to tests/data/property-corpus
//   prehensile-property --corpus tests/data/property-corpus

#include <sys/resource.h>
#include <sys/time.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "prehensile/core/io/problem_file.hpp"
#include "property/problem_generator.hpp"
#include "property/property_checks.hpp"

namespace fs = std::filesystem;
using namespace prehensile::property;
using OJson = nlohmann::ordered_json;

namespace {

/// Set by SIGINT or SIGTERM: launch nothing more, stop what runs, print the summary.
volatile std::sig_atomic_t g_stop = 0;
void onStop(int) { g_stop = 1; }

struct Options {
  std::uint64_t seed = 1;
  std::uint64_t first = 0;
  long long count = -1;
  double seconds = -1;
  int starts = 2;
  int jobs = 1;
  int determinism_every = 10;
  int diagnose_every = 1;
  double timeout = 900;
  double shrink_seconds = 900;
  int shrink_per_property = 3;
  bool shrink = true;
  bool keep = false;
  bool quiet = false;
  bool read_only = false;
  fs::path corpus;
  fs::path shrink_problem;
  fs::path out = fs::temp_directory_path() / "prehensile-property";
  fs::path shrink_to;
  fs::path repo = PREHENSILE_DATA_DIR;
};

[[noreturn]] void usage(int status) {
  std::cout <<
      R"(usage: prehensile-property [options]
  --seed S              generator seed (default 1)
  --first I             first problem index (default 0)
  --count N             problems to run (default 100 unless --seconds/--hours)
  --seconds T, --hours H  run until this much wall time has passed
  --starts N            solver starts per problem (default 2)
  --jobs J              problems solved at the same time, one thread each (default 1)
  --determinism-every K also solve every K-th problem on 2 threads and compare (default 10, 0: never)
  --diagnose-every K    diagnose every K-th infeasible problem (default 1: all; 0: none)
  --timeout S           per-problem limit in seconds, a hang beyond it (default 900)
  --corpus PATH         replay a corpus folder (one problem.json per subfolder) or one problem
  --shrink-problem DIR  solve DIR/problem.json (with its files) and shrink it if it fails
  --out DIR             work folder; failing problems are kept in DIR/failures (default
                        $TMPDIR/prehensile-property)
  --shrink-to DIR       write each failure's shrunk reproducer into DIR/<name>/ (a corpus)
  --no-shrink           keep failures as they are
  --shrink-seconds T    time budget of one shrink (default 900)
  --shrink-per-property N  shrink the first N failures of each property only (default 3)
  --keep                keep every problem's folder, not only failing ones
                        (with --read-only: every generated problem, in DIR/work)
  --repo DIR            repository root (hands, test data; default the source tree)
  --quiet               one line per failure and the summary only
  --read-only           only generate and read each problem (the generator's own check)
Exit status: 0 when every property held, 1 when one failed, 2 for bad arguments.
)";
  std::exit(status);
}

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "prehensile-property: " << a << " needs a value\n";
        usage(2);
      }
      return argv[++i];
    };
    try {
      if (a == "--seed")
        o.seed = std::stoull(value());
      else if (a == "--first")
        o.first = std::stoull(value());
      else if (a == "--count")
        o.count = std::stoll(value());
      else if (a == "--seconds")
        o.seconds = std::stod(value());
      else if (a == "--hours")
        o.seconds = 3600 * std::stod(value());
      else if (a == "--starts")
        o.starts = std::stoi(value());
      else if (a == "--jobs")
        o.jobs = std::max(1, std::stoi(value()));
      else if (a == "--determinism-every")
        o.determinism_every = std::stoi(value());
      else if (a == "--diagnose-every")
        o.diagnose_every = std::stoi(value());
      else if (a == "--timeout")
        o.timeout = std::stod(value());
      else if (a == "--corpus")
        o.corpus = value();
      else if (a == "--shrink-problem")
        o.shrink_problem = value();
      else if (a == "--out")
        o.out = value();
      else if (a == "--shrink-to")
        o.shrink_to = value();
      else if (a == "--no-shrink")
        o.shrink = false;
      else if (a == "--shrink-seconds")
        o.shrink_seconds = std::stod(value());
      else if (a == "--shrink-per-property")
        o.shrink_per_property = std::stoi(value());
      else if (a == "--keep")
        o.keep = true;
      else if (a == "--repo")
        o.repo = value();
      else if (a == "--quiet")
        o.quiet = true;
      else if (a == "--read-only")
        o.read_only = true;
      else if (a == "--help" || a == "-h")
        usage(0);
      else {
        std::cerr << "prehensile-property: unknown argument " << a << "\n";
        usage(2);
      }
    } catch (const std::logic_error&) {
      std::cerr << "prehensile-property: bad value for " << a << "\n";
      usage(2);
    }
  }
  if (o.count < 0 && o.seconds < 0) o.count = 100;
  if (o.starts < 1) usage(2);
  o.repo = fs::absolute(o.repo);
  return o;
}

std::string readText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
void writeText(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// ---- One problem in a child process ----

struct Task {
  std::string name;
  fs::path folder;  ///< Holds problem.json and its files.
  std::string summary;
  CheckOptions check;
};

struct Finished {
  CheckOutcome outcome;
  double cpu_seconds = 0;
  double wall_seconds = 0;
};

pid_t launch(const Task& t, double timeout) {
  std::cout.flush();
  std::cerr.flush();
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("prehensile-property: fork");
    std::exit(3);
  }
  if (pid > 0) return pid;
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  // The child: limited in time, and what it finds goes to outcome.json.
  struct itimerval limit {};
  limit.it_value.tv_sec = static_cast<time_t>(timeout);
  setitimer(ITIMER_REAL, &limit, nullptr);
  CheckOutcome o = checkProblem(t.folder / "problem.json", t.check);
  writeText(t.folder / "outcome.json", toJson(o).dump(1));
  std::cout.flush();
  _exit(0);
}

CheckOutcome collect(const Task& t, int status) {
  CheckOutcome o;
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    o.accepted = o.solved = true;
    o.result = sig == SIGALRM ? "hang" : "crash";
    o.failures.push_back({sig == SIGALRM ? kHang : kCrash,
                          sig == SIGALRM ? "still running after the time limit"
                                         : std::string("killed by signal ") + std::to_string(sig) +
                                               " (" + strsignal(sig) + ")"});
    return o;
  }
  const fs::path f = t.folder / "outcome.json";
  std::error_code ec;
  if (WEXITSTATUS(status) != 0 || !fs::exists(f, ec)) {
    o.result = "crash";
    o.failures.push_back(
        {kCrash, "exited with status " + std::to_string(WEXITSTATUS(status)) + " and no outcome"});
    return o;
  }
  try {
    o = outcomeFromJson(nlohmann::json::parse(readText(f)));
  } catch (const std::exception& e) {
    o.failures.push_back({kCrash, std::string("unreadable outcome: ") + e.what()});
  }
  return o;
}

double seconds(const struct timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; }

/// Runs one task to its end (for shrinking and the corpus).
Finished runOne(const Task& t, double timeout) {
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = launch(t, timeout);
  int status = 0;
  struct rusage usage {};
  while (wait4(pid, &status, 0, &usage) < 0 && errno == EINTR) {
  }
  Finished f;
  f.outcome = collect(t, status);
  f.cpu_seconds = seconds(usage.ru_utime) + seconds(usage.ru_stime);
  f.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return f;
}

// ---- Shrinking ----

/// Copies a problem folder's inputs (not its outputs).
void copyInputs(const fs::path& from, const fs::path& to) {
  fs::create_directories(to);
  for (const auto& e : fs::directory_iterator(from)) {
    const std::string n = e.path().filename().string();
    if (n == "outcome.json" || n.rfind("solution", 0) == 0 || n == "problem.json") continue;
    if (e.is_regular_file()) fs::copy_file(e.path(), to / n, fs::copy_options::overwrite_existing);
  }
}

OJson roundNumbers(const OJson& j) {
  if (j.is_number_float()) {
    const double v = j.get<double>();
    char b[32];
    std::snprintf(b, sizeof b, "%.2g", v);
    return std::strtod(b, nullptr);
  }
  if (j.is_structured()) {
    OJson o = j;
    for (auto& v : o) v = roundNumbers(v);
    return o;
  }
  return j;
}

/// Smaller or simpler variants of a problem, most promising first.
std::vector<std::pair<std::string, OJson>> candidates(const OJson& p) {
  std::vector<std::pair<std::string, OJson>> out;
  auto with = [&](const std::string& what, auto edit) {
    OJson q = p;
    edit(q);
    if (q != p) out.emplace_back(what, std::move(q));
  };
  const int starts = p.contains("solver") ? p["solver"].value("starts", 32) : 32;
  if (starts > 1) {
    with("one start", [](OJson& q) { q["solver"]["starts"] = 1; });
    with("half the starts", [&](OJson& q) { q["solver"]["starts"] = starts / 2; });
  }
  if (p.contains("contacts") && p["contacts"].size() > 1)
    for (std::size_t k = 0; k < p["contacts"].size(); ++k)
      with("without contact " + std::to_string(k),
           [&](OJson& q) { q["contacts"].erase(q["contacts"].begin() + static_cast<long>(k)); });
  for (const char* key :
       {"external_wrench", "palm_bounds", "torque_limits", "joint_stiffness", "phalanx_samples"})
    with(std::string("without ") + key, [&](OJson& q) { q.erase(key); });
  if (p.contains("torque_limits"))
    for (const char* key : {"min", "max"})
      with(std::string("without torque_limits/") + key, [&](OJson& q) {
        q["torque_limits"].erase(key);
        if (q["torque_limits"].empty()) q.erase("torque_limits");
      });
  if (p.contains("solver"))
    for (const char* key : {"method", "staged_initialisation", "staged_attempts", "max_iterations",
                            "feasibility_tolerance", "max_solutions"})
      with(std::string("without solver/") + key, [&](OJson& q) { q["solver"].erase(key); });
  static const std::vector<std::vector<std::string>> kContactKeys = {
      {"region"},       {"model", "stiffness"}, {"stiffness"}, {"friction"}, {"torsional_friction"},
      {"align_normal"}, {"fingertip"}};
  if (p.contains("contacts"))
    for (std::size_t k = 0; k < p["contacts"].size(); ++k)
      for (const auto& keys : kContactKeys)
        with("contact " + std::to_string(k) + " without " + keys[0], [&](OJson& q) {
          for (const auto& key : keys) q["contacts"][k].erase(key);
        });
  if (p.contains("contact_defaults"))
    for (const auto& keys : kContactKeys)
      with("defaults without " + keys[0], [&](OJson& q) {
        for (const auto& key : keys) q["contact_defaults"].erase(key);
      });
  if (p.contains("external_wrench"))
    with("force only", [](OJson& q) {
      for (int i = 3; i < 6; ++i) q["external_wrench"][i] = 0;
    });
  if (p.contains("contact_defaults") && p["contact_defaults"].empty())
    with("without the empty contact_defaults", [](OJson& q) { q.erase("contact_defaults"); });
  with("numbers to 2 digits", [](OJson& q) {
    for (const char* key : {"object", "contact_defaults", "contacts", "joint_stiffness",
                            "torque_limits", "external_wrench"})
      if (q.contains(key) && !(std::string(key) == "object" && q[key].value("type", "") == "mesh"))
        q[key] = roundNumbers(q[key]);
  });
  return out;
}

/// The same property failing the same way: a new failure, or the same open finding (so that
/// shrinking does not drift from one finding to another of the same property).
bool stillFails(const CheckOutcome& o, const std::string& property, const std::string& known) {
  for (const PropertyFailure& f : o.failures)
    if (f.property == property && f.known == known) return true;
  return false;
}

/// Greedy: apply the first variant that still fails the property, until none does.
fs::path shrink(const Task& failing, const std::string& property, const std::string& known,
                const Options& opt, std::string& log) {
  const auto t0 = std::chrono::steady_clock::now();
  OJson best = OJson::parse(readText(failing.folder / "problem.json"));
  const fs::path base = failing.folder.parent_path() / (failing.name + "-shrink");
  fs::remove_all(base);
  fs::create_directories(base);
  fs::path best_folder = base / "best";
  copyInputs(failing.folder, best_folder);
  writeText(best_folder / "problem.json", best.dump(2) + "\n");
  int attempt = 0, accepted = 0;
  bool progress = true;
  while (progress) {
    progress = false;
    for (auto& [what, variant] : candidates(best)) {
      if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() >
          opt.shrink_seconds) {
        log += "  shrink: time budget spent\n";
        progress = false;
        break;
      }
      Task t = failing;
      t.folder = base / ("try" + std::to_string(++attempt));
      copyInputs(best_folder, t.folder);
      writeText(t.folder / "problem.json", variant.dump(2) + "\n");
      const Finished f = runOne(t, opt.timeout);
      if (stillFails(f.outcome, property, known)) {
        log += "  shrink: " + what + ": still fails\n";
        best = variant;
        fs::remove_all(best_folder);
        fs::rename(t.folder, best_folder);
        ++accepted;
        progress = true;
        break;
      }
      fs::remove_all(t.folder);
    }
  }
  log += "  shrink: " + std::to_string(accepted) + " of " + std::to_string(attempt) +
         " variants kept\n";
  if (accepted > 0) {
    best["description"] =
        "Shrunk from " + failing.name + " (" + failing.summary + "), failing " + property + ".";
    writeText(best_folder / "problem.json", best.dump(2) + "\n");
  }
  return best_folder;
}

// ---- The run ----

struct Totals {
  long long problems = 0, accepted = 0, with_feasible = 0, feasible_grasps = 0, infeasible = 0,
            diagnosed = 0, compared = 0, failing = 0;
  double cpu = 0;
  std::map<std::string, int> by_property;
  std::map<std::string, int> known;  ///< Problems that show an open finding, by its id.
};

bool isNew(const PropertyFailure& f) { return f.known.empty(); }
bool anyNew(const CheckOutcome& o) {
  return std::any_of(o.failures.begin(), o.failures.end(), isNew);
}

std::string slug(const std::string& s) {
  std::string out;
  for (char c : s) out += std::isalnum(static_cast<unsigned char>(c)) ? c : '-';
  return out;
}

/// A failure: kept in out/failures, shrunk, and written to the corpus folder if asked.
void handleFailure(const Task& t, const Finished& f, const Options& opt) {
  const fs::path kept = opt.out / "failures" / t.name;
  fs::remove_all(kept);
  fs::create_directories(kept.parent_path());
  fs::rename(t.folder, kept);
  std::string log;
  for (const PropertyFailure& x : f.outcome.failures)
    log += "  FAIL " + x.property + ": " + x.detail + "\n";
  std::cout << log << "  kept in " << kept.string() << "\n";
  if (!opt.shrink) return;
  // The first few failures of each property are shrunk; a property that fails often would
  // otherwise spend the run's time shrinking the same finding again.
  static std::map<std::string, int> shrunk;
  std::string first = f.outcome.failures.front().property;
  for (const PropertyFailure& x : f.outcome.failures)
    if (isNew(x)) {
      first = x.property;
      break;
    }
  if (++shrunk[first] > opt.shrink_per_property) {
    std::cout << "  not shrunk: " << opt.shrink_per_property << " failures of " << first
              << " already were\n";
    return;
  }
  Task k = t;
  k.folder = kept;
  std::string property = f.outcome.failures.front().property;
  std::string known = f.outcome.failures.front().known;
  for (const PropertyFailure& x : f.outcome.failures)
    if (isNew(x)) {
      property = x.property;
      known.clear();
      break;
    }
  std::string shrink_log;
  const fs::path small = shrink(k, property, known, opt, shrink_log);
  std::cout << shrink_log << "  reproducer: " << (small / "problem.json").string() << "\n";
  if (opt.shrink_to.empty()) return;
  const fs::path dest = opt.shrink_to / (t.name + "-" + slug(property));
  fs::remove_all(dest);
  copyInputs(small, dest);
  fs::copy_file(small / "problem.json", dest / "problem.json");
  writeText(dest / "finding.txt", "property: " + property + "\nproblem: " + t.name + " (" +
                                      t.summary + ")\n" + "found:\n" + log + "shrunk:\n" +
                                      shrink_log +
                                      "replay: build/tests/property/prehensile-property --corpus " +
                                      dest.string() + "\n");
  std::cout << "  corpus entry: " << dest.string() << "\n";
}

void account(Totals& tot, const Task& t, const Finished& f, const Options& opt, long long n) {
  const CheckOutcome& o = f.outcome;
  ++tot.problems;
  tot.cpu += f.cpu_seconds;
  tot.accepted += o.accepted;
  tot.with_feasible += o.feasible_grasps > 0;
  tot.feasible_grasps += o.feasible_grasps;
  tot.infeasible += o.solved && o.feasible_grasps == 0;
  tot.diagnosed += o.diagnosed;
  tot.compared += o.compared;
  std::set<std::string> props, known;
  for (const PropertyFailure& x : o.failures)
    (isNew(x) ? props : known).insert(isNew(x) ? x.property : x.known);
  for (const std::string& p : props) ++tot.by_property[p];
  for (const std::string& k : known) ++tot.known[k];
  const bool failed = anyNew(o);
  tot.failing += failed;
  std::string status = failed ? "FAILED" : "ok";
  for (const std::string& k : known) status += " (open finding " + k + ")";
  if (!opt.quiet || !o.failures.empty()) {
    char head[64];
    std::snprintf(head, sizeof head, "[%5lld] ", n);
    std::cout << head << t.name << ": " << status << ", "
              << (o.result.empty() ? "not solved" : o.result) << ", "
              << std::to_string(f.cpu_seconds).substr(0, 5) << " s cpu"
              << (o.compared ? ", compared" : "") << " | " << t.summary << "\n";
  }
  if (failed) {
    handleFailure(t, f, opt);
  } else if (!known.empty() && tot.known[*known.begin()] <= 3) {
    // The first few problems of each open finding are kept for a look.
    const fs::path kept = opt.out / "known" / t.name;
    fs::remove_all(kept);
    fs::create_directories(kept.parent_path());
    fs::rename(t.folder, kept);
    for (const PropertyFailure& x : o.failures)
      std::cout << "  open finding " << x.known << ": " << x.property << ": " << x.detail << "\n";
    std::cout << "  kept in " << kept.string() << "\n";
  } else if (!opt.keep) {
    fs::remove_all(t.folder);
  }
  std::cout.flush();
}

void summary(const Totals& t, double wall, const std::string& what) {
  std::cout << "\nproperty " << what << ": " << t.problems << " problems (" << t.accepted
            << " accepted), " << t.with_feasible << " with feasible grasps, " << t.feasible_grasps
            << " feasible grasps checked, " << t.infeasible << " infeasible (" << t.diagnosed
            << " diagnosed), " << t.compared << " compared across thread counts\n";
  char line[160];
  std::snprintf(line, sizeof line, "CPU %.1f s (%.2f s per problem), wall %.1f s\n", t.cpu,
                t.problems ? t.cpu / static_cast<double>(t.problems) : 0.0, wall);
  std::cout << line;
  for (const auto& [k, n] : t.known)
    std::cout << "open finding " << k << " (reported, awaiting its fix): " << n << " problems\n";
  if (t.by_property.empty()) {
    std::cout << "failures: none\n";
  } else {
    std::cout << "failures: " << t.failing << " problems; by property:";
    for (const auto& [p, n] : t.by_property) std::cout << " " << p << " " << n;
    std::cout << "\n";
  }
}

std::vector<fs::path> corpusProblems(const fs::path& corpus) {
  std::vector<fs::path> out;
  if (fs::is_regular_file(corpus)) return {corpus};
  if (fs::is_regular_file(corpus / "problem.json")) return {corpus / "problem.json"};
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(corpus, ec))
    if (fs::is_regular_file(e.path() / "problem.json")) out.push_back(e.path() / "problem.json");
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const Options opt = parse(argc, argv);
  std::signal(SIGPIPE, SIG_IGN);
  // Without SA_RESTART, so that the wait for a child returns at once.
  struct sigaction stop {};
  stop.sa_handler = onStop;
  sigemptyset(&stop.sa_mask);
  sigaction(SIGINT, &stop, nullptr);
  sigaction(SIGTERM, &stop, nullptr);
  fs::create_directories(opt.out / "work");
  const auto t0 = std::chrono::steady_clock::now();
  const auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  };
  Totals tot;

  if (!opt.shrink_problem.empty()) {
    Task t;
    t.name = fs::absolute(opt.shrink_problem).lexically_normal().filename().string();
    if (t.name.empty()) t.name = "problem";
    t.folder = opt.out / "work" / t.name;
    fs::remove_all(t.folder);
    copyInputs(opt.shrink_problem, t.folder);
    fs::copy_file(opt.shrink_problem / "problem.json", t.folder / "problem.json");
    t.summary = (opt.shrink_problem / "problem.json").string();
    t.check.repo_root = opt.repo;
    Finished f = runOne(t, opt.timeout);
    if (f.outcome.failures.empty()) {
      std::cout << t.name << ": every property holds, nothing to shrink\n";
      return 0;
    }
    handleFailure(t, f, opt);
    return 1;
  }

  if (!opt.corpus.empty()) {
    const std::vector<fs::path> problems = corpusProblems(opt.corpus);
    if (problems.empty()) {
      std::cerr << "prehensile-property: no problem.json in " << opt.corpus << "\n";
      return 2;
    }
    long long n = 0;
    for (const fs::path& problem : problems) {
      if (g_stop) break;
      // Work on a copy: the corpus is never written to.
      Task t;
      t.name = problem.parent_path().filename().string();
      t.folder = opt.out / "work" / ("corpus-" + t.name);
      fs::remove_all(t.folder);
      copyInputs(problem.parent_path(), t.folder);
      fs::copy_file(problem, t.folder / "problem.json");
      t.summary = problem.string();
      t.check.repo_root = opt.repo;
      t.check.determinism = opt.determinism_every != 0;
      t.check.diagnose = opt.diagnose_every != 0;
      Options o = opt;
      o.shrink = false;
      o.shrink_to.clear();
      account(tot, t, runOne(t, opt.timeout), o, ++n);
    }
    summary(tot, elapsed(), "corpus replay of " + opt.corpus.string());
    return tot.failing ? 1 : 0;
  }

  GeneratorOptions gen;
  gen.starts = opt.starts;
  gen.repo_root = opt.repo;
  if (opt.read_only) {
    // Every problem must be valid: read each one (in this process) and count refusals.
    long long n = 0, refused = 0;
    for (std::uint64_t i = opt.first; opt.count < 0 || n < opt.count; ++i, ++n) {
      if (opt.seconds >= 0 && elapsed() >= opt.seconds) break;
      const GeneratedProblem g = generateProblem(opt.seed, i, gen);
      const fs::path folder = opt.out / "work" / g.name;
      fs::remove_all(folder);
      try {
        (void)prehensile::readProblemFile(writeProblem(g, folder),
                                          prehensile::plugin::defaultHandRegistry(),
                                          prehensile::ProblemSearchPaths{{opt.repo}});
        // --keep leaves the problems in DIR/work: a folder to pick from for --corpus.
        if (!opt.keep) fs::remove_all(folder);
      } catch (const std::exception& e) {
        ++refused;
        std::cout << g.name << ": refused: " << e.what() << " | " << g.summary << "\n";
      }
    }
    std::cout << n << " problems generated and read, " << refused << " refused\n";
    return refused ? 1 : 0;
  }
  std::map<pid_t, std::pair<Task, std::chrono::steady_clock::time_point>> running;
  std::uint64_t index = opt.first;
  long long launched = 0, done = 0;
  long long infeasible_seen = 0;
  auto more = [&] {
    if (g_stop) return false;
    if (opt.count >= 0 && launched >= opt.count) return false;
    if (opt.seconds >= 0 && elapsed() >= opt.seconds) return false;
    return true;
  };
  while (more() || !running.empty()) {
    while (more() && static_cast<int>(running.size()) < opt.jobs) {
      const GeneratedProblem g = generateProblem(opt.seed, index, gen);
      Task t;
      t.name = g.name;
      t.summary = g.summary;
      t.folder = opt.out / "work" / g.name;
      fs::remove_all(t.folder);
      writeProblem(g, t.folder);
      t.check.repo_root = opt.repo;
      t.check.determinism =
          opt.determinism_every > 0 && (index - opt.first) % opt.determinism_every == 0;
      // Diagnose every K-th problem (whether it turns out infeasible is known only after).
      t.check.diagnose = opt.diagnose_every > 0 && (index - opt.first) % opt.diagnose_every == 0;
      const pid_t pid = launch(t, opt.timeout);
      running.emplace(pid, std::make_pair(t, std::chrono::steady_clock::now()));
      ++index;
      ++launched;
    }
    int status = 0;
    struct rusage usage {};
    const pid_t pid = wait4(-1, &status, 0, &usage);
    if (pid < 0) {
      if (errno == EINTR) {
        // Stopped: the problems still running are abandoned, not counted.
        if (g_stop)
          for (const auto& [child, task] : running) kill(child, SIGKILL);
        continue;
      }
      break;
    }
    if (g_stop && WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) {
      running.erase(pid);
      continue;
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    Finished f;
    const Task t = it->second.first;
    f.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - it->second.second).count();
    running.erase(it);
    f.outcome = collect(t, status);
    f.cpu_seconds = seconds(usage.ru_utime) + seconds(usage.ru_stime);
    infeasible_seen += f.outcome.solved && f.outcome.feasible_grasps == 0;
    account(tot, t, f, opt, ++done);
    if (opt.quiet && done % 500 == 0) {
      char line[200];
      std::snprintf(line, sizeof line,
                    "progress: %lld problems, last %s, %lld feasible grasps checked, CPU %.0f s, "
                    "wall %.0f s, %lld failing\n",
                    done, t.name.c_str(), tot.feasible_grasps, tot.cpu, elapsed(), tot.failing);
      std::cout << line << std::flush;
    }
  }
  if (g_stop) std::cout << "stopped by a signal after " << done << " problems\n";
  summary(tot, elapsed(),
          "run, seed " + std::to_string(opt.seed) + ", problems " + std::to_string(opt.first) +
              " to " + std::to_string(index == opt.first ? index : index - 1) +
              (g_stop ? " (the last abandoned)" : "") + ", " + std::to_string(opt.starts) +
              " starts each");
  return tot.failing ? 1 : 0;
}
