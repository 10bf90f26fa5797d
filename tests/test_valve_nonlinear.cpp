// Nonlinear whole-valve model (Eqs. 1-8, 10): paper Fig. 3, the steady force balance, the
// analytic steady state against the simulation, the orifice law, stops and friction.
#include <algorithm>
#include <cmath>

#include <catch2/catch.hpp>

#include "engine/config/config.hpp"
#include "models/failure_criteria.hpp"
#include "models/valve_nonlinear.hpp"

using namespace servolife;

namespace {
const std::string kBaseline = std::string(SERVOLIFE_SOURCE_DIR) + "/configs/baseline.toml";
}  // namespace

TEST_CASE("Fig. 3: 21 MPa at 60 mA, settling 0.02-0.06 s, no overshoot", "[nonlinear]") {
  const Config c = load_config(kBaseline);
  const StepResponse r =
      step_response(c.valve, c.demand, c.criteria, c.solver, ValveModel::nonlinear);
  // Paper Fig. 3 / Sec. 3.4: "stabilizes at 21 MPa after receiving the 60 mA input signal".
  CHECK(r.metrics.final_pressure == Approx(21.0e6).epsilon(0.005));
  // Fig. 3 settles within a few hundredths of a second (spec 4: ~0.025-0.04 s).
  CHECK(r.metrics.settling_time >= 0.02);
  CHECK(r.metrics.settling_time <= 0.06);
  CHECK(r.metrics.overshoot < 0.01);  // Fig. 3 shows no overshoot
  CHECK(std::abs(r.metrics.steady_state_error) < 0.005);
}

TEST_CASE("steady force balance at Ps = Ph leaves the spool open", "[nonlinear]") {
  const Config c = load_config(kBaseline);
  const ValveParams& v = c.valve;
  const double xf = steady_deflection(v, c.demand.current);
  CHECK(xf == Approx(v.r * v.Kt * c.demand.current / (v.Ka - v.Km)).epsilon(1e-15));  // Eqs. 2-3
  // Eq. 5 at rest with Ps = Ph: Av*kp*xf - (Ph - Pr)*Af - Ff = Kh*xv.
  const double xv = (v.Av * v.kp * xf - (v.Ph - v.Pr) * v.Af - v.Ff()) / v.Kh;
  CHECK(xv > v.x0);
  CHECK(xv < v.stroke);
  const NonlinearSteadyState ss = nonlinear_steady_state(v, c.demand.current);
  CHECK(ss.saturated);
  CHECK(ss.Ps == v.Ph);
  CHECK(ss.xv == Approx(xv).epsilon(1e-12));
  // The simulation ends there: spool position to 1e-5 (integration tolerance 1e-7 relative).
  const ValveTrajectory tr = simulate_nonlinear(v, c.demand.current, c.solver);
  CHECK(tr.xv.back() == Approx(xv).epsilon(1e-5));
  CHECK(tr.theta.back() == Approx(xf / v.r).epsilon(1e-9));
}

TEST_CASE("analytic steady state equals the simulated one below saturation", "[nonlinear]") {
  Config c = load_config(kBaseline);
  // Degraded valves whose spool comes to rest on the supply edge (xv = x0):
  // Ps_inf = Pr + (Av*kp*xf - Ff - Kh*x0)/Af (Eq. 5 at rest).
  for (const auto& [kp, Ff1] :
       {std::pair{4.5e10, 7.29}, std::pair{3.0e10, 0.0}, std::pair{5.0e10, 29.17}}) {
    ValveParams v = c.valve;
    v.kp = kp;
    v.Ff1 = Ff1;
    const NonlinearSteadyState ss = nonlinear_steady_state(v, c.demand.current);
    REQUIRE_FALSE(ss.saturated);
    const double xf = steady_deflection(v, c.demand.current);
    CHECK(ss.Ps == Approx(v.Pr + (v.Av * kp * xf - v.Ff() - v.Kh * v.x0) / v.Af).epsilon(1e-14));
    const ValveTrajectory tr = simulate_nonlinear(v, c.demand.current, c.solver);
    // The cavity approaches Ps_inf with tau ~ 9 ms; after 0.15 s the gap is ~e^-14 of the rise.
    CHECK(tail_mean(tr.t, tr.Ps) == Approx(ss.Ps).epsilon(1e-5));
    CHECK(tr.xv.back() == Approx(v.x0).epsilon(1e-4));
  }
}

TEST_CASE("orifice flow follows Eq. 8 with overlap and return edge", "[nonlinear]") {
  const ValveParams v = load_config(kBaseline).valve;
  const double lam = 1e-4;  // regularisation below 1e-4*(Ph - Pr) = 2 kPa only
  const double xv = 1e-4, Ps = 10e6;
  // Eq. 8 by hand: Cv*W*(xv - x0)*sqrt(2(Ph - Ps)/rho).
  CHECK(orifice_flow(v, xv, Ps, lam) ==
        Approx(v.Cv * v.W * (xv - v.x0) * std::sqrt(2.0 * (v.Ph - Ps) / v.rho)).epsilon(1e-14));
  CHECK(orifice_flow(v, -xv, Ps, lam) ==
        Approx(-v.Cv * v.W * (xv - v.x0) * std::sqrt(2.0 * (Ps - v.Pr) / v.rho)).epsilon(1e-14));
  CHECK(orifice_flow(v, 0.5 * v.x0, Ps, lam) == 0.0);  // overlap: no flow
  CHECK(orifice_flow(v, -0.5 * v.x0, Ps, lam) == 0.0);
  CHECK(orifice_flow(v, xv, v.Ph, lam) == 0.0);       // no drop, no flow
  CHECK(orifice_flow(v, xv, v.Ph + 1e5, lam) < 0.0);  // Ps > Ph drives oil back (guard)
  // Continuity at the regularisation edge dp = 1e-4*(Ph - Pr).
  const double dp = lam * (v.Ph - v.Pr);
  CHECK(orifice_flow(v, xv, v.Ph - dp * (1 - 1e-9), lam) ==
        Approx(orifice_flow(v, xv, v.Ph - dp * (1 + 1e-9), lam)).epsilon(1e-8));
}

TEST_CASE("stroke stops hold and Ps never exceeds Ph", "[nonlinear]") {
  const Config c = load_config(kBaseline);
  const ValveTrajectory tr = simulate_nonlinear(c.valve, c.demand.current, c.solver);
  // The initial drive (Av*kp*xf + Pr*Af - Ff = 167 N) would push the spool to 0.8 mm: it must
  // hit the 0.2 mm stop (an event) and stay within it.
  CHECK(tr.events >= 2);  // impact on the stop, release from it
  CHECK(*std::max_element(tr.xv.begin(), tr.xv.end()) <= c.valve.stroke * (1 + 1e-12));
  CHECK(*std::max_element(tr.xv.begin(), tr.xv.end()) == Approx(c.valve.stroke).epsilon(1e-12));
  CHECK(*std::max_element(tr.Ps.begin(), tr.Ps.end()) <= c.valve.Ph * (1 + 1e-7));
  CHECK(*std::min_element(tr.Ps.begin(), tr.Ps.end()) >= 0.0);
}

TEST_CASE("Coulomb friction opposes the closing motion at the end of the rise", "[nonlinear]") {
  Config c = load_config(kBaseline);
  ValveParams v = c.valve;
  v.friction = FrictionModel::coulomb;
  v.kp = 4.5e10;
  v.Ff1 = 7.29;
  const ValveTrajectory tr = simulate_nonlinear(v, c.demand.current, c.solver);
  const double drive = v.Av * v.kp * steady_deflection(v, c.demand.current);
  // The spool slides back onto the supply edge while Ps rises, so Ff = Ff*sgn(xv') pushes it
  // open: Eq. 5 at rest gives Ps_inf = Pr + (drive + Ff - Kh*x0)/Af, the constant-friction
  // balance with Ff reversed (19.25 MPa against 16.87 MPa).
  const double expected = v.Pr + (drive + v.Ff() - v.Kh * v.x0) / v.Af;
  CHECK(tr.Ps.back() == Approx(expected).epsilon(1e-4));  // slow creep, tau ~ 30 ms: 3e-6 left
  const ValveParams constant = [&] {
    ValveParams w = v;
    w.friction = FrictionModel::constant;
    return w;
  }();
  CHECK(nonlinear_steady_state(constant, c.demand.current).Ps < 0.9 * expected);
  CHECK(tr.events >= 3);  // starts stuck (|F| < Ff), breaks free, hits the stop, leaves it
}
