#pragma once
// Service life along a contamination trajectory (paper Sec. 5.3, Eqs. 50-54; spec section 8).
// Pure functions: the per-interval inputs (erosion per flight, critical length, first
// sticking flight) are computed by the caller, deterministically or from sampled inputs.
#include <cmath>
#include <cstdint>
#include <limits>

#include "models/failure_mode.hpp"
#include "models/trajectory.hpp"

namespace servolife {

// What one maintenance interval at one contamination class does to the valve.
struct IntervalConditions {
  int class_code;                // contamination class during the interval
  double erosion_per_flight;     // T0*E_i/rho_w: receiver wear per flight [m] (Eq. 50)
  double critical_length;        // Le,crit,i: wear at which the valve fails at this class [m]
  double first_sticking_flight;  // flight (1-based) of the interval in which the spool sticks,
                                 // +inf if it never does (Eqs. 53-54: F_i > Fmax)
};

struct ServiceLife {
  double flights;         // flights completed before failure (or the horizon if censored)
  FailureMode mode;       // what ended it (none when censored)
  bool censored;          // true if no failure within the horizon
  int failure_class;      // class in force at failure (or at the horizon)
  double erosion_length;  // accumulated wear at the end [m]
};

// Eq. 50 at a single class: flights until the wear reaches the critical length.
inline double single_class_erosion_life(double critical_length, double erosion_per_flight) {
  if (critical_length <= 0.0) return 0.0;
  if (erosion_per_flight <= 0.0) return std::numeric_limits<double>::infinity();
  return critical_length / erosion_per_flight;
}

// Walk maintenance intervals of `flights_per_interval` flights (M in Eqs. 51-53) until the
// accumulated wear reaches the current class's critical length, the spool sticks, or the
// horizon is reached; the first failure wins. `interval(j)` returns the conditions of
// interval j = 0, 1, 2, ... . Wear accumulates continuously over flights, so a failure can
// fall inside a flight (the returned life is fractional, as Eq. 50's quotient is).
template <class IntervalFn>
ServiceLife walk_service_life(double flights_per_interval, double horizon, IntervalFn&& interval) {
  double wear = 0.0;
  double flown = 0.0;
  int current_class = 0;
  for (std::uint64_t j = 0; flown < horizon; ++j) {
    const IntervalConditions c = interval(j);
    current_class = c.class_code;
    const double length = std::fmin(flights_per_interval, horizon - flown);
    // A move to a dirtier class can lower the critical length below the wear already done.
    const double to_erosion =
        c.critical_length <= wear
            ? 0.0
            : single_class_erosion_life(c.critical_length - wear, c.erosion_per_flight);
    // Sticking happens during flight n, so n - 1 flights are completed.
    const double to_sticking = c.first_sticking_flight - 1.0;
    const double first = std::fmin(to_erosion, to_sticking);
    if (first < length) {
      // A class whose friction alone violates Eq. 49 (Le,crit = 0: the valve fails even
      // unworn) is a clamping failure, as is sticking; otherwise the wear ended the life.
      const bool friction_alone = c.critical_length <= 0.0 && to_erosion <= to_sticking;
      const FailureMode mode =
          to_sticking < to_erosion || friction_alone ? FailureMode::clamping : FailureMode::erosion;
      wear += c.erosion_per_flight * first;
      return {flown + first, mode, false, current_class, wear};
    }
    wear += c.erosion_per_flight * length;
    flown += length;
  }
  return {horizon, FailureMode::none, true, current_class, wear};
}

// walk_service_life along the trajectory t: interval j's class by trajectory_class (Markov
// moves from `move_uniform()`), its conditions from `at_class(class_code)`.
template <class MoveUniform, class AtClass>
ServiceLife walk_trajectory(const TrajectoryParams& t, MoveUniform&& move_uniform,
                            AtClass&& at_class) {
  int current = t.start_class;
  return walk_service_life(t.flights_per_interval, t.horizon, [&](std::uint64_t j) {
    current = trajectory_class(t, current, j, move_uniform);
    return at_class(current);
  });
}

}  // namespace servolife
