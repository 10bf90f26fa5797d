#pragma once
// Failure criteria of the step response (paper Eq. 49, Sec. 5.3.1; spec section 3) and the
// critical values of the degradation parameters: the pilot pressure gain kp (falls with
// erosion) and the clamping friction Ff1 (rises with contamination).
#include <optional>
#include <vector>

#include "models/step_metrics.hpp"
#include "models/valve_params.hpp"

namespace servolife {

enum class ValveModel { nonlinear, linear };
enum class DegradationParameter { kp, Ff1 };
enum class Criterion { settling, overshoot, steady_state_error };

// A step response and its metrics.
struct StepResponse {
  PressureSeries series;
  StepMetrics metrics;
  double horizon = 0.0;  // simulated horizon [s]: SolverSettings::horizon, or longer (below)
};

// Horizon extension (spec section 2: the steady value of a long enough horizon): a response
// that is not steady to its settling band (steadiness(), models/step_metrics.hpp) at the
// configured horizon is simulated again over twice the horizon, up to kMaxHorizonDoublings
// times (64 x the configured horizon) and kMaxSeriesSamples samples; past that it throws
// ModelError(horizon): an unsettled response is never judged.
inline constexpr int kMaxHorizonDoublings = 6;

// Step response of `model` to demand.current, with metrics against demand.pressure, run until
// steady (above). Final value: nonlinear model, mean of the last 5 % of the horizon (the
// simulation's own steady value); linear model, the analytic steady state u/k1.
// Throws ModelError (horizon, solver_steps, series_length, non_finite).
StepResponse step_response(const ValveParams& v, const Demand& demand,
                           const FailureCriteria& criteria, const SolverSettings& s,
                           ValveModel model);

// An interval [from, to] (from <= to, in parameter units) of the searched range in which one
// criterion of Eq. 49 is violated. `from_range_end` / `to_range_end`: the interval reaches
// that end of the searched range (it may continue beyond).
struct ViolationInterval {
  double from, to;
  bool from_range_end = false, to_range_end = false;
};

// Critical value of each criterion of Eq. 49 and the combined one; empty = never violated
// in the searched (physical) range. The critical value of a criterion is the edge of its
// violation interval nearest the healthy end (largest kp, smallest Ff1); every interval is
// kept in `intervals`.
struct CriterionValues {
  std::optional<double> settling;            // ts = alpha_s * ts0
  std::optional<double> overshoot;           // overshoot = beta_sigma
  std::optional<double> steady_state_error;  // (Pd - Ps_inf)/Pd = gamma_E
  std::optional<double> critical;            // max (falling kp) / min (rising Ff1) of the above
  struct Intervals {
    std::vector<ViolationInterval> settling, overshoot, steady_state_error;
  } intervals;
  // The scan: range [lo, hi] and its uniform spacing.
  double scan_lo = 0.0, scan_hi = 0.0, scan_spacing = 0.0;
  int scan_points = 0;
};

struct CriticalSearch {
  ValveModel model = ValveModel::nonlinear;
  // Searched range of the parameter. Defaults: kp in [0.01, 1] x the valve's kp;
  // Ff1 from the valve's Ff1 up to the whole steady drive force Av*kp*xf.
  std::optional<double> lo, hi;
  // Scan cells over the range (scan_points + 1 evaluations, uniform): 400 cells put 0.25 %
  // of the range (1.5e8 Pa/m of the baseline's kp range) between neighbours.
  int scan_points = 400;
  double rel_tol = 1e-7;  // on each interval edge (toms748 termination)
  // ts0 of the settling criterion; default: the settling time of the valve as given.
  std::optional<double> reference_settling_time;
};

// Eq. 49 for one degradation parameter over its range (healthy value in `v` at one end). Every
// violation interval of each criterion is found: the criterion g(p) (> 0 when violated) is
// evaluated on a uniform scan of the range, and each sign change between neighbours is
// refined with boost::math::tools::toms748_solve. The critical value of a criterion is the
// edge nearest the healthy end; the combined one is the max (falling kp) / min (rising Ff1).
// The settling criterion is not monotone: ts/ts0 peaks near the gain at which the healthy
// valve starts to saturate at Ph (slow approach to Ph), so a band can lie inside a range
// whose ends both satisfy it. Settling time also jumps where an excursion leaves or enters
// the band; toms748 keeps a sign-change bracket and converges onto the jump, which is then
// the interval's edge. What the scan can miss: a violation interval narrower than the scan
// spacing that falls between two scan points, and two edges within one cell (the cell's ends
// agree). Throws ModelError as step_response, naming the parameter value.
CriterionValues critical_values(const ValveParams& v, const Demand& demand,
                                const FailureCriteria& criteria, const SolverSettings& s,
                                DegradationParameter param, const CriticalSearch& search = {});

double critical_pressure_gain_static(const ValveParams& v, const Demand& demand,
                                     const FailureCriteria& criteria);
// The same balance solved for the clamping friction at v.kp:
//   Ff1_crit = Av*kp*xf - Af*((1 - gamma_E)*Pd - Pr) - Ff2 - Kh*x0.
double critical_friction_static(const ValveParams& v, const Demand& demand,
                                const FailureCriteria& criteria);

// kp_crit(Ff1) of Table 3. Reading (spec section 4): the friction term of the balance is
// Ff1 + Ff2 + Kh*x0 = Ff1 + 2 N on the baseline (the spool comes to rest on the overlap edge,
// so the spring carries Kh*x0 = 1 N besides Ff2 = 1 N). That gives 4.481/4.746/5.276e10 Pa/m
// at 7.29/14.57/29.17 N, +0.7/+0.8/+0.5 % from Table 3; the table itself is fitted best by
// Ff1 + 1.15 N, i.e. the paper counted one of Ff2 and Kh*x0, not both.
// Static path: critical_pressure_gain_static at clamping friction Ff1.
double kp_crit_static(const ValveParams& v, const Demand& demand, const FailureCriteria& criteria,
                      double Ff1);
// Nonlinear path: the steady-state-error criterion (the one that binds, Table 3) on the
// simulated response, bracketed around the static estimate and solved with toms748 (4-6
// simulations). v.kp if already violated there; empty if not violated for kp >= 0.01*v.kp.
std::optional<double> kp_crit_nonlinear(const ValveParams& v, const Demand& demand,
                                        const FailureCriteria& criteria, const SolverSettings& s,
                                        double Ff1);

}  // namespace servolife
