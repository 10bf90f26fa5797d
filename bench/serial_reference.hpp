#pragma once
// A straightforward serial implementation of the per-sample life model of
// engine/run/life_evaluator (docs/methods.md "How a Monte-Carlo sample works"): the baseline a
// careful engineer writes first, kept to time the engine against (bench/bench_serial_reference.cpp,
// docs/performance.md) and to check it (tests/test_serial_reference.cpp).
//
// One sample at a time, in index order, plain loops over the models/ functions: a quantile and
// the angular moments (Gauss-Legendre in theta) for every clamping particle, a mass quantile
// and a table lookup for every erosion particle, the filter cake, particle mass flow (an
// incomplete gamma), p_stick (the translated-gamma tail) and Le,crit (root of the gain curve)
// for every class a sample visits, kp_crit from two static solves per sample, then the walk.
// No batching, no per-bin or per-run caches, no Chernoff shortcut, no TBB; the plain
// Accumulator::add per sample. The only thing hoisted out of the sample loop is the erosion
// kernel (the w(d) table) when no kernel input is uncertain: building it per sample would
// be a strawman. Same plan points and random streams as the engine (engine/mc/random_streams),
// so every sample's result is bit-identical to LifeEvaluator's.
#include <cstdint>
#include <optional>
#include <vector>

#include "distributions/rosin_rammler_strata.hpp"
#include "engine/config/config.hpp"
#include "engine/config/uncertain_inputs.hpp"
#include "engine/mc/random_streams.hpp"
#include "engine/mc/sampling_plan.hpp"
#include "engine/run/run_setup.hpp"
#include "engine/stats/accumulator.hpp"
#include "models/erosion.hpp"
#include "models/life.hpp"
#include "models/sticking.hpp"
#include "models/trajectory.hpp"

namespace servolife::serial {

// The walk of one sample along trajectory t (models/life.hpp) with the per-class state
// state(class_code) (sticking_probability, erosion_per_flight, critical_erosion_length): the
// Markov moves from the trajectory stream, the first sticking flight of each interval from its
// stream. Also the direct reference of tests/test_life_performance_invariants.cpp.
template <class State>
ServiceLife walk_sample(const TrajectoryParams& t, std::uint64_t seed, std::uint64_t index,
                        State&& state) {
  SampleRng sticking = make_rng(seed, index, Stream::first_sticking_flight);
  SampleRng moves = make_rng(seed, index, Stream::trajectory);
  return walk_trajectory(
      t, [&] { return uniform_open(moves); },
      [&](int code) {
        const auto& s = state(code);
        const double first = first_sticking_flight(s.sticking_probability, uniform_open(sticking));
        return IntervalConditions{code, s.erosion_per_flight, s.critical_erosion_length, first};
      });
}

class SerialReference {
 public:
  // The config's model with the run's inputs, plan and seed (`samples` as `run --samples`:
  // the LHS block depends on it).
  SerialReference(const Config& c, std::uint64_t samples);

  // Sample `index`: its plan point (this object's cursor: call in increasing index order for
  // speed), then the model.
  SampleResult sample(std::uint64_t index);

  // Samples [0, samples) accumulated one by one (Accumulator::add).
  Accumulator run();

  std::uint64_t samples() const { return run_.settings.stopping.samples; }

 private:
  SampleResult evaluate(std::uint64_t index, const std::vector<double>& u) const;

  PreparedRun run_;
  SampleModel nominal_;
  std::optional<ErosionKernel> kernel_;  // the nominal model's, unless a kernel input varies
  StratifiedReducedLogQuantile erosion_strata_;  // ln(-ln(1 - u)) of the erosion strata
  PlanCursor cursor_;
  std::vector<double> u_;
};

}  // namespace servolife::serial
