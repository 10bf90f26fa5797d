// Life statistics on large samples: both parametric fits with Fisher and likelihood-ratio
// bounds and goodness of fit (fit_lives), the Kaplan-Meier curve, and the grouping (sort) of
// the raw lives, on N simulated lives: Weibull(1.3, 10^4) with 10 % zero lives and Type-I
// censoring at 2.5 10^4 flights (~9 % censored), as a run produces them.
#include <cmath>
#include <vector>

#include <benchmark/benchmark.h>
#include <boost/math/distributions/weibull.hpp>

#include "engine/mc/random_streams.hpp"
#include "engine/stats/kaplan_meier.hpp"
#include "engine/stats/life_fit.hpp"

namespace {

using namespace servolife;

struct Sample {
  std::vector<double> failures;
  double censored = 0.0;
};

// integral: lives rounded up to whole flights (sticking failures are; many ties), else
// continuous (erosion failures are; every life distinct, the costly case).
Sample simulate(std::int64_t n, bool integral = true) {
  const boost::math::weibull_distribution<double> W(1.3, 1.0e4);
  constexpr double kHorizon = 2.5e4;
  Sample s;
  for (std::int64_t i = 0; i < n; ++i) {
    SampleRng rng = make_rng(7, static_cast<std::uint64_t>(i), Stream::parameters);
    const double u = uniform_open(rng);
    if (u < 0.1) {
      s.failures.push_back(0.0);
      continue;
    }
    const double x = boost::math::quantile(W, (u - 0.1) / 0.9);
    const double t = integral ? std::floor(x) + 1.0 : x;
    if (t < kHorizon) {
      s.failures.push_back(t);
    } else {
      s.censored += 1.0;
    }
  }
  return s;
}

RightCensoredLives lives_of(const Sample& s) {
  return make_lives(s.failures, {{2.5e4, s.censored}});
}

void BM_GroupLives(benchmark::State& state) {
  const Sample s = simulate(state.range(0), state.range(1) != 0);
  for (auto _ : state) benchmark::DoNotOptimize(lives_of(s));
}
BENCHMARK(BM_GroupLives)
    ->Args({10'000'000, 1})
    ->Args({10'000'000, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

void BM_FitLives(benchmark::State& state) {
  // Args: N, likelihood-ratio bounds (0/1), integral lives (0/1).
  const RightCensoredLives lives = lives_of(simulate(state.range(0), state.range(2) != 0));
  FitSettings settings;
  settings.likelihood_ratio = state.range(1) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(fit_lives(lives, settings));
  state.counters["distinct"] = static_cast<double>(lives.failures.size());
}
BENCHMARK(BM_FitLives)
    ->Args({100'000, 1, 1})
    ->Args({10'000'000, 1, 1})
    ->Args({100'000, 1, 0})
    ->Args({1'000'000, 1, 0})
    ->Args({10'000'000, 1, 0})
    ->Args({10'000'000, 0, 0})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

void BM_KaplanMeier(benchmark::State& state) {
  const RightCensoredLives lives = lives_of(simulate(state.range(0), false));
  for (auto _ : state) benchmark::DoNotOptimize(kaplan_meier(lives, 0.90));
}
BENCHMARK(BM_KaplanMeier)->Arg(10'000'000)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
