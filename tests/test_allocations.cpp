// Zero heap allocations per sample in the steady state, counted: this executable replaces every
// global operator new/delete overload with a counting version (each new adds one to a global
// atomic counter, from any thread), and runs the life model of configs/uq-baseline.toml and
// configs/baseline.toml
//   1. batch by batch through LifeEvaluator::evaluate with a warm BatchScratch: after the first
//      batch (which creates the workspace), evaluating 16 more batches allocates exactly 0;
//   2. through the whole pipeline (run_samples: plan, evaluator, summaries, serial in-order
//      accumulation) at 1 and 2 threads, after a warm-up run: N and 4N samples allocate the
//      same number of times. That fixed count is the per-run setup: the 4 x threads token slots
//      with their buffers and BatchScratch (grown on each slot's first batch), the
//      accumulator's per-class failure counters (one map node per class that ever fails), the
//      two convergence-trace points and the final stopping decision.
// The pipeline run keeps no exact failure lives (exact_storage_cap = 0: quantiles from the
// sketch) and traces once (trace_growth 1000): with the defaults the exact-lives vector and the
// trace grow geometrically with N (O(log N) reallocations, none per sample), which is storage,
// not per-sample work. Below operator new, the executable also replaces malloc, calloc,
// realloc, the aligned allocators and free (forwarding to glibc's __libc_* entry points), so
// that allocations of every library in the process count too: oneTBB's task memory, Eigen's
// aligned_malloc, libstdc++'s. The same zero-per-sample checks hold for that count. Not in
// the sanitizer builds, whose runtimes own malloc (there the operator new count alone runs).
#include <catch2/catch.hpp>

#include <atomic>
#include <cerrno>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <new>
#include <string>
#include <vector>

#include "engine/config/config.hpp"
#include "engine/mc/pipeline.hpp"
#include "engine/mc/sampling_plan.hpp"
#include "engine/run/run_setup.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SERVOLIFE_COUNT_MALLOC 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer)
#define SERVOLIFE_COUNT_MALLOC 0
#endif
#endif
#ifndef SERVOLIFE_COUNT_MALLOC
#define SERVOLIFE_COUNT_MALLOC 1
#endif

namespace {

std::atomic<std::uint64_t> g_allocations{0};       // operator new
std::atomic<std::uint64_t> g_heap_allocations{0};  // malloc and friends (operator new included)

[[maybe_unused]] void count_heap_allocation() {
  g_heap_allocations.fetch_add(1, std::memory_order_relaxed);
}

void* counted_allocation(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}

void* counted_aligned_allocation(std::size_t size, std::align_val_t align) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const auto a = static_cast<std::size_t>(align);
  const std::size_t rounded = (size + a - 1) / a * a;  // aligned_alloc: a multiple of a
  if (void* p = std::aligned_alloc(a, rounded == 0 ? a : rounded)) return p;
  throw std::bad_alloc();
}

}  // namespace

#if SERVOLIFE_COUNT_MALLOC
// The C allocator, replaced in this executable (glibc resolves every library's malloc to the
// executable's definition); glibc's own implementation stays reachable as __libc_*.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* __libc_valloc(std::size_t);
void* __libc_pvalloc(std::size_t);
void __libc_free(void*);

void* malloc(std::size_t n) noexcept {
  count_heap_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) noexcept {
  count_heap_allocation();
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) noexcept {  // a move to a new block counts as one
  count_heap_allocation();
  return __libc_realloc(p, n);
}
void* memalign(std::size_t align, std::size_t n) noexcept {
  count_heap_allocation();
  return __libc_memalign(align, n);
}
void* aligned_alloc(std::size_t align, std::size_t n) noexcept {
  count_heap_allocation();
  return __libc_memalign(align, n);
}
int posix_memalign(void** out, std::size_t align, std::size_t n) noexcept {
  if (align % sizeof(void*) != 0 || (align & (align - 1)) != 0) return EINVAL;
  count_heap_allocation();
  void* p = __libc_memalign(align, n);
  if (p == nullptr && n != 0) return ENOMEM;
  *out = p;
  return 0;
}
void* valloc(std::size_t n) noexcept {
  count_heap_allocation();
  return __libc_valloc(n);
}
void* pvalloc(std::size_t n) noexcept {
  count_heap_allocation();
  return __libc_pvalloc(n);
}
void free(void* p) noexcept {
  __libc_free(p);
}
}
#endif

// Every replaceable global allocation function ([new.delete.single], [new.delete.array]).
void* operator new(std::size_t n) {
  return counted_allocation(n);
}
void* operator new[](std::size_t n) {
  return counted_allocation(n);
}
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_allocation(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return counted_allocation(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new(std::size_t n, std::align_val_t a) {
  return counted_aligned_allocation(n, a);
}
void* operator new[](std::size_t n, std::align_val_t a) {
  return counted_aligned_allocation(n, a);
}
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return counted_aligned_allocation(n, a);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  try {
    return counted_aligned_allocation(n, a);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept {
  std::free(p);
}

using namespace servolife;

namespace {

std::uint64_t allocations() {
  return g_allocations.load(std::memory_order_relaxed);
}

std::uint64_t heap_allocations() {
  return g_heap_allocations.load(std::memory_order_relaxed);
}

struct Counts {
  std::uint64_t operator_new = 0;
  std::uint64_t heap = 0;  // malloc and friends (0 in the sanitizer builds: not replaced)
};

Counts counts() {
  return {allocations(), heap_allocations()};
}

Counts since(const Counts& before) {
  const Counts now = counts();
  return {now.operator_new - before.operator_new, now.heap - before.heap};
}

PreparedRun prepared(const std::string& name, int threads, std::uint64_t samples) {
  // A filesystem path, not string concatenation: GCC 12 flags the latter here with a false
  // -Warray-bounds once malloc is declared in this file.
  const Config c =
      load_config((std::filesystem::path(SERVOLIFE_SOURCE_DIR) / "configs" / name).string());
  RunOverrides o;
  o.threads = threads;
  o.samples = samples;
  PreparedRun run = prepare_run(c, o);
  run.settings.exact_storage_cap = 0;  // quantiles from the sketch: no storage growing with N
  run.settings.trace_growth = 1000.0;  // trace at the first batch and at the end only
  return run;
}

// Allocations of one run_samples call of `samples` samples (after a warm-up call).
Counts run_allocations(const PreparedRun& run) {
  const Counts before = counts();
  const RunResult r = run_samples(run.settings, *run.evaluator, *run.plan);
  const Counts count = since(before);
  REQUIRE(r.accumulator.count() == run.settings.stopping.samples);
  return count;
}

}  // namespace

TEST_CASE("the counting operator new sees allocations", "[allocations]") {
  // The counter itself: a vector of 3 doubles is one allocation (guards against a build in
  // which the replacement is not linked and every count below is trivially 0).
  const std::uint64_t before = allocations();
  std::vector<double>* v = new std::vector<double>(3, 1.0);
  CHECK(allocations() - before == 2);  // the vector object and its buffer
  delete v;
}

TEST_CASE("the counting malloc sees every library's allocations", "[allocations]") {
  if (!SERVOLIFE_COUNT_MALLOC) {  // sanitizer build: malloc belongs to its runtime
    WARN("malloc is not replaced in a sanitizer build: only operator new is counted");
    return;
  }
  const Counts before = counts();
  void* p = std::malloc(24);
  void* q = std::realloc(p, 4096);
  void* a = std::aligned_alloc(64, 128);
  std::vector<double>* v = new std::vector<double>(3, 1.0);  // operator new -> malloc
  const Counts n = since(before);
  CHECK(n.heap == 5);
  CHECK(n.operator_new == 2);
  delete v;
  std::free(a);
  std::free(q);
}

TEST_CASE("LifeEvaluator::evaluate allocates nothing after the first batch", "[allocations]") {
  constexpr std::size_t kBatch = 1024;
  constexpr std::uint64_t kBatches = 17;  // a warm-up batch and 16 counted ones
  for (const char* name : {"uq-baseline.toml", "baseline.toml"}) {
    INFO(name);
    const PreparedRun run = prepared(name, 1, kBatches * kBatch);
    const std::size_t D = run.evaluator->dimensions();
    const std::uint64_t seed = run.settings.seed;
    // Plan points first (the plan is not the evaluator: its LHS block is made once per run).
    std::vector<double> u(kBatches * kBatch * D);
    PlanCursor cursor = run.plan->cursor();
    cursor.fill(seed, 0, u);
    std::vector<SampleResult> out(kBatch);
    BatchScratch scratch;
    const auto batch = [&](std::uint64_t b) {
      const std::span<const double> ub(u.data() + b * kBatch * D, kBatch * D);
      run.evaluator->evaluate(seed, b * kBatch, ub, out, scratch);
    };
    batch(0);  // warm-up: creates the workspace (the nominal model's copy, particle buffers)
    const Counts before = counts();
    for (std::uint64_t b = 1; b < kBatches; ++b) batch(b);
    // 16 x 1024 samples, exact count 0 (any allocation in the per-sample path shows here),
    // through operator new and through malloc.
    const Counts n = since(before);
    CHECK(n.operator_new == 0);
    CHECK(n.heap == 0);
    CHECK(scratch.growths() == 1);  // the workspace, created once
  }
}

TEST_CASE("run_samples: the allocation count does not depend on the number of samples",
          "[allocations]") {
  constexpr std::uint64_t kN = 8 * 1024;  // 8 batches of the configs' 1024
  for (const char* name : {"uq-baseline.toml", "baseline.toml"}) {
    for (int threads : {1, 2}) {
      INFO(name << ", " << threads << " threads");
      const PreparedRun small = prepared(name, threads, kN);
      const PreparedRun large = prepared(name, threads, 4 * kN);
      run_allocations(small);  // warm-up: oneTBB's worker threads, lazily built statics
      const Counts counted = run_allocations(small);
      const Counts counted4 = run_allocations(large);
      const std::uint64_t n = counted.operator_new;
      // Exact: the same fixed setup count for 8,192 and 32,768 samples, so 0 per sample;
      // the same for malloc (oneTBB's tasks and arenas included).
      CHECK(counted4.operator_new == n);
      CHECK(counted4.heap == counted.heap);
      INFO("malloc-level count " << counted.heap);
      // What the fixed count is (measured: uq-baseline 213 at 1 thread, 398 at 2; baseline
      // 187 / 356; malloc-level the same: oneTBB allocated nothing more): about 46 per token slot
      // (the slot, its u/results buffers, the workspace, and the batch summary's four vectors grown
      // by doubling up to the 1024 failures of its first batch: 3 x 11 of them) and about 25 per
      // run (slot ring, accumulator, classes, trace points, statistics of the stopping decision).
      // Bound: 50 per slot + 50.
      const std::uint64_t tokens = 4 * static_cast<std::uint64_t>(threads);
      CHECK(n <= 50 * tokens + 50);
    }
  }
}
