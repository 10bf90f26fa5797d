#pragma once
// Step-response metrics of the output pressure (spec section 2, "Step-response metrics"):
// final value, 10-90 % rise time, settling time, overshoot and steady-state error.
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace servolife {

// Longest series a step response may hold (t = 0, output_step, ..., horizon): bounds the
// memory of a response whatever the horizon and the output step.
inline constexpr std::size_t kMaxSeriesSamples = (std::size_t{1} << 20) + 1;

// Samples of the series t = 0, output_step, ..., horizon; throws ModelError(series_length)
// beyond kMaxSeriesSamples (or for a non-finite ratio).
std::size_t series_samples(double horizon, double output_step);

// A sampled output-pressure series, t[i] ascending [s], Ps[i] [Pa].
struct PressureSeries {
  std::vector<double> t;
  std::vector<double> Ps;
};

struct StepMetrics {
  double final_pressure;      // Ps_inf [Pa]
  double rise_time;           // 10 % -> 90 % of Ps_inf [s]; +inf if 90 % is never reached
  double settling_time;       // last exit from the band |Ps - Ps_inf| <= band*Ps_inf [s];
                              // +inf if the series ends outside the band
  double overshoot;           // (max Ps - Ps_inf)/Ps_inf, >= 0 [-]
  double steady_state_error;  // (Pdemand - Ps_inf)/Pdemand [-] (negative above the demand)
  double band_half_width;     // settling band half-width [Pa]: band*|Ps_inf|, or band*Pdemand
                              // for a valve that does not respond (Ps_inf ~ 0)
  bool responds;              // |Ps_inf| > 1e-9 * Pdemand
};

// Metrics of a step response. `final_pressure` is the analytic steady state when the model
// has one; otherwise the mean of the last 5 % of the horizon is used. Crossing times are
// interpolated linearly between samples, so they vary continuously with the response.
// Needs at least two samples.
StepMetrics step_metrics(std::span<const double> t, std::span<const double> Ps,
                         double demand_pressure, double settling_band,
                         std::optional<double> final_pressure = std::nullopt);

// Mean of the samples with t >= t_end - 5 % of the horizon (the numeric steady value).
double tail_mean(std::span<const double> t, std::span<const double> Ps, double fraction = 0.05);

// Whether a series is steady to its settling band, so that its metrics can be judged: it ends
// inside the band (settling time finite) and its steady value moved by at most
// kSteadyDrift * band_half_width between half the horizon and the horizon (the tail mean of
// the first half, over its own last 5 %, against tail_mean of the whole). For a valve that
// does not respond (Ps_inf ~ 0) the band is that fraction of the series' own largest |Ps|,
// so a response that has not started yet is not steady. An algebraic creep e ~ 1/t^2 (the
// approach to Ph at the onset of saturation) then leaves at most a third of that drift, i.e.
// < 1 % of the band, still to come. A creep much slower than the horizon itself (time
// constant >> t_end) cannot be told from a steady value by any finite series.
inline constexpr double kSteadyDrift = 0.02;
struct Steadiness {
  bool steady;
  double drift;    // |steady value at t_end - steady value at t_end/2| [Pa]
  double allowed;  // kSteadyDrift * band_half_width [Pa]
};
Steadiness steadiness(std::span<const double> t, std::span<const double> Ps, const StepMetrics& m,
                      double settling_band);
// The same drift test for another state component x (armature angle, spool position), against
// kSteadyDrift * settling_band * max|x|.
bool steady_component(std::span<const double> t, std::span<const double> x, double settling_band);

}  // namespace servolife
