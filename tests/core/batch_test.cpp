// Batch synthesis: shard slicing, batch planning, and the `batch` command resumed after a kill
// and split in shards, compared with one uninterrupted run.
#include "prehensile/core/analysis/batch.hpp"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;
using namespace prehensile;
using nlohmann::json;

const fs::path kRoot = PREHENSILE_DATA_DIR;

TEST(Shard, ParsesOnlyValidSlices) {
  ASSERT_TRUE(parseShard("2/5").has_value());
  EXPECT_EQ(parseShard("2/5")->index, 2);
  EXPECT_EQ(parseShard("2/5")->count, 5);
  for (const char* bad : {"0/3", "4/3", "1/0", "1", "a/b", "1/2/3", "-1/2", "1 /2", ""})
    EXPECT_FALSE(parseShard(bad).has_value()) << bad;
}

TEST(Shard, EveryItemRunsInExactlyOneShard) {
  for (const std::size_t size : {0u, 1u, 7u, 20u}) {
    for (int n = 1; n <= 6; ++n) {
      std::vector<int> runs(size, 0);
      for (int i = 1; i <= n; ++i)
        for (const std::size_t k : shardItems(size, {i, n})) ++runs.at(k);
      for (std::size_t k = 0; k < size; ++k) EXPECT_EQ(runs[k], 1) << size << " " << n << " " << k;
    }
  }
}

TEST(Batch, PlanNamesOutputsAndRejectsCollisions) {
  const auto items = planBatch({"a/x.json", "b/y.json"}, "out");
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[1].solution, fs::path("out/y.solution.json"));
  EXPECT_THROW(planBatch({"a/x.json", "b/x.json"}, "out"), std::runtime_error);
}

TEST(Batch, IncompleteFilesAreNotComplete) {
  const fs::path dir = fs::temp_directory_path() / "prehensile_batch_complete";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path f = dir / "p.solution.json";
  EXPECT_FALSE(isCompleteSolutionFile(f));
  std::ofstream(f) << R"({"format": "prehensile-solution/1", "solutions": [)";
  EXPECT_FALSE(isCompleteSolutionFile(f));
  std::ofstream(f) << R"({"format": "prehensile-solution/1", "solutions": [], "stats": {}})";
  EXPECT_TRUE(isCompleteSolutionFile(f));
  std::ofstream(dir / "p.solution.json.tmp-123") << "{";
  EXPECT_EQ(removeStaleTemporaries(f), 1);
  EXPECT_FALSE(fs::exists(dir / "p.solution.json.tmp-123"));
  fs::remove_all(dir);
}

// Problem files for the CLI batch: the shipped Example 1 under several names and seeds.
std::vector<fs::path> writeProblems(const fs::path& dir, int count) {
  fs::create_directories(dir);
  std::ifstream in(kRoot / "resources/problems/example1.json");
  const json base = json::parse(in);
  std::vector<fs::path> files;
  for (int i = 0; i < count; ++i) {
    json p = base;
    p["name"] = "ex1_" + std::to_string(i);
    p["solver"]["seed"] = 10 + i;
    p["solver"]["starts"] = 12;
    // No time budget: on a loaded machine or a sanitizer build a start cut short by the clock
    // would make the two runs differ.
    p["solver"]["max_seconds_per_start"] = 600;
    p["hand"] = (kRoot / base["hand"].get<std::string>()).string();
    const fs::path f = dir / ("ex1_" + std::to_string(i) + ".json");
    std::ofstream(f) << p.dump(2);
    files.push_back(f);
  }
  return files;
}

pid_t spawnCli(const std::vector<std::string>& args) {
  std::vector<std::string> all{PREHENSILE_CLI};
  all.insert(all.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& a : all) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  return rc == 0 ? pid : -1;
}

int runCli(const std::vector<std::string>& args) {
  const pid_t pid = spawnCli(args);
  if (pid < 0) return -1;
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::string> batchArgs(const std::vector<fs::path>& problems, const fs::path& out) {
  std::vector<std::string> args{"batch"};
  for (const auto& p : problems) args.push_back(p.string());
  for (const char* a : {"--threads", "1", "--quiet", "--out-dir"}) args.emplace_back(a);
  args.push_back(out.string());
  return args;
}

// A solution file without what depends on the clock (timings), for comparing runs.
json withoutTimings(const fs::path& f) {
  std::ifstream in(f);
  json j = json::parse(in);
  j["stats"].erase("wall_time_ms");
  for (auto& s : j["solutions"]) {
    s.erase("solve_time_ms");
    if (s.contains("quality")) s["quality"].erase("compute_time_ms");
  }
  return j;
}

std::map<std::string, json> solutionFiles(const fs::path& dir) {
  std::map<std::string, json> files;
  if (!fs::is_directory(dir)) return files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (name.ends_with(".solution.json")) files[name] = withoutTimings(e.path());
  }
  return files;
}

TEST(BatchCommand, KilledAndResumedGivesTheSameFilesAsOneRun) {
  const fs::path base = fs::temp_directory_path() / "prehensile_batch_resume";
  fs::remove_all(base);
  const auto problems = writeProblems(base / "problems", 5);

  ASSERT_EQ(runCli(batchArgs(problems, base / "whole")), 0);
  const auto whole = solutionFiles(base / "whole");
  ASSERT_EQ(whole.size(), problems.size());

  // Kill (no chance to clean up) as soon as the first file appears.
  const fs::path out = base / "resumed";
  const pid_t pid = spawnCli(batchArgs(problems, out));
  ASSERT_GT(pid, 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  while (solutionFiles(out).empty() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  const auto partial = solutionFiles(out);  // parses every file: none is half-written
  ASSERT_GE(partial.size(), 1u);
  EXPECT_LT(partial.size(), problems.size()) << "the batch finished before it was killed";
  for (const auto& [name, j] : partial) EXPECT_EQ(j, whole.at(name)) << name;

  EXPECT_EQ(runCli(batchArgs(problems, out)), 0);
  const auto resumed = solutionFiles(out);
  EXPECT_EQ(resumed, whole);
  for (const auto& e : fs::directory_iterator(out))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();

  // Everything done: a third run solves nothing and leaves the files alone.
  const auto stamp = fs::last_write_time(out / "ex1_0.solution.json");
  EXPECT_EQ(runCli(batchArgs(problems, out)), 0);
  EXPECT_EQ(fs::last_write_time(out / "ex1_0.solution.json"), stamp);
  fs::remove_all(base);
}

TEST(BatchCommand, TwoShardsCoverTheBatchExactlyOnce) {
  const fs::path base = fs::temp_directory_path() / "prehensile_batch_shards";
  fs::remove_all(base);
  const auto problems = writeProblems(base / "problems", 5);
  std::ofstream(base / "list.txt") << "# the batch\nproblems/ex1_0.json\n\n"
                                   << "problems/ex1_1.json\nproblems/ex1_2.json\n"
                                   << "problems/ex1_3.json\nproblems/ex1_4.json\n";
  ASSERT_EQ(runCli(batchArgs(problems, base / "whole")), 0);
  const auto whole = solutionFiles(base / "whole");
  std::map<std::string, json> joined;
  for (const char* shard : {"1/2", "2/2"}) {
    const fs::path out = base / (std::string("shard") + shard[0]);
    ASSERT_EQ(runCli({"batch", "--list", (base / "list.txt").string(), "--shard", shard,
                      "--threads", "1", "--quiet", "--out-dir", out.string()}),
              0);
    for (const auto& [name, j] : solutionFiles(out)) {
      EXPECT_TRUE(joined.emplace(name, j).second) << name << " solved by two shards";
    }
  }
  EXPECT_EQ(joined, whole);
  fs::remove_all(base);
}

TEST(BatchCommand, ObjectsFolderWithATemplateAndClearErrors) {
  const fs::path base = fs::temp_directory_path() / "prehensile_batch_objects";
  fs::remove_all(base);
  fs::create_directories(base / "objects");
  std::ofstream(base / "objects/small.json") << R"({"type": "ellipse", "semi_axes": [0.8, 0.7]})";
  std::ofstream(base / "objects/round.json") << R"({"type": "ellipse", "semi_axes": [0.75, 0.75]})";
  std::ofstream(base / "objects/broken.json") << R"({"type": "ellipse", "semi_axes": [)";
  const std::vector<std::string> args{"batch",
                                      "--objects",
                                      (base / "objects").string(),
                                      "--template",
                                      (kRoot / "resources/problems/example1.json").string(),
                                      "--starts",
                                      "8",
                                      "--threads",
                                      "1",
                                      "--quiet",
                                      "--out-dir",
                                      (base / "out").string()};
  // The broken object is reported (exit 3) and the others are solved.
  EXPECT_EQ(runCli(args), 3);
  EXPECT_TRUE(isCompleteSolutionFile(base / "out/small.solution.json"));
  EXPECT_TRUE(isCompleteSolutionFile(base / "out/round.solution.json"));
  EXPECT_FALSE(fs::exists(base / "out/broken.solution.json"));
  EXPECT_EQ(runCli({"batch", "--shard", "3/2", "x.json", "--out-dir", "o"}), 2);
  EXPECT_EQ(runCli({"batch", "x.json"}), 2);
  fs::remove_all(base);
}

}  // namespace
