// Throughput of the libm functions on the per-sample path (glibc, scalar), over 1024
// arguments in the ranges the life model uses: the bound of docs/performance.md (count per
// sample x cost per call). Reported in docs/performance.md, never asserted.
#include <array>
#include <cmath>
#include <cstddef>

#include <benchmark/benchmark.h>

namespace {

constexpr std::size_t kN = 1024;

// u in (0, 1), stratified like the particle draws.
std::array<double, kN> uniforms() {
  std::array<double, kN> u{};
  for (std::size_t i = 0; i < kN; ++i) u[i] = (static_cast<double>(i) + 0.5) / kN;
  return u;
}

template <class F>
void run(benchmark::State& state, F f) {
  const std::array<double, kN> u = uniforms();
  for (auto _ : state) {
    double s = 0.0;
    for (const double x : u) s += f(x);
    benchmark::DoNotOptimize(s);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kN));
  state.counters["ns/call"] =
      benchmark::Counter(static_cast<double>(state.iterations() * kN),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_log(benchmark::State& s) {
  run(s, [](double u) { return std::log(u); });
}
void BM_log1p(benchmark::State& s) {
  run(s, [](double u) { return std::log1p(-u); });
}
void BM_exp(benchmark::State& s) {
  run(s, [](double u) { return std::exp(-3.0 * u); });
}
void BM_expm1(benchmark::State& s) {
  run(s, [](double u) { return std::expm1(-u); });
}
void BM_pow(benchmark::State& s) {
  run(s, [](double u) { return std::pow(3.0 * u, 0.66); });
}
void BM_cos(benchmark::State& s) {
  run(s, [](double u) { return std::cos(3.14 * u); });
}
void BM_acos(benchmark::State& s) {
  run(s, [](double u) { return std::acos(2.0 * u - 1.0); });
}
void BM_sqrt(benchmark::State& s) {
  run(s, [](double u) { return std::sqrt(u); });
}
BENCHMARK(BM_log);
BENCHMARK(BM_log1p);
BENCHMARK(BM_exp);
BENCHMARK(BM_expm1);
BENCHMARK(BM_pow);
BENCHMARK(BM_cos);
BENCHMARK(BM_acos);
BENCHMARK(BM_sqrt);

}  // namespace

BENCHMARK_MAIN();
