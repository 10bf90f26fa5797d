// Clamping model timings: the per-diameter θ quadrature (Eq. 43), the per-geometry table and
// the class total (Eq. 47) from a table, for the baseline [clamping] configuration.
#include <benchmark/benchmark.h>

#include "engine/config/config.hpp"
#include "models/clamping.hpp"
#include "models/mission.hpp"

using namespace servolife;

namespace {

const Config& baseline() {
  static const Config c = load_config(std::string(SERVOLIFE_SOURCE_DIR) + "/configs/baseline.toml");
  return c;
}

constexpr double kClass7PerM3 = 100000.0 * 1e4;  // GJB420B class 7, >1 µm: 100,000 per 100 mL

void BM_PerParticleForce(benchmark::State& state) {
  const ClampingParams& p = baseline().clamping.params;
  const double d = static_cast<double>(state.range(0)) * 1e-6;
  for (auto _ : state) benchmark::DoNotOptimize(per_particle_force(p, d));
}
BENCHMARK(BM_PerParticleForce)->Arg(3)->Arg(4)->Arg(5)->Unit(benchmark::kMicrosecond);

// The clamping integral of the Monte-Carlo sample: the four angular moments of one grid
// diameter (fixed Gauss-Legendre in theta, Eqs. 40-43); a sample evaluates ~5 of them.
void BM_AngularMoments(benchmark::State& state) {
  const ClampingParams& p = baseline().clamping.params;
  const double d = static_cast<double>(state.range(0)) * 1e-6;
  for (auto _ : state) benchmark::DoNotOptimize(angular_moments(p, d));
}
BENCHMARK(BM_AngularMoments)->Arg(3)->Arg(4)->Arg(5);

void BM_MakeTable(benchmark::State& state) {
  ClampingParams p = baseline().clamping.params;
  p.diameter_sum = state.range(0) == 0 ? DiameterSum::grid : DiameterSum::continuous;
  for (auto _ : state) benchmark::DoNotOptimize(make_clamping_table(p));
}
BENCHMARK(BM_MakeTable)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_ClassForceFromTable(benchmark::State& state) {
  const auto& cc = baseline().clamping;
  const ClampingTable table = make_clamping_table(cc.params);
  const double t = longest_static_phase(paper_mission_profile());
  for (auto _ : state) {
    benchmark::DoNotOptimize(clamping_force(cc.params, table, cc.particles, kClass7PerM3, t));
  }
}
BENCHMARK(BM_ClassForceFromTable)->Unit(benchmark::kMicrosecond);

void BM_ClassForceWithTableBuild(benchmark::State& state) {
  const auto& cc = baseline().clamping;
  const double t = longest_static_phase(paper_mission_profile());
  for (auto _ : state) {
    benchmark::DoNotOptimize(clamping_force(cc.params, cc.particles, kClass7PerM3, t));
  }
}
BENCHMARK(BM_ClassForceWithTableBuild)->Unit(benchmark::kMicrosecond);

void BM_PhaseModel(benchmark::State& state) {
  const auto& cc = baseline().clamping;
  const ClampingTable table = make_clamping_table(cc.params);
  const double t = longest_static_phase(paper_mission_profile());
  for (auto _ : state) {
    benchmark::DoNotOptimize(clamping_phase_model(cc.params, table, cc.particles, kClass7PerM3, t));
  }
}
BENCHMARK(BM_PhaseModel)->Unit(benchmark::kMicrosecond);

void BM_TrappedAngleQuantile(benchmark::State& state) {
  const ClampingParams& p = baseline().clamping.params;
  double u = 0.0;
  for (auto _ : state) {
    u = u > 0.99 ? 0.01 : u + 0.013;
    benchmark::DoNotOptimize(trapped_angle_quantile(p, 4e-6, u));
  }
}
BENCHMARK(BM_TrappedAngleQuantile)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
