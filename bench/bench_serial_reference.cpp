// The straightforward serial implementation (bench/serial_reference.hpp) on
// configs/uq-baseline.toml and configs/baseline.toml: samples [0, N) one by one, plan point,
// model, Accumulator::add. Beside bench_life's BM_RunSamples (the engine) in docs/performance.md
// "Performance" table. Reported, never asserted.
#include <cstdint>
#include <string>

#include <benchmark/benchmark.h>

#include "bench/serial_reference.hpp"
#include "engine/config/config.hpp"

using namespace servolife;

namespace {

void BM_SerialReference(benchmark::State& state, const char* file) {
  const Config c = load_config(std::string(SERVOLIFE_SOURCE_DIR) + "/configs/" + file);
  const auto n = static_cast<std::uint64_t>(state.range(0));
  serial::SerialReference reference(c, n);
  std::uint64_t samples = 0;
  for (auto _ : state) {
    const Accumulator acc = reference.run();
    samples += acc.count();
    benchmark::DoNotOptimize(acc.moments().mean);
  }
  state.counters["samples/s"] =
      benchmark::Counter(static_cast<double>(samples), benchmark::Counter::kIsRate);
}
BENCHMARK_CAPTURE(BM_SerialReference, uq_baseline, "uq-baseline.toml")
    ->Arg(20'000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_SerialReference, baseline, "baseline.toml")
    ->Arg(20'000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
