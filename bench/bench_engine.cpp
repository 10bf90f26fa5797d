// Engine costs that do not depend on the physics: per-sample RNG creation (and the engines
// it was chosen against), sampling-plan points, accumulation, and the pipeline's overhead per
// sample with a trivial evaluator. Reported in docs/performance.md, never asserted.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>
#include <boost/random/additive_combine.hpp>
#include <boost/random/lagged_fibonacci.hpp>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/ranlux.hpp>

#include "engine/mc/pipeline.hpp"
#include "engine/mc/random_streams.hpp"
#include "engine/mc/sampling_plan.hpp"
#include "engine/stats/accumulator.hpp"
#include "engine/stats/life_statistics.hpp"

using namespace servolife;

namespace {

// make_rng (taus88 from 3 hashed words) + one uniform: the per-(sample, stream) cost.
void BM_MakeRng(benchmark::State& state) {
  std::uint64_t i = 0;
  for (auto _ : state) {
    SampleRng rng = make_rng(12345, i++, Stream::erosion_particles);
    benchmark::DoNotOptimize(uniform_open(rng));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MakeRng);

// Alternatives, seeded from the same hash (words from stream_key over substreams), + a draw.
template <class Engine, int Words>
void BM_SeedAlternative(benchmark::State& state) {
  std::uint64_t i = 0;
  for (auto _ : state) {
    std::array<std::uint32_t, Words> w;
    for (int k = 0; k < Words; ++k) {
      w[k] = static_cast<std::uint32_t>(
          stream_key(12345, i, Stream::erosion_particles, static_cast<std::uint32_t>(k)));
    }
    ++i;
    auto first = w.begin();
    Engine e(first, w.end());
    benchmark::DoNotOptimize(e());
  }
}
BENCHMARK_TEMPLATE(BM_SeedAlternative, boost::random::ecuyer1988, 2);
BENCHMARK_TEMPLATE(BM_SeedAlternative, boost::random::ranlux24_base, 24);
BENCHMARK_TEMPLATE(BM_SeedAlternative, boost::random::ranlux48_base, 24);

// mt19937_64 and lagged_fibonacci607 seeded from one integer (their cheapest seeding).
template <class Engine, class Seed>
void BM_SeedFromInteger(benchmark::State& state) {
  std::uint64_t i = 0;
  for (auto _ : state) {
    Engine e(static_cast<Seed>(stream_key(12345, i++, Stream::erosion_particles)));
    benchmark::DoNotOptimize(e());
  }
}
BENCHMARK_TEMPLATE(BM_SeedFromInteger, boost::random::mt19937_64, std::uint64_t);
BENCHMARK_TEMPLATE(BM_SeedFromInteger, boost::random::lagged_fibonacci607, std::uint32_t);

// Steady-state draw cost of the chosen engine (one 52-bit uniform = two taus88 outputs).
void BM_UniformOpen(benchmark::State& state) {
  SampleRng rng = make_rng(1, 2, Stream::trajectory);
  for (auto _ : state) benchmark::DoNotOptimize(uniform_open(rng));
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_UniformOpen);

// Plan points: batches of 1024 samples in D = 16 dimensions; items = points.
void BM_PlanPoints(benchmark::State& state) {
  const auto kind = static_cast<PlanKind>(state.range(0));
  constexpr std::size_t D = 16, B = 1024;
  const SamplingPlan plan(kind, D, 4096);
  PlanCursor cursor = plan.cursor();
  std::vector<double> u(B * D);
  std::uint64_t first = 0;
  for (auto _ : state) {
    cursor.fill(7, first, u);
    first += B;
    benchmark::DoNotOptimize(u.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(B));
  state.SetLabel(std::string(to_string(kind)) + ", D = 16");
}
BENCHMARK(BM_PlanPoints)->Arg(0)->Arg(1)->Arg(2);

// Accumulation per sample: summarize (parallel half) + merge_batch (serial half), batches of
// 1024 lives spread over 4 decades, 10 % censored; exact storage on (range 1) or off (0).
void BM_AccumulatorInsert(benchmark::State& state) {
  constexpr std::size_t B = 1024;
  std::vector<SampleResult> proto(B);
  for (std::size_t r = 0; r < B; ++r) {
    SampleRng rng = make_rng(3, r, Stream::parameters);
    const double life = 10.0 * std::pow(1e4, uniform_open(rng));
    proto[r] = life > 4e4 ? SampleResult{4e4, FailureMode::none, true, 0}
                          : SampleResult{life, FailureMode::erosion, false, 7};
  }
  Accumulator acc({4e4, state.range(0) != 0 ? 10'000'000ULL : 0ULL, {}});
  std::vector<SampleResult> batch(B);
  BatchSummary summary;
  for (auto _ : state) {
    batch = proto;
    acc.summarize(batch, summary);
    acc.merge_batch(summary);
    if (acc.count() >= 8'000'000) {
      state.PauseTiming();
      acc = Accumulator(acc.settings());
      state.ResumeTiming();
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(B));
  state.SetLabel(state.range(0) != 0 ? "exact storage" : "sketch only");
}
BENCHMARK(BM_AccumulatorInsert)->Arg(1)->Arg(0);

// The per-batch stopping check on B10 (order-statistic ranks from Boost.Math's binomial, three
// sketch rank look-ups) at n = range(0) samples.
void BM_B10Interval(benchmark::State& state) {
  const auto n = static_cast<std::uint64_t>(state.range(0));
  Accumulator acc({1e12, 0, {}});
  BatchSummary summary;
  std::vector<SampleResult> batch(1024);
  for (std::uint64_t first = 0; first < n; first += batch.size()) {
    for (std::size_t r = 0; r < batch.size(); ++r) {
      SampleRng rng = make_rng(4, first + r, Stream::parameters);
      batch[r] = {10.0 * std::pow(1e4, uniform_open(rng)), FailureMode::erosion, false, 0};
    }
    acc.summarize(batch, summary);
    acc.merge_batch(summary);
  }
  for (auto _ : state) benchmark::DoNotOptimize(sketch_quantile(acc, 0.10, 0.90));
}
BENCHMARK(BM_B10Interval)->Arg(1 << 14)->Arg(1 << 20)->Arg(1 << 24);

// The binomial rank search alone, up to n = 10^9.
void BM_QuantileRanks(benchmark::State& state) {
  const auto n = static_cast<std::uint64_t>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(quantile_ranks(n, 0.10, 0.90));
}
BENCHMARK(BM_QuantileRanks)->Arg(1000)->Arg(1'000'000)->Arg(1'000'000'000);

// A trivial evaluator: the pipeline's own cost per sample dominates.
class TrivialEvaluator final : public BatchEvaluator {
 public:
  std::size_t dimensions() const override { return 1; }
  void evaluate(std::uint64_t, std::uint64_t, std::span<const double> u,
                std::span<SampleResult> out, BatchScratch&) const override {
    for (std::size_t r = 0; r < out.size(); ++r) {
      out[r] = {1.0 + 1e4 * u[r], FailureMode::erosion, false, 0};
    }
  }
};

// Whole run_samples per sample (MC plan point, evaluation, censoring, accumulation), 2^20
// samples a run, batch 1024; threads = range(0).
void BM_PipelineOverhead(benchmark::State& state) {
  const TrivialEvaluator eval;
  const SamplingPlan plan(PlanKind::monte_carlo, 1);
  RunSettings s;
  s.threads = static_cast<int>(state.range(0));
  s.stopping = StoppingRule::fixed(1 << 20);
  for (auto _ : state) {
    const RunResult r = run_samples(s, eval, plan);
    benchmark::DoNotOptimize(r.accumulator.count());
  }
  state.SetItemsProcessed(state.iterations() * (1 << 20));
}
BENCHMARK(BM_PipelineOverhead)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
