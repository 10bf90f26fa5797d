// Erosion-rate cost: the per-Monte-Carlo-sample path (256 sampled particles through a
// precomputed kernel), the deterministic quadrature path, and building a kernel.
#include <string>
#include <vector>

#include <benchmark/benchmark.h>
#include <boost/random/mersenne_twister.hpp>
#include <boost/random/uniform_01.hpp>

#include "engine/config/config.hpp"
#include "models/erosion.hpp"

using namespace servolife;

namespace {

const ErosionParams& params() {
  static const ErosionParams p =
      load_config(std::string(SERVOLIFE_SOURCE_DIR) + "/configs/baseline.toml").erosion;
  return p;
}

std::vector<double> sample(std::size_t n) {
  boost::random::mt19937_64 gen(42);
  boost::random::uniform_01<double> u01;
  std::vector<double> d(n);
  for (auto& v : d) v = mass_quantile(params().size, u01(gen));
  return d;
}

void BM_ErosionRateSampled(benchmark::State& state) {
  const ErosionKernel k = make_erosion_kernel(params(), 0.0);
  const std::vector<double> d = sample(static_cast<std::size_t>(state.range(0)));
  const double mdot = particle_mass_flow(params(), GjbClass{7});
  for (auto _ : state) benchmark::DoNotOptimize(erosion_rate(k, d, mdot));
  state.SetItemsProcessed(state.iterations() * state.range(0));
}
BENCHMARK(BM_ErosionRateSampled)->Arg(256)->Arg(4096);

// Sampling the 256 diameters from Rosin-Rammler (mass_quantile) plus the rate, as the engine
// would do per sample (uniforms precomputed).
void BM_ErosionRateSampledWithQuantiles(benchmark::State& state) {
  const ErosionKernel k = make_erosion_kernel(params(), 0.0);
  boost::random::mt19937_64 gen(7);
  boost::random::uniform_01<double> u01;
  std::vector<double> u(256);
  for (auto& v : u) v = u01(gen);
  std::vector<double> d(256);
  const double mdot = particle_mass_flow(params(), GjbClass{7});
  for (auto _ : state) {
    for (std::size_t i = 0; i < u.size(); ++i) d[i] = mass_quantile(params().size, u[i]);
    benchmark::DoNotOptimize(erosion_rate(k, d, mdot));
  }
}
BENCHMARK(BM_ErosionRateSampledWithQuantiles);

void BM_ErosionRateQuadrature(benchmark::State& state) {
  const ErosionKernel k = make_erosion_kernel(params(), 0.0);
  const double mdot = particle_mass_flow(params(), GjbClass{7});
  for (auto _ : state) benchmark::DoNotOptimize(erosion_rate_quadrature(k, params().size, mdot));
}
BENCHMARK(BM_ErosionRateQuadrature)->Unit(benchmark::kMicrosecond);

void BM_MakeErosionKernel(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(make_erosion_kernel(params(), 0.0));
}
BENCHMARK(BM_MakeErosionKernel)->Unit(benchmark::kMicrosecond);

void BM_ParticleMassFlow(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(particle_mass_flow(params(), GjbClass{7}));
}
BENCHMARK(BM_ParticleMassFlow);

}  // namespace

BENCHMARK_MAIN();
