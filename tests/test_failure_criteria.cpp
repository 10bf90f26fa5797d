// Step metrics on analytic responses; critical values of Eq. 49 (paper Table 3) by the
// nonlinear simulation, the static force balance and the linear model.
#include <cmath>
#include <numbers>
#include <vector>

#include <catch2/catch.hpp>

#include "engine/config/config.hpp"
#include "models/failure_criteria.hpp"
#include "models/model_error.hpp"
#include "models/valve_linear.hpp"
#include "models/valve_nonlinear.hpp"

using namespace servolife;

namespace {
const std::string kBaseline = std::string(SERVOLIFE_SOURCE_DIR) + "/configs/baseline.toml";

// Paper Table 3: sticking force Ff1 [N] at classes 6/7/8 and the critical pressure gain [Pa/m].
struct TableRow {
  double Ff1, kp_crit;
};
constexpr TableRow kTable3[] = {{7.29, 4.45e10}, {14.57, 4.71e10}, {29.17, 5.25e10}};

PressureSeries sampled(double (*f)(double), double dt, double horizon) {
  PressureSeries s;
  for (int i = 0; i * dt <= horizon + 1e-12; ++i) {
    s.t.push_back(i * dt);
    s.Ps.push_back(f(i * dt));
  }
  return s;
}
}  // namespace

TEST_CASE("step metrics of a first-order response", "[metrics]") {
  // Ps = P(1 - exp(-t/tau)), P = 20 MPa, tau = 10 ms: rise 10-90 % = tau*ln 9,
  // 2 % settling = tau*ln 50 (analytic). Linear interpolation between 10 us samples: ~1e-6.
  const PressureSeries s =
      sampled([](double t) { return 20e6 * (1.0 - std::exp(-t / 0.01)); }, 1e-5, 0.3);
  const StepMetrics m = step_metrics(s.t, s.Ps, 21e6, 0.02, 20e6);
  CHECK(m.rise_time == Approx(0.01 * std::log(9.0)).epsilon(1e-5));
  CHECK(m.settling_time == Approx(0.01 * std::log(50.0)).epsilon(1e-5));
  CHECK(m.overshoot == 0.0);
  CHECK(m.steady_state_error == Approx(1.0 / 21.0).epsilon(1e-12));  // (21 - 20)/21
  // Without the analytic final value the tail mean is used: e^-28.5 away from 20 MPa.
  CHECK(step_metrics(s.t, s.Ps, 21e6, 0.02).final_pressure == Approx(20e6).epsilon(1e-9));
}

TEST_CASE("step metrics of an underdamped second-order response", "[metrics]") {
  // zeta = 0.3, wn = 100 rad/s: overshoot = exp(-pi*zeta/sqrt(1 - zeta^2)) = 37.23 %.
  const PressureSeries s = sampled(
      [](double t) {
        const double z = 0.3, wn = 100.0, wd = wn * std::sqrt(1 - z * z);
        return 1e7 *
               (1 - std::exp(-z * wn * t) * (std::cos(wd * t) + z * wn / wd * std::sin(wd * t)));
      },
      1e-5, 1.0);
  const StepMetrics m = step_metrics(s.t, s.Ps, 1e7, 0.02, 1e7);
  CHECK(m.overshoot ==
        Approx(std::exp(-std::numbers::pi * 0.3 / std::sqrt(1 - 0.09))).epsilon(1e-6));
  // The envelope bound exp(-zeta*wn*t)/sqrt(1-zeta^2) = 0.02 gives 0.1288 s; the true last
  // exit lies within one half-period (pi/wd = 0.033 s) before it.
  CHECK(m.settling_time < 0.1288);
  CHECK(m.settling_time > 0.1288 - 0.033);
}

TEST_CASE("Table 3: kp_crit(Ff1) within 2 %, nonlinear and static paths agree", "[criteria]") {
  const Config c = load_config(kBaseline);
  for (const TableRow& row : kTable3) {
    INFO("Ff1 = " << row.Ff1 << " N");
    const std::optional<double> nonlinear =
        kp_crit_nonlinear(c.valve, c.demand, c.criteria, c.solver, row.Ff1);
    const double fast = kp_crit_static(c.valve, c.demand, c.criteria, row.Ff1);
    REQUIRE(nonlinear.has_value());
    CHECK(*nonlinear == Approx(row.kp_crit).epsilon(0.02));  // paper Table 3
    CHECK(fast == Approx(row.kp_crit).epsilon(0.02));
    CHECK(*nonlinear == Approx(fast).epsilon(0.005));  // (a) vs (b): computed agree to 1e-7
    // The closed form of the static path (spec section 4 with Ff = Ff1 + Ff2 + Kh*x0).
    const ValveParams& v = c.valve;
    const double xf = steady_deflection(v, c.demand.current);
    CHECK(fast == Approx((v.Af * (0.8 * 21e6 - v.Pr) + row.Ff1 + v.Ff2 + v.Kh * v.x0) / (v.Av * xf))
                      .epsilon(1e-12));
  }
}

TEST_CASE("Eq. 49 on kp: steady-state error binds, overshoot never", "[criteria]") {
  const Config c = load_config(kBaseline);
  const double ts0 = step_response(c.valve, c.demand, c.criteria, c.solver, ValveModel::nonlinear)
                         .metrics.settling_time;
  ValveParams v = c.valve;
  v.Ff1 = kTable3[1].Ff1;
  CriticalSearch search;
  search.reference_settling_time = ts0;
  const CriterionValues cv =
      critical_values(v, c.demand, c.criteria, c.solver, DegradationParameter::kp, search);
  // Settling peaks at ~1.94 ts0 just below the saturation threshold (< alpha_s = 2); it is
  // violated only in one narrow band near 4e9 Pa/m (a long-failed valve that fills slowly to
  // Pr), inside the steady-state error's interval. The response never overshoots by 25 %.
  REQUIRE(cv.intervals.settling.size() == 1);
  CHECK(cv.intervals.settling[0].to < 5e9);
  CHECK(cv.intervals.settling[0].to - cv.intervals.settling[0].from < 1e9);
  CHECK_FALSE(cv.overshoot.has_value());
  REQUIRE(cv.intervals.steady_state_error.size() == 1);
  CHECK(cv.intervals.steady_state_error[0].from_range_end);
  REQUIRE(cv.steady_state_error.has_value());
  REQUIRE(cv.critical.has_value());
  CHECK(*cv.critical == *cv.steady_state_error);
  CHECK(*cv.critical == Approx(kp_crit_static(c.valve, c.demand, c.criteria, v.Ff1)).epsilon(1e-5));
}

TEST_CASE("Eq. 49 combines criteria: max for falling kp", "[criteria]") {
  // With alpha_s = 1.2 the settling criterion fires near the saturation threshold (the
  // slow approach to Ph), at a higher gain than the steady-state error: it becomes critical.
  const Config c = load_config(kBaseline);
  FailureCriteria strict = c.criteria;
  strict.settling_multiple = 1.2;
  const CriterionValues cv =
      critical_values(c.valve, c.demand, strict, c.solver, DegradationParameter::kp);
  REQUIRE(cv.settling.has_value());
  REQUIRE(cv.steady_state_error.has_value());
  CHECK(*cv.settling > *cv.steady_state_error);
  CHECK(*cv.critical == *cv.settling);
  // At the critical gain the settling time is 1.2*ts0 (the root toms748 found).
  const double ts0 = step_response(c.valve, c.demand, c.criteria, c.solver, ValveModel::nonlinear)
                         .metrics.settling_time;
  ValveParams at = c.valve;
  at.kp = *cv.settling * (1 - 1e-6);  // just on the violated side
  const double ts =
      step_response(at, c.demand, strict, c.solver, ValveModel::nonlinear).metrics.settling_time;
  CHECK(ts == Approx(1.2 * ts0).epsilon(1e-3));
}

TEST_CASE("Eq. 49 on Ff1: critical friction, min for rising", "[criteria]") {
  const Config c = load_config(kBaseline);
  const CriterionValues cv =
      critical_values(c.valve, c.demand, c.criteria, c.solver, DegradationParameter::Ff1);
  REQUIRE(cv.critical.has_value());
  // Static balance: Ff1 = Av*kp*xf - Af*(0.8*Pd - Pr) - Ff2 - Kh*x0 = 49.07 N at kp0.
  CHECK(*cv.critical ==
        Approx(critical_friction_static(c.valve, c.demand, c.criteria)).epsilon(1e-5));
  CHECK(*cv.critical == Approx(49.07).epsilon(1e-3));
  CHECK_FALSE(cv.overshoot.has_value());
}

TEST_CASE("linear path: only the steady-state error moves with kp", "[criteria]") {
  const Config c = load_config(kBaseline);
  CriticalSearch search;
  search.model = ValveModel::linear;
  const CriterionValues cv =
      critical_values(c.valve, c.demand, c.criteria, c.solver, DegradationParameter::kp, search);
  CHECK_FALSE(cv.settling.has_value());  // kp enters only the forcing (spec section 2)
  CHECK_FALSE(cv.overshoot.has_value());
  REQUIRE(cv.critical.has_value());
  // Closed form: k1*(1 - gamma_E)*Pd = b(kp)*ic - d*Ff + c*Pr + g*Ph with b linear in kp.
  const LinearCoefficients k = linear_coefficients(c.valve);
  const double rest = -k.d * c.valve.Ff() + k.c * c.valve.Pr + k.g * c.valve.Ph;
  const double kp = (k.k1 * 0.8 * c.demand.pressure - rest) / (k.b * c.demand.current) * c.valve.kp;
  CHECK(*cv.critical == Approx(kp).epsilon(1e-6));
}

TEST_CASE("Eq. 49's steady-state error is signed: an output above the demand never fails",
          "[criteria]") {
  // The linear path with the demand at 60 % of the healthy valve's steady output: |Pd - Ps|/Pd
  // = 0.67 > gamma_E would fail the unworn valve; the signed (Pd - Ps)/Pd = -0.67 does not,
  // and kp fails only where the output falls to (1 - gamma_E) Pd (closed form as above).
  Config c = load_config(kBaseline);
  c.demand.pressure = 0.6 * linear_steady_pressure(c.valve, c.demand.current);
  const std::vector<double> t = {0.0, 0.5, 1.0};
  const std::vector<double> above(3, c.demand.pressure / 0.6);  // settled above the demand
  CHECK(step_metrics(t, above, c.demand.pressure, 0.02, above[0]).steady_state_error ==
        Approx(1.0 - 1.0 / 0.6).epsilon(1e-12));
  CriticalSearch search;
  search.model = ValveModel::linear;
  const CriterionValues cv =
      critical_values(c.valve, c.demand, c.criteria, c.solver, DegradationParameter::kp, search);
  REQUIRE(cv.critical.has_value());
  const LinearCoefficients k = linear_coefficients(c.valve);
  const double rest = -k.d * c.valve.Ff() + k.c * c.valve.Pr + k.g * c.valve.Ph;
  const double kp = (k.k1 * 0.8 * c.demand.pressure - rest) / (k.b * c.demand.current) * c.valve.kp;
  CHECK(*cv.critical == Approx(kp).epsilon(1e-6));
  REQUIRE(cv.intervals.steady_state_error.size() == 1);  // [0.01 kp0, kp_crit], not at kp0
  CHECK(cv.intervals.steady_state_error[0].to == Approx(kp).epsilon(1e-6));
  CHECK_FALSE(cv.intervals.steady_state_error[0].to_range_end);
}

TEST_CASE("the steady drive force Av kp xf is Eq. 54's 165 N and the top of the Ff1 scan",
          "[criteria]") {
  // Baseline: xf = r Kt ic/(Ka - Km) = 0.012*2.122*0.06/25 m, Av kp xf = 4.5e-5*6e10*xf
  // = 165.007 N (the Fmax of configs/baseline.toml's comment).
  const Config c = load_config(kBaseline);
  const double drive = steady_drive_force(c.valve, c.demand.current);
  CHECK(drive == Approx(4.5e-5 * 6e10 * 0.012 * 2.122 * 0.06 / 25.0).epsilon(1e-12));
  CHECK(drive == Approx(165.007).epsilon(1e-5));
  CriticalSearch search;
  search.model = ValveModel::linear;
  const CriterionValues cv =
      critical_values(c.valve, c.demand, c.criteria, c.solver, DegradationParameter::Ff1, search);
  CHECK(cv.scan_hi == drive);
}

TEST_CASE("steadiness: a response still creeping at the horizon is not steady", "[metrics]") {
  // First order y = 1 - exp(-t/tau), 2 % band (half-width 0.02 of the final value).
  // tau = 5 ms over 0.15 s: steady value and its value at 75 ms agree to ~1e-7.
  static double tau = 5e-3;
  const auto first_order = [](double t) { return 1.0 - std::exp(-t / tau); };
  const PressureSeries fast = sampled(first_order, 1e-4, 0.15);
  const StepMetrics mf = step_metrics(fast.t, fast.Ps, 1.0, 0.02);
  CHECK(steadiness(fast.t, fast.Ps, mf, 0.02).steady);
  // tau = 40 ms: y(0.15) = 0.976 and the tail mean moved by ~0.08 from 75 ms, far more than
  // kSteadyDrift * 0.02 = 4e-4.
  tau = 40e-3;
  const PressureSeries slow = sampled(first_order, 1e-4, 0.15);
  const StepMetrics ms = step_metrics(slow.t, slow.Ps, 1.0, 0.02);
  const Steadiness st = steadiness(slow.t, slow.Ps, ms, 0.02);
  CHECK_FALSE(st.steady);
  CHECK(st.allowed == Approx(kSteadyDrift * 0.02 * ms.final_pressure));
  CHECK(st.drift > 0.05);
}

TEST_CASE("the integrator's step limit is a ModelError, not a hang", "[nonlinear]") {
  const Config c = load_config(kBaseline);
  NonlinearOptions opt;
  opt.max_steps = 10;  // the baseline needs hundreds
  try {
    simulate_nonlinear(c.valve, c.demand.current, c.solver, opt);
    FAIL("no ModelError");
  } catch (const ModelError& e) {
    CHECK(e.kind() == ModelFailure::solver_steps);
    CHECK_THAT(e.what(), Catch::Contains("10 steps"));
  }
  SolverSettings s = c.solver;
  s.horizon = 1e9;  // 1e13 samples: refused before any allocation
  CHECK_THROWS_AS(simulate_nonlinear(c.valve, c.demand.current, s), ModelError);
}
