#include "models/failure_criteria.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>

#include <boost/math/tools/toms748_solve.hpp>

#include "models/model_error.hpp"
#include "models/valve_linear.hpp"
#include "models/valve_nonlinear.hpp"

namespace servolife {

namespace {

double& param_ref(ValveParams& v, DegradationParameter p) {
  return p == DegradationParameter::kp ? v.kp : v.Ff1;
}

// toms748 termination for a relative tolerance on the parameter.
boost::math::tools::eps_tolerance<double> tolerance(double rel_tol) {
  const int bits = static_cast<int>(std::ceil(1.0 - std::log2(rel_tol)));
  return boost::math::tools::eps_tolerance<double>(std::clamp(bits, 4, 52));
}

// Root of g between `ok` (g <= 0) and `bad` (g > 0), either order, by toms748.
template <class G>
double solve_bracket(G&& g, double ok, double g_ok, double bad, double g_bad, double rel_tol) {
  const bool ok_low = ok < bad;
  const double a = ok_low ? ok : bad, b = ok_low ? bad : ok;
  const double fa = ok_low ? g_ok : g_bad, fb = ok_low ? g_bad : g_ok;
  std::uintmax_t iters = 100;
  const auto r = boost::math::tools::toms748_solve(g, a, b, fa, fb, tolerance(rel_tol), iters);
  return 0.5 * (r.first + r.second);
}

// Metrics of the valve with the degradation parameter set to p, cached per p.
class Evaluator {
 public:
  Evaluator(const ValveParams& v, const Demand& d, const FailureCriteria& c,
            const SolverSettings& s, DegradationParameter param, ValveModel model)
      : v_(v), demand_(d), criteria_(c), solver_(s), param_(param), model_(model) {
    if (model_ == ValveModel::linear) linear_shape_ = response(v_).metrics;
  }

  const StepMetrics& metrics(double p) {
    auto it = cache_.find(p);
    if (it != cache_.end()) return it->second;
    ValveParams w = v_;
    param_ref(w, param_) = p;
    StepMetrics m;
    if (model_ == ValveModel::nonlinear) {
      try {
        m = response(w).metrics;
      } catch (const ModelError& e) {
        throw ModelError(e.kind(), std::string(e.what()) + " (at " +
                                       (param_ == DegradationParameter::kp ? "kp = " : "Ff1 = ") +
                                       model_number(p) +
                                       (param_ == DegradationParameter::kp ? " Pa/m)" : " N)"));
      }
    } else {
      // LTI from rest: Ps(t) = Ps_inf * s(t) with s independent of kp and Ff (they enter
      // only the forcing), so settling time and overshoot are those of the shape.
      m = linear_shape_;
      m.final_pressure = linear_steady_pressure(w, demand_.current);
      m.steady_state_error = (demand_.pressure - m.final_pressure) / demand_.pressure;
    }
    return cache_.emplace(p, m).first->second;
  }

  // > 0 when the criterion is violated at p (Eq. 49).
  double violation(Criterion c, double p, double ts0) {
    const StepMetrics& m = metrics(p);
    switch (c) {
      case Criterion::settling:  // finite: step_response runs until steady
        return m.settling_time - criteria_.settling_multiple * ts0;
      case Criterion::overshoot:
        return m.overshoot - criteria_.overshoot_max;
      case Criterion::steady_state_error:
        return m.steady_state_error - criteria_.steady_state_error_max;
    }
    return 0.0;
  }

 private:
  StepResponse response(const ValveParams& w) const {
    return step_response(w, demand_, criteria_, solver_, model_);
  }
  ValveParams v_;
  Demand demand_;
  FailureCriteria criteria_;
  SolverSettings solver_;
  DegradationParameter param_;
  ValveModel model_;
  StepMetrics linear_shape_{};
  std::map<double, StepMetrics> cache_;
};

// Every violation interval of one criterion on the ascending scan grid: each sign change of
// g between neighbours is refined by toms748 (solve_bracket).
std::vector<ViolationInterval> violation_intervals(Evaluator& e, Criterion c,
                                                   const std::vector<double>& grid, double ts0,
                                                   double rel_tol) {
  auto g = [&](double p) { return e.violation(c, p, ts0); };
  std::vector<ViolationInterval> out;
  std::optional<ViolationInterval> open;
  double g_prev = g(grid[0]);
  if (g_prev > 0.0) open = ViolationInterval{grid[0], grid[0], true, false};
  for (std::size_t k = 1; k < grid.size(); ++k) {
    const double g_k = g(grid[k]);
    if ((g_prev > 0.0) != (g_k > 0.0)) {
      const bool entering = g_k > 0.0;
      const double edge = entering ? solve_bracket(g, grid[k - 1], g_prev, grid[k], g_k, rel_tol)
                                   : solve_bracket(g, grid[k], g_k, grid[k - 1], g_prev, rel_tol);
      if (entering) {
        open = ViolationInterval{edge, edge, false, false};
      } else {
        open->to = edge;
        out.push_back(*open);
        open.reset();
      }
    }
    g_prev = g_k;
  }
  if (open) {
    open->to = grid.back();
    open->to_range_end = true;
    out.push_back(*open);
  }
  return out;
}

// Samples of a series over `horizon` fit in kMaxSeriesSamples.
bool series_fits(double horizon, double output_step) {
  return std::floor(horizon / output_step + 1e-9) + 1.0 <= static_cast<double>(kMaxSeriesSamples);
}

// One response over s.horizon; `state_steady`: the armature and the spool (nonlinear model)
// are steady too (steady_component), so a response whose pressure has not started is not.
StepResponse simulate_once(const ValveParams& v, const Demand& demand,
                           const FailureCriteria& criteria, const SolverSettings& s,
                           ValveModel model, bool& state_steady) {
  StepResponse r;
  r.horizon = s.horizon;
  state_steady = true;
  std::optional<double> final_value;
  if (model == ValveModel::nonlinear) {
    ValveTrajectory tr = simulate_nonlinear(v, demand.current, s);
    state_steady = steady_component(tr.t, tr.theta, criteria.settling_band) &&
                   steady_component(tr.t, tr.xv, criteria.settling_band);
    r.series.t = std::move(tr.t);
    r.series.Ps = std::move(tr.Ps);
  } else {
    r.series = linear_step_response(v, demand.current, s);
    if (routh_stable(linear_coefficients(v))) {
      final_value = linear_steady_pressure(v, demand.current);
    }
  }
  for (std::size_t i = 0; i < r.series.Ps.size(); ++i) {
    if (!std::isfinite(r.series.Ps[i])) {
      throw ModelError(ModelFailure::non_finite,
                       "the output pressure is " + model_number(r.series.Ps[i]) +
                           " at t = " + model_number(r.series.t[i]) + " s");
    }
  }
  r.metrics =
      step_metrics(r.series.t, r.series.Ps, demand.pressure, criteria.settling_band, final_value);
  const StepMetrics& m = r.metrics;
  if (!std::isfinite(m.final_pressure) || !std::isfinite(m.overshoot) ||
      !std::isfinite(m.steady_state_error) || !std::isfinite(m.band_half_width)) {
    throw ModelError(ModelFailure::non_finite, "the step metrics are not finite (final pressure " +
                                                   model_number(m.final_pressure) +
                                                   " Pa, overshoot " + model_number(m.overshoot) +
                                                   ")");
  }
  return r;
}

}  // namespace

StepResponse step_response(const ValveParams& v, const Demand& demand,
                           const FailureCriteria& criteria, const SolverSettings& s,
                           ValveModel model) {
  SolverSettings run = s;
  for (int k = 0;; ++k) {
    bool state_steady = true;
    StepResponse r = simulate_once(v, demand, criteria, run, model, state_steady);
    const Steadiness st = steadiness(r.series.t, r.series.Ps, r.metrics, criteria.settling_band);
    if (st.steady && state_steady) return r;
    if (k < kMaxHorizonDoublings && series_fits(2.0 * run.horizon, run.output_step)) {
      run.horizon *= 2.0;
      continue;
    }
    const std::string why =
        !state_steady ? "the armature or the spool is still moving"
        : std::isfinite(r.metrics.settling_time)
            ? "its steady value still moved by " + model_number(st.drift) + " Pa from " +
                  model_number(0.5 * run.horizon) + " s to " + model_number(run.horizon) +
                  " s (allowed " + model_number(st.allowed) + " Pa, " +
                  model_number(100.0 * kSteadyDrift) + " % of the settling band)"
            : "it ends outside its settling band";
    throw ModelError(ModelFailure::horizon,
                     "the step response is not steady after " + model_number(run.horizon) + " s (" +
                         std::to_string(1 << k) + " x the configured " + model_number(s.horizon) +
                         " s, the longest allowed): " + why);
  }
}

CriterionValues critical_values(const ValveParams& v, const Demand& demand,
                                const FailureCriteria& criteria, const SolverSettings& s,
                                DegradationParameter param, const CriticalSearch& search) {
  assert(search.scan_points >= 1);
  const bool falling = param == DegradationParameter::kp;
  const double drive = steady_drive_force(v, demand.current);
  const double lo = falling ? search.lo.value_or(0.01 * v.kp) : search.lo.value_or(v.Ff1);
  const double hi = falling ? search.hi.value_or(v.kp) : search.hi.value_or(std::max(drive, v.Ff1));
  const int cells = hi > lo ? search.scan_points : 0;
  std::vector<double> grid(static_cast<std::size_t>(cells) + 1);
  for (std::size_t k = 0; k < grid.size(); ++k) {
    grid[k] =
        cells == 0 ? lo : lo + (hi - lo) * static_cast<double>(k) / static_cast<double>(cells);
  }
  Evaluator e(v, demand, criteria, s, param, search.model);
  const double ts0 =
      search.reference_settling_time
          ? *search.reference_settling_time
          : step_response(v, demand, criteria, s, search.model).metrics.settling_time;
  CriterionValues out;
  out.scan_lo = lo;
  out.scan_hi = hi;
  out.scan_points = static_cast<int>(grid.size());
  out.scan_spacing = cells == 0 ? 0.0 : (hi - lo) / cells;
  const auto solve = [&](Criterion c, std::vector<ViolationInterval>& intervals,
                         std::optional<double>& value) {
    intervals = violation_intervals(e, c, grid, ts0, search.rel_tol);
    for (const ViolationInterval& i : intervals) {
      const double edge = falling ? i.to : i.from;  // the edge nearest the healthy end
      value = value ? (falling ? std::max(*value, edge) : std::min(*value, edge)) : edge;
    }
  };
  solve(Criterion::settling, out.intervals.settling, out.settling);
  solve(Criterion::overshoot, out.intervals.overshoot, out.overshoot);
  solve(Criterion::steady_state_error, out.intervals.steady_state_error, out.steady_state_error);
  for (const auto& c : {out.settling, out.overshoot, out.steady_state_error}) {
    if (!c) continue;
    if (!out.critical) out.critical = *c;
    out.critical = falling ? std::max(*out.critical, *c) : std::min(*out.critical, *c);
  }
  return out;
}

double critical_pressure_gain_static(const ValveParams& v, const Demand& demand,
                                     const FailureCriteria& criteria) {
  const double xf = steady_deflection(v, demand.current);  // Eqs. 2-3 at rest
  const double Ps_crit = (1.0 - criteria.steady_state_error_max) * demand.pressure;
  // Eq. 5 at rest on the supply edge: Av*kp*xf - (Ps - Pr)*Af - Ff = Kh*x0
  return (v.Af * (Ps_crit - v.Pr) + v.Ff() + v.Kh * v.x0) / (v.Av * xf);
}

double critical_friction_static(const ValveParams& v, const Demand& demand,
                                const FailureCriteria& criteria) {
  const double Ps_crit = (1.0 - criteria.steady_state_error_max) * demand.pressure;
  return steady_drive_force(v, demand.current) - v.Af * (Ps_crit - v.Pr) - v.Ff2 -
         v.Kh * v.x0;  // Eq. 5 at rest
}

double kp_crit_static(const ValveParams& v, const Demand& demand, const FailureCriteria& criteria,
                      double Ff1) {
  ValveParams w = v;
  w.Ff1 = Ff1;
  return critical_pressure_gain_static(w, demand, criteria);
}

std::optional<double> kp_crit_nonlinear(const ValveParams& v, const Demand& demand,
                                        const FailureCriteria& criteria, const SolverSettings& s,
                                        double Ff1) {
  ValveParams w = v;
  w.Ff1 = Ff1;
  Evaluator e(w, demand, criteria, s, DegradationParameter::kp, ValveModel::nonlinear);
  auto g = [&](double kp) { return e.violation(Criterion::steady_state_error, kp, 0.0); };
  const double hi = v.kp, lo = 0.01 * v.kp;
  const double seed = std::clamp(critical_pressure_gain_static(w, demand, criteria), lo, hi);
  // Coarse bracket search around the static estimate, widening x4 until the sign changes.
  double ok = std::min(hi, seed * 1.01), bad = std::max(lo, seed * 0.99);
  double g_ok = g(ok), g_bad = g(bad);
  for (double width = 0.04; g_ok > 0.0 && ok < hi; width *= 4.0) {
    bad = ok, g_bad = g_ok;
    ok = std::min(hi, seed * (1.0 + width));
    g_ok = g(ok);
  }
  if (g_ok > 0.0) return hi;  // violated already at the valve's gain
  for (double width = 0.04; g_bad <= 0.0 && bad > lo; width *= 4.0) {
    ok = bad, g_ok = g_bad;
    bad = std::max(lo, seed * (1.0 - width));
    g_bad = g(bad);
  }
  if (g_bad <= 0.0) return std::nullopt;  // never violated in the physical range
  return solve_bracket(g, ok, g_ok, bad, g_bad, 1e-7);
}

}  // namespace servolife
