// The fast paths of engine/run/life_evaluator against the direct evaluation they replace, bit for
// bit: per-sample factors scaled per class (filter cake, particle mass flow), the clamping
// grid's cdf-edge test instead of a quantile per particle, and the lazily evaluated sticking
// probability. The reference below is the per-sample model written out from the public model
// functions (the evaluator's code before the fast paths); every comparison is exact (==).
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include "bench/serial_reference.hpp"
#include "distributions/cleanliness.hpp"
#include "distributions/rosin_rammler_strata.hpp"
#include "engine/config/config.hpp"
#include "engine/config/model_setup.hpp"
#include "engine/mc/random_streams.hpp"
#include "engine/run/run_setup.hpp"
#include "models/clamping.hpp"
#include "models/erosion.hpp"
#include "models/failure_criteria.hpp"
#include "models/filter_cake.hpp"
#include "models/life.hpp"
#include "models/sticking.hpp"

using namespace servolife;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

std::string read_text(const std::string& name) {
  std::ifstream in(std::string(SERVOLIFE_SOURCE_DIR) + "/configs/" + name);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  return text.replace(pos, from.size(), to);
}

// Σ d³·[F(d + Δd) - F(d)] over the grid (Eq. 46), as first written.
double direct_cake_moment(const ClampingParams& p, const ModifiedLognormal& m) {
  const double d_max = p.aspect_ratio * (p.clearance + p.eccentricity);
  double sum = 0.0;
  for (int i = 0;; ++i) {
    const double d = m.d_ref + i * p.diameter_step;
    if (!(d < d_max)) break;
    sum += d * d * d * (cdf(m, d + p.diameter_step) - cdf(m, d));
  }
  return sum;
}

// Qt of a class (Eqs. 45-46), as first written.
double direct_leaked_volume(const ClampingParams& p, const ModifiedLognormal& m, double nn,
                            double t) {
  const double moment =
      p.diameter_sum == DiameterSum::grid ? direct_cake_moment(p, m) : cake_size_moment(p, m);
  const double K2 = p.aspect_ratio * p.aspect_ratio;
  const double rate =
      nn * (initial_leakage(p) - cake_saturation_flow(p)) * std::numbers::pi / (6.0 * K2) * moment;
  const double tau = rate > 0.0 ? cake_solids_volume(p) / rate : kInf;
  const double q0 = initial_leakage(p);
  return std::isinf(tau) ? q0 * t : -tau * q0 * std::expm1(-t / tau);
}

// Particle mass flow of a class, as first written.
double direct_mass_flow(const ErosionParams& p, int code) {
  std::size_t col = 0;
  while (std::abs(kGjbSizes[col] - p.count_reference_size) > 1e-9 * kGjbSizes[col]) ++col;
  const double count = gjb420b_counts_per_100mL(GjbClass{code})[col] * 1e4;
  return p.particle_density * jet_volume_flow(p) * count *
         number_mean_volume(p.size, p.count_reference_size) /
         mass_fraction_larger(p.size, p.count_reference_size);
}

// One sample of the life model evaluated directly (no shared factors, no grid edges, p_stick
// of every class visited).
struct DirectSample {
  double erosion_rate_per_mass_flow = 0.0;
  std::array<double, 4> moments{};
  std::vector<std::pair<int, SampleClassState>> classes;
  SampleResult result{};
};

DirectSample direct_sample(const Config& c, const PreparedRun& run, std::uint64_t index,
                           std::span<const double> u, LifeEvaluatorSettings settings) {
  const std::uint64_t seed = run.settings.seed;
  const SampleModel nominal{degradation_model(c), c.life.trajectory};
  SampleModel sm = nominal;
  for (std::size_t j = 0; j < run.inputs.size(); ++j) {
    run.inputs[j].definition->apply(sm, quantile(run.inputs[j].distribution, u[j]));
  }
  finish_inputs(sm);
  const DegradationModel& m = sm.degradation;
  DirectSample out;
  // Erosion (Eq. 29), the kernel of the nominal model scaled by C (no kernel input here).
  {
    SampleRng rng = make_rng(seed, index, Stream::erosion_particles);
    const std::uint32_t n = settings.erosion_particles;
    std::vector<double> log_d(n);
    for (std::uint32_t k = 0; k < n; ++k) log_d[k] = stratum_jitter(rng);
    stratified_mass_log_quantiles(m.erosion.size, StratifiedReducedLogQuantile(n), log_d, log_d);
    const ErosionKernel kernel = make_erosion_kernel(nominal.degradation.erosion,
                                                     nominal.degradation.erosion.operating_offset);
    out.erosion_rate_per_mass_flow =
        m.erosion.C / nominal.degradation.erosion.C * erosion_rate_at_log_sizes(kernel, log_d, 1.0);
  }
  // Clamping moments (Eqs. 40-43): a quantile per particle, binned on the grid.
  {
    const ClampingParams& p = m.clamping;
    const ModifiedLognormal& dist = m.clamping_particles;
    const std::uint32_t n = settings.clamping_particles;
    const bool grid = p.diameter_sum == DiameterSum::grid;
    SampleRng rng = make_rng(seed, index, Stream::clamping_particles);
    const auto bin_moments = [&](std::size_t bin) {
      return angular_moments(p, dist.d_ref + static_cast<double>(bin) * p.diameter_step);
    };
    // Grid: stratum k's own substream; continuous: one stream (random_streams.hpp).
    out.moments = stratified_moment_sum(
        p, dist, n,
        [&](std::uint32_t k) {
          return grid ? clamping_stratum_jitter(seed, index, k) : uniform_open(rng);
        },
        bin_moments);
    for (double& v : out.moments) v /= n * std::numbers::pi;
  }
  const double kp_a = kp_crit_static(m.valve, m.demand, m.criteria, 0.0);
  const double kp_b = kp_crit_static(m.valve, m.demand, m.criteria, 1.0) - kp_a;
  const double gain0 = pilot_gain(m.gain, 0.0);
  std::map<int, SampleClassState> states;
  const auto state = [&](int code) -> const SampleClassState& {
    if (auto it = states.find(code); it != states.end()) return it->second;
    SampleClassState s;
    const double nn = class_particles_per_m3(code);
    const double passed =
        nn * direct_leaked_volume(m.clamping, m.clamping_particles, nn, m.static_time);
    const double g = 2.0 * std::numbers::pi * m.clamping.clamping_coefficient;
    s.mean_friction = passed * g * out.moments[1];
    const double variance = passed * g * g * out.moments[2];
    s.sd_friction = std::sqrt(variance);
    s.sticking_probability = compound_poisson_tail(
        s.mean_friction, variance, passed * g * g * g * out.moments[3], m.max_friction);
    s.critical_pressure_gain = kp_a + kp_b * s.mean_friction;
    s.critical_erosion_length = critical_erosion_length(
        m.gain, scaled_gain_target(s.critical_pressure_gain, gain0, m.valve.kp));
    s.erosion_rate = out.erosion_rate_per_mass_flow * direct_mass_flow(m.erosion, code);
    s.erosion_per_flight = wear_per_flight(m, s.erosion_rate);
    s.evaluated = true;
    return states.emplace(code, s).first->second;
  };
  const ServiceLife life = serial::walk_sample(sm.trajectory, seed, index, state);
  out.classes.assign(states.begin(), states.end());
  out.result = {life.flights, life.mode, life.censored, life.failure_class};
  return out;
}

bool same(const SampleClassState& a, const SampleClassState& b) {
  return a.mean_friction == b.mean_friction && a.sd_friction == b.sd_friction &&
         a.sticking_probability == b.sticking_probability &&
         a.critical_pressure_gain == b.critical_pressure_gain &&
         a.critical_erosion_length == b.critical_erosion_length &&
         a.erosion_rate == b.erosion_rate && a.erosion_per_flight == b.erosion_per_flight;
}

bool same(const SampleResult& a, const SampleResult& b) {
  return a.life == b.life && a.mode == b.mode && a.censored == b.censored &&
         a.failure_class == b.failure_class;
}

// trace() of samples [0, count) against the direct evaluation, every field exactly.
void check_against_direct(const Config& c, std::uint64_t count,
                          std::optional<LifeEvaluatorSettings> settings = std::nullopt) {
  const PreparedRun run = prepare_run(c, {});
  const LifeEvaluatorSettings es =
      settings.value_or(LifeEvaluatorSettings{run.mc.erosion_particles, run.mc.clamping_particles});
  const LifeEvaluator ev(SampleModel{degradation_model(c), c.life.trajectory}, run.inputs, es);
  PlanCursor cursor = run.plan->cursor();
  std::vector<double> u(run.inputs.size());
  for (std::uint64_t i = 0; i < count; ++i) {
    cursor.fill(run.settings.seed, i, u);
    const SampleTrace t = ev.trace(run.settings.seed, i, u);
    const DirectSample d = direct_sample(c, run, i, u, es);
    INFO("sample " << i);
    REQUIRE(t.erosion_rate_per_mass_flow == d.erosion_rate_per_mass_flow);
    for (int k = 0; k < 4; ++k) REQUIRE(t.clamping_moments[k] == d.moments[k]);
    REQUIRE(t.classes.size() == d.classes.size());
    for (std::size_t k = 0; k < t.classes.size(); ++k) {
      REQUIRE(t.classes[k].first == d.classes[k].first);
      REQUIRE(same(t.classes[k].second, d.classes[k].second));
    }
    REQUIRE(same(t.result, d.result));
  }
}

// evaluate() (p_stick only where the Chernoff bound does not settle an interval) against
// trace() (p_stick of every class visited), samples [0, count).
void check_evaluate_against_trace(const Config& c, std::uint64_t count) {
  const PreparedRun run = prepare_run(c, {});
  const std::size_t D = run.inputs.size();
  std::vector<double> u(count * D);
  PlanCursor cursor = run.plan->cursor();
  cursor.fill(run.settings.seed, 0, u);
  std::vector<SampleResult> out(count);
  BatchScratch scratch;
  run.evaluator->evaluate(run.settings.seed, 0, u, out, scratch);
  for (std::uint64_t i = 0; i < count; ++i) {
    const SampleTrace t =
        run.evaluator->trace(run.settings.seed, i, std::span<const double>(u.data() + i * D, D));
    INFO("sample " << i);
    REQUIRE(same(out[i], t.result));
  }
}

const Config& uq() {
  static const Config c = load_config_string(read_text("uq-baseline.toml"), "uq-baseline.toml");
  return c;
}

}  // namespace

TEST_CASE("per-class factors reproduce the direct filter-cake and mass-flow formulas",
          "[life_performance]") {
  const Config& c = uq();
  DegradationModel m = degradation_model(c);
  // Steps whose grid diameters d + Δd and d_ref + (i + 1)Δd round differently, and the 1 µm.
  for (double step : {1e-6, 0.3e-6, 0.1e-6, 0.7e-6}) {
    m.clamping.diameter_step = step;
    const FilterCakeFactors f = filter_cake_factors(m.clamping, m.clamping_particles);
    INFO("step " << step);
    CHECK(f.size_moment == direct_cake_moment(m.clamping, m.clamping_particles));
    for (int code = kGjbMinCode; code <= kGjbMaxCode; ++code) {
      const double nn = class_particles_per_m3(code);
      const double direct = direct_leaked_volume(m.clamping, m.clamping_particles, nn, 6000.0);
      CHECK(class_leaked_volume(f, nn, 6000.0) == direct);
      CHECK(class_leaked_volume(m.clamping, m.clamping_particles, nn, 6000.0) == direct);
    }
  }
  for (double spread : {1.3, 1.52, 1.8, 3.5}) {
    m.erosion.size.spread = spread;
    const ParticleMassFlowFactors f = particle_mass_flow_factors(m.erosion);
    for (int code = kGjbMinCode; code <= kGjbMaxCode; ++code) {
      CHECK(particle_mass_flow(f, GjbClass{code}) == direct_mass_flow(m.erosion, code));
      CHECK(particle_mass_flow(m.erosion, GjbClass{code}) == direct_mass_flow(m.erosion, code));
    }
  }
}

TEST_CASE("traced samples equal the direct per-sample model bit for bit", "[life_performance]") {
  SECTION("uq-baseline (per-sample factors and grid edges)") {
    check_against_direct(uq(), 300);
  }
  SECTION("baseline (factors and grid shared by the evaluator)") {
    check_against_direct(load_config_string(read_text("baseline.toml"), "baseline.toml"), 100);
  }
  SECTION("finer grid, 18 bins with inexact grid diameters") {
    const std::string text =
        replaced(read_text("uq-baseline.toml"), "diameter_step_um = 1.0", "diameter_step_um = 0.3");
    check_against_direct(load_config_string(text, "fine.toml"), 100);
  }
  SECTION("grid of more bins than the evaluator memoises (direct path)") {
    const std::string text =
        replaced(read_text("uq-baseline.toml"), "diameter_step_um = 1.0", "diameter_step_um = 0.1");
    check_against_direct(load_config_string(text, "finest.toml"), 50);
  }
  SECTION("continuous diameter sum (direct path)") {
    const std::string text = replaced(read_text("uq-baseline.toml"), "diameter_sum = \"grid\"",
                                      "diameter_sum = \"continuous\"");
    check_against_direct(load_config_string(text, "continuous.toml"), 20);
  }
  SECTION("2^20 clamping particles: strata narrower than the edge guard's reach") {
    // Strata of width 1e-6 put about one particle per sample within 1e-7 of a bin edge, where
    // the edge path evaluates the quantile.
    check_against_direct(uq(), 3, LifeEvaluatorSettings{64, 1u << 20});
  }
}

TEST_CASE("evaluate() gives trace()'s results bit for bit", "[life_performance]") {
  check_evaluate_against_trace(uq(), 4096);
  check_evaluate_against_trace(load_config_string(read_text("baseline.toml"), "baseline.toml"),
                               2048);
  check_evaluate_against_trace(
      load_config_string(read_text("paper-table3.toml"), "paper-table3.toml"), 1024);
}
