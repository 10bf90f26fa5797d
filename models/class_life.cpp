#include "models/class_life.hpp"

#include <cassert>
#include <cmath>
#include <limits>
#include <map>

#include "distributions/cleanliness.hpp"
#include "models/failure_criteria.hpp"

namespace servolife {

double class_particles_per_m3(int class_code) {
  constexpr double kPer100mLToPerM3 = 1.0e4;  // 100 mL = 1e-4 m³
  return gjb420b_counts_per_100mL(GjbClass{class_code})[0] * kPer100mLToPerM3;
}

double wear_per_flight(const DegradationModel& m, double erosion_rate) {
  return m.erosion_time_per_flight * erosion_rate / m.wear_density;  // Eq. 50's T0*E_i/rho
}

ClassLevel evaluate_class_level(const DegradationModel& m, int class_code) {
  ClassLevel c{};
  c.class_code = class_code;
  c.particles_per_m3 = class_particles_per_m3(class_code);
  // Eqs. 47-48: the longest static phase sets the clamping friction.
  const double force =
      clamping_force(m.clamping, m.clamping_particles, c.particles_per_m3, m.static_time);
  c.sticking_force = clamping_friction(m.clamping, force);
  // Eq. 49: the pilot gain at which the valve with this friction fails.
  c.critical_pressure_gain = kp_crit_static(m.valve, m.demand, m.criteria, c.sticking_force);
  // The gain model scaled to the valve's healthy gain kp0, as in the Monte-Carlo life.
  c.critical_erosion_length =
      valve_critical_erosion_length(m.gain, c.critical_pressure_gain, m.valve.kp);
  // Eq. 29 at the class's particle mass flow, then Eq. 50.
  const ErosionKernel kernel = make_erosion_kernel(m.erosion, m.erosion.operating_offset);
  c.erosion_rate = erosion_rate_quadrature(kernel, m.erosion.size,
                                           particle_mass_flow(m.erosion, GjbClass{class_code}));
  c.erosion_per_flight = wear_per_flight(m, c.erosion_rate);
  c.erosion_life = single_class_erosion_life(c.critical_erosion_length, c.erosion_per_flight);
  // Eqs. 53-54: a class whose friction exceeds Fmax is not survivable at all.
  // A friction at which even the unworn valve fails Eq. 49 (Le,crit = 0) counts as clamping.
  c.sticks = c.sticking_force > m.max_friction;
  c.life = c.sticks ? 0.0 : c.erosion_life;
  // Nothing wears (no erosion at this offset or particle size) or no gain loss can fail the
  // valve: an infinite life with no limiting mode.
  c.limiting_mode = c.sticks || c.critical_erosion_length <= 0.0 ? FailureMode::clamping
                    : std::isinf(c.life)                         ? FailureMode::none
                                                                 : FailureMode::erosion;
  return c;
}

ServiceLife deterministic_service_life(const DegradationModel& m, const TrajectoryParams& t) {
  assert(t.kind != TrajectoryKind::markov);
  std::map<int, ClassLevel> levels;  // each class evaluated once
  const auto level = [&](int code) -> const ClassLevel& {
    auto it = levels.find(code);
    if (it == levels.end()) it = levels.emplace(code, evaluate_class_level(m, code)).first;
    return it->second;
  };
  return walk_service_life(t.flights_per_interval, t.horizon, [&](std::uint64_t j) {
    const ClassLevel& c = level(class_at(t, j));
    return IntervalConditions{c.class_code, c.erosion_per_flight, c.critical_erosion_length,
                              c.sticks ? 1.0 : std::numeric_limits<double>::infinity()};
  });
}

}  // namespace servolife
