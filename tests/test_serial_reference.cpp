// The engine (LifeEvaluator through run_samples) against the straightforward serial
// implementation of the same per-sample model in bench/serial_reference (plain loops over the
// models/ functions: no batching, no caches, no TBB). Both use the same plan points and
// random streams, so the expected result is bit-identical per sample: every life, failure mode,
// censoring flag and class must be equal (==, no tolerance), and the run statistics equal up to
// the order of the floating-point merges (the engine merges batch moments with Chan's formula,
// the reference adds one sample at a time: relative 1e-12 on the mean and sd).
#include <catch2/catch.hpp>

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "bench/serial_reference.hpp"
#include "engine/config/config.hpp"
#include "engine/mc/pipeline.hpp"
#include "engine/run/run_setup.hpp"

using namespace servolife;

namespace {

Config config(const std::string& name) {
  return load_config(std::string(SERVOLIFE_SOURCE_DIR) + "/configs/" + name);
}

// A result as the accumulator records it (censored at the horizon, in place): what the
// engine's on_sample callback sees.
SampleResult as_accumulated(const Accumulator& acc, SampleResult r) {
  BatchSummary unused;
  acc.summarize(std::span<SampleResult>(&r, 1), unused);
  return r;
}

}  // namespace

TEST_CASE("engine samples equal the serial reference's, bit for bit", "[serial_reference]") {
  constexpr std::uint64_t kSamples = 3000;  // three batches of 1024, the last partial
  for (const char* name : {"uq-baseline.toml", "baseline.toml", "paper-table3.toml"}) {
    INFO(name);
    const Config c = config(name);
    RunOverrides o;
    o.samples = kSamples;
    o.threads = 2;
    PreparedRun run = prepare_run(c, o);
    std::vector<SampleResult> engine(kSamples);
    run.settings.on_sample = [&](std::uint64_t i, const SampleResult& r) { engine[i] = r; };
    const RunResult result = run_samples(run.settings, *run.evaluator, *run.plan);
    REQUIRE(result.accumulator.count() == kSamples);

    serial::SerialReference reference(c, kSamples);
    Accumulator acc(accumulator_settings(run.settings));
    std::uint64_t erosion = 0, clamping = 0;
    for (std::uint64_t i = 0; i < kSamples; ++i) {
      const SampleResult r = as_accumulated(acc, reference.sample(i));
      acc.add(r);
      INFO("sample " << i);
      REQUIRE(r.life == engine[i].life);
      REQUIRE(r.mode == engine[i].mode);
      REQUIRE(r.censored == engine[i].censored);
      REQUIRE(r.failure_class == engine[i].failure_class);
      erosion += r.mode == FailureMode::erosion;
      clamping += r.mode == FailureMode::clamping;
    }
    // Both failure modes occur in uq-baseline (docs/user-guide.md, uq-baseline results: 39 % / 61
    // %), so the comparison covers both paths of the walk.
    if (std::string(name) == "uq-baseline.toml") {
      CHECK(erosion > 0);
      CHECK(clamping > 0);
    }
    const Accumulator& e = result.accumulator;
    CHECK(acc.count() == e.count());
    CHECK(acc.mode_count(FailureMode::erosion) == e.mode_count(FailureMode::erosion));
    CHECK(acc.mode_count(FailureMode::clamping) == e.mode_count(FailureMode::clamping));
    CHECK(acc.moments().mean == Approx(e.moments().mean).epsilon(1e-12));
    CHECK(acc.moments().variance() == Approx(e.moments().variance()).epsilon(1e-12));
    CHECK(std::vector<double>(acc.failure_lives().begin(), acc.failure_lives().end()) ==
          std::vector<double>(e.failure_lives().begin(), e.failure_lives().end()));
  }
}
