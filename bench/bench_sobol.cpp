// Costs of the Sobol-index machinery apart from the model: the Saltelli design through
// run_samples with a cheap model (Ishigami: the design and pipeline overhead per row), the
// estimators over N base rows, and one bootstrap replicate at the life model's d = 14.
// Reported in docs/performance.md, never asserted.
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>

#include "engine/mc/random_streams.hpp"
#include "engine/run/analytic_models.hpp"
#include "engine/studies/sobol.hpp"

using namespace servolife;

namespace {

AnalyticConfig ishigami() {
  return *read_analytic_config("[analytic]\nmodel = \"ishigami\"\n", "bench.toml");
}

// N = 2^14 base rows, 6 N rows (A, B, AB_1..3, BA_W), no bootstrap; threads = state.range(0).
void BM_SobolIshigamiDesign(benchmark::State& state) {
  const AnalyticEvaluator model(ishigami());
  SobolSettings s;
  s.base = 1 << 14;
  s.bootstrap = 0;
  s.threads = static_cast<int>(state.range(0));
  s.output_offset = model.offset();
  for (auto _ : state) benchmark::DoNotOptimize(sobol_analysis(model, s).variance);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(s.base) * 6);
}
BENCHMARK(BM_SobolIshigamiDesign)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

// One replicate's estimates at d = 14 and N = 2^14 (outputs of uniform noise).
void BM_SaltelliEstimates(benchmark::State& state) {
  constexpr std::size_t d = 14;
  constexpr std::uint64_t n = 1 << 14;
  std::vector<double> f(n * (d + 3));
  SampleRng rng = make_rng(1, 0, Stream::parameters);
  for (double& x : f) x = uniform_open(rng);
  std::vector<std::uint32_t> rows(n);
  for (std::uint32_t j = 0; j < n; ++j) rows[j] = j;
  for (auto _ : state) benchmark::DoNotOptimize(saltelli_estimates(f, n, d, rows).variance);
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(n));
}
BENCHMARK(BM_SaltelliEstimates)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
