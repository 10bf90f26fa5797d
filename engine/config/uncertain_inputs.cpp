#include "engine/config/uncertain_inputs.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include "engine/config/derived_params.hpp"
#include "engine/config/monte_carlo.hpp"
#include "engine/config/renamed_keys.hpp"
#include "engine/toml/limits.hpp"
#include "engine/util/input_error.hpp"
#include "engine/util/units.hpp"

namespace servolife {

namespace {

using namespace units;

int whole_class(double v) {
  return static_cast<int>(std::lround(v));
}

// Each entry's unit matches the key's unit in the config reader of its section.
std::vector<InputDefinition> make_definitions() {
  using G = InputGroup;
  return {
      // Valve dynamics ([valve], [demand], [criteria]) -> kp_crit(Ff1)
      {"valve.torque_motor.Kt", "N·m/A", Range::positive(), G::dynamics,
       [](SampleModel& m, double v) { m.degradation.valve.Kt = v; }},
      {"valve.torque_motor.Km", "N·m/rad", Range::non_negative(), G::dynamics,
       [](SampleModel& m, double v) { m.degradation.valve.Km = v; }},
      {"valve.torque_motor.Ka", "N·m/rad", Range::positive(), G::dynamics,
       [](SampleModel& m, double v) { m.degradation.valve.Ka = v; }},
      {"valve.torque_motor.r", "m", Range::positive(), G::dynamics,
       [](SampleModel& m, double v) { m.degradation.valve.r = v; }},
      {"valve.spool.Av", "m²", Range::positive(), G::dynamics,
       [](SampleModel& m, double v) { m.degradation.valve.Av = v; }},
      {"valve.spool.Af", "m²", Range::positive(), G::dynamics,
       [](SampleModel& m, double v) { m.degradation.valve.Af = v; }},
      {"valve.spool.Kh", "N/m", Range::non_negative(), G::dynamics,
       [](SampleModel& m, double v) { m.degradation.valve.Kh = v; }},
      {"valve.spool.Ff2", "N", Range::non_negative(), G::dynamics,
       [](SampleModel& m, double v) { m.degradation.valve.Ff2 = v; }},
      {"valve.flow.x0", "m", Range::non_negative(), G::dynamics,
       [](SampleModel& m, double v) { m.degradation.valve.x0 = v; }},
      {"valve.flow.Pr", "Pa", Range::non_negative(), G::dynamics,
       [](SampleModel& m, double v) { m.degradation.valve.Pr = v; }},
      {"criteria.steady_state_error_max", "-", Range::open(0.0, 1.0), G::dynamics,
       [](SampleModel& m, double v) { m.degradation.criteria.steady_state_error_max = v; }},
      // The healthy pilot gain kp0 scales the gain curve (Le,crit depends on kp_crit/kp0).
      {"valve.jet_amplifier.kp", "Pa/m", Range::positive(), G::gain,
       [](SampleModel& m, double v) { m.degradation.valve.kp = v; }},
      // Clamping ([clamping])
      {"clamping.coefficient", "-", Range::non_negative(), G::clamping,
       [](SampleModel& m, double v) { m.degradation.clamping.clamping_coefficient = v; }},
      {"clamping.geometry.clearance_um", "µm", Range::positive(), G::clamping,
       [](SampleModel& m, double v) { m.degradation.clamping.clearance = v * kUm; }},
      {"clamping.geometry.eccentricity_um", "µm", Range::non_negative(), G::clamping,
       [](SampleModel& m, double v) { m.degradation.clamping.eccentricity = v * kUm; }},
      {"clamping.geometry.eccentricity_fraction", "-", Range{0.0, 1.0, false, true}, G::clamping,
       [](SampleModel& m, double v) { m.eccentricity_fraction = v; }},
      {"clamping.geometry.aspect_ratio", "-", Range::at_least(1.0), G::clamping,
       [](SampleModel& m, double v) { m.degradation.clamping.aspect_ratio = v; }},
      {"clamping.geometry.land_length_mm", "mm", Range::positive(), G::clamping,
       [](SampleModel& m, double v) { m.degradation.clamping.land_length = v * kMm; }},
      {"clamping.materials.hardness_sleeve_GPa", "GPa", Range::positive(), G::clamping,
       [](SampleModel& m, double v) { m.degradation.clamping.hardness_sleeve = v * kGPa; }},
      {"clamping.materials.hardness_spool_GPa", "GPa", Range::positive(), G::clamping,
       [](SampleModel& m, double v) { m.degradation.clamping.hardness_spool = v * kGPa; }},
      {"clamping.materials.crushing_stress_GPa", "GPa", Range::positive(), G::clamping,
       [](SampleModel& m, double v) { m.degradation.clamping.crushing_stress = v * kGPa; }},
      {"clamping.flow.system_flow_L_min", "L/min", Range::positive(), G::clamping,
       [](SampleModel& m, double v) { m.degradation.clamping.system_flow = v * kLitrePerMin; }},
      {"clamping.particles.B", "-", Range::open(0.0, 100.0), G::clamping,
       [](SampleModel& m, double v) { m.degradation.clamping_particles.B = v; }},
      // Erosion ([erosion])
      {"erosion.C", "(kg/kg)/(m/s)^b", Range::positive(), G::erosion_scale,
       [](SampleModel& m, double v) { m.degradation.erosion.C = v; }},
      {"erosion.particles.characteristic_diameter_um", "µm", Range::positive(), G::erosion_size,
       [](SampleModel& m, double v) {
         m.degradation.erosion.size.characteristic_diameter = v * kUm;
       }},
      {"erosion.particles.spread", "-", Range::open(0.0, 20.0), G::erosion_size,
       [](SampleModel& m, double v) { m.degradation.erosion.size.spread = v; }},
      {"erosion.deflector_offset_mm", "mm", Range::closed(-1.0, 1.0), G::erosion_kernel,
       [](SampleModel& m, double v) { m.degradation.erosion.operating_offset = v * kMm; }},
      {"erosion.jet.velocity_coefficient", "-", Range::open_closed(0.0, 1.0), G::erosion_kernel,
       [](SampleModel& m, double v) { m.degradation.erosion.velocity_coefficient = v; }},
      {"erosion.jet.inlet_pressure_MPa", "MPa", Range::positive(), G::erosion_kernel,
       [](SampleModel& m, double v) { m.degradation.erosion.inlet_pressure = v * kMPa; }},
      // Pilot gain ([pilot_gain.eq32]; used when model = "eq32")
      {"pilot_gain.eq32.e0_mm", "mm", Range::positive(), G::gain,
       [](SampleModel& m, double v) { m.degradation.gain.eq32.e0 = v * kMm; }},
      {"pilot_gain.eq32.flank_angle_deg", "deg", Range::open(0.0, 90.0), G::gain,
       [](SampleModel& m, double v) { m.degradation.gain.eq32.flank_angle = v * kDeg; }},
      // Life ([life], [life.trajectory])
      {"life.max_friction_N", "N", Range::positive(), G::life,
       [](SampleModel& m, double v) { m.degradation.max_friction = v; }},
      {"life.wear_density", "kg/m³", Range::positive(), G::life,
       [](SampleModel& m, double v) { m.degradation.wear_density = v; }},
      {"life.trajectory.flights_per_interval", "flights", Range::at_least(1.0), G::life,
       [](SampleModel& m, double v) { m.trajectory.flights_per_interval = std::round(v); }},
      {"life.trajectory.start_class", "class", Range::open(-2.5, 12.5), G::life,
       [](SampleModel& m, double v) { m.trajectory.start_class = whole_class(v); }},
      {"life.trajectory.p_up", "-", Range::closed(0.0, 1.0), G::life,
       [](SampleModel& m, double v) { m.trajectory.p_up = v; }},
      {"life.trajectory.p_down", "-", Range::closed(0.0, 1.0), G::life,
       [](SampleModel& m, double v) { m.trajectory.p_down = v; }},
  };
}

}  // namespace

void finish_inputs(SampleModel& m) {
  if (!std::isnan(m.eccentricity_fraction)) {
    m.degradation.clamping.eccentricity =
        m.eccentricity_fraction * m.degradation.clamping.clearance;
  }
  DegradationModel& d = m.degradation;
  for (const DerivedDefinition* def : m.rederived) {
    def->set(d, def->compute(d.valve, d.demand, d.clamping));
  }
}

std::string_view replaced_key(std::string_view input_path) {
  if (input_path == "clamping.geometry.eccentricity_fraction") {
    return "clamping.geometry.eccentricity_um";
  }
  return {};
}

const std::vector<InputDefinition>& input_definitions() {
  static const std::vector<InputDefinition> defs = make_definitions();
  return defs;
}

const InputDefinition* find_input(std::string_view path) {
  for (const auto& d : input_definitions()) {
    if (d.path == path) return &d;
  }
  return nullptr;
}

std::vector<UncertainInput> resolve_uncertain_inputs(const std::vector<UncertainParameter>& list) {
  std::vector<UncertainInput> out;
  for (const UncertainParameter& p : list) {
    const InputDefinition* def = find_input(p.path);
    if (def == nullptr) {
      for (const RenamedKey& r : renamed_keys()) {
        if (p.path != r.old_path) continue;
        throw InputError(fmt::format("{}: key 'uncertainty.parameter.path': {} was renamed \"{}\" ({})",
                                     p.where, quoted_text(p.path), r.new_path, r.why));
      }
      std::string best;
      std::size_t best_d = 6;
      for (const auto& d : input_definitions()) {
        if (p.path.size() > d.path.size() + best_d) continue;  // at least best_d edits
        const std::size_t dist = edit_distance(d.path, p.path);
        if (dist < best_d) {
          best_d = dist;
          best = d.path;
        }
      }
      throw InputError(fmt::format(
          "{}: key 'uncertainty.parameter.path': {} is not an input that can be uncertain{}; "
          "see docs/config-reference.md, \"Uncertain inputs\"",
          p.where, quoted_text(p.path),
          best.empty() ? "" : fmt::format(" (did you mean \"{}\"?)", best)));
    }
    const auto [lo, hi] = support(p.distribution);
    // An unbounded support is fine where the key's range is unbounded on that side too, and a
    // continuous distribution may touch an open end of the range (it has probability 0 there).
    const bool continuous = p.distribution.kind() != DistributionKind::fixed;
    const auto end_ok = [&](double x, double bound) {
      return def->range.contains(x) || (std::isinf(x) && std::isinf(bound)) ||
             (continuous && x == bound);
    };
    const bool lo_ok = end_ok(lo, def->range.lo);
    const bool hi_ok = end_ok(hi, def->range.hi);
    if (!lo_ok || !hi_ok) {
      const bool unbounded = !std::isfinite(lo) || !std::isfinite(hi);
      throw InputError(fmt::format(
          "{}: key 'uncertainty.parameter.dist': {} for \"{}\" has support [{}, {}] {}, outside "
          "what the key allows ({} {}){}",
          p.where, describe(p.distribution), p.path, lo, hi, def->unit, def->range.describe(),
          def->unit,
          unbounded ? "; use a bounded distribution (uniform, triangular, truncated_normal) or "
                      "one with the right support (lognormal, weibull for positive values)"
                    : ""));
    }
    // What is actually sampled: the quantiles at the ends of u (clamped to [2^-53, 1 - 2^-53]).
    // A very wide distribution whose support fits can still round there to the open end of
    // the range or overflow (a lognormal with a huge gsd gives 0 and inf): the model would
    // then divide by zero or see an infinite input.
    const double q_lo = quantile(p.distribution, 0.0);
    const double q_hi = quantile(p.distribution, 1.0);
    if (!def->range.contains(q_lo) || !def->range.contains(q_hi)) {
      throw InputError(fmt::format(
          "{}: key 'uncertainty.parameter.dist': {} for \"{}\" gives sampled values from {} to "
          "{} {} (its quantiles at u = 2^-53 and 1 - 2^-53), outside what the key allows ({} "
          "{}): narrow the distribution",
          p.where, describe(p.distribution), p.path, q_lo, q_hi, def->unit, def->range.describe(),
          def->unit));
    }
    out.push_back({def, p.distribution});
  }
  return out;
}

}  // namespace servolife
