// An evaluation of the kinestatic program allocates nothing once its workspace is set up
// (kinestatic_workspace.hpp): the optimisers evaluate it tens of thousands of times a solve,
// from every thread at once. Every heap allocation of the process is counted here (this test
// binary replaces malloc), over evaluations at points the workspace has seen
// once, so that caches filled lazily by design (a mesh's distance grid) are already filled.

#include <gtest/gtest.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <random>

#include "prehensile/core/io/problem_file.hpp"
#include "prehensile/core/optim/kinestatic_problem.hpp"
#include "prehensile/core/plugin/hand_registry.hpp"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// glibc's allocator under its own names: malloc and friends defined here take the place of
// the C library's for the whole process (shared libraries included), count, and forward.
// Counting operator new alone would miss Eigen, which allocates through malloc.
extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* p);

void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
void* memalign(std::size_t alignment, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(std::size_t alignment, std::size_t size) { return memalign(alignment, size); }
int posix_memalign(void** out, std::size_t alignment, std::size_t size) {
  void* p = memalign(alignment, size);
  if (!p) return ENOMEM;
  *out = p;
  return 0;
}
void free(void* p) { __libc_free(p); }
}

namespace prehensile {
namespace {

namespace fs = std::filesystem;
const fs::path kRoot = PREHENSILE_DATA_DIR;

void expectNoAllocation(const fs::path& file) {
  SCOPED_TRACE(file.string());
  const GraspProblem problem =
      readProblemFile(kRoot / file, plugin::defaultHandRegistry(), ProblemSearchPaths{{kRoot}, {}});
  KinestaticProblem p(std::make_shared<const GraspProblem>(problem));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(0.3, 0.7);
  std::vector<Eigen::VectorXd> points;
  for (int i = 0; i < 4; ++i) {
    Eigen::VectorXd y(p.variableCount());
    for (int k = 0; k < y.size(); ++k)
      y(k) = p.lowerBounds()(k) + u(rng) * (p.upperBounds()(k) - p.lowerBounds()(k));
    points.push_back(y);
  }
  // The caller's buffers, one set per selection as the solver's stages keep them.
  struct Buffers {
    Eigen::VectorXd grad, ce, ci;
    Eigen::MatrixXd Je, Ji;
  };
  Buffers buffers[2];
  double sum = 0;  // used, so that no call is optimised away
  auto evaluateAll = [&]() {
    for (const ConstraintSelection s : {ConstraintSelection::kTouching, ConstraintSelection::kAll})
      for (const Eigen::VectorXd& y : points) {
        auto& [grad, ce, ci, Je, Ji] = buffers[s == ConstraintSelection::kAll ? 1 : 0];
        sum += p.objective(y, &grad, s);
        p.equalities(y, ce, &Je, s);
        p.inequalities(y, ci, &Ji, s);
        sum += ce.sum() + ci.sum() + Je.sum() + Ji.sum();
        p.objective(y, nullptr, s);                   // cached
        p.setPalmBaseRotation(p.palmBaseRotation());  // drops the cache: the next is computed
        sum += p.objective(y, nullptr, s);
        p.equalities(y, ce, nullptr, s);
        p.inequalities(y, ci, nullptr, s);
        p.setPalmBaseRotation(p.palmBaseRotation());
      }
  };
  evaluateAll();  // sizes the caller's buffers, fills lazy caches
  const long before = g_allocations.load();
  evaluateAll();
  const long allocations = g_allocations.load() - before;
  EXPECT_EQ(allocations, 0) << "heap allocations in " << 2 * 2 * points.size()
                            << " evaluations (sum " << sum << ")";
}

TEST(EvaluationAllocation, PlanarExample1) {
  expectNoAllocation("resources/problems/example1.json");
}
TEST(EvaluationAllocation, SpatialExample2) {
  expectNoAllocation("resources/problems/example2.json");
}
TEST(EvaluationAllocation, FourFingerPadsWithSelfCollision) {
  expectNoAllocation("resources/problems/allegro_sphere40_pads.json");
}
TEST(EvaluationAllocation, MeshObject) { expectNoAllocation("objects/box/box.json"); }

TEST(EvaluationAllocation, TheCounterSeesAllocations) {
  const long before = g_allocations.load();
  auto* v = new std::vector<int>(100);
  const long after = g_allocations.load();
  delete v;
  EXPECT_GE(after - before, 2);
}

}  // namespace
}  // namespace prehensile
