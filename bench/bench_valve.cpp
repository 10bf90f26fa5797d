// Whole-valve dynamics timings for the baseline config: one nonlinear step response
// (Eqs. 1-8, 10), the linear closed form and sensitivities, and one kp_crit(Ff1) solve by the
// nonlinear simulation and by the static force balance (Eq. 49, Table 3).
#include <benchmark/benchmark.h>

#include <vector>

#include "engine/config/config.hpp"
#include "models/failure_criteria.hpp"
#include "models/trajectory_sensitivity.hpp"
#include "models/valve_linear.hpp"
#include "models/valve_nonlinear.hpp"

using namespace servolife;

namespace {

const Config& baseline() {
  static const Config c = load_config(std::string(SERVOLIFE_SOURCE_DIR) + "/configs/baseline.toml");
  return c;
}

void BM_NonlinearStep(benchmark::State& state) {
  const Config& c = baseline();
  int steps = 0;
  for (auto _ : state) {
    const ValveTrajectory tr = simulate_nonlinear(c.valve, c.demand.current, c.solver);
    steps = tr.steps;
    benchmark::DoNotOptimize(tr.Ps.back());
  }
  state.counters["steps"] = steps;
}
BENCHMARK(BM_NonlinearStep)->Unit(benchmark::kMicrosecond);

void BM_LinearStepClosedForm(benchmark::State& state) {
  const Config& c = baseline();
  for (auto _ : state) {
    benchmark::DoNotOptimize(linear_step_response(c.valve, c.demand.current, c.solver).Ps.back());
  }
}
BENCHMARK(BM_LinearStepClosedForm)->Unit(benchmark::kMicrosecond);

void BM_Sensitivity17(benchmark::State& state) {
  const Config& c = baseline();
  std::vector<int> all(kLinearParamCount);
  for (int i = 0; i < kLinearParamCount; ++i) all[i] = i;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        trajectory_sensitivity(c.valve, c.demand.current, c.solver, all).Ps.back());
  }
}
BENCHMARK(BM_Sensitivity17)->Unit(benchmark::kMicrosecond);

// kp_crit at the Table 3 sticking force of class 7 (14.57 N).
void BM_KpCritNonlinear(benchmark::State& state) {
  const Config& c = baseline();
  for (auto _ : state) {
    benchmark::DoNotOptimize(kp_crit_nonlinear(c.valve, c.demand, c.criteria, c.solver, 14.57));
  }
}
BENCHMARK(BM_KpCritNonlinear)->Unit(benchmark::kMicrosecond);

void BM_KpCritStatic(benchmark::State& state) {
  const Config& c = baseline();
  double ff = 14.57;
  for (auto _ : state) {
    benchmark::DoNotOptimize(kp_crit_static(c.valve, c.demand, c.criteria, ff));
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_KpCritStatic)->Unit(benchmark::kNanosecond);

// All three criteria of Eq. 49 with the coarse scan (what `servolife threshold` runs).
void BM_CriticalValuesNonlinear(benchmark::State& state) {
  const Config& c = baseline();
  ValveParams v = c.valve;
  v.Ff1 = 14.57;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        critical_values(v, c.demand, c.criteria, c.solver, DegradationParameter::kp).critical);
  }
}
BENCHMARK(BM_CriticalValuesNonlinear)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
