// The per-sample life model (engine/run/life_evaluator) and the whole Monte-Carlo pipeline:
// one life sample of uq-baseline (LifeEvaluator::evaluate on a batch), and run_samples at 1
// and 2 threads on configs/uq-baseline.toml (uncertain inputs, Markov trajectory) and on
// configs/baseline.toml (every input fixed, progressive trajectory). Counters are full life
// samples per second. Reported in docs/performance.md, never asserted.
#include <cstdint>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "engine/config/config.hpp"
#include "engine/config/model_setup.hpp"
#include "engine/mc/pipeline.hpp"
#include "engine/mc/sampling_plan.hpp"
#include "engine/run/run_setup.hpp"
#include "models/pilot_gain.hpp"

using namespace servolife;

namespace {

const Config& config(const char* name) {
  static const Config uq =
      load_config(std::string(SERVOLIFE_SOURCE_DIR) + "/configs/uq-baseline.toml");
  static const Config base =
      load_config(std::string(SERVOLIFE_SOURCE_DIR) + "/configs/baseline.toml");
  return std::string(name) == "uq" ? uq : base;
}

// LifeEvaluator::evaluate on batches of 1024 consecutive samples (plan points precomputed,
// the workspace warm): the per-sample cost without the pipeline.
void BM_LifeSample(benchmark::State& state, const char* name) {
  const PreparedRun run = prepare_run(config(name), {});
  constexpr std::size_t kBatch = 1024;
  constexpr std::uint64_t kBatches = 16;  // cycle over 16 batches of distinct samples
  const std::size_t D = run.evaluator->dimensions();
  std::vector<double> u(kBatches * kBatch * D);
  PlanCursor cursor = run.plan->cursor();
  cursor.fill(run.settings.seed, 0, u);
  std::vector<SampleResult> out(kBatch);
  BatchScratch scratch;
  std::uint64_t b = 0;
  for (auto _ : state) {
    const std::span<const double> ub(u.data() + b * kBatch * D, kBatch * D);
    run.evaluator->evaluate(run.settings.seed, b * kBatch, ub, out, scratch);
    benchmark::DoNotOptimize(out.data());
    b = (b + 1) % kBatches;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * kBatch));
  state.counters["samples/s"] = benchmark::Counter(static_cast<double>(state.iterations() * kBatch),
                                                   benchmark::Counter::kIsRate);
  state.counters["us/sample"] =
      benchmark::Counter(static_cast<double>(state.iterations() * kBatch),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK_CAPTURE(BM_LifeSample, uq_baseline, "uq")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_LifeSample, baseline, "base")->Unit(benchmark::kMillisecond);

// The threshold solve of every class a sample visits: Le,crit from kp_crit on the baseline's
// gain curve (PCHIP root, TOMS 748), at class 7's kp_crit (Table 3: 4.71e10 Pa/m).
void BM_CriticalErosionLength(benchmark::State& state) {
  const Config& c = config("base");
  const DegradationModel m = degradation_model(c);
  double kp = 4.71e10;
  for (auto _ : state) {
    benchmark::DoNotOptimize(critical_erosion_length(m.gain, kp));
    kp = kp == 4.71e10 ? 4.7101e10 : 4.71e10;  // no constant folding across iterations
  }
}
BENCHMARK(BM_CriticalErosionLength);

// run_samples end to end (plan, evaluator, summary, in-order accumulation) with the config's
// batch size, range(0) threads and range(1) samples per run.
void BM_RunSamples(benchmark::State& state, const char* name) {
  RunOverrides o;
  o.threads = static_cast<int>(state.range(0));
  o.samples = static_cast<std::uint64_t>(state.range(1));
  const PreparedRun run = prepare_run(config(name), o);
  std::uint64_t samples = 0;
  for (auto _ : state) {
    const RunResult r = run_samples(run.settings, *run.evaluator, *run.plan);
    samples += r.accumulator.count();
    benchmark::DoNotOptimize(r.accumulator.count());
  }
  state.counters["samples/s"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
  state.counters["threads"] = static_cast<double>(state.range(0));
}
BENCHMARK_CAPTURE(BM_RunSamples, uq_baseline, "uq")
    ->ArgsProduct({{1, 2}, {200'000}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();
BENCHMARK_CAPTURE(BM_RunSamples, baseline, "base")
    ->ArgsProduct({{1, 2}, {200'000}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
