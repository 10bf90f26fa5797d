#include "models/step_metrics.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <string>

#include "models/model_error.hpp"

namespace servolife {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// First time the normalised response y = Ps/ref reaches `level`, linearly interpolated.
double first_crossing(std::span<const double> t, std::span<const double> Ps, double ref,
                      double level) {
  if (Ps[0] / ref >= level) return t[0];
  for (std::size_t i = 1; i < t.size(); ++i) {
    const double y1 = Ps[i] / ref;
    if (y1 >= level) {
      const double y0 = Ps[i - 1] / ref;
      return t[i - 1] + (level - y0) / (y1 - y0) * (t[i] - t[i - 1]);
    }
  }
  return kInf;
}

// Last exit time from the band |Ps - Ps_inf| <= half_width (absolute, Pa).
double settling_time(std::span<const double> t, std::span<const double> Ps, double final_value,
                     double half_width) {
  const std::size_t n = t.size();
  std::size_t last_out = n;  // index of the last sample outside the band
  for (std::size_t i = n; i-- > 0;) {
    if (std::abs(Ps[i] - final_value) > half_width) {
      last_out = i;
      break;
    }
  }
  if (last_out == n) return t[0];      // never outside the band
  if (last_out == n - 1) return kInf;  // ends outside: not settled within the horizon
  const double e0 = Ps[last_out] - final_value;
  const double e1 = Ps[last_out + 1] - final_value;
  const double edge = e0 > 0.0 ? half_width : -half_width;
  return t[last_out] + (edge - e0) / (e1 - e0) * (t[last_out + 1] - t[last_out]);
}

}  // namespace

std::size_t series_samples(double horizon, double output_step) {
  const double n = std::floor(horizon / output_step + 1e-9) + 1.0;
  if (!(n <= static_cast<double>(kMaxSeriesSamples))) {
    throw ModelError(ModelFailure::series_length,
                     "a step response of " + model_number(horizon) + " s sampled every " +
                         model_number(output_step) + " s needs more than " +
                         std::to_string(kMaxSeriesSamples) + " samples");
  }
  return static_cast<std::size_t>(n);
}

double tail_mean(std::span<const double> t, std::span<const double> Ps, double fraction) {
  assert(!t.empty() && t.size() == Ps.size());
  const double t_from = t.back() - fraction * (t.back() - t.front());
  double sum = 0.0;
  std::size_t count = 0;
  for (std::size_t i = t.size(); i-- > 0 && t[i] >= t_from;) {
    sum += Ps[i];
    ++count;
  }
  return sum / static_cast<double>(count);
}

double half_horizon_drift(std::span<const double> t, std::span<const double> x) {
  assert(t.size() >= 2 && t.size() == x.size());
  const double half = t.front() + 0.5 * (t.back() - t.front());
  const auto n_half =
      static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), half) - t.begin());
  const double earlier = n_half >= 2 ? tail_mean(t.first(n_half), x.first(n_half)) : x[0];
  return std::abs(tail_mean(t, x) - earlier);
}

double max_abs(std::span<const double> x) {
  double m = 0.0;
  for (double v : x) m = std::max(m, std::abs(v));
  return m;
}

Steadiness steadiness(std::span<const double> t, std::span<const double> Ps, const StepMetrics& m,
                      double settling_band) {
  const double drift = half_horizon_drift(t, Ps);
  // A valve that does not respond (Ps_inf ~ 0) is judged on its own excursion, not the
  // demand's band, so a response that has not started yet is not taken as steady.
  const double allowed =
      m.responds ? kSteadyDrift * m.band_half_width : kSteadyDrift * settling_band * max_abs(Ps);
  return {std::isfinite(m.settling_time) && drift <= allowed, drift, allowed};
}

bool steady_component(std::span<const double> t, std::span<const double> x, double settling_band) {
  return half_horizon_drift(t, x) <= kSteadyDrift * settling_band * max_abs(x);
}

StepMetrics step_metrics(std::span<const double> t, std::span<const double> Ps,
                         double demand_pressure, double settling_band,
                         std::optional<double> final_pressure) {
  assert(t.size() >= 2 && t.size() == Ps.size());
  assert(demand_pressure > 0.0 && settling_band > 0.0);
  StepMetrics m{};
  m.final_pressure = final_pressure ? *final_pressure : tail_mean(t, Ps);
  m.steady_state_error = (demand_pressure - m.final_pressure) / demand_pressure;
  // A valve that does not respond (Ps_inf ~ 0) has no rise time; its band is taken relative
  // to the demand so the settling time stays defined.
  const bool responds = std::abs(m.final_pressure) > 1e-9 * demand_pressure;
  m.responds = responds;
  if (!responds) {
    m.rise_time = kInf;
    m.overshoot = 0.0;
    m.band_half_width = settling_band * demand_pressure;
    m.settling_time = settling_time(t, Ps, m.final_pressure, m.band_half_width);
    return m;
  }
  const double ref = m.final_pressure;
  m.band_half_width = settling_band * std::abs(ref);
  m.rise_time = first_crossing(t, Ps, ref, 0.9) - first_crossing(t, Ps, ref, 0.1);
  if (!std::isfinite(m.rise_time)) m.rise_time = kInf;
  double peak =
      ref > 0.0 ? *std::max_element(Ps.begin(), Ps.end()) : *std::min_element(Ps.begin(), Ps.end());
  m.overshoot = std::max(0.0, (peak - ref) / ref);  // (max - Ps_inf)/Ps_inf >= 0
  m.settling_time = settling_time(t, Ps, ref, m.band_half_width);
  return m;
}

}  // namespace servolife
