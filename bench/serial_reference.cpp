#include "bench/serial_reference.hpp"

#include <array>
#include <cmath>
#include <numbers>

#include "distributions/cleanliness.hpp"
#include "distributions/modified_lognormal.hpp"
#include "distributions/rosin_rammler.hpp"
#include "distributions/rosin_rammler_strata.hpp"
#include "engine/config/model_setup.hpp"
#include "engine/mc/random_streams.hpp"
#include "engine/run/life_evaluator.hpp"
#include "models/clamping.hpp"
#include "models/failure_criteria.hpp"
#include "models/life.hpp"
#include "models/pilot_gain.hpp"
#include "models/sticking.hpp"
#include "models/trajectory.hpp"

namespace servolife::serial {

namespace {

bool any_input_in(const std::vector<UncertainInput>& inputs, InputGroup g) {
  for (const auto& in : inputs) {
    if (in.definition->group == g) return true;
  }
  return false;
}

// Eq. 29 from N stratified Rosin-Rammler mass quantiles, per kg/s of particle flow.
double erosion_per_mass_flow(const ErosionParams& e, const ErosionKernel& kernel, double scale,
                             const StratifiedReducedLogQuantile& strata, std::uint64_t seed,
                             std::uint64_t index) {
  SampleRng rng = make_rng(seed, index, Stream::erosion_particles);
  const std::uint32_t n = strata.strata();
  std::vector<double> log_d(n);
  for (std::uint32_t k = 0; k < n; ++k) log_d[k] = stratum_jitter(rng);
  stratified_mass_log_quantiles(e.size, strata, log_d, log_d);  // tabulated, as the engine
  return scale * erosion_rate_at_log_sizes(kernel, log_d, 1.0);
}

// E[P], E[F P], E[F² P], E[F³ P] (Eqs. 40-43) over N stratified clamping particles; on the
// counting grid (Eq. 47) each particle counts in its bin, and the sum is the count per bin
// times the bin's moments (GridMomentRuns).
std::array<double, 4> clamping_moments(const ClampingParams& p, const ModifiedLognormal& dist,
                                       std::uint64_t seed, std::uint64_t index, std::uint32_t n) {
  SampleRng rng = make_rng(seed, index, Stream::clamping_particles);
  const bool grid = p.diameter_sum == DiameterSum::grid;
  const auto bin_moments = [&](std::size_t bin) {
    return angular_moments(p, dist.d_ref + static_cast<double>(bin) * p.diameter_step);
  };
  // Grid: stratum k's own substream; continuous: one stream (random_streams.hpp).
  std::array<double, 4> s = stratified_moment_sum(
      p, dist, n,
      [&](std::uint32_t k) {
        return grid ? clamping_stratum_jitter(seed, index, k) : uniform_open(rng);
      },
      bin_moments);
  for (double& v : s) v /= n * std::numbers::pi;
  return s;
}

struct ClassState {
  double sticking_probability;
  double critical_erosion_length;  // [m]
  double erosion_per_flight;       // [m]
};

}  // namespace

SerialReference::SerialReference(const Config& c, std::uint64_t samples)
    : run_(prepare_run(c, RunOverrides{samples, std::nullopt, 1, std::nullopt})),
      nominal_(nominal_sample_model(c, run_.inputs)),
      erosion_strata_(run_.mc.erosion_particles),
      cursor_(run_.plan->cursor()),
      u_(run_.inputs.size()) {
  if (!any_input_in(run_.inputs, InputGroup::erosion_kernel)) {
    const ErosionParams& e = nominal_.degradation.erosion;
    kernel_ = make_erosion_kernel(e, e.operating_offset);
  }
}

SampleResult SerialReference::sample(std::uint64_t index) {
  cursor_.fill(run_.settings.seed, index, u_);
  return evaluate(index, u_);
}

Accumulator SerialReference::run() {
  Accumulator acc(accumulator_settings(run_.settings));
  for (std::uint64_t i = 0; i < samples(); ++i) acc.add(sample(i));
  return acc;
}

SampleResult SerialReference::evaluate(std::uint64_t index, const std::vector<double>& u) const {
  const std::uint64_t seed = run_.settings.seed;
  SampleModel sm = nominal_;
  for (std::size_t j = 0; j < run_.inputs.size(); ++j) {
    run_.inputs[j].definition->apply(sm, quantile(run_.inputs[j].distribution, u[j]));
  }
  finish_inputs(sm);
  const DegradationModel& m = sm.degradation;
  const ErosionParams& e = m.erosion;

  // Erosion (Eq. 29) and clamping moments (Eqs. 40-43) of this valve's particles.
  const double unit_rate =
      kernel_ ? erosion_per_mass_flow(e, *kernel_, e.C / nominal_.degradation.erosion.C,
                                      erosion_strata_, seed, index)
              : erosion_per_mass_flow(e, make_erosion_kernel(e, e.operating_offset), 1.0,
                                      erosion_strata_, seed, index);
  const std::array<double, 4> moments =
      clamping_moments(m.clamping, m.clamping_particles, seed, index, run_.mc.clamping_particles);

  // Eq. 49 on the static path, affine in Ff1.
  const double kp_a = kp_crit_static(m.valve, m.demand, m.criteria, 0.0);
  const double kp_b = kp_crit_static(m.valve, m.demand, m.criteria, 1.0) - kp_a;
  const double gain0 = pilot_gain(m.gain, 0.0);
  std::array<std::optional<ClassState>, kGjbMaxCode - kGjbMinCode + 1> classes;
  const auto state = [&](int code) -> const ClassState& {
    std::optional<ClassState>& s = classes[static_cast<std::size_t>(code - kGjbMinCode)];
    if (s) return *s;
    // Compound Poisson static-phase friction: Nn·Qt entering particles (Eqs. 45-46), each
    // adding 2πk·F when trapped; its mean is k·F of Eqs. 47-48.
    const double nn = class_particles_per_m3(code);
    const double passed =
        nn * class_leaked_volume(m.clamping, m.clamping_particles, nn, m.static_time);
    const double g = 2.0 * std::numbers::pi * m.clamping.clamping_coefficient;
    const double mean = passed * g * moments[1];
    const double p_stick = compound_poisson_tail(mean, passed * g * g * moments[2],
                                                 passed * g * g * g * moments[3], m.max_friction);
    const double kp_crit = kp_a + kp_b * mean;
    const double le_crit =
        critical_erosion_length(m.gain, scaled_gain_target(kp_crit, gain0, m.valve.kp));
    const double rate = unit_rate * particle_mass_flow(e, GjbClass{code});
    s = ClassState{p_stick, le_crit, wear_per_flight(m, rate)};
    return *s;
  };

  const ServiceLife life = walk_sample(sm.trajectory, seed, index, state);
  return {life.flights, life.mode, life.censored, life.failure_class};
}

}  // namespace servolife::serial
