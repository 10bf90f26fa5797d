// Cost of the distribution evaluations on the Monte-Carlo hot path: one parameter quantile
// per sample per uncertain parameter; particle-size draws per sample (erosion: Rosin-Rammler
// by mass, clamping: modified lognormal).
#include <cmath>
#include <cstdint>
#include <vector>

#include <benchmark/benchmark.h>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_01.hpp>

#include "distributions/cleanliness.hpp"
#include "distributions/modified_lognormal.hpp"
#include "distributions/parameter_distribution.hpp"
#include "distributions/rosin_rammler.hpp"
#include "distributions/rosin_rammler_strata.hpp"

using namespace servolife;
using PD = ParameterDistribution;

namespace {

std::vector<double> uniforms(std::size_t n) {
  boost::random::mt19937_64 eng(7);
  boost::random::uniform_01<double> u01;
  std::vector<double> u(n);
  for (auto& v : u) v = u01(eng);
  return u;
}

PD distribution(int which) {
  switch (which) {
    case 0:
      return PD::fixed(1.0);
    case 1:
      return PD::normal(3e-6, 0.2e-6);
    case 2:
      return PD::lognormal_median_gsd(0.39, 1.1);
    case 3:
      return PD::uniform(2.0, 5.0);
    case 4:
      return PD::triangular(0.0, 1.0, 3.0);
    case 5:
      return PD::truncated_normal(3e-6, 0.5e-6, 2e-6, 4e-6);
    default:
      return PD::weibull(2.0, 1.0, 1.0);
  }
}

// Time per quantile call (a batch of 1024 precomputed u).
void BM_ParameterQuantile(benchmark::State& state) {
  const PD d = distribution(static_cast<int>(state.range(0)));
  const auto u = uniforms(1024);
  state.SetLabel(std::string(kind_name(d)));
  for (auto _ : state) {
    for (double v : u) benchmark::DoNotOptimize(quantile(d, v));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 1024);
}
BENCHMARK(BM_ParameterQuantile)->DenseRange(0, 6);

// One sample's erosion particles: 256 RR mass-weighted sizes from mt19937_64.
void BM_RosinRammlerMass256(benchmark::State& state) {
  const RosinRammler rr{44e-6, 1.52};
  boost::random::mt19937_64 eng(1);
  boost::random::uniform_01<double> u01;
  for (auto _ : state) {
    double sum = 0.0;
    for (int i = 0; i < 256; ++i) sum += mass_quantile(rr, u01(eng));
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 256);
}
BENCHMARK(BM_RosinRammlerMass256);

// One uq-baseline sample's erosion sizes as the engine draws them: 64 stratified jitters to
// ln d through the tabulated ln(-ln(1 - u)) (the w(d) table is in ln d); beside it the same
// sizes with the two logarithms of each evaluated directly.
template <class LogSizes>
void erosion_log_sizes_64(benchmark::State& state, LogSizes log_sizes) {
  const RosinRammler rr{44e-6, 1.52};
  std::vector<double> jitter(64);
  for (std::size_t k = 0; k < jitter.size(); ++k) {
    jitter[k] = std::fmod(0.37 + 0.61 * static_cast<double>(k), 1.0);
  }
  std::vector<double> log_d(jitter.size());
  for (auto _ : state) {
    log_sizes(rr, jitter, log_d);
    benchmark::DoNotOptimize(log_d.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 64);
}

void BM_RosinRammlerStrataLogMass64(benchmark::State& state) {
  const StratifiedReducedLogQuantile table(64);
  erosion_log_sizes_64(state, [&](const RosinRammler& rr, const std::vector<double>& jitter,
                                  std::vector<double>& log_d) {
    stratified_mass_log_quantiles(rr, table, jitter, log_d);
  });
}
BENCHMARK(BM_RosinRammlerStrataLogMass64);

void BM_RosinRammlerDirectLogMass64(benchmark::State& state) {
  erosion_log_sizes_64(state, [](const RosinRammler& rr, const std::vector<double>& jitter,
                                 std::vector<double>& log_d) {
    const double log_mean = std::log(rr.characteristic_diameter);
    for (std::uint32_t k = 0; k < 64; ++k) {
      log_d[k] = log_mean + stratum_reduced_log_quantile(k, 64, jitter[k]) / rr.spread;
    }
  });
}
BENCHMARK(BM_RosinRammlerDirectLogMass64);

// Number-weighted RR draw (root finding on the incomplete gamma), per particle.
void BM_RosinRammlerNumberQuantile(benchmark::State& state) {
  const RosinRammler rr{44e-6, 1.52};
  const auto u = uniforms(256);
  for (auto _ : state) {
    for (double v : u) benchmark::DoNotOptimize(number_quantile(rr, v, 1e-6));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 256);
}
BENCHMARK(BM_RosinRammlerNumberQuantile);

// 256 clamping-particle sizes from the modified lognormal (B = 0.39).
void BM_ModifiedLognormal256(benchmark::State& state) {
  const ModifiedLognormal m{0.39};
  boost::random::mt19937_64 eng(2);
  boost::random::uniform_01<double> u01;
  for (auto _ : state) {
    double sum = 0.0;
    for (int i = 0; i < 256; ++i) sum += quantile(m, u01(eng));
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 256);
}
BENCHMARK(BM_ModifiedLognormal256);

// Particles per m^3 above a size for a class (table lookup + log-log interpolation).
void BM_ParticlesAbove(benchmark::State& state) {
  const CleanlinessClass c = GjbClass{7};
  double d = 3e-6;
  for (auto _ : state) {
    benchmark::DoNotOptimize(particles_per_m3_above(c, d));
    d = d < 90e-6 ? d * 1.01 : 3e-6;
  }
}
BENCHMARK(BM_ParticlesAbove);

}  // namespace

BENCHMARK_MAIN();
