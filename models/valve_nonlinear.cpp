#include "models/valve_nonlinear.hpp"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>

#include "models/model_error.hpp"

namespace servolife {

namespace {

namespace odeint = boost::numeric::odeint;

// Scaled state y = (theta/kTheta, omega/(kTheta/kTime), xv/kX, v/(kX/kTime), Ps/kP), so that
// one absolute tolerance is meaningful for every component.
constexpr double kTheta = 1e-3;  // rad
constexpr double kX = 1e-4;      // m
constexpr double kP = 1e7;       // Pa
constexpr double kTime = 1e-3;   // s, velocity scale = position scale / kTime
using State = std::array<double, 5>;

struct Physical {
  double theta, omega, xv, v, Ps;
};
Physical unscale(const State& y) {
  return {y[0] * kTheta, y[1] * (kTheta / kTime), y[2] * kX, y[3] * (kX / kTime), y[4] * kP};
}
State scale(const Physical& p) {
  return {p.theta / kTheta, p.omega * kTime / kTheta, p.xv / kX, p.v * kTime / kX, p.Ps / kP};
}

// What the spool is doing: moving freely, held at a stroke stop, or stuck (Coulomb).
enum class Spool { free, upper_stop, lower_stop, stuck };
struct Mode {
  Spool spool = Spool::free;
  int dir = 1;  // Coulomb: direction of motion in free mode (friction opposes it)
};

// Regularised sqrt law of Eq. 8 (the guard of its domain): sgn(dp)*sqrt(|dp|) for
// |dp| >= p_lam; below, the odd cubic (dp/(4 sqrt(p_lam)))*(5 - (dp/p_lam)^2), which matches
// value and slope at |dp| = p_lam and has a finite (laminar) slope at dp = 0.
double root_law(double dp, double p_lam) {
  const double a = std::abs(dp);
  if (a >= p_lam) return std::copysign(std::sqrt(a), dp);
  const double x = dp / p_lam;
  return 0.25 * dp / std::sqrt(p_lam) * (5.0 - x * x);
}

struct Rhs {
  Rhs(const ValveParams& valve, double current, double laminar_fraction)
      : v(valve),
        ic(current),
        p_lam(laminar_fraction * (valve.Ph - valve.Pr)),
        torque(valve.Kt * current),
        net_stiffness(valve.Ka - valve.Km),
        inv_Ja(1.0 / valve.Ja),
        inv_mv(1.0 / valve.mv),
        drive_gain(valve.kp * valve.r * valve.Av),
        k_orifice(valve.Cv * valve.W * std::sqrt(2.0 / valve.rho)),
        E_over_Vt(valve.E / valve.Vt) {}

  const ValveParams& v;
  double ic;
  double p_lam;
  Mode mode;
  // Constant groups of the equations, precomputed.
  double torque;         // Kt*ic [N·m], Eq. 1
  double net_stiffness;  // Ka - Km [N·m/rad], Eq. 2
  double inv_Ja, inv_mv;
  double drive_gain;  // kp*r*Av [N/rad]: dP*Av = kp*xf*Av = kp*r*theta*Av, Eqs. 3-4
  double k_orifice;   // Cv*W*sqrt(2/rho), Eq. 8
  double E_over_Vt;   // Eq. 10

  // Spool force without friction, damping and stops: Eq. 5 drive and feedback minus Kh*xv.
  double static_force(const Physical& p) const {
    return drive_gain * p.theta - (p.Ps - v.Pr) * v.Af - v.Kh * p.xv;
  }
  // Friction of Eq. 6: constant force opposing opening (paper, Fig. 2), or Coulomb.
  double friction() const {
    return v.friction == FrictionModel::constant ? v.Ff() : mode.dir * v.Ff();
  }
  void operator()(const State& y, State& dy, double /*t*/) const {
    const Physical p = unscale(y);
    // Eq. 2: Ja*theta'' + Ba*theta' + (Ka - Km)*theta = Kt*ic
    const double alpha = (torque - v.Ba * p.omega - net_stiffness * p.theta) * inv_Ja;
    // Eq. 5: mv*xv'' = dP*Av - (Ps - Pr)*Af - Bv*xv' - Kh*xv - Ff
    double accel = 0.0, vel = 0.0;
    if (mode.spool == Spool::free) {
      vel = p.v;
      accel = (static_force(p) - v.Bv * p.v - friction()) * inv_mv;
    }
    // Eq. 10: Ps' = (E/Vt)*QL, QL from Eq. 8
    const double dPs = E_over_Vt * orifice_flow_regularised(p.xv, p.Ps);
    dy = {p.omega * (1.0 / kTheta), alpha * (kTime / kTheta), vel * (1.0 / kX),
          accel * (kTime / kX), dPs * (1.0 / kP)};
  }
  // Eq. 8: QL = Cv*W*(xv - x0)*sqrt(2(Ph - Ps)/rho) on the supply edge, the mirror on the
  // return edge, zero in the overlap |xv| <= x0.
  double orifice_flow_regularised(double xv, double Ps) const {
    if (xv > v.x0) return k_orifice * (xv - v.x0) * root_law(v.Ph - Ps, p_lam);
    if (xv < -v.x0) return -k_orifice * (-xv - v.x0) * root_law(Ps - v.Pr, p_lam);
    return 0.0;
  }
};

// The mode a spool at rest (v = 0) at position xv takes under the current forces.
Mode settle(const Rhs& rhs, const Physical& p) {
  const ValveParams& v = rhs.v;
  const double f0 = rhs.static_force(p);
  const bool at_upper = p.xv >= v.stroke, at_lower = p.xv <= -v.stroke;
  if (v.friction == FrictionModel::constant) {
    const double net = f0 - v.Ff();
    if (at_upper && net >= 0.0) return {Spool::upper_stop, 1};
    if (at_lower && net <= 0.0) return {Spool::lower_stop, -1};
    return {Spool::free, 1};
  }
  if (std::abs(f0) <= v.Ff()) return {Spool::stuck, 1};
  const int dir = f0 > 0.0 ? 1 : -1;
  if (at_upper && dir > 0) return {Spool::upper_stop, 1};
  if (at_lower && dir < 0) return {Spool::lower_stop, -1};
  return {Spool::free, dir};
}

// Guard functions of the current mode; an event fires when one goes from >= 0 to < 0.
constexpr int kGuards = 3;
std::array<double, kGuards> guards(const Rhs& rhs, const State& y) {
  constexpr double kOff = std::numeric_limits<double>::infinity();
  const ValveParams& v = rhs.v;
  const Physical p = unscale(y);
  const bool constant = v.friction == FrictionModel::constant;
  switch (rhs.mode.spool) {
    case Spool::free:
      return {(v.stroke - p.xv) / kX, (p.xv + v.stroke) / kX,
              constant ? kOff : rhs.mode.dir * p.v * kTime / kX};
    case Spool::upper_stop:
      return {rhs.static_force(p) + (constant ? -v.Ff() : v.Ff()), kOff, kOff};
    case Spool::lower_stop:  // leaves upwards once the force exceeds Ff (both models)
      return {v.Ff() - rhs.static_force(p), kOff, kOff};
    case Spool::stuck:
      return {v.Ff() - std::abs(rhs.static_force(p)), kOff, kOff};
  }
  return {kOff, kOff, kOff};
}

using Dense = odeint::result_of::make_dense_output<odeint::runge_kutta_dopri5<State>>::type;

// Locate the earliest guard crossing inside the last step; returns the time just past it.
double locate_event(Dense& stepper, const Rhs& rhs, int guard, double t0, double t1) {
  State y;
  auto g = [&](double t) {
    stepper.calc_state(t, y);
    return guards(rhs, y)[guard];
  };
  const double g0 = g(t0), g1 = g(t1);
  if (g0 < 0.0) return t0;  // interpolation round-off at the step start
  boost::math::tools::eps_tolerance<double> tol(40);
  std::uintmax_t iters = 60;
  const auto bracket = boost::math::tools::toms748_solve(g, t0, t1, g0, g1, tol, iters);
  // Return a time at which the guard is already negative, so the transition is taken.
  double te = bracket.second;
  for (int k = 0; k < 8 && g(te) >= 0.0; ++k) te = std::min(t1, te + (t1 - t0) * 1e-12 * (1 << k));
  return g(te) < 0.0 ? te : t1;
}

// Apply the transition at an event: impacts stop the spool (inelastic), reversals stop it,
// then the spool settles into the mode its forces dictate.
Mode transition(const Rhs& rhs, State& y) {
  Physical p = unscale(y);
  p.xv = std::clamp(p.xv, -rhs.v.stroke, rhs.v.stroke);
  if (rhs.mode.spool == Spool::free) p.v = 0.0;  // impact or velocity reversal
  y = scale(p);
  return settle(rhs, p);
}

struct Sampler {
  const SolverSettings& s;
  ValveTrajectory& out;
  std::size_t n;
  std::size_t next = 0;
  void sample_until(Dense& stepper, double t_end) {
    State y;
    while (next < n) {
      const double t = static_cast<double>(next) * s.output_step;
      if (t > t_end) break;
      stepper.calc_state(t, y);
      const Physical p = unscale(y);
      out.t.push_back(t);
      out.theta.push_back(p.theta);
      out.xv.push_back(p.xv);
      out.Ps.push_back(p.Ps);
      ++next;
    }
  }
};

bool all_finite(const State& y) {
  return std::all_of(y.begin(), y.end(), [](double x) { return std::isfinite(x); });
}

// One step of the dense-output stepper; Odeint's own failure (no step size meets the
// tolerances) is a ModelError like the step limit.
std::pair<double, double> do_step(Dense& stepper, const Rhs& rhs) {
  try {
    return stepper.do_step(std::cref(rhs));
  } catch (const odeint::odeint_error& e) {
    throw ModelError(ModelFailure::solver_steps,
                     std::string("the integrator cannot meet the tolerances (") + e.what() +
                         ") at t = " + model_number(stepper.current_time()) + " s");
  }
}

}  // namespace

double orifice_flow(const ValveParams& v, double xv, double Ps, double laminar_fraction) {
  const Rhs rhs(v, 0.0, laminar_fraction);
  return rhs.orifice_flow_regularised(xv, Ps);
}

double steady_deflection(const ValveParams& v, double ic) {
  return v.r * v.Kt * ic / (v.Ka - v.Km);  // Eqs. 2-3 at rest
}

double steady_drive_force(const ValveParams& v, double ic) {
  return v.Av * v.kp * steady_deflection(v, ic);
}

NonlinearSteadyState nonlinear_steady_state(const ValveParams& v, double ic,
                                            const NonlinearOptions& opt) {
  const double xf = steady_deflection(v, ic);
  const double drive = steady_drive_force(v, ic) - v.Ff();  // Eq. 4-6: dP*Av - Ff
  const auto spool_at = [&](double Ps) {                    // Eq. 5 at rest, within the stops
    const double f = drive - (Ps - v.Pr) * v.Af;
    if (v.Kh == 0.0) return f > 0.0 ? v.stroke : (f < 0.0 ? -v.stroke : 0.0);
    return std::clamp(f / v.Kh, -v.stroke, v.stroke);
  };
  // Open to supply at Ps = Ph: the cavity fills to Ph (Eq. 8 flow vanishes only there).
  if (drive - (v.Ph - v.Pr) * v.Af >= v.Kh * v.x0) return {xf, spool_at(v.Ph), v.Ph, true};
  // Otherwise the supply edge closes at Ps_close (xv = x0) ...
  const double Ps_close = v.Pr + (drive - v.Kh * v.x0) / v.Af;
  const double Ps0 = opt.initial_pressure;
  if (Ps0 < Ps_close) return {xf, v.x0, Ps_close, false};
  // ... or the return edge opens and drains the cavity to Ps_open (xv = -x0), but not below
  // Pr, where the return flow of Eq. 8 vanishes with the spool still open to return ...
  const double Ps_open = v.Pr + (drive + v.Kh * v.x0) / v.Af;
  if (Ps0 > Ps_open) {
    return Ps_open >= v.Pr ? NonlinearSteadyState{xf, -v.x0, Ps_open, false}
                           : NonlinearSteadyState{xf, spool_at(v.Pr), v.Pr, false};
  }
  // ... or the spool never leaves the overlap and Ps keeps its initial value.
  return {xf, spool_at(Ps0), Ps0, false};
}

ValveTrajectory simulate_nonlinear(const ValveParams& v, double ic, const SolverSettings& s,
                                   const NonlinearOptions& opt) {
  assert(v.Ka > v.Km && v.Ph > v.Pr && s.horizon > 0.0 && s.output_step > 0.0);
  ValveTrajectory out;
  const std::size_t n = series_samples(s.horizon, s.output_step);
  out.t.reserve(n);
  out.theta.reserve(n);
  out.xv.reserve(n);
  out.Ps.reserve(n);

  Rhs rhs(v, ic, opt.laminar_fraction);
  State y = scale({0.0, 0.0, 0.0, 0.0, opt.initial_pressure});
  rhs.mode = settle(rhs, unscale(y));
  auto stepper = odeint::make_dense_output(s.abs_tol, s.rel_tol, s.horizon / 20.0,
                                           odeint::runge_kutta_dopri5<State>());
  double dt = std::min(1e-6, s.output_step);
  stepper.initialize(y, 0.0, dt);
  Sampler sampler{s, out, n};
  constexpr int kMaxEvents = 100000;
  auto g0 = guards(rhs, stepper.current_state());
  while (sampler.next < n) {
    if (out.steps >= opt.max_steps) {
      throw ModelError(ModelFailure::solver_steps,
                       "the integrator took " + std::to_string(out.steps) +
                           " steps and reached only t = " + model_number(stepper.current_time()) +
                           " s of " + model_number(s.horizon) + " s (abs_tol " +
                           model_number(s.abs_tol) + ", rel_tol " + model_number(s.rel_tol) + ")");
    }
    const auto [t0, t1] = do_step(stepper, rhs);
    ++out.steps;
    if (!all_finite(stepper.current_state())) {
      throw ModelError(ModelFailure::non_finite,
                       "the valve state is not finite at t = " + model_number(t1) + " s");
    }
    const auto g1 = guards(rhs, stepper.current_state());
    int hit = -1;
    double t_event = t1;
    for (int k = 0; k < kGuards; ++k) {
      if (g0[k] >= 0.0 && g1[k] < 0.0) {
        const double te = locate_event(stepper, rhs, k, t0, t1);
        if (te <= t_event) t_event = te, hit = k;
      }
    }
    sampler.sample_until(stepper, t_event);
    if (hit < 0) {
      g0 = g1;
      continue;
    }
    if (++out.events > kMaxEvents) throw std::runtime_error("nonlinear valve: event storm");
    stepper.calc_state(t_event, y);
    rhs.mode = transition(rhs, y);
    dt = std::max(stepper.current_time_step(), 1e-9);
    stepper.initialize(y, t_event, dt);
    g0 = guards(rhs, y);
  }
  return out;
}

}  // namespace servolife
