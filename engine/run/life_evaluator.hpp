#pragma once
// The per-sample life model of a Monte-Carlo run (spec section 9). One sample is one valve
// and its service history:
//   1. uncertain inputs from the plan point u (quantile of each distribution);
//   2. erosion: particle sizes drawn from Rosin-Rammler by mass (erosion stream, stratified in
//      the mass quantile) into the Eq. 29 sum -> erosion rate per kg/s of particle flow;
//   3. clamping: particles (d from the modified lognormal, entry angle theta uniform on (0, pi);
//      clamping stream, stratified in d) -> the moments E[P], E[F P], E[F^2 P], E[F^3 P] of
//      Eqs. 40-43; per class, the static-phase friction is a compound-Poisson sum whose
//      cumulants follow (mean = Eqs. 47-48), and the per-flight sticking probability is its
//      tail above Fmax (translated-gamma approximation, matched to three cumulants);
//   4. per class visited: kp_crit(mean friction) (Eq. 49, static path; its affine coefficients
//      cached when no dynamics input is uncertain), Le,crit from the gain model, wear per
//      flight (Eq. 50);
//   5. the walk along the trajectory (models/life.hpp): the first sticking flight of an
//      interval is geometric in p_stick (trapped_counts stream), Markov moves from the
//      trajectory stream; right-censored at the horizon.
// Every random number is a pure function of (seed, sample index, stream).
//
// Cost (bench/bench_life.cpp). What depends only on the sample (the filter-cake size moment
// of Eq. 46, the Rosin-Rammler mean volume of the particle mass flow) is computed once per
// sample, or once per evaluator when no input it depends on is uncertain, and each class
// scales it by its concentration. On the grid sum a clamping particle only selects a grid
// bin: its stratum is compared with the bins' cdf edges, and the quantile is evaluated only
// within 1e-7 of an edge. Outside trace(), p_stick is evaluated only when an interval's
// uniform could make the spool stick within the interval under a Chernoff upper bound of the
// tail. Le,crit (a root of the gain curve) is solved only for an interval whose wear could
// reach a tabulated lower bound of it (LengthBounds: the walk then ends the interval the same
// way). Each gives the same bits as the direct evaluation
// (tests/test_life_performance_invariants.cpp, tests/test_serial_reference.cpp).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "distributions/cleanliness.hpp"
#include "distributions/rosin_rammler_strata.hpp"
#include "engine/mc/pipeline.hpp"
#include "engine/mc/sample_error.hpp"
#include "engine/config/uncertain_inputs.hpp"
#include "models/erosion.hpp"
#include "models/filter_cake.hpp"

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

class LifeEvaluator final : public BatchEvaluator {
 public:
  LifeEvaluator(SampleModel nominal, std::vector<UncertainInput> inputs,
                LifeEvaluatorSettings settings);
  ~LifeEvaluator() override;

  std::size_t dimensions() const override { return inputs_.size(); }
  void evaluate(std::uint64_t seed, std::uint64_t first, std::span<const double> u,
                std::span<SampleResult> out, BatchScratch& scratch) const override;

  // evaluate() with a steady_clock read at every stage boundary, the time since the previous
  // read added to `times` (the same results; evaluate() itself carries no timing code).
  void evaluate_timed(std::uint64_t seed, std::uint64_t first, std::span<const double> u,
                      std::span<SampleResult> out, BatchScratch& scratch, StageTimes& times) const;

  // One sample with its trace (replay). `u` is the sample's plan point.
  SampleTrace trace(std::uint64_t seed, std::uint64_t index, std::span<const double> u) const;

  const std::vector<UncertainInput>& inputs() const { return inputs_; }
  double horizon() const { return nominal_.trajectory.horizon; }

  struct Workspace;
  struct ClampingGrid;  // grid bins of the clamping particle sum (the .cpp)
  struct LengthBounds;  // lower bounds of Le,crit on a kp grid (the .cpp)

 private:
  template <class Laps>  // Laps::lap(SampleStage): end of a stage (no-op outside bench)
  SampleResult evaluate_sample(std::uint64_t seed, std::uint64_t index, const double* u,
                               Workspace& w, SampleTrace* trace, Laps& laps) const;
  template <class Laps>  // a batch of samples first, first + 1, ... (evaluate, evaluate_timed)
  void evaluate_batch(std::uint64_t seed, std::uint64_t first, std::span<const double> u,
                      std::span<SampleResult> out, BatchScratch& scratch, Laps& laps) const;
  void apply_inputs(const double* u, Workspace& w, SampleTrace* trace) const;
  double sample_erosion(std::uint64_t seed, std::uint64_t index, Workspace& w) const;
  void sample_clamping(std::uint64_t seed, std::uint64_t index, Workspace& w) const;
  std::array<double, 4> grid_moment_sum(const ClampingGrid& g, bool memoise, std::uint64_t seed,
                                        std::uint64_t index, Workspace& w) const;
  std::array<double, 4> direct_moment_sum(std::uint64_t seed, std::uint64_t index,
                                          Workspace& w) const;
  const SampleClassState& class_state(int class_code, Workspace& w, bool exact_tail) const;
  double first_sticking_flight(int class_code, Workspace& w, double u) const;

  SampleModel nominal_;
  std::vector<UncertainInput> inputs_;
  LifeEvaluatorSettings settings_;
  bool dynamics_uncertain_ = false;
  bool erosion_kernel_uncertain_ = false;
  std::optional<ErosionKernel> shared_kernel_;  // when no kernel input is uncertain
  // ln(-ln(1 - u)) of the erosion strata u = (k + U)/N, tabulated once for N
  std::shared_ptr<const StratifiedReducedLogQuantile> erosion_strata_;
  double kernel_C_ = 0.0;         // C the shared kernel was built with
  double kp_crit_at_zero_ = 0.0;  // nominal kp_crit(Ff1) = a + b*Ff1
  double kp_crit_slope_ = 0.0;
  static constexpr std::size_t kClassSlots = kGjbMaxCode - kGjbMinCode + 1;
  std::array<double, kClassSlots> class_particles_{};  // Nn of each class [1/m³]
  bool clamping_uncertain_ = false;
  bool mass_flow_uncertain_ = false;  // Rosin-Rammler shape or jet uncertain
  // When no input they depend on is uncertain (else per sample, in the workspace):
  std::optional<FilterCakeFactors> shared_cake_;
  std::optional<ParticleMassFlowFactors> shared_mass_flow_;
  std::shared_ptr<const ClampingGrid> shared_grid_;  // with every bin's moments; null if none
  // Lower bounds of Le,crit(kp) on a kp grid, when no gain input is uncertain (else null): an
  // interval whose wear cannot reach the bound needs no root of the gain curve.
  std::shared_ptr<const LengthBounds> length_bounds_;
  std::optional<double> shared_gain_at_zero_;  // kp(Le = 0), under the same condition
  double critical_length_for_interval(int class_code, Workspace& w, double wear_bound) const;
};

// Tail P(S > x) of a compound-Poisson sum with mean, variance and third cumulant, by the
// translated gamma matched to them (normal when the skewness vanishes).
double compound_poisson_tail(double mean, double variance, double third_cumulant, double x);

}  // namespace servolife
