#pragma once
// The per-sample life model of a Monte-Carlo run: one sample is one valve and its service
// history (sampled inputs, erosion and clamping particles, per-class critical values, the walk
// along the trajectory); every random number is a pure function of (seed, sample index,
// stream). docs/methods.md "How a Monte-Carlo sample works" gives the steps and equations.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "engine/config/uncertain_inputs.hpp"
#include "engine/mc/pipeline.hpp"
#include "engine/mc/sample_error.hpp"

namespace servolife {

struct LifeEvaluatorSettings {
  std::uint32_t erosion_particles = 64;
  std::uint32_t clamping_particles = 256;
};

// Per-class quantities of one sample (also the replay trace).
struct SampleClassState {
  bool evaluated = false;
  double mean_friction = 0.0;            // E[Ff1] of a static phase [N]
  double sd_friction = 0.0;              // its standard deviation [N]
  double sticking_probability = 0.0;     // per flight
  double critical_pressure_gain = 0.0;   // [Pa/m]
  double critical_erosion_length = 0.0;  // [m]
  double erosion_rate = 0.0;             // [kg/(m²·s)]
  double erosion_per_flight = 0.0;       // [m]
};

struct SampleTrace {
  std::vector<std::pair<std::string, double>> inputs;     // sampled values, in their config units
  double erosion_rate_per_mass_flow = 0.0;                // [kg/(m²·s) per kg/s]
  std::array<double, 4> clamping_moments{};               // E[P], E[FP], E[F²P], E[F³P]
  std::vector<std::pair<int, SampleClassState>> classes;  // classes visited, in order
  std::vector<std::pair<int, double>> intervals;  // (class, first sticking flight) per interval
  SampleResult result{};
};

// Stages of the per-sample model, for the instrumented pass of `servolife bench`.
enum class SampleStage : std::uint8_t {
  parameters,       // uncertain inputs from the plan point (quantiles), validity checks
  erosion,          // particle mass flow factors, erosion particle sizes and the Eq. 29 sum
  clamping,         // filter-cake factors, clamping particles and their angular moments
  critical_values,  // kp_crit coefficients, and per class visited: cumulants, sticking bound,
                    // kp_crit, Le,crit, wear per flight (Eqs. 45-50)
  walk,             // the trajectory walk (Markov moves, sticking flights, wear)
};
inline constexpr std::size_t kSampleStages = 5;

// Wall time attributed to each stage [s] and the number of intervals (clock reads) in it.
struct StageTimes {
  std::array<double, kSampleStages> seconds{};
  std::array<std::uint64_t, kSampleStages> laps{};
};

// The evaluator; its caches and shortcuts, each giving the same bits as the direct evaluation,
// are private to the .cpp (docs/methods.md "Fast paths that change no bit").
class LifeEvaluator final : public BatchEvaluator {
 public:
  LifeEvaluator(SampleModel nominal, std::vector<UncertainInput> inputs,
                LifeEvaluatorSettings settings);
  ~LifeEvaluator() override;

  std::size_t dimensions() const override;
  void evaluate(std::uint64_t seed, std::uint64_t first, std::span<const double> u,
                std::span<SampleResult> out, BatchScratch& scratch) const override;

  // evaluate() with a steady_clock read at every stage boundary, the time since the previous
  // read added to `times` (the same results; evaluate() itself carries no timing code).
  void evaluate_timed(std::uint64_t seed, std::uint64_t first, std::span<const double> u,
                      std::span<SampleResult> out, BatchScratch& scratch, StageTimes& times) const;

  // One sample with its trace (replay). `u` is the sample's plan point.
  SampleTrace trace(std::uint64_t seed, std::uint64_t index, std::span<const double> u) const;

  const std::vector<UncertainInput>& inputs() const;
  double horizon() const;

 private:
  struct Impl;  // the nominal model, the caches shared by all samples, the per-sample steps
  std::unique_ptr<const Impl> impl_;
};

}  // namespace servolife
