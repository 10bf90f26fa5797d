#pragma once
// The nonlinear whole-valve model (paper Eqs. 1-8, 10; Fig. 2; spec section 2): second-order
// torque motor, static jet amplifier, spool with friction and stroke stops, nonlinear orifice
// with return edge and overlap, blind brake cavity. The reference model of servolife.
#include <vector>

#include "models/step_metrics.hpp"
#include "models/valve_params.hpp"

namespace servolife {

// Numerical details of the nonlinear model that are not valve parameters.
struct NonlinearOptions {
  // Orifice regularisation: below this pressure drop, as a fraction of (Ph - Pr), the
  // sqrt law of Eq. 8 turns smoothly into a laminar (linear) law, so the flow keeps a finite
  // pressure derivative at Ps = Ph. Changes the response only within ~1e-4 of Ph.
  double laminar_fraction = 1e-4;
  // Initial brake pressure Ps(0) [Pa] (the paper starts from x = 0).
  double initial_pressure = 0.0;
  // Accepted integrator steps allowed per response: beyond, the tolerances cannot be met
  // (ModelError solver_steps) instead of a hang. The baseline needs a few hundred.
  int max_steps = 1'000'000;
};

// A simulated step response, sampled every SolverSettings::output_step from t = 0.
struct ValveTrajectory {
  std::vector<double> t;      // [s]
  std::vector<double> theta;  // armature angle [rad]
  std::vector<double> xv;     // spool displacement [m]
  std::vector<double> Ps;     // brake pressure [Pa]
  int events = 0;             // stop impacts, stop releases, stick/slip transitions
  int steps = 0;              // accepted integrator steps
};

// Step response to a current step ic [A] at t = 0 from rest, integrated with Boost.Odeint
// Dormand-Prince 5(4) with dense output on a scaled state; stroke stops (and Coulomb
// stick/slip) are located as events on the dense output. Throws ModelError: solver_steps
// past opt.max_steps accepted steps (or when Odeint cannot adjust its step), series_length
// past kMaxSeriesSamples samples, non_finite when the state overflows.
ValveTrajectory simulate_nonlinear(const ValveParams& v, double ic, const SolverSettings& s,
                                   const NonlinearOptions& opt = {});

// Flow into the brake cavity, Eq. 8 with the return edge and overlap, regularised near
// zero pressure drop as NonlinearOptions::laminar_fraction [m³/s].
double orifice_flow(const ValveParams& v, double xv, double Ps, double laminar_fraction);

// Steady deflector displacement xf = r*Kt*ic/(Ka - Km) (Eqs. 2-3 at rest) [m].
double steady_deflection(const ValveParams& v, double ic);

// Steady drive force on the spool Av*kp*xf (Eqs. 2-4 at rest: dP = kp*xf on Av) [N]: Eq. 54's
// default Fmax and the top of the Ff1 scan of Eq. 49.
double steady_drive_force(const ValveParams& v, double ic);

// Steady state of the nonlinear model with constant friction (the spool force balance of
// Eq. 5 at rest, exact for FrictionModel::constant):
// - if the spool is still open (xv > x0) with Ps = Ph, the cavity fills to Ph (saturated);
// - otherwise Ps rises until the spool closes onto the overlap edge xv = x0:
//   Av*kp*xf - (Ps - Pr)*Af - Ff = Kh*x0;
// - if even Ps(0) leaves the spool closed, Ps stays at its initial value.
struct NonlinearSteadyState {
  double xf;       // deflector displacement [m]
  double xv;       // spool displacement [m]
  double Ps;       // brake pressure [Pa]
  bool saturated;  // Ps = Ph with the spool open
};
NonlinearSteadyState nonlinear_steady_state(const ValveParams& v, double ic,
                                            const NonlinearOptions& opt = {});

}  // namespace servolife
