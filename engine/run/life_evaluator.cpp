#include "engine/run/life_evaluator.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <optional>
#include <tuple>

#include <fmt/format.h>

#include "distributions/cleanliness.hpp"
#include "distributions/modified_lognormal.hpp"
#include "distributions/rosin_rammler.hpp"
#include "distributions/rosin_rammler_strata.hpp"
#include "engine/config/derived_params.hpp"
#include "engine/config/model_conditions.hpp"
#include "engine/mc/random_streams.hpp"
#include "models/clamping.hpp"
#include "models/class_life.hpp"
#include "models/erosion.hpp"
#include "models/failure_criteria.hpp"
#include "models/filter_cake.hpp"
#include "models/life.hpp"
#include "models/pilot_gain.hpp"
#include "models/sticking.hpp"
#include "models/trajectory.hpp"

namespace servolife {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool is_group(const UncertainInput& in, InputGroup g) {
  return in.definition->group == g;
}

// kp_crit(Ff1) = a + b*Ff1 (Eq. 49 on the static force balance, exactly affine in Ff1).
std::pair<double, double> kp_crit_coefficients(const DegradationModel& m) {
  const double a = kp_crit_static(m.valve, m.demand, m.criteria, 0.0);
  return {a, kp_crit_static(m.valve, m.demand, m.criteria, 1.0) - a};
}

// Uniforms u below this cannot make a spool whose per-flight sticking probability is at most
// `bound` stick within an interval of at most M flights: 1 - u > 8(M + 1)·bound gives
// |ln u| >= 1 - u > 4(M + 1)·2p >= 4(M + 1)|ln(1 - p)| for p <= 1/4, so the geometric first
// sticking flight exceeds 4(M + 1) (a factor 4 over M + 1 for rounding and the accuracy of
// gamma_q). 0 (never) when the bound is too weak.
double no_sticking_below(double bound, double flights_per_interval) {
  if (!(bound <= 0.25)) return 0.0;
  return 1.0 - 8.0 * (flights_per_interval + 1.0) * bound;
}

// Bins of the grid sum that are memoised per sample (bins beyond take the direct path).
constexpr std::size_t kGridBins = 32;
// Per-class slots, by GJB code.
constexpr std::size_t kClassSlots = kGjbMaxCode - kGjbMinCode + 1;
// Strata within this of a bin's cdf edge evaluate the quantile (see ClampingGrid).
constexpr double kEdgeGuard = 1e-7;

}  // namespace

// The grid sum of sample_clamping: bin j holds the particles with
// floor((quantile(u) - d_ref)/Δd) = j, i.e. u in [F(e_j), F(e_{j+1})) with e_j = d_ref + jΔd,
// and particles of the bins j >= bins (grid diameter >= d_max) are skipped. Away from the
// edges (by kEdgeGuard in u, where the quantile's rounding moves d by ~1e-15 relative, i.e.
// u by < 1e-12) the comparison of u with the edges selects the same bin as the quantile.
namespace {

struct ClampingGrid {
  std::size_t bins = 0;                     // bins whose grid diameter is below d_max
  std::array<double, kGridBins> upper_u{};  // F(e_{j+1}): upper cdf edge of bin j
  std::array<std::array<double, 4>, kGridBins> moments{};  // angular moments at e_j
  std::array<bool, kGridBins> known{};                     // moments[j] computed
};

// Le,crit(x) = critical_erosion_length(gain, x) is decreasing in the target gain x: on the grid
// x_j = x_lo + jΔ of (x_lo, x_hi) (the PCHIP part of the curve, between its last point and
// kp(0)) the value at the first x_j >= x, less a relative margin far above the root's 2^-48
// tolerance, is a lower bound of Le,crit(x).
struct LengthBounds {
  static constexpr std::size_t kPoints = 256;
  static constexpr double kMargin = 1e-9;  // relative
  double x_lo = 0.0, x_hi = 0.0, inv_step = 0.0;
  std::array<double, kPoints> lower{};

  // A lower bound of Le,crit(x), or -inf where the table does not apply.
  double at(double x) const {
    if (!(x > x_lo && x < x_hi)) return -kInf;
    const auto j = static_cast<std::size_t>(std::ceil((x - x_lo) * inv_step));
    return j < kPoints ? lower[j] : -kInf;
  }
};

std::shared_ptr<const LengthBounds> make_length_bounds(const PilotGainModel& g) {
  if (g.kind != PilotGainKind::curve || g.kp.size() < 2) return nullptr;
  auto b = std::make_shared<LengthBounds>();
  b->x_lo = g.kp.back();
  b->x_hi = pilot_gain(g, 0.0);
  const double step = (b->x_hi - b->x_lo) / static_cast<double>(b->kPoints - 1);
  b->inv_step = 1.0 / step;
  for (std::size_t j = 0; j < b->kPoints; ++j) {
    const double x = std::min(b->x_hi, b->x_lo + static_cast<double>(j) * step);
    b->lower[j] = critical_erosion_length(g, x) * (1.0 - b->kMargin);
  }
  return b;
}

// The grid of (p, dist), or false when the sum is continuous or has too many bins.
bool make_clamping_grid(const ClampingParams& p, const ModifiedLognormal& dist, ClampingGrid& g) {
  if (p.diameter_sum != DiameterSum::grid) return false;
  const double d_max = sensitive_diameter_max(p);
  std::size_t bins = 0;
  while (dist.d_ref + static_cast<double>(bins) * p.diameter_step < d_max) {
    if (++bins > kGridBins) return false;
  }
  g.bins = bins;
  for (std::size_t j = 0; j < bins; ++j) {
    g.upper_u[j] = cdf(dist, dist.d_ref + static_cast<double>(j + 1) * p.diameter_step);
    g.known[j] = false;
  }
  return true;
}

}  // namespace

namespace {

struct Workspace {
  SampleModel model;  // the nominal model with the current sample's inputs (apply_inputs)
  std::vector<double> log_diameters;    // ln(d / 1 m) of the erosion particles
  std::optional<ErosionKernel> kernel;  // per-sample kernel when a kernel input is uncertain
  double erosion_unit_rate = 0.0;       // peak rate per kg/s of particle flow [1/m²]
  std::array<double, 4> moments{};      // E[P], E[F P], E[F² P], E[F³ P] (theta ~ U(0, pi))
  struct Bin {
    bool known = false;
    std::array<double, 4> moments{};  // angular moments of one grid diameter
  };
  std::array<Bin, kGridBins> bins{};    // grid bins of the current sample (direct path)
  ClampingGrid grid;                    // grid bins of the current sample (edge path)
  FilterCakeFactors cake{};             // of the current sample (unless shared)
  ParticleMassFlowFactors mass_flow{};  // of the current sample (unless shared)
  double kp_crit_at_zero = 0.0;         // kp_crit(Ff1) = a + b*Ff1 (Eq. 49, static path)
  double kp_crit_slope = 0.0;
  double gain_at_zero = 0.0;  // kp(Le = 0) of the gain model
  std::array<SampleClassState, kClassSlots> classes{};
  // The static-phase friction of each class: its cumulants, and p_stick once evaluated.
  struct Tail {
    bool exact = false;  // classes[.].sticking_probability holds p_stick
    double mean = 0.0, variance = 0.0, third = 0.0;
    double no_sticking_below = 0.0;  // uniforms below this do not stick (bound)
    double log1m_p = 0.0;            // log1p(-p_stick) once exact
  };
  std::array<Tail, kClassSlots> tails{};
  // Le,crit of each class: the gain-curve target, and whether critical_erosion_length holds it.
  struct Length {
    bool exact = false;
    double target = 0.0;  // kp_crit scaled to the curve's kp(0) [Pa/m]
    double lower = 0.0;   // LengthBounds::at(target)
  };
  std::array<Length, kClassSlots> lengths{};
};

}  // namespace

struct LifeEvaluator::Impl {
  Impl(SampleModel nominal, std::vector<UncertainInput> inputs, LifeEvaluatorSettings settings);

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
  double interval_sticking_flight(int class_code, Workspace& w, double u) const;
  double critical_length_for_interval(int class_code, Workspace& w, double wear_bound) const;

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
};

LifeEvaluator::Impl::Impl(SampleModel nominal, std::vector<UncertainInput> inputs,
                          LifeEvaluatorSettings settings)
    : nominal_(std::move(nominal)),
      inputs_(std::move(inputs)),
      settings_(settings),
      erosion_strata_(
          std::make_shared<const StratifiedReducedLogQuantile>(settings.erosion_particles)) {
  for (const auto& in : inputs_) {
    dynamics_uncertain_ |= is_group(in, InputGroup::dynamics);
    erosion_kernel_uncertain_ |= is_group(in, InputGroup::erosion_kernel);
  }
  for (const auto& in : inputs_) {
    clamping_uncertain_ |= is_group(in, InputGroup::clamping);
    mass_flow_uncertain_ |=
        is_group(in, InputGroup::erosion_size) || is_group(in, InputGroup::erosion_kernel);
  }
  // A derived value re-derived per sample (an uncertain Av or Pr sets Dv, Δp, pout) varies
  // the model it feeds like an uncertain input of that group.
  bool derived_gain = false;
  for (const DerivedDefinition* d : nominal_.rederived) {
    clamping_uncertain_ |= d->path.starts_with("clamping.");
    erosion_kernel_uncertain_ |= d->path.starts_with("erosion.jet.");
    mass_flow_uncertain_ |= d->path.starts_with("erosion.jet.");
    derived_gain |= d->path.starts_with("pilot_gain.");
  }
  std::tie(kp_crit_at_zero_, kp_crit_slope_) = kp_crit_coefficients(nominal_.degradation);
  const DegradationModel& m = nominal_.degradation;
  if (!erosion_kernel_uncertain_) {
    shared_kernel_ = make_erosion_kernel(m.erosion, m.erosion.operating_offset);
    kernel_C_ = m.erosion.C;
  }
  for (int code = kGjbMinCode; code <= kGjbMaxCode; ++code) {
    class_particles_[static_cast<std::size_t>(code - kGjbMinCode)] = class_particles_per_m3(code);
  }
  if (!clamping_uncertain_) {
    shared_cake_ = filter_cake_factors(m.clamping, m.clamping_particles);
    auto grid = std::make_shared<ClampingGrid>();
    if (make_clamping_grid(m.clamping, m.clamping_particles, *grid)) {
      for (std::size_t j = 0; j < grid->bins; ++j) {
        const double d =
            m.clamping_particles.d_ref + static_cast<double>(j) * m.clamping.diameter_step;
        grid->moments[j] = angular_moments(m.clamping, d);
        grid->known[j] = true;
      }
      shared_grid_ = std::move(grid);
    }
  }
  if (!mass_flow_uncertain_) shared_mass_flow_ = particle_mass_flow_factors(m.erosion);
  // The bounds hold while the gain curve is the nominal one: no pilot_gain.* input (kp0,
  // valve.jet_amplifier.kp, only scales the target gain, class_state).
  bool curve_uncertain = derived_gain;
  for (const auto& in : inputs_) curve_uncertain |= in.definition->path.starts_with("pilot_gain.");
  if (!curve_uncertain) {
    length_bounds_ = make_length_bounds(m.gain);
    shared_gain_at_zero_ = pilot_gain(m.gain, 0.0);
  }
}

// w.model holds the nominal model, copied once per batch (evaluate, trace), with the previous
// sample's inputs: every input's apply() assigns its field (and finish_inputs its derived
// one), so applying all inputs gives the same model as a fresh copy of the nominal, without
// copying its vectors and shared gain curve for every sample.
void LifeEvaluator::Impl::apply_inputs(const double* u, Workspace& w, SampleTrace* trace) const {
  for (std::size_t j = 0; j < inputs_.size(); ++j) {
    const double value = quantile(inputs_[j].distribution, u[j]);
    inputs_[j].definition->apply(w.model, value);
    if (trace) trace->inputs.emplace_back(std::string(inputs_[j].definition->path), value);
  }
  finish_inputs(w.model);
}

// Eq. 29 from sampled sizes: stratified mass quantiles u_k = (k + U_k)/N of Rosin-Rammler, in
// ln d from the tabulated ln(-ln(1 - u_k)) (distributions/rosin_rammler_strata.hpp).
double LifeEvaluator::Impl::sample_erosion(std::uint64_t seed, std::uint64_t index,
                                           Workspace& w) const {
  const ErosionParams& e = w.model.degradation.erosion;
  const std::uint32_t n = settings_.erosion_particles;
  SampleRng rng = make_rng(seed, index, Stream::erosion_particles);
  w.log_diameters.resize(n);
  for (std::uint32_t k = 0; k < n; ++k) w.log_diameters[k] = stratum_jitter(rng);
  stratified_mass_log_quantiles(e.size, *erosion_strata_, w.log_diameters, w.log_diameters);
  const ErosionKernel* kernel = &*shared_kernel_;
  double scale = kernel_C_ > 0.0 ? e.C / kernel_C_ : 0.0;
  if (erosion_kernel_uncertain_) {
    w.kernel = make_erosion_kernel(e, e.operating_offset);
    kernel = &*w.kernel;
    scale = 1.0;
  }
  return scale * erosion_rate_at_log_sizes(*kernel, w.log_diameters, 1.0);
}

// Moments of Eqs. 40-43 over entering particles, theta uniform on (0, pi): d stratified in the
// modified lognormal, binned to the counting grid when the config sums on it (as Eq. 47
// does), and the theta integrals of each diameter by Gauss-Legendre (models/clamping.hpp),
// memoised per grid bin within the sample. Stratum k's jitter: on the grid, its own
// substream (clamping_stratum_jitter), so that a stratum lying inside one bin draws nothing;
// in the continuous sum, where every stratum needs its quantile, the strata's jitters in
// sequence from one stream.
void LifeEvaluator::Impl::sample_clamping(std::uint64_t seed, std::uint64_t index,
                                          Workspace& w) const {
  const ClampingParams& p = w.model.degradation.clamping;
  const ModifiedLognormal& dist = w.model.degradation.clamping_particles;
  const std::uint32_t n = settings_.clamping_particles;
  const ClampingGrid* shared = shared_grid_.get();  // every bin's moments known (grid only)
  const bool edges =
      p.diameter_sum == DiameterSum::grid && (shared || make_clamping_grid(p, dist, w.grid));
  std::array<double, 4> s =
      edges ? grid_moment_sum(shared ? *shared : w.grid, !shared, seed, index, w)
            : direct_moment_sum(seed, index, w);
  for (double& v : s) v /= n * std::numbers::pi;
  w.moments = s;
}

namespace {

// The last stratum e >= k with (e + 1)·(1/n) < x, given that k is one: from the estimate
// floor(x n) - 1, corrected with the very comparison the strata loop makes, so that the
// strata counted at once are exactly those the loop would have taken one by one.
std::uint32_t last_stratum_below(std::uint32_t k, std::uint32_t n, double x) {
  const double inv_n = 1.0 / n;
  const double guess = std::floor(x * n) - 1.0;
  std::uint32_t e = k;
  if (guess > k) e = guess < n - 1 ? static_cast<std::uint32_t>(guess) : n - 1;
  while (e > k && !((e + 1) * inv_n < x)) --e;
  while (e + 1 < n && (e + 2) * inv_n < x) ++e;
  return e;
}

}  // namespace

// The grid sum by its bin edges (ClampingGrid). Particle k's u = (k + U)/n lies in its stratum
// [k/n, (k+1)/n], so the bin only moves up with k, the first stratum past the last edge ends
// the sum, and a stratum inside one bin (by the guard) needs no uniform. (The stratum bounds
// k·(1/n) are within 1e-16 of k/n, far inside the guard.)
std::array<double, 4> LifeEvaluator::Impl::grid_moment_sum(const ClampingGrid& g, bool memoise,
                                                           std::uint64_t seed, std::uint64_t index,
                                                           Workspace& w) const {
  const ClampingParams& p = w.model.degradation.clamping;
  const ModifiedLognormal& dist = w.model.degradation.clamping_particles;
  const std::uint32_t n = settings_.clamping_particles;
  const auto bin_moments = [&](std::size_t bin) -> const std::array<double, 4>& {
    if (!memoise) return g.moments[bin];
    ClampingGrid& local = w.grid;
    if (!local.known[bin]) {
      local.moments[bin] =
          angular_moments(p, dist.d_ref + static_cast<double>(bin) * p.diameter_step);
      local.known[bin] = true;
    }
    return local.moments[bin];
  };
  const double inv_n = 1.0 / n;
  std::size_t j = 0;
  const auto past = [&](double x) {
    while (j < g.bins && x > g.upper_u[j] + kEdgeGuard) ++j;
    return j == g.bins;  // this and every later particle: d >= d_max
  };
  GridMomentRuns runs;
  for (std::uint32_t k = 0; k < n;) {
    if (past(k * inv_n)) break;
    const double inside = g.upper_u[j] - kEdgeGuard;
    if ((k + 1) * inv_n < inside) {  // strata k..e lie inside bin j: counted at once
      const std::uint32_t e = last_stratum_below(k, n, inside);
      runs.add(j, static_cast<double>(e - k + 1), bin_moments);
      k = e + 1;
      continue;
    }
    const double u = (k + clamping_stratum_jitter(seed, index, k)) / n;
    ++k;
    if (past(u)) break;
    std::size_t bin = j;
    if (u >= g.upper_u[j] - kEdgeGuard) {
      const double d = quantile(dist, u);
      bin = static_cast<std::size_t>(std::floor((d - dist.d_ref) / p.diameter_step));
      if (bin >= g.bins) continue;
    }
    runs.add(bin, 1.0, bin_moments);
  }
  return runs.finish(bin_moments);
}

// Every stratum's quantile: the continuous sum, and a grid with more bins than ClampingGrid
// holds (memoised in w.bins as far as it reaches).
std::array<double, 4> LifeEvaluator::Impl::direct_moment_sum(std::uint64_t seed,
                                                             std::uint64_t index,
                                                             Workspace& w) const {
  const ClampingParams& p = w.model.degradation.clamping;
  const ModifiedLognormal& dist = w.model.degradation.clamping_particles;
  const std::uint32_t n = settings_.clamping_particles;
  const bool grid = p.diameter_sum == DiameterSum::grid;
  SampleRng rng = make_rng(seed, index, Stream::clamping_particles);
  for (auto& b : w.bins) b.known = false;
  const auto bin_moments = [&](std::size_t bin) -> std::array<double, 4> {
    const double d = dist.d_ref + static_cast<double>(bin) * p.diameter_step;
    if (bin >= w.bins.size()) return angular_moments(p, d);
    if (!w.bins[bin].known) w.bins[bin] = {true, angular_moments(p, d)};
    return w.bins[bin].moments;
  };
  return stratified_moment_sum(
      p, dist, n,
      [&](std::uint32_t k) {
        return grid ? clamping_stratum_jitter(seed, index, k) : uniform_open(rng);
      },
      bin_moments);
}

namespace {

// p_stick of a class from its cumulants (translated gamma).
void evaluate_sticking(Workspace::Tail& tail, SampleClassState& c, double max_friction) {
  c.sticking_probability =
      compound_poisson_tail(tail.mean, tail.variance, tail.third, max_friction);
  tail.log1m_p = std::log1p(-c.sticking_probability);
  tail.exact = true;
}

}  // namespace

// Per class: everything but p_stick is evaluated on the first visit; p_stick too when
// `exact_tail` (trace), else only the Chernoff bound of it (first_sticking_flight).
const SampleClassState& LifeEvaluator::Impl::class_state(int class_code, Workspace& w,
                                                         bool exact_tail) const {
  const auto slot = static_cast<std::size_t>(class_code - kGjbMinCode);
  SampleClassState& c = w.classes[slot];
  if (c.evaluated) return c;
  const DegradationModel& m = w.model.degradation;
  // Compound Poisson over trapped particles: trapped count ~ Poisson(Nn*Qt*E[P]); a trapped
  // particle adds 2*pi*k*F (models/clamping.hpp); the mean is k*F of Eqs. 47-48.
  const double nn = class_particles_[slot];
  const FilterCakeFactors& cake = shared_cake_ ? *shared_cake_ : w.cake;
  const double passed = nn * class_leaked_volume(cake, nn, m.static_time);  // Eqs. 45-46
  const double g = 2.0 * std::numbers::pi * m.clamping.clamping_coefficient;
  Workspace::Tail& tail = w.tails[slot];
  tail.mean = passed * g * w.moments[1];
  tail.variance = passed * g * g * w.moments[2];
  tail.third = passed * g * g * g * w.moments[3];
  c.mean_friction = tail.mean;
  c.sd_friction = std::sqrt(tail.variance);
  tail.exact = false;
  if (exact_tail) {
    evaluate_sticking(tail, c, m.max_friction);
    tail.no_sticking_below = 0.0;
  } else {
    c.sticking_probability = std::numeric_limits<double>::quiet_NaN();  // not evaluated yet
    tail.no_sticking_below = no_sticking_below(
        compound_poisson_tail_bound(tail.mean, tail.variance, tail.third, m.max_friction),
        w.model.trajectory.flights_per_interval);
  }
  // Eq. 49 (static path) at the mean friction, then the gain model (scaled to kp0).
  c.critical_pressure_gain = w.kp_crit_at_zero + w.kp_crit_slope * c.mean_friction;
  Workspace::Length& len = w.lengths[slot];
  len.target = scaled_gain_target(c.critical_pressure_gain, w.gain_at_zero, m.valve.kp);
  len.lower = length_bounds_ && !exact_tail ? length_bounds_->at(len.target) : -kInf;
  len.exact = !(len.lower > 0.0);  // no usable bound: solve now
  c.critical_erosion_length = len.exact ? critical_erosion_length(m.gain, len.target)
                                        : std::numeric_limits<double>::quiet_NaN();
  const ParticleMassFlowFactors& flow = shared_mass_flow_ ? *shared_mass_flow_ : w.mass_flow;
  c.erosion_rate = w.erosion_unit_rate * particle_mass_flow(flow, GjbClass{class_code});
  c.erosion_per_flight = wear_per_flight(m, c.erosion_rate);
  c.evaluated = true;
  return c;
}

// The critical length the walk needs for an interval at the class that starts with at most
// `wear_bound` of wear: the bound of LengthBounds when even M flights of this class's wear
// cannot reach it (the walk then ends the interval exactly as with the true Le,crit >= bound:
// to_erosion > M, no friction-alone failure), else the root of the gain curve (once).
double LifeEvaluator::Impl::critical_length_for_interval(int class_code, Workspace& w,
                                                         double wear_bound) const {
  const auto slot = static_cast<std::size_t>(class_code - kGjbMinCode);
  Workspace::Length& len = w.lengths[slot];
  SampleClassState& c = w.classes[slot];
  if (len.exact) return c.critical_erosion_length;
  const double reach =
      (wear_bound + c.erosion_per_flight * w.model.trajectory.flights_per_interval) *
      (1.0 + LengthBounds::kMargin);
  if (reach < len.lower) return len.lower;
  c.critical_erosion_length = critical_erosion_length(w.model.degradation.gain, len.target);
  len.exact = true;
  return c.critical_erosion_length;
}

// The geometric first sticking flight of an interval at the class with uniform u; p_stick
// (the translated-gamma tail, Eqs. 47-48 cumulants) is evaluated on the first call that the
// bound does not settle. +inf when the spool cannot stick within the interval: the walk
// (models/life.hpp) then ends the interval exactly as with the geometric value, > M + 1.
double LifeEvaluator::Impl::interval_sticking_flight(int class_code, Workspace& w, double u) const {
  const auto slot = static_cast<std::size_t>(class_code - kGjbMinCode);
  Workspace::Tail& tail = w.tails[slot];
  if (u < tail.no_sticking_below) return kInf;
  SampleClassState& c = w.classes[slot];
  if (!tail.exact) evaluate_sticking(tail, c, w.model.degradation.max_friction);
  return first_sticking_flight(c.sticking_probability, tail.log1m_p, u);
}

namespace {

// Stage boundaries of evaluate_sample: nothing in evaluate() and trace() ...
struct NoLaps {
  void lap(SampleStage) {}
};

// ... and a steady_clock read in evaluate_timed().
struct StageLaps {
  using Clock = std::chrono::steady_clock;
  StageTimes& times;
  Clock::time_point last = Clock::now();
  void lap(SampleStage s) {
    const Clock::time_point now = Clock::now();
    const auto k = static_cast<std::size_t>(s);
    times.seconds[k] += std::chrono::duration<double>(now - last).count();
    ++times.laps[k];
    last = now;
  }
};

}  // namespace

template <class Laps>
SampleResult LifeEvaluator::Impl::evaluate_sample(std::uint64_t seed, std::uint64_t index,
                                                  const double* u, Workspace& w, SampleTrace* trace,
                                                  Laps& laps) const {
  apply_inputs(u, w, trace);
  if (const std::string why = sampled_model_violation(w.model); !why.empty()) {
    throw SampleError(seed, index, "sampled inputs are invalid: " + why);
  }
  laps.lap(SampleStage::parameters);
  const DegradationModel& m = w.model.degradation;
  if (!shared_mass_flow_) w.mass_flow = particle_mass_flow_factors(m.erosion);
  w.erosion_unit_rate = sample_erosion(seed, index, w);
  laps.lap(SampleStage::erosion);
  if (!shared_cake_) w.cake = filter_cake_factors(m.clamping, m.clamping_particles);
  sample_clamping(seed, index, w);
  laps.lap(SampleStage::clamping);
  // kp_crit is affine in Ff1 on the static path: re-solve per sample only when a dynamics
  // input is uncertain, else use the coefficients cached at construction.
  const auto [kp_at_zero, kp_slope] =
      dynamics_uncertain_ ? kp_crit_coefficients(m) : std::pair{kp_crit_at_zero_, kp_crit_slope_};
  w.kp_crit_at_zero = kp_at_zero;
  w.kp_crit_slope = kp_slope;
  w.gain_at_zero = shared_gain_at_zero_ ? *shared_gain_at_zero_ : pilot_gain(m.gain, 0.0);
  for (auto& c : w.classes) c.evaluated = false;
  laps.lap(SampleStage::critical_values);

  const TrajectoryParams& t = w.model.trajectory;
  SampleRng sticking = make_rng(seed, index, Stream::first_sticking_flight);
  SampleRng moves = make_rng(seed, index, Stream::trajectory);
  double wear_bound = 0.0;  // >= the walk's wear at the start of the interval
  const bool exact_tail = trace != nullptr;
  const ServiceLife life = walk_trajectory(
      t, [&] { return uniform_open(moves); },
      [&](int current) {
        const bool first_visit =
            !w.classes[static_cast<std::size_t>(current - kGjbMinCode)].evaluated;
        if (first_visit) laps.lap(SampleStage::walk);
        const SampleClassState& c = class_state(current, w, exact_tail);
        if (first_visit) laps.lap(SampleStage::critical_values);
        const double first = interval_sticking_flight(current, w, uniform_open(sticking));
        if (trace) trace->intervals.emplace_back(current, first);
        const double length = critical_length_for_interval(current, w, wear_bound);
        wear_bound += c.erosion_per_flight * t.flights_per_interval;
        return IntervalConditions{current, c.erosion_per_flight, length, first};
      });
  laps.lap(SampleStage::walk);
  if (!std::isfinite(life.flights)) {
    throw SampleError(seed, index, "the life is not finite (no wear and no sticking)");
  }
  SampleResult r{life.flights, life.mode, life.censored, life.failure_class};
  if (trace) {
    trace->erosion_rate_per_mass_flow = w.erosion_unit_rate;
    trace->clamping_moments = w.moments;
    for (int code = kGjbMinCode; code <= kGjbMaxCode; ++code) {
      const auto& c = w.classes[static_cast<std::size_t>(code - kGjbMinCode)];
      if (c.evaluated) trace->classes.emplace_back(code, c);
    }
    trace->result = r;
  }
  return r;
}

template <class Laps>
void LifeEvaluator::Impl::evaluate_batch(std::uint64_t seed, std::uint64_t first,
                                         std::span<const double> u, std::span<SampleResult> out,
                                         BatchScratch& scratch, Laps& laps) const {
  Workspace& w = scratch.workspace<Workspace>();
  w.model = nominal_;
  const std::size_t d = inputs_.size();
  for (std::size_t r = 0; r < out.size(); ++r) {
    out[r] = evaluate_sample(seed, first + r, u.data() + r * d, w, nullptr, laps);
  }
}

LifeEvaluator::LifeEvaluator(SampleModel nominal, std::vector<UncertainInput> inputs,
                             LifeEvaluatorSettings settings)
    : impl_(std::make_unique<const Impl>(std::move(nominal), std::move(inputs), settings)) {}

LifeEvaluator::~LifeEvaluator() = default;

std::size_t LifeEvaluator::dimensions() const {
  return impl_->inputs_.size();
}

const std::vector<UncertainInput>& LifeEvaluator::inputs() const {
  return impl_->inputs_;
}

double LifeEvaluator::horizon() const {
  return impl_->nominal_.trajectory.horizon;
}

void LifeEvaluator::evaluate(std::uint64_t seed, std::uint64_t first, std::span<const double> u,
                             std::span<SampleResult> out, BatchScratch& scratch) const {
  NoLaps laps;
  impl_->evaluate_batch(seed, first, u, out, scratch, laps);
}

void LifeEvaluator::evaluate_timed(std::uint64_t seed, std::uint64_t first,
                                   std::span<const double> u, std::span<SampleResult> out,
                                   BatchScratch& scratch, StageTimes& times) const {
  StageLaps laps{times};
  impl_->evaluate_batch(seed, first, u, out, scratch, laps);
}

SampleTrace LifeEvaluator::trace(std::uint64_t seed, std::uint64_t index,
                                 std::span<const double> u) const {
  assert(u.size() == impl_->inputs_.size());
  Workspace w;
  w.model = impl_->nominal_;
  SampleTrace t;
  NoLaps laps;
  impl_->evaluate_sample(seed, index, u.data(), w, &t, laps);
  return t;
}

}  // namespace servolife
