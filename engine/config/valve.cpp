// Reading of [valve], [demand], [criteria] and [solver]. Units are those of the config file;
// everything is SI except where the key name says otherwise (e.g. current_mA).
#include <fmt/format.h>

#include "engine/config/config.hpp"
#include "engine/config/derived_params.hpp"
#include "engine/toml/reader.hpp"
#include "models/step_metrics.hpp"

namespace servolife {

// Physical ranges: each bound lies orders of magnitude beyond any servo valve (the baseline's
// value in the comment), so that every value allowed gives a response the solver can
// integrate in bounded work and finite arithmetic (a torque coefficient of 1e308 N·m/A or a
// supply of 1e308 Pa is no valve: it overflowed or hung the solver).
ValveParams read_valve(const TableReader& t) {
  using R = Range;
  // Keys of the step response only are read through `dyn` views (kStepResponseOnly).
  const std::string step_only(kStepResponseOnly);
  ValveParams v{};
  const TableReader tm = t.table("torque_motor");
  const TableReader tm_dyn = tm.not_in_life_model(step_only);
  v.Kt = tm.number("Kt", "N·m/A", R::open_closed(0.0, 1e3));     // 2.122
  v.Km = tm.number("Km", "N·m/rad", R::closed(0.0, 1e6));        // 15
  v.Ka = tm.number("Ka", "N·m/rad", R::open_closed(0.0, 1e6));   // 40
  v.Ja = tm_dyn.number("Ja", "kg·m²", R::closed(1e-12, 1.0));    // 4e-7
  v.Ba = tm_dyn.number("Ba", "N·m·s/rad", R::closed(0.0, 1e3));  // 2.5e-3
  v.r = tm.number("r", "m", R::open_closed(0.0, 1.0));           // 0.012

  const TableReader amp = t.table("jet_amplifier");
  v.kp = amp.number("kp", "Pa/m", R::open_closed(0.0, 1e14));  // 6e10

  const TableReader sp = t.table("spool");
  const TableReader sp_dyn = sp.not_in_life_model(step_only);
  v.Av = sp.number("Av", "m²", R::open_closed(0.0, 1.0));    // 4.5e-5
  v.Af = sp.number("Af", "m²", R::open_closed(0.0, 1.0));    // 6.99e-6
  v.mv = sp_dyn.number("mv", "kg", R::closed(1e-6, 1e3));    // 0.012
  v.Bv = sp_dyn.number("Bv", "N·s/m", R::closed(0.0, 1e7));  // 60
  v.Kh = sp.number("Kh", "N/m", R::closed(0.0, 1e10));       // 2e5
  v.Ff1 = sp.not_in_life_model(
                "the clamping model sets Ff1 of every class (Eqs. 47-48); valve.spool.Ff1 is the "
                "clean-oil friction of the step commands")
              .number("Ff1", "N", R::closed(0.0, 1e7));               // 0
  v.Ff2 = sp.number("Ff2", "N", R::closed(0.0, 1e7));                 // 1
  v.stroke = sp_dyn.number("stroke", "m", R::open_closed(0.0, 1.0));  // 2e-4
  const std::string friction =
      sp_dyn.text_or("friction_model", "constant", {"constant", "coulomb"});
  v.friction = friction == "coulomb" ? FrictionModel::coulomb : FrictionModel::constant;

  const TableReader fl = t.table("flow");
  const TableReader fl_dyn = fl.not_in_life_model(step_only);
  v.Cv = fl_dyn.number("Cv", "-", R::open_closed(0.0, 1.0));   // 0.62
  v.W = fl_dyn.number("W", "m", R::open_closed(0.0, 1.0));     // 3e-3
  v.x0 = fl.number("x0", "m", R::closed(0.0, 1.0));            // 5e-6
  v.Vt = fl_dyn.number("Vt", "m³", R::closed(1e-12, 1.0));     // 5e-5
  v.E = fl_dyn.number("E", "Pa", R::closed(1e5, 1e12));        // 1e9
  v.rho = fl_dyn.number("rho", "kg/m³", R::closed(1.0, 1e5));  // 1070
  v.Ph = fl_dyn.number("Ph", "Pa", R::open_closed(0.0, 1e9));  // 21e6
  v.Pr = fl.number("Pr", "Pa", R::closed(0.0, 1e9));           // 0.5e6

  // Derived from the keys above unless given (engine/config/derived_params.hpp): NaN until then.
  const TableReader lin = t.table("linear").not_in_life_model(step_only);
  v.kq = lin.derived_number("kq", "m²/s", R::open_closed(0.0, 1e3), kKqFormula);   // 0.2606
  v.kc = lin.derived_number("kc", "m³/(s·Pa)", R::closed(0.0, 1e-3), kKcFormula);  // 1.1e-13
  const std::string sign = lin.text_or("kc_sign", "physical", {"physical", "printed"});
  v.kc_sign = sign == "printed" ? KcSign::printed : KcSign::physical;
  return v;
}

Demand read_demand(const TableReader& t) {
  Demand d{};
  d.current = t.number("current_mA", "mA", Range::open_closed(0.0, 1000.0)) * 1e-3;
  d.pressure = t.number("pressure_MPa", "MPa", Range::open_closed(0.0, 1e3)) * 1e6;
  return d;
}

FailureCriteria read_criteria(const TableReader& t) {
  FailureCriteria c{};
  // The life model's Eq. 49 is the steady-state-error criterion of the static balance.
  const TableReader dyn = t.not_in_life_model(std::string(kStepResponseOnly));
  c.settling_multiple = dyn.number("settling_multiple", "-", Range::open(1.0, 1e6));
  c.overshoot_max = dyn.number("overshoot_max", "-", Range::open(0.0, 10.0));
  c.steady_state_error_max = t.number("steady_state_error_max", "-", Range::open(0.0, 1.0));
  c.settling_band = dyn.number("settling_band", "-", Range::open(0.0, 0.5));
  return c;
}

// Tolerances the Dormand-Prince 5(4) integrator can meet in double precision on the scaled
// state (components of order 1); a horizon and an output step that keep a series within
// kMaxSeriesSamples (models/step_metrics.hpp). The step response is extended up to
// 64 x horizon_s until steady (models/failure_criteria.hpp).
SolverSettings read_solver(const TableReader& t) {
  SolverSettings s{};
  s.abs_tol = t.number_or("abs_tol", 1e-10, "-", Range::closed(1e-14, 1e-2));
  s.rel_tol = t.number_or("rel_tol", 1e-8, "-", Range::closed(1e-13, 1e-2));
  s.horizon = t.number("horizon_s", "s", Range::open_closed(0.0, 100.0));
  s.output_step = t.number("output_step_s", "s", Range::closed(1e-9, 1.0));
  if (s.output_step > s.horizon) {
    t.fail("output_step_s", fmt::format("output step {} s must not exceed horizon_s = {} s",
                                        s.output_step, s.horizon));
  }
  constexpr double kMaxSteps = static_cast<double>(kMaxSeriesSamples - 1);
  if (s.horizon / s.output_step > kMaxSteps) {
    t.fail("output_step_s",
           fmt::format("horizon_s / output_step_s = {} s / {} s = {:.4g} output steps; allowed: at "
                       "most {} (2^20) output steps per horizon",
                       s.horizon, s.output_step, s.horizon / s.output_step, kMaxSteps));
  }
  return s;
}

}  // namespace servolife
